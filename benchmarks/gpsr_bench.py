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


def _time_each(fn, texts: list[str]) -> tuple[list[float], float, float]:
    """Per-sentence wall times (s), total wall and total CPU time (s)."""
    times = []
    cpu0, wall0 = time.process_time(), time.perf_counter()
    for text in texts:
        t0 = time.perf_counter()
        fn(text)
        times.append(time.perf_counter() - t0)
    return times, time.perf_counter() - wall0, time.process_time() - cpu0


def _best(fn, texts: list[str], repeat: int) -> tuple[list[float], float, float]:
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
    print(f"{'workload':<11} {'sentences/s':>11} {'p50 ms':>7} {'p99 ms':>7} {'max ms':>7} "
          f"{'cpu ms/sent':>11} {'lex-only ms':>11} {'parse/lex':>9} {'frames':>7}")
    for name, texts in workloads.items():
        times, wall, cpu = _best(parser.parse, texts, args.repeat)
        peer_times, peer_wall, _ = _best(lex_only, texts, args.repeat)
        found = sum(parser.parse(t).frame is not None for t in texts)
        print(f"{name:<11} {len(texts) / wall:>11.0f} {_percentile(times, 0.5) * 1e3:>7.2f} "
              f"{_percentile(times, 0.99) * 1e3:>7.2f} {max(times) * 1e3:>7.2f} "
              f"{cpu / len(texts) * 1e3:>11.2f} {peer_wall / len(texts) * 1e3:>11.3f} "
              f"{wall / peer_wall:>9.0f} {found:>7}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
