"""Per-frame success of the GPSR task on seeded generated commands, in the PyBullet house.

Commands come from the arena's generator (:mod:`sim_robots.gpsr.generator`, seeded), three per
episode as the thesis's parent graph (Listing 4.2) takes them, each episode in a fresh house of
the given scenario. The robot is :class:`~sim_robots.gpsr_task.house_robot.HouseRobotWorld`
(in process, no ROS). A scripted operator presses Stop Subtask when a subtask has run for
``--stuck-after`` wall seconds (a person who never answers, a location nobody gives), and
ends the episode when the robot is stuck with no subtask to stop. The
referee (:mod:`sim_robots.gpsr_task.referee`) scores each command against the ground truth of
the house when it was given. Usage::

    .venv/bin/python benchmarks/gpsr_task_bench.py [--commands 30] [--seed 1] [--scenario episode_1]

A benchmark, not a test: it prints a table and exits 0 whatever the rates are.
"""
from __future__ import annotations

import argparse
import time
from collections import defaultdict

from sim_robots.gpsr import FrameParser, load_arena
from sim_robots.gpsr.generator import CommandGenerator
from sim_robots.gpsr.grammar import CommandGrammar
from sim_robots.gpsr_task.episode import run_commands
from sim_robots.gpsr_task.house_map import load_house_map
from sim_robots.gpsr_task.navigation import Planner
from sim_robots.gpsr_task.scenario import load_scenario


def main() -> int:
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--commands", type=int, default=30)
    args.add_argument("--seed", type=int, default=1)
    args.add_argument("--scenario", default="episode_1")
    args.add_argument("--stuck-after", type=float, default=5.0)
    opts = args.parse_args()
    if opts.commands < 1 or opts.stuck_after <= 0:
        args.error("--commands must be at least 1 and --stuck-after positive")
    arena = load_arena()
    parser = FrameParser(arena)
    house_map = load_house_map(arena)
    planner = Planner(house_map)
    scenario = load_scenario(arena, opts.scenario)
    generator = CommandGenerator(CommandGrammar(arena), seed=opts.seed)
    texts = [c.text for c in generator.generate_many(opts.commands)]
    rows: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0, 0])  # n, scored, ok, stopped
    started = time.perf_counter()
    sim_time = 0.0
    for k in range(0, len(texts), 3):  # a fresh house for each parent run of three commands
        episode = run_commands(arena, house_map, scenario, texts[k:k + 3], parser=parser,
                               planner=planner, stuck_after=opts.stuck_after)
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
            print(f"{mark}{command.frame.frame}: {command.command!r} -> {verdict.why}{stop}",
                  flush=True)
        for run in episode.runs:
            if run not in ("completed", "ended"):
                print(f"   episode {k // 3 + 1}: {run}")
    wall = time.perf_counter() - started
    print(f"\n{'frame':22s} {'n':>3s} {'scored':>6s} {'success':>7s} {'stopped':>7s}")
    totals = [0, 0, 0, 0]
    for name in sorted(rows):
        n, scored, ok, stopped = rows[name]
        totals = [a + b for a, b in zip(totals, rows[name])]
        rate = f"{ok}/{scored}" if scored else "-"
        print(f"{name:22s} {n:3d} {scored:6d} {rate:>7s} {stopped:7d}")
    n, scored, ok, stopped = totals
    print(f"{'all':22s} {n:3d} {scored:6d} {f'{ok}/{scored}':>7s} {stopped:7d}")
    print(f"\n{len(texts)} commands, seed {opts.seed}, scenario {opts.scenario}: "
          f"{wall:.1f} s wall, {sim_time:.0f} s simulated driving")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
