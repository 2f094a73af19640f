"""``taig-gpsr run``: serve given commands on the simulated robot in the house, one JSON
result per command.

::

    taig-gpsr run [--arena DIR] [--map FILE] --scenario FILE|NAME --commands FILE
                  [--robot NAME] [--stuck-after S] [--ros [--time-scale X] [--out DIR]]
                  [--voice [--snr DB|clean]]

Each command (one per line of FILE; blank lines and ``#`` comments skipped) is served by the
thesis's parent graph on the simulated robot in the PyBullet house (``--robot``: any registered
robot that can play GPSR, default the first; its profile gives its base, head camera, voice
and buttons; every robot runs the same graph files, whose SHA-256 go to stderr first), and one
line is printed as soon as its run ends. In process by default
(:func:`~sim_robots.tasks.gpsr.episode.run_commands`); with ``--ros``, over the ROS topics of
the house: the fleet of ``config/launch/gpsr.launch.yaml`` under the supervisor, logs in
``--out``/logs (:func:`~sim_robots.tasks.gpsr.ros_episode.run_commands_ros`). With ``--voice``
every human utterance (the operator's commands and answers, the house's people's answers) is
spoken by a simulated person's voice over room noise at ``--snr`` dB and recognised
(:mod:`sim_robots.tasks.gpsr.voice`): in process through the recogniser directly, over ROS
through the room's microphone and the ``speech_recognizer`` node (the operator waits
:data:`~sim_robots.tasks.gpsr.voice.VOICE_LATENCY_S` longer before Stop Subtask); in process,
what was heard goes to stderr (``heard <who>: <text> (confidence C, grammar) for <said>``).
Needs flite and the ``voice`` extra::

    {"command": ..., "frame": {...}, "subtask_graph": ..., "outcome": ..., "score": {...},
     "said": [...]}

Exit status: 0 when every command was taken and finished (done, stopped by Stop Subtask, or
explained as not served); 1 when a run ended before a command was taken; 2 for a bad arena,
map, scenario or commands file (the message names the file and the entry) or bad arguments;
130 when interrupted (Ctrl-C; the house is closed).

``taig-gpsr`` (:mod:`sim_robots.tasks.gpsr.cli`) hands ``run`` to :func:`main` here, importing this
module only then: the language package never imports the task package.
"""
from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from sim_robots.tasks.gpsr.episode import (
    CommandResult,
    graph_digests,
    read_commands,
    run_commands,
)
from sim_robots.tasks.gpsr.house_map import MapError, load_house_map
from sim_robots.tasks.gpsr.language.arena import ArenaError, default_arena_dir, load_arena
from sim_robots.tasks.gpsr.scenario import ScenarioError, load_scenario, scenarios_dir
from sim_robots.tasks.gpsr.topics import gpsr_robot, gpsr_robots
from sim_robots.tasks.gpsr.voice import (
    DEFAULT_SNR_DB,
    VOICE_LATENCY_S,
    HeardLine,
    VoiceChannel,
)

EXIT_OK, EXIT_UNFINISHED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="taig-gpsr run", description="Serve GPSR commands on a simulated robot in the "
        "PyBullet house (in process, or over ROS with --ros) and print one JSON result per "
        "command.",
        epilog="Exit status: 0 every command finished; 1 a run ended before a command was "
        "taken; 2 bad arena, map, scenario, commands file or arguments.")
    ap.add_argument("--arena", default=None, metavar="DIR",
                    help=f"arena directory (default: {default_arena_dir()})")
    ap.add_argument("--map", default=None, metavar="FILE",
                    help="house map (default: config/gpsr/map.yaml)")
    ap.add_argument("--scenario", required=True, metavar="FILE",
                    help=f"scenario file, or a name in {scenarios_dir()}")
    ap.add_argument("--commands", required=True, metavar="FILE",
                    help="the commands, one per line")
    robots = gpsr_robots()
    ap.add_argument("--robot", default=robots[0] if robots else "", choices=robots,
                    help=f"the robot (default {robots[0] if robots else 'none'}): its profile "
                    "gives its base, head camera, voice and buttons")
    ap.add_argument("--stuck-after", type=float, default=5.0, metavar="S",
                    help="wall seconds without progress before the operator presses Stop "
                    "Subtask (default 5)")
    ap.add_argument("--ros", action="store_true",
                    help="run over ROS: the house simulator, frame parser, primitive server "
                    "and executor as nodes (config/launch/gpsr.launch.yaml)")
    ap.add_argument("--time-scale", type=float, default=1.0, metavar="X",
                    help="with --ros: sim seconds per wall second (default 1)")
    ap.add_argument("--out", default="out", metavar="DIR",
                    help="with --ros: where the nodes' logs (DIR/logs) go (default out)")
    ap.add_argument("--voice", action="store_true",
                    help="every human utterance spoken (flite) and recognised (pocketsphinx) "
                    "instead of typed")
    ap.add_argument("--snr", default=str(DEFAULT_SNR_DB), metavar="DB",
                    help=f"with --voice: the room noise's SNR in dB, or 'clean' (default "
                    f"{DEFAULT_SNR_DB:g})")
    return ap


