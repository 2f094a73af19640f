"""GPSR frame parser speed: sentences per second and the p50/p99 parse time per sentence
(target: well under 10 ms), in one process.

Workloads, from the default arena's seeded generator: complete commands, incomplete commands
(one missing or unexpected parameter each), and sentences that match nothing (the null frame).
Two peers run on the same sentences in the same process:

* ``lex only``: the parser's first stage alone (normalising and lexing into words and arena
  phrases), so the ratio says what the grammar itself costs;
* ``gc as is``: the same parse with the cyclic collector left to itself (without
  :mod:`sim_robots.tasks.gpsr.language.parser`'s collection of each parse's forest), which is where the tail
  came from.

Each figure is the best of ``--repeat`` runs (by total CPU time). CPU time (this process's) is
the headline, as the machine may be shared; wall time is printed beside it. The grammar's build
time (once per arena and frameset) is printed separately.

Run: .venv/bin/python benchmarks/gpsr_bench.py [--sentences N] [--repeat R] [--arena DIR]
"""
from __future__ import annotations

import argparse
import contextlib
import time
from collections.abc import Callable
from unittest import mock

from sim_robots.tasks.gpsr.language import FrameParser, load_arena, normalise
from sim_robots.tasks.gpsr.language import parser as parser_module
from sim_robots.tasks.gpsr.language.generator import CommandGenerator

TARGET_MS = 10.0


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


class Run:
    """Per-sentence CPU and wall times (s) of one pass over the sentences."""

    def __init__(self, fn: Callable[[str], object], texts: list[str]) -> None:
        self.cpus: list[float] = []
        self.walls: list[float] = []
        for text in texts:
            t0, c0 = time.perf_counter(), time.process_time()
            fn(text)
            self.cpus.append(time.process_time() - c0)
            self.walls.append(time.perf_counter() - t0)
        self.cpu = sum(self.cpus)

    def ms(self, values: list[float], q: float) -> float:
        return _percentile(values, q) * 1e3


def _best(fn: Callable[[str], object], texts: list[str], repeat: int) -> Run:
    return min((Run(fn, texts) for _ in range(repeat)), key=lambda run: run.cpu)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sentences", type=int, default=500, help="per workload (default 500)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--arena", default=None)
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    parser = FrameParser(load_arena(args.arena))
    parser.grammar.parser("gpsr")
    build = time.perf_counter() - t0
    generator = CommandGenerator(parser.grammar, seed=1)
    workloads = {
        "complete": [generator.generate().text for _ in range(args.sentences)],
        "incomplete": [generator.generate(incomplete=True).text for _ in range(args.sentences)],
        "no frame": [" ".join(generator.generate().text.split()[::-1])
                     for _ in range(args.sentences)],
    }

    def lex_only(text: str) -> None:
        parser.grammar.tokens(normalise(text))

    print(f"grammar built in {build * 1000:.0f} ms (arena {parser.arena.directory})")
    print(f"{args.sentences} sentences per workload, best of {args.repeat} runs; times in ms "
          f"per sentence; cpu: this process's CPU time, wall: elapsed; sent/s by cpu")
    head = (f"{'workload':<11} {'sent/s':>7} {'cpu p50':>8} {'cpu p99':>8} {'cpu max':>8} "
            f"{'wall p50':>8} {'wall p99':>8} | {'gc as is: p50':>13} {'p99':>6} {'max':>6} "
            f"| {'lex only':>8} {'parse/lex':>9} {'frames':>6}")
    print(head)
    print("-" * len(head))
    tail = []
    for name, texts in workloads.items():
        run = _best(parser.parse, texts, args.repeat)
        with mock.patch.object(parser_module, "_young_garbage", contextlib.nullcontext):
            peer = _best(parser.parse, texts, args.repeat)
        lex = _best(lex_only, texts, args.repeat)
        found = sum(parser.parse(t).frame is not None for t in texts)
        tail.append(run.ms(run.cpus, 0.99))
        print(f"{name:<11} {len(texts) / run.cpu:>7.0f} {run.ms(run.cpus, .5):>8.2f} "
              f"{run.ms(run.cpus, .99):>8.2f} {max(run.cpus) * 1e3:>8.2f} "
              f"{run.ms(run.walls, .5):>8.2f} {run.ms(run.walls, .99):>8.2f} | "
              f"{peer.ms(peer.cpus, .5):>13.2f} {peer.ms(peer.cpus, .99):>6.2f} "
              f"{max(peer.cpus) * 1e3:>6.2f} | {lex.cpu / len(texts) * 1e3:>8.3f} "
              f"{run.cpu / lex.cpu:>9.0f} {found:>6}")
    print(f"p99 parse time (cpu): {max(tail):.2f} ms at worst over the workloads "
          f"(target: well under {TARGET_MS:.0f} ms)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
