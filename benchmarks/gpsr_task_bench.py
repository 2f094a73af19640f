"""Per-kind success of the GPSR task on seeded generated commands, per command set, robot and
mode (in process, over ROS), and the agreement between the two modes (issue 23's proof).

Commands come from the arena's generator (:mod:`sim_robots.tasks.gpsr.language.generator`,
seeded), per command set: ``thesis`` (the thesis's frames, frameset ``gpsr``) and ``robocup``
(the current RoboCup@Home set, chained follow-ups included, frameset ``robocup``). Three go to
each episode, as the thesis's parent graph (Listing 4.2) takes them, each episode in a fresh
house: the given scenario fitted to the episode's commands (:func:`fit_scenario`, seeded by the
same seed; the steps of a chained command are fitted as single commands): a person a command
names waits where the command says; a person a command describes by a gesture, pose or gender
in a room is put there half the time; an object a command looks for at a placement lies there
most of the time — so a command is not right just because what it asks about is absent. The
fitted houses are made once per set and played on every robot in every mode, so a command
meets the same house everywhere.

Modes: ``process`` — :func:`~sim_robots.tasks.gpsr.episode.run_commands`, the robot
:class:`~sim_robots.tasks.gpsr.house_robot.HouseRobotWorld` with no ROS; ``ros`` —
:func:`~sim_robots.tasks.gpsr.ros_episode.run_commands_ros`, the fleet of
``config/launch/gpsr.launch.yaml`` (house simulator, frame parser, primitive server, executor)
per episode with the fitted scenario written to a file. Both have the same scripted operator
(it answers the robot's questions at the start, presses Stop Subtask when a subtask has made
no progress for ``--stuck-after`` wall seconds, and ends a run stuck with no subtask to stop)
and the same referee (:func:`~sim_robots.tasks.gpsr.referee.judge`), which scores each command
against the ground truth of the house before and after it. Usage::

    .venv/bin/python benchmarks/gpsr_task_bench.py [--commands 30] [--seed 1]
        [--sets thesis,robocup] [--robots pepper,tiago] [--modes process[,ros]]
        [--ros-commands N] [--time-scale 6] [--episode-timeout 900] [--out DIR]

(``--ros`` alone is ``--modes ros``.) ``--ros-commands`` plays only the first N commands of
each set over ROS (a fleet per episode costs about a minute on a busy 2-core machine), and the
agreement is counted on the commands both modes played.

Long runs: each episode runs in a child process of its own with a wall-clock limit
(``--episode-timeout``); an episode that raises, crashes or overruns is recorded as an error
for its commands (outcome ``error``) and the run goes on. Progress goes to stderr, one line
per command to stdout, and the results to ``DIR/gpsr_task_bench.json`` (every command with its
outcome and the referee's why) and ``DIR/gpsr_task_bench.md`` (the tables), rewritten after
every episode, so a run cut short still leaves what it measured.

A benchmark, not a test: it prints, per set, robot and mode, a table kind -> family, n, done,
scored, success, rate, Stop Subtask presses; then the agreement per set and robot (the same
outcome, scored and success per command) with the commands that disagree; and exits 0 whatever
the rates are (2 for bad options).
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import random
import signal
import sys
import tempfile
import time
import traceback
from collections import defaultdict
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.fitting import fit_scenario, scenario_yaml
from sim_robots.tasks.gpsr.house_map import load_house_map
from sim_robots.tasks.gpsr.language import FrameParser, load_arena
from sim_robots.tasks.gpsr.language.generator import CommandGenerator
from sim_robots.tasks.gpsr.language.grammar import CommandGrammar
from sim_robots.tasks.gpsr.navigation import Planner
from sim_robots.tasks.gpsr.referee import RULES
from sim_robots.tasks.gpsr.scenario import Scenario, load_scenario

SETS = {"thesis": "gpsr", "robocup": "robocup"}
"""Command set -> the generator's frameset."""
MODES = ("process", "ros")
PER_EPISODE = 3
"""Commands per episode (one parent run, Listing 4.2: ``counter_less [3]``)."""


@dataclass
class Episode:
    """One episode's commands and its fitted house, the same for every robot and mode."""

    index: int
    commands: list[str]
    kinds: list[str]
    scenario: Scenario


@dataclass
class Outcome:
    """What became of one command in one mode (a JSON row)."""

    index: int
    command: str
    kind: str
    outcome: str
    scored: bool = False
    success: bool = False
    stopped: bool = False
    why: str = ""
    graph: str = ""
    said: list[str] = field(default_factory=list)

    def key(self) -> tuple[str, bool, bool]:
        """What must be the same in both modes."""
        return (self.outcome, self.scored, self.success)


