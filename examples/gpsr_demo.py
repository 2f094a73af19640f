"""GPSR in simulation, one seeded episode, robot after robot (thesis §4.2): ``make gpsr``.

The robot — the first registered robot that can play GPSR (the Pepper-like one); with
``--all-robots`` (``make gpsr``) each such robot in turn, the Pepper-like robot then the
TIAGo-like one; ``--robot NAME`` (repeatable) picks — in the PyBullet house
(config/gpsr/map.yaml, a scenario of config/gpsr/scenarios/) serves the same episode with the
same graph files: three commands from the arena's generator (seeded) and one
scripted stuck case: a guide command whose start nobody tells it (the person is not in the
house), so the robot waits for an answer until the scripted operator presses Stop Subtask and
the parent goes on. The scenario is fitted to the generated commands
(:mod:`sim_robots.tasks.gpsr.fitting`, seeded; ``--no-fit`` plays it as it is): the people and
objects they ask about are put where they ask, most of the time. For each
command it prints the command, its frame, the subtask graph, the outcome and the referee's
score; it writes ``gpsr_map.png`` (the house from above with the robot's path) and
``gpsr_camera.png`` (the robot camera's final views, four headings) to ``--out`` (one robot) or
``--out``/<robot> (several). Before each robot's episode it prints the SHA-256 of every graph
file it is served from (``graph <robot> <sha256> <file>``), and at the end whether they were
the same for every robot: the thesis's claim that one graph transfers.

Over ROS by default: the fleet of config/launch/gpsr.launch.yaml (house simulator, frame
parser, the robot's GPSR primitive server, executor) under the project's supervisor, the
operator speaking on ``speech/text`` and pressing the robot's Stop Subtask button (Pepper's
tablet, TIAGo's button panel), the referee reading
``sim/house_truth``, the pictures from the simulator's ``sim/snapshot``; the house runs
``--time-scale`` times faster than real time. ``--in-process`` runs the same episode in one
process with no ROS. ``--voice`` (``make gpsr VOICE=1``): every human utterance is spoken
(flite: the operator ``slt``, the house's people ``rms``) over room noise at ``--snr`` dB and
recognised (pocketsphinx, :mod:`sim_robots.tasks.gpsr.voice`); the default stays typed text. Exit status 0 only when, on every robot, all four commands finished
(done, stopped or explained) and the stuck case was stopped, and the graph files were the
same for every robot; 1 otherwise.
"""
from __future__ import annotations

import argparse
import dataclasses
import random
import sys
import time
from pathlib import Path

from taig_ros.runtime import choose_domain, configure_environment  # before rclpy loads

configure_environment()
choose_domain()

from sim_robots.tasks.gpsr.episode import CommandResult, EpisodeResult, graph_digests  # noqa: E402
from sim_robots.tasks.gpsr.fitting import fit_scenario, scenario_yaml  # noqa: E402
from sim_robots.tasks.gpsr.house_map import load_house_map  # noqa: E402
from sim_robots.tasks.gpsr.language import FrameParser, load_arena  # noqa: E402
from sim_robots.tasks.gpsr.language.generator import CommandGenerator  # noqa: E402
from sim_robots.tasks.gpsr.scenario import load_scenario  # noqa: E402
from sim_robots.tasks.gpsr.store import gpsr_store  # noqa: E402
from sim_robots.tasks.gpsr.topics import gpsr_robot, gpsr_robots  # noqa: E402
from taig_core import atomic_write_text  # noqa: E402

STUCK_COMMAND = "guide Jennifer to the bed"
"""The scripted stuck case: guidenostart asks the operator where Jennifer is; she is not in the
house, so nobody says, and the robot waits until Stop Subtask."""
STUCK_PERSON = "jennifer"
"""Who the stuck case asks for: nobody of that name is in the house."""


