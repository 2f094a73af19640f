"""GPSR frame parser speed: sentences per second and the p99 parse time (target: well under
10 ms per sentence), in one process.

Workloads, from the default arena's seeded generator: complete commands, incomplete commands
(one missing or unexpected parameter each), and sentences that match nothing (the null frame).
The peer, run on the same sentences in the same process, is the parser's own first stage alone
(normalising and lexing into words and arena phrases), so the ratio says what the grammar itself
costs. Each figure is the best of ``--repeat`` runs; CPU time is printed beside wall time, as
the machine may be shared. The grammar's build time (once per arena and frameset) is printed
separately.

Run: .venv/bin/python benchmarks/gpsr_bench.py [--sentences N] [--repeat R] [--arena DIR]
"""
from __future__ import annotations

import argparse
import time

from sim_robots.gpsr import FrameParser, load_arena, normalise
from sim_robots.gpsr.generator import CommandGenerator


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def _time_each(fn, texts: list[str]) -> tuple[list[float], list[float], float]:
    """Per-sentence wall and CPU times (s), and the total wall time (s)."""
    walls, cpus = [], []
    wall0 = time.perf_counter()
    for text in texts:
        t0, c0 = time.perf_counter(), time.process_time()
        fn(text)
        cpus.append(time.process_time() - c0)
        walls.append(time.perf_counter() - t0)
    return walls, cpus, time.perf_counter() - wall0


def _best(fn, texts: list[str], repeat: int) -> tuple[list[float], list[float], float]:
    runs = [_time_each(fn, texts) for _ in range(repeat)]
    return min(runs, key=lambda run: run[1])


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
    def lex_only(text: str) -> None:  # the peer: the parser's first stage alone
        parser.grammar.tokens(normalise(text))

    print(f"grammar built in {build * 1000:.0f} ms (arena {parser.arena.directory})")
    print("wall: elapsed time; cpu: this process's CPU time (what a busy machine does not "
          "inflate)")
    print(f"{'workload':<11} {'sentences/s':>11} {'wall p50':>8} {'wall p99':>8} {'cpu p50':>8} "
          f"{'cpu p99':>8} {'cpu max':>8} {'lex-only':>8} {'parse/lex':>9} {'frames':>7}  (ms)")
    for name, texts in workloads.items():
        walls, cpus, wall = _best(parser.parse, texts, args.repeat)
        _, _, peer_wall = _best(lex_only, texts, args.repeat)
        found = sum(parser.parse(t).frame is not None for t in texts)
        ms = [_percentile(walls, 0.5), _percentile(walls, 0.99), _percentile(cpus, 0.5),
              _percentile(cpus, 0.99), max(cpus), peer_wall / len(texts)]
        print(f"{name:<11} {len(texts) / wall:>11.0f} "
              + " ".join(f"{v * 1e3:>8.2f}" for v in ms)
              + f" {wall / peer_wall:>9.0f} {found:>7}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