def _kind(frame) -> str:
    """A command's kind for the table: its frame's name (``sequence`` for a chained one,
    with its steps' kinds), ``(none)`` when nothing matched."""
    if frame.frame is None:
        return "(none)"
    steps = getattr(frame, "steps", None)
    if steps:
        return "sequence:" + "+".join(step.frame or "?" for step in steps)
    return frame.frame


def _fit_frames(frame) -> list:
    """The single frames a command asks about (a chained command's steps)."""
    return list(getattr(frame, "steps", None) or [frame])


def make_episodes(arena, parser: FrameParser, command_set: str, n: int, seed: int,
                  base: Scenario) -> list[Episode]:
    """``n`` seeded commands of ``command_set`` in episodes of three, each with its house."""
    generator = CommandGenerator(CommandGrammar(arena), seed=seed)
    generated = generator.generate_many(n, SETS[command_set])
    rng = random.Random(seed)
    episodes = []
    for k in range(0, len(generated), PER_EPISODE):
        batch = generated[k:k + PER_EPISODE]
        frames = [f for c in batch for f in _fit_frames(c.frame)]
        episodes.append(Episode(k // PER_EPISODE, [c.text for c in batch],
                                [_kind(parser.parse(c.text)) for c in batch],
                                fit_scenario(arena, base, frames, rng)))
    return episodes


# --- one episode, in a child process -------------------------------------------------------
_ACTIVE: list = []
"""The episode's child process while one runs (stopped with the run, :func:`_stop`)."""
_LOADED: dict = {}
"""The arena, parser and map, loaded once by :func:`main`; a forked child inherits them."""


def _play(episode: Episode, robot: str, mode: str, opts, logs: Path | None) -> dict:
    """Serve one episode (in the child) and return its rows as plain data."""
    arena, parser, house_map = _LOADED["arena"], _LOADED["parser"], _LOADED["map"]
    if mode == "ros":
        from sim_robots.tasks.gpsr.ros_episode import RosSettings, run_commands_ros

        with tempfile.TemporaryDirectory(prefix="gpsr_bench_") as tmp:
            path = Path(tmp) / "scenario.yaml"
            path.write_text(scenario_yaml(arena, episode.scenario), encoding="utf-8")
            result = run_commands_ros(
                arena, house_map.path, path, episode.commands, parser=parser,
                stuck_after=opts.stuck_after,
                settings=RosSettings(robot=robot, time_scale=opts.time_scale,
                                     out_dir=Path(tmp), log_dir=logs,
                                     run_timeout=opts.episode_timeout))
    else:
        from sim_robots.tasks.gpsr.episode import run_commands
        result = run_commands(arena, house_map, episode.scenario, episode.commands,
                              parser=parser, planner=_LOADED["planner"],
                              stuck_after=opts.stuck_after, robot=robot)
    rows = []
    for i, command in enumerate(result.commands):
        verdict = command.verdict
        rows.append(dict(index=i, command=command.command, kind=episode.kinds[i],
                         outcome=command.outcome, scored=verdict.scored,
                         success=bool(verdict.scored and verdict.success),
                         stopped=command.outcome == "stopped", why=verdict.why,
                         graph=command.subtask_graph, said=list(command.said)))
    return {"rows": rows, "runs": list(result.runs), "sim_time": result.sim_time}


def _child(conn, episode: Episode, robot: str, mode: str, opts, logs: Path | None) -> None:
    """The child's body: SIGTERM unwinds (so the fleet's supervisor stops its nodes)."""
    def on_term(*_):
        raise SystemExit(143)
    signal.signal(signal.SIGTERM, on_term)
    try:
        conn.send(("ok", _play(episode, robot, mode, opts, logs)))
    except BaseException as exc:  # noqa: BLE001 — every failure is reported, none ends the run
        conn.send(("error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=8)}"))
    finally:
        conn.close()


def _stop(*_) -> None:
    """SIGTERM or SIGINT to the run: stop the episode's child (its fleet's nodes with it) and
    end, the results so far already written."""
    for child in _ACTIVE:
        child.terminate()
        child.join(60.0)
        if child.is_alive():
            child.kill()
    raise SystemExit(143)


