"""Per-frame success of the GPSR task on seeded generated commands, in the PyBullet house.

Commands come from the arena's generator (:mod:`sim_robots.tasks.gpsr.language.generator`, seeded), three per
episode as the thesis's parent graph (Listing 4.2) takes them, each episode in a fresh house.
The house is the given scenario fitted to the episode's commands (:func:`fit_scenario`, seeded
by the same seed): a person a command names waits where the command says; a person a command
describes by a gesture, pose or gender in a room is put there half the time; an object a
command looks for at a placement lies there most of the time — so a command is not right just
because what it asks about is absent. The robot is
:class:`~sim_robots.tasks.gpsr.house_robot.HouseRobotWorld` (in process, no ROS), the scripted
operator that of :func:`~sim_robots.tasks.gpsr.episode.run_commands`: it answers the robot's
questions at the start, presses Stop Subtask when a subtask has made no progress for
``--stuck-after`` wall seconds, and ends the run when the robot is stuck with no subtask to
stop. The referee (:mod:`sim_robots.tasks.gpsr.referee`) scores each command against the
ground truth of the house before and after it. Usage::

    .venv/bin/python benchmarks/gpsr_task_bench.py [--commands 30] [--seed 1] [--scenario episode_1]
        [--ros [--time-scale 6]]

With ``--ros`` each episode runs over ROS instead: the fleet of ``config/launch/gpsr.launch.yaml``
(house simulator, frame parser, primitive server, executor) with the fitted scenario written to
a file, the operator and referee of :func:`~sim_robots.tasks.gpsr.ros_episode.run_commands_ros`
— the same table, from the robot's topics.

A benchmark, not a test: it prints one line per command, then a table frame -> family, n,
scored, success, rate, Stop Subtask presses, the overall rate and the wall time, and exits 0
whatever the rates are.
"""
from __future__ import annotations

import argparse
import os
import random
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from sim_robots.tasks.gpsr.episode import EpisodeResult, run_commands
from sim_robots.tasks.gpsr.fitting import fit_scenario, scenario_yaml
from sim_robots.tasks.gpsr.house_map import load_house_map
from sim_robots.tasks.gpsr.language import FrameParser, load_arena
from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.tasks.gpsr.language.generator import CommandGenerator
from sim_robots.tasks.gpsr.language.grammar import CommandGrammar
from sim_robots.tasks.gpsr.navigation import Planner
from sim_robots.tasks.gpsr.referee import RULES
from sim_robots.tasks.gpsr.scenario import Scenario, load_scenario


def _over_ros(arena: Arena, house_map, scenario: Scenario, commands: list[str],
              parser: FrameParser, opts) -> EpisodeResult:
    """One episode over ROS: ``scenario`` written to a file for the fleet."""
    from sim_robots.tasks.gpsr.ros_episode import RosSettings, run_commands_ros

    with tempfile.TemporaryDirectory(prefix="gpsr_bench_") as tmp:
        path = Path(tmp) / "scenario.yaml"
        path.write_text(scenario_yaml(arena, scenario), encoding="utf-8")
        return run_commands_ros(arena, house_map.path, path, commands, parser=parser,
                                stuck_after=opts.stuck_after,
                                settings=RosSettings(time_scale=opts.time_scale,
                                                     out_dir=Path(tmp)))


def main() -> int:
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--commands", type=int, default=30)
    args.add_argument("--seed", type=int, default=1)
    args.add_argument("--scenario", default="episode_1")
    args.add_argument("--stuck-after", type=float, default=5.0)
    args.add_argument("--ros", action="store_true",
                      help="run each episode over ROS (a fleet per episode)")
    args.add_argument("--time-scale", type=float, default=6.0,
                      help="with --ros: sim seconds per wall second (default 6)")
    opts = args.parse_args()
    if opts.commands < 1 or opts.stuck_after <= 0 or opts.time_scale <= 0:
        args.error("--commands must be at least 1, --stuck-after and --time-scale positive")
    if opts.ros:  # DDS on this machine, a domain of this run's own
        from taig_ros.runtime import choose_domain

        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ.pop("ROS_LOCALHOST_ONLY", None)
        choose_domain()
    arena = load_arena()
    parser = FrameParser(arena)
    house_map = load_house_map(arena)
    planner = Planner(house_map)
    base = load_scenario(arena, opts.scenario)
    generator = CommandGenerator(CommandGrammar(arena), seed=opts.seed)
    rng = random.Random(opts.seed)
    generated = generator.generate_many(opts.commands)
    rows: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0, 0])  # n, scored, ok, stopped
    started = time.perf_counter()
    sim_time = 0.0
    for k in range(0, len(generated), 3):  # a fresh house for each parent run of three
        batch = generated[k:k + 3]
        scenario = fit_scenario(arena, base, [c.frame for c in batch], rng)
        if opts.ros:
            episode = _over_ros(arena, house_map, scenario, [c.text for c in batch], parser,
                                opts)
        else:
            episode = run_commands(arena, house_map, scenario, [c.text for c in batch],
                                   parser=parser, planner=planner,
                                   stuck_after=opts.stuck_after)
        sim_time += episode.sim_time
        for command in episode.commands:
            verdict, stopped = command.verdict, command.outcome == "stopped"
            row = rows[command.frame.frame or "(none)"]
            row[0] += 1
            row[1] += verdict.scored
            row[2] += verdict.scored and verdict.success
            row[3] += stopped
            mark = "OK " if verdict.success else "no " if verdict.scored else "-- "
            stop = " [Stop Subtask]" if stopped else ""
            print(f"{mark}{command.frame.frame}: {command.command!r} ({command.outcome}) -> "
                  f"{verdict.why}{stop}", flush=True)
        for run in episode.runs:
            if run not in ("completed", "ended"):
                print(f"   episode {k // 3 + 1}: {run}")
    wall = time.perf_counter() - started
    print(f"\n{'frame':20s} {'family':9s} {'n':>3s} {'scored':>6s} {'success':>7s} "
          f"{'rate':>5s} {'stopped':>7s}")
    totals = [0, 0, 0, 0]
    for name in sorted(rows):
        n, scored, ok, stopped = rows[name]
        totals = [a + b for a, b in zip(totals, rows[name])]
        family = RULES[name].__name__.strip("_") if name in RULES else "-"
        rate = f"{100 * ok / scored:4.0f}%" if scored else "    -"
        print(f"{name:20s} {family:9s} {n:3d} {scored:6d} {ok:7d} {rate} {stopped:7d}")
    n, scored, ok, stopped = totals
    rate = f"{100 * ok / scored:4.0f}%" if scored else "    -"
    print(f"{'all':20s} {'':9s} {n:3d} {scored:6d} {ok:7d} {rate} {stopped:7d}")
    how = f"over ROS, time scale {opts.time_scale:g}" if opts.ros else "in process"
    print(f"\n{len(generated)} commands, seed {opts.seed}, scenario {opts.scenario} (fitted per "
          f"episode), --stuck-after {opts.stuck_after:g}, {how}: {wall:.1f} s wall, "
          f"{sim_time:.0f} s simulated")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
