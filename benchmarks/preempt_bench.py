"""Halt-to-return latency: how long after a stop request does ``Executor.run`` return?

A cooperative primitive waits on its cancel token for 60 s. Another thread stops it, either by
``Executor.cancel()`` or by making the graph's halt condition true, and the time from that moment
to ``run()`` returning is recorded. Cancel wakes the primitive at once; a halt condition is found
by the poller, so its latency is bounded by ``poll_period`` (plus the halt check itself; the
request comes at a random phase, so the median is about half a period). One row halts a
parent graph whose ``run_ig`` child runs the primitive: the parent's halt condition is polled
while the child runs, and its token reaches the child's primitive. The
last row is a primitive that ignores its token: the run ends only when it returns (here: when it
is released 20 ms later), which is what the latency then measures.

Run: .venv/bin/python benchmarks/preempt_bench.py [--runs N]
"""
from __future__ import annotations

import argparse
import random
import statistics
import tempfile
import threading
import time

from taig_core import (
    ActionPrimitive,
    ConditionalPrimitive,
    DefaultMemory,
    Executor,
    Graph,
    GraphStore,
    Outcome,
    PrimitiveLibrary,
)
from taig_core.cancel import CancelToken

LONG = 60.0


class Memory(DefaultMemory):
    def __init__(self) -> None:
        super().__init__()
        self.started = threading.Event()
        self.release = threading.Event()
        self.stop = False


def drive(memory: Memory, *, token: CancelToken) -> None:
    memory.started.set()
    token.wait(LONG)


def stubborn(memory: Memory) -> None:
    memory.started.set()
    memory.release.wait(LONG)


def stop_flag(memory: Memory) -> bool:
    return memory.stop


LIBRARY = PrimitiveLibrary([ActionPrimitive("drive", drive), ActionPrimitive("stubborn", stubborn)],
                           [ConditionalPrimitive("stop", stop_flag)], name="bench")


def graph(pid: str, halt: bool, store: GraphStore | None = None) -> Graph:
    """One node running ``pid``; with ``store``, a parent whose run_ig child runs it."""
    g = Graph(pid)
    if halt:
        g.set_halt_condition("stop")
    if store is None:
        g.add_action(pid)
    else:
        child = Graph("child")
        child.add_action(pid)
        store.save("child", child)
        g.add_action(LIBRARY.run_ig_name, args=["child"])
    return g


def one_run(pid: str, how: str, poll_period: float, settle: float,
            store: GraphStore | None = None) -> float:
    """ms from the stop request to run() returning, for one run."""
    memory = Memory()
    executor = Executor(LIBRARY, memory, store, poll_period=poll_period)
    stamp: list[float] = []

    def stop() -> None:
        memory.started.wait(LONG)
        time.sleep(settle)  # a random phase against the poller
        stamp.append(time.perf_counter())
        if how == "cancel":
            executor.cancel()
        else:
            memory.stop = True
        if pid == "stubborn":
            time.sleep(0.02)
            memory.release.set()

    thread = threading.Thread(target=stop)
    thread.start()
    result = executor.run(graph(pid, how == "halt", store))
    done = time.perf_counter()
    thread.join()
    assert result.outcome is (Outcome.CANCELLED if how == "cancel" else Outcome.HALTED), result
    return (done - stamp[0]) * 1e3


def measure(pid: str, how: str, poll_period: float, runs: int, nested: bool = False
            ) -> list[float]:
    """Latencies in ms, one per run."""
    rng = random.Random(7)
    with tempfile.TemporaryDirectory(prefix="preempt_bench_") as directory:
        store = GraphStore(directory) if nested else None
        return [one_run(pid, how, poll_period, rng.uniform(0.002, 0.002 + poll_period), store)
                for _ in range(runs)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=30)
    args = parser.parse_args()
    rows = [("cancel, cooperative primitive", "drive", "cancel", 0.05, False),
            ("halt condition, poll_period 0.01 s", "drive", "halt", 0.01, False),
            ("halt condition, poll_period 0.05 s", "drive", "halt", 0.05, False),
            ("parent's halt condition, primitive in its run_ig child, 0.01 s", "drive", "halt",
             0.01, True),
            ("cancel, primitive ignoring the token (returns 20 ms later)", "stubborn", "cancel",
             0.05, False)]
    print(f"{'stop request':62} {'median ms':>10} {'p95 ms':>8} {'max ms':>8}")
    for label, pid, how, period, nested in rows:
        values = sorted(measure(pid, how, period, args.runs, nested))
        p95 = values[min(len(values) - 1, int(0.95 * len(values)))]
        print(f"{label:62} {statistics.median(values):10.3f} {p95:8.3f} {values[-1]:8.3f}")


if __name__ == "__main__":
    main()