def run_episode(episode: Episode, robot: str, mode: str, opts, logs: Path | None
                ) -> tuple[list[Outcome], str, float]:
    """The episode in a child process with a wall-clock limit: its rows, how it ended
    (``ok``, or the error), its simulated seconds. A failed episode gives every command the
    outcome ``error``."""
    ctx = multiprocessing.get_context("fork")
    mine, theirs = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_child, args=(theirs, episode, robot, mode, opts, logs),
                        daemon=False)
    child.start()
    _ACTIVE[:] = [child]
    theirs.close()
    limit = opts.episode_timeout * (1.5 if mode == "ros" else 1.0) + 60.0
    message = None
    if mine.poll(limit):
        try:
            message = mine.recv()
        except EOFError:
            message = None
    if message is None:
        if child.is_alive():
            child.terminate()
            child.join(60.0)
            if child.is_alive():
                child.kill()
            message = ("error", f"timeout: no result within {limit:.0f} s wall")
        else:
            message = ("error", f"the episode's process died (exit code {child.exitcode})")
    child.join(60.0)
    _ACTIVE.clear()
    mine.close()
    status, body = message
    if status == "ok":
        rows = [Outcome(**row) for row in body["rows"]]
        bad = [r for r in body["runs"] if r not in ("completed", "ended")]
        return rows, ("ok" if not bad else "run: " + "; ".join(bad)), body["sim_time"]
    first = body.splitlines()[0] if body else "error"
    rows = [Outcome(i, text, kind, "error", why=first)
            for i, (text, kind) in enumerate(zip(episode.commands, episode.kinds))]
    return rows, body, 0.0


# --- tables --------------------------------------------------------------------------------
def family_of(kind: str) -> str:
    if kind.startswith("sequence"):
        return "chain"
    rule = RULES.get(kind)
    return rule.__name__.strip("_") if rule is not None else "-"


def kind_table(rows: list[Outcome], chains_apart: bool = False) -> list[list]:
    """kind, family, n, done, scored, success, stopped per kind, then ``all``. Chained
    commands are one ``sequence`` row unless ``chains_apart``."""
    table: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0, 0, 0])
    for row in rows:
        kind = row.kind if chains_apart or not row.kind.startswith("sequence") else "sequence"
        cell = table[kind]
        cell[0] += 1
        cell[1] += row.outcome == "done"
        cell[2] += row.scored
        cell[3] += row.success
        cell[4] += row.stopped
    out = [[k, family_of(k), *table[k]] for k in sorted(table)]
    out.append(["all", "", *[sum(table[k][i] for k in table) for i in range(5)]])
    return out


def _rate(ok: int, scored: int) -> str:
    return f"{100 * ok / scored:.0f}%" if scored else "-"


def text_table(rows: list[Outcome]) -> str:
    lines = [f"{'kind':34s} {'family':8s} {'n':>4s} {'done':>5s} {'scored':>6s} "
             f"{'success':>7s} {'rate':>5s} {'stopped':>7s}"]
    for kind, family, n, done, scored, ok, stopped in kind_table(rows):
        lines.append(f"{kind:34s} {family:8s} {n:4d} {done:5d} {scored:6d} {ok:7d} "
                     f"{_rate(ok, scored):>5s} {stopped:7d}")
    return "\n".join(lines)


def md_table(rows: list[Outcome]) -> str:
    lines = ["| kind | family | n | done | scored | success | rate | stopped |",
             "|---|---|--:|--:|--:|--:|--:|--:|"]
    for kind, family, n, done, scored, ok, stopped in kind_table(rows):
        name = f"**{kind}**" if kind == "all" else f"`{kind}`"
        lines.append(f"| {name} | {family} | {n} | {done} | {scored} | {ok} | "
                     f"{_rate(ok, scored)} | {stopped} |")
    return "\n".join(lines)


def agreement(a: list[Outcome], b: list[Outcome]) -> tuple[int, list[tuple[Outcome, Outcome]]]:
    """How many commands both lists hold (by position), and those whose outcome, scored or
    success differ."""
    pairs = list(zip(a, b))
    return len(pairs), [(x, y) for x, y in pairs if x.key() != y.key()]


@dataclass
class Cell:
    """One set x robot x mode: its rows so far, episode errors, wall and sim time."""

    rows: list[Outcome] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    wall: float = 0.0
    sim: float = 0.0
    planned: int = 0