def _print_result(index: int, result: CommandResult, store) -> None:
    v = result.verdict
    score = ("SUCCESS" if v.success else "FAIL") if v.scored else "unscored"
    frame = result.frame
    print(f"\n--- command {index}: {result.command!r}")
    print(f"    frame:   {frame.frame} {dict(frame.parameters)}"
          + (f" missing {list(frame.missing)}" if frame.missing else ""))
    graph = store.load(result.subtask_graph) if store.exists(result.subtask_graph) else None
    steps = f" ({len(graph.nodes)} nodes)" if graph is not None else ""
    print(f"    subtask graph: {result.subtask_graph}{steps}")
    for line in result.said:
        print(f"      robot: {line}")
    print(f"    outcome: {result.outcome}")
    print(f"    score:   {score}: {v.why}", flush=True)


def _in_process(args, robot, out, arena, house_map, scenario, commands, on_result
                ) -> tuple[EpisodeResult, list[Path]]:
    from sim_robots.tasks.gpsr.episode import run_commands
    from sim_robots.tasks.gpsr.pictures import save_pictures

    pictures: list[Path] = []
    hear = None
    if args.voice:
        from sim_robots.tasks.gpsr.run_cli import print_heard
        from sim_robots.tasks.gpsr.voice import VOICE_LATENCY_S, VoiceChannel

        hear = VoiceChannel(str(arena.directory), args.snr, on_line=print_heard).prepare().hear
    patience = args.stuck_after + (VOICE_LATENCY_S if args.voice else 0.0)
    episode = run_commands(
        arena, house_map, scenario, commands, parser=FrameParser(arena),
        stuck_after=patience, on_result=on_result, robot=robot, hear=hear,
        on_house=lambda house, world: pictures.extend(
            save_pictures(world.detector, world.trace, world.robot.pose, out)))
    return episode, pictures