def snr_value(text: str) -> float | None:
    """``--snr``'s value: None for ``clean``, else the dB (ValueError when neither)."""
    return None if text.strip().lower() == "clean" else float(text)


def print_heard(line: HeardLine) -> None:
    """One line on stderr per utterance of an in-process voice episode."""
    print(f"heard {line.who}: {line.heard.text!r} (confidence {line.heard.confidence:.2f}, "
          f"{line.heard.grammar}) for {line.said!r}", file=sys.stderr, flush=True)


def _print(result: CommandResult) -> None:
    print(json.dumps(result.to_json(), ensure_ascii=False, separators=(",", ":")), flush=True)


def print_digests(robot: str, digests: dict[str, str], file) -> None:
    """One line per graph file: ``graph <robot> <sha256> <file>``."""
    for path, digest in digests.items():
        print(f"graph {robot} {digest} {path}", file=file, flush=True)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``taig-gpsr run``; returns the exit status."""
    args = _parser().parse_args(argv)
    for flag, value in (("--stuck-after", args.stuck_after), ("--time-scale", args.time_scale)):
        if not value > 0:
            print(f"taig-gpsr run: {flag} must be positive", file=sys.stderr)
            return EXIT_BAD_INPUT
    try:
        snr = snr_value(args.snr)
    except ValueError:
        print(f"taig-gpsr run: --snr must be a number of dB or 'clean', got {args.snr!r}",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        arena = load_arena(args.arena)
        house_map = load_house_map(arena, args.map)
        scenario = load_scenario(arena, args.scenario)
        commands = read_commands(args.commands)
    except (ArenaError, MapError, ScenarioError, ValueError) as exc:
        kind = {ArenaError: "arena", MapError: "map", ScenarioError: "scenario"}.get(
            type(exc), "commands")
        print(f"taig-gpsr run: bad {kind}: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    where = "over ROS" if args.ros else "in process (--ros: over the house's ROS topics)"
    if args.voice:
        where += f", by voice ({'clean' if snr is None else f'{snr:g} dB SNR'})"
    robot = gpsr_robot(args.robot).profile
    print(f"taig-gpsr run: {where}; the {robot.title} robot ({robot.base.kind} base); "
          f"{len(commands)} command(s) in {scenario.path.name}", file=sys.stderr)
    print_digests(robot.name, graph_digests(), sys.stderr)
    try:
        if args.ros:
            # deferred: ROS only with --ros
            from sim_robots.tasks.gpsr.ros_episode import RosSettings, run_commands_ros
            from taig_ros.tools.supervisor import SupervisorError  # deferred: ROS only with --ros

            settings = RosSettings(time_scale=args.time_scale, out_dir=Path(args.out),
                                   robot=args.robot, voice=args.voice, snr_db=snr)
            # by voice, an answer comes seconds later than typed: the operator waits longer
            patience = args.stuck_after + (VOICE_LATENCY_S if args.voice else 0.0)
            try:
                episode = run_commands_ros(arena, house_map.path, scenario.path, commands,
                                           stuck_after=patience, settings=settings,
                                           on_result=_print)
            except (SupervisorError, TimeoutError) as exc:
                print(f"taig-gpsr run: the ROS fleet failed: {exc}", file=sys.stderr)
                return EXIT_UNFINISHED
        else:
            channel = VoiceChannel(str(arena.directory), snr, on_line=print_heard).prepare() \
                if args.voice else None
            patience = args.stuck_after + (VOICE_LATENCY_S if args.voice else 0.0)
            episode = run_commands(arena, house_map, scenario, commands,
                                   stuck_after=patience, on_result=_print,
                                   robot=args.robot,
                                   hear=channel.hear if channel is not None else None)
    except KeyboardInterrupt:
        print("taig-gpsr run: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    for i, run in enumerate(episode.runs, 1):
        if run not in ("completed", "ended"):
            print(f"taig-gpsr run: parent run {i}: {run}", file=sys.stderr)
    return EXIT_OK if episode.all_finished else EXIT_UNFINISHED