def report(cells: dict[tuple[str, str, str], Cell], opts, started: str, command: str,
           done: bool) -> tuple[str, dict]:
    """The Markdown report and the JSON document of what was measured so far."""
    md = [f"# GPSR task benchmark ({'complete' if done else 'in progress'})", "",
          f"`{command}` — started {started}", "",
          "| set | robot | mode | commands | done | scored | success | rate | stopped | "
          "episode errors | wall s | sim s |",
          "|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|"]
    for (cset, robot, mode), cell in cells.items():
        *_, n, done_n, scored, ok, stopped = kind_table(cell.rows)[-1]
        md.append(f"| {cset} | {robot} | {mode} | {n}/{cell.planned} | {done_n} | {scored} | "
                  f"{ok} | {_rate(ok, scored)} | {stopped} | {len(cell.errors)} | "
                  f"{cell.wall:.0f} | {cell.sim:.0f} |")
    agree = {}
    md += ["", "Agreement between modes (same outcome, scored and success per command):", "",
           "| set | robot | compared | agree | rate |", "|---|---|--:|--:|--:|"]
    for cset in opts.sets:
        for robot in opts.robots:
            a, b = cells.get((cset, robot, "process")), cells.get((cset, robot, "ros"))
            if a is None or b is None:
                continue
            n, bad = agreement(a.rows, b.rows)
            agree[f"{cset}/{robot}"] = {
                "compared": n, "agree": n - len(bad),
                "disagree": [{"command": x.command, "kind": x.kind,
                              "process": [*x.key(), x.why], "ros": [*y.key(), y.why]}
                             for x, y in bad]}
            md.append(f"| {cset} | {robot} | {n} | {n - len(bad)} | {_rate(n - len(bad), n)} |")
    for (cset, robot, mode), cell in cells.items():
        md += ["", f"## {cset}, {robot}, {'in process' if mode == 'process' else 'over ROS'}",
               "", md_table(cell.rows)]
        failed = [r for r in cell.rows if r.outcome != "done" or (r.scored and not r.success)]
        if failed:
            md += ["", "Not done or not successful:", ""]
            md += [f"- `{r.kind}` {r.command!r} ({r.outcome}): {r.why}" for r in failed]
    for key, value in agree.items():
        if value["disagree"]:
            md += ["", f"## Disagreements, {key}", ""]
            md += [f"- {d['command']!r}: in process {d['process']}, over ROS {d['ros']}"
                   for d in value["disagree"]]
    doc = {"command": command, "started": started, "complete": done,
           "options": {k: v for k, v in vars(opts).items() if k != "out"},
           "cells": [{"set": s, "robot": r, "mode": m, "planned": c.planned, "wall": c.wall,
                      "sim": c.sim, "errors": c.errors,
                      "table": kind_table(c.rows, chains_apart=True),
                      "commands": [vars(row) for row in c.rows]}
                     for (s, r, m), c in cells.items()],
           "agreement": agree}
    return "\n".join(md) + "\n", doc


def _csv(value: str, known: tuple[str, ...] | dict, what: str, args) -> list[str]:
    items = [v.strip() for v in value.split(",") if v.strip()]
    bad = [v for v in items if v not in known]
    if not items or bad:
        args.error(f"--{what}: {', '.join(bad) or 'nothing'} is not one of "
                   f"{', '.join(known)}")
    return items