def _over_ros(args, robot, out, arena, house_map, scenario, commands, on_result
              ) -> tuple[EpisodeResult, list[Path]]:
    from std_srvs.srv import Trigger

    from sim_robots.tasks.gpsr import topics
    from sim_robots.tasks.gpsr.ros_episode import RosSettings, run_commands_ros

    pictures: list[Path] = []

    def snapshot(probe, robot) -> None:
        answer = probe.call_service(Trigger, topics.SNAPSHOT.resolve(robot.ns),
                                    Trigger.Request(), timeout=60.0)
        if answer is None or not answer.success:
            print(f"note: no pictures: {answer.message if answer else 'sim/snapshot timed out'}")
            return
        pictures.extend(Path(p) for p in answer.message.split())

    from sim_robots.tasks.gpsr.voice import VOICE_LATENCY_S

    settings = RosSettings(time_scale=args.time_scale, out_dir=out.resolve(), robot=robot,
                           voice=args.voice, snr_db=args.snr)
    patience = args.stuck_after + (VOICE_LATENCY_S if args.voice else 0.0)
    episode = run_commands_ros(arena, house_map.path, scenario.path, commands,
                               stuck_after=patience, settings=settings,
                               on_result=on_result, on_fleet=snapshot)
    return episode, pictures


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out"))
    ap.add_argument("--seed", type=int, default=3, help="seed of the generated commands")
    ap.add_argument("--scenario", default="episode_2")
    ap.add_argument("--generated", type=int, default=3,
                    help="how many generated commands besides the stuck case (default 3)")
    ap.add_argument("--stuck-after", type=float, default=3.0,
                    help="wall seconds without progress before Stop Subtask is pressed")
    ap.add_argument("--time-scale", type=float, default=4.0,
                    help="sim seconds per wall second of the house over ROS (default 4)")
    ap.add_argument("--no-fit", action="store_true",
                    help="play the scenario as it is (default: the people and objects the "
                         "generated commands ask about are put where they ask)")
    ap.add_argument("--in-process", action="store_true",
                    help="run in one process, no ROS (the house, robot and operator in process)")
    ap.add_argument("--robot", action="append", choices=gpsr_robots(), default=None,
                    help=f"a robot to play (repeatable; default {gpsr_robots()[0]})")
    ap.add_argument("--all-robots", action="store_true",
                    help="play every robot that can play GPSR, in turn: "
                         f"{', '.join(gpsr_robots())}")
    ap.add_argument("--voice", action="store_true",
                    help="people speak and the robot hears them (flite, pocketsphinx)")
    ap.add_argument("--snr", default="20", help="with --voice: room noise SNR in dB, or clean")
    args = ap.parse_args(argv)
    args.snr = None if args.snr.strip().lower() == "clean" else float(args.snr)
    robots = list(gpsr_robots()) if args.all_robots else args.robot or list(gpsr_robots()[:1])
    if args.stuck_after <= 0 or args.time_scale <= 0:
        ap.error("--stuck-after and --time-scale must be positive")
    arena = load_arena()
    parser = FrameParser(arena)
    house_map = load_house_map(arena)
    scenario = load_scenario(arena, args.scenario)
    generator = CommandGenerator(parser.grammar, seed=args.seed)
    generated = generator.generate_many(args.generated)
    args.out.mkdir(parents=True, exist_ok=True)
    if not args.no_fit:
        fitted = fit_scenario(arena, scenario, [c.frame for c in generated],
                              random.Random(args.seed))
        # the stuck case stays stuck only while its person is not in the house
        people = tuple(q for q in fitted.people if q.name.lower() != STUCK_PERSON)
        path = args.out / "gpsr_scenario.yaml"  # the house simulator reads a file
        fitted = dataclasses.replace(fitted, path=path, people=people)
        atomic_write_text(path, scenario_yaml(arena, fitted))
        scenario = fitted
    commands = [c.text for c in generated]
    commands.insert(min(1, len(commands)), STUCK_COMMAND)
    store = gpsr_store()
    how = "in process, no ROS" if args.in_process else \
        f"over ROS (config/launch/gpsr.launch.yaml, time scale {args.time_scale:g})"
    if args.voice:
        how += ", by voice (" + ("clean" if args.snr is None else f"{args.snr:g} dB SNR") + ")"
    run = _in_process if args.in_process else _over_ros
    finished, digests = {}, {}
    for robot in robots:
        profile = gpsr_robot(robot).profile
        out = args.out if len(robots) == 1 else args.out / robot
        out.mkdir(parents=True, exist_ok=True)
        print(f"\n=== the {profile.title} robot ({profile.base.kind} base, voice on "
              f"'{profile.speaker.topic}', Stop Subtask on '{profile.buttons.press_topic}')")
        print(f"GPSR episode: scenario {args.scenario}, seed {args.seed}, {len(commands)} "
              f"commands (command {min(1, len(commands) - 1) + 1} is the scripted stuck case); "
              f"{how}", flush=True)
        digests[robot] = graph_digests(store)
        for path, digest in digests[robot].items():
            print(f"graph {robot} {digest} {path}")
        counter = iter(range(1, len(commands) + 1))
        started = time.perf_counter()
        try:
            episode, pictures = run(args, robot, out, arena, house_map, scenario, commands,
                                    lambda r, counter=counter: _print_result(next(counter), r,
                                                                             store))
        except KeyboardInterrupt:
            print("\ninterrupted", file=sys.stderr)
            return 130
        except (RuntimeError, TimeoutError) as exc:  # SupervisorError is a RuntimeError
            print(f"\nerror: {exc}", file=sys.stderr)
            return 1
        wall = time.perf_counter() - started
        scored = [c for c in episode.commands if c.verdict.scored]
        print(f"\nparent runs: {', '.join(episode.runs)}")
        print(f"score: {sum(c.verdict.success for c in scored)}/{len(scored)} scored commands "
              f"right; outcomes: {', '.join(c.outcome for c in episode.commands)}")
        print(f"{wall:.1f} s wall, {episode.sim_time:.0f} s simulated; pictures: "
              f"{', '.join(map(str, pictures)) or 'none'}")
        stuck = next((c for c in episode.commands if c.command == STUCK_COMMAND), None)
        finished[robot] = episode.all_finished and (stuck is None or stuck.outcome == "stopped")
        print(f"{robot}: all commands finished" if finished[robot]
              else f"{robot}: NOT all commands finished")
    same = all(d == digests[robots[0]] for d in digests.values())
    print(f"\ngraph files: {len(digests[robots[0]])}, the same SHA-256 for "
          f"{', '.join(robots)}" if same else "\ngraph files DIFFER between the robots")
    ok = same and all(finished.values())
    print("all commands finished" if ok else "NOT all commands finished")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