def main() -> int:
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--commands", type=int, default=30, help="commands per set (default 30)")
    args.add_argument("--ros-commands", type=int, default=None,
                      help="over ROS, only the first N commands of each set (default: all)")
    args.add_argument("--seed", type=int, default=1)
    args.add_argument("--sets", default="thesis,robocup", help="thesis, robocup (default both)")
    args.add_argument("--robots", default=",".join(topics.gpsr_robots()),
                      help="robots that play GPSR (default: every one)")
    args.add_argument("--modes", default="process", help="process, ros (default process)")
    args.add_argument("--ros", action="store_true", help="the same as --modes ros")
    args.add_argument("--scenario", default="episode_1")
    args.add_argument("--stuck-after", type=float, default=5.0)
    args.add_argument("--time-scale", type=float, default=6.0,
                      help="over ROS: sim seconds per wall second (default 6)")
    args.add_argument("--episode-timeout", type=float, default=900.0,
                      help="wall seconds a parent run may take (over ROS x1.5, +60 s start)")
    args.add_argument("--out", type=Path, default=Path("out"),
                      help="directory for gpsr_task_bench.json and .md (default out)")
    args.add_argument("--quiet", action="store_true", help="no line per command on stdout")
    opts = args.parse_args()
    if opts.commands < 1 or opts.stuck_after <= 0 or opts.time_scale <= 0 \
            or opts.episode_timeout <= 0 or (opts.ros_commands is not None
                                             and opts.ros_commands < 1):
        args.error("--commands and --ros-commands must be at least 1, --stuck-after, "
                   "--time-scale and --episode-timeout positive")
    opts.sets = _csv(opts.sets, SETS, "sets", args)
    opts.robots = _csv(opts.robots, topics.gpsr_robots(), "robots", args)
    opts.modes = ["ros"] if opts.ros else _csv(opts.modes, MODES, "modes", args)
    if "ros" in opts.modes:  # DDS on this machine, a domain of this run's own
        from taig_ros.runtime import choose_domain

        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ.pop("ROS_LOCALHOST_ONLY", None)
        choose_domain()
    command = "python benchmarks/gpsr_task_bench.py " + " ".join(sys.argv[1:])
    started = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    opts.out.mkdir(parents=True, exist_ok=True)
    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)
    arena = load_arena()
    parser = FrameParser(arena)
    house_map = load_house_map(arena)
    _LOADED.update(arena=arena, parser=parser, map=house_map, planner=Planner(house_map))
    base = load_scenario(arena, opts.scenario)
    plans = {s: make_episodes(arena, parser, s, opts.commands, opts.seed, base)
             for s in opts.sets}
    cells: dict[tuple[str, str, str], Cell] = {}
    order = [(s, r, m) for m in opts.modes for s in opts.sets for r in opts.robots]
    for key in order:
        limit = opts.ros_commands if key[2] == "ros" and opts.ros_commands else opts.commands
        cells[key] = Cell(planned=min(limit, opts.commands))
    total = sum(c.planned for c in cells.values())
    served, t0 = 0, time.perf_counter()

    def write(done: bool) -> None:
        md, doc = report(cells, opts, started, command, done)
        (opts.out / "gpsr_task_bench.md").write_text(md, encoding="utf-8")
        (opts.out / "gpsr_task_bench.json").write_text(json.dumps(doc, indent=1),
                                                        encoding="utf-8")
    for cset, robot, mode in order:
        cell = cells[(cset, robot, mode)]
        for episode in plans[cset]:
            if len(cell.rows) >= cell.planned:
                break
            logs = (opts.out / "gpsr_task_bench_logs" / f"{cset}-{robot}-e{episode.index:03d}"
                    if mode == "ros" else None)
            t = time.perf_counter()
            rows, status, sim = run_episode(episode, robot, mode, opts, logs)
            rows = rows[:cell.planned - len(cell.rows)]
            for row in rows:
                row.index = len(cell.rows)
                cell.rows.append(row)
            cell.wall += time.perf_counter() - t
            cell.sim += sim
            if status != "ok":
                cell.errors.append(f"episode {episode.index}: {status}")
                print(f"[{cset} {robot} {mode}] episode {episode.index}: {status.strip()}",
                      file=sys.stderr, flush=True)
            served += len(rows)
            elapsed = time.perf_counter() - t0
            print(f"[{cset} {robot} {mode}] {len(cell.rows)}/{cell.planned}  all "
                  f"{served}/{total}  {elapsed:.0f} s, about "
                  f"{elapsed / served * (total - served):.0f} s left",
                  file=sys.stderr, flush=True)
            if not opts.quiet:
                for row in rows:
                    mark = "OK " if row.success else "no " if row.scored else "-- "
                    stop = " [Stop Subtask]" if row.stopped else ""
                    print(f"{cset} {robot} {mode} {mark}{row.kind}: {row.command!r} "
                          f"({row.outcome}) -> {row.why}{stop}", flush=True)
            write(False)
    write(True)
    for (cset, robot, mode), cell in cells.items():
        how = f"over ROS, time scale {opts.time_scale:g}" if mode == "ros" else "in process"
        print(f"\n== {cset} set, {robot}, {how}: {len(cell.rows)} commands, seed "
              f"{opts.seed}, scenario {opts.scenario} (fitted per episode), --stuck-after "
              f"{opts.stuck_after:g}: {cell.wall:.1f} s wall, {cell.sim:.0f} s simulated, "
              f"{len(cell.errors)} episode errors")
        print(text_table(cell.rows))
    for cset in opts.sets:
        for robot in opts.robots:
            a, b = cells.get((cset, robot, "process")), cells.get((cset, robot, "ros"))
            if a is None or b is None:
                continue
            n, bad = agreement(a.rows, b.rows)
            print(f"\nagreement {cset}/{robot}: {n - len(bad)} of {n} commands "
                  f"({_rate(n - len(bad), n)})")
            for x, y in bad:
                print(f"  {x.command!r}: in process {x.key()} {x.why!r}; over ROS "
                      f"{y.key()} {y.why!r}")
    print(f"\nwritten: {opts.out / 'gpsr_task_bench.md'}, {opts.out / 'gpsr_task_bench.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
