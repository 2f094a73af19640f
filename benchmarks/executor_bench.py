"""Per-node cost of taig_core's executor against py_trees' per-leaf cost, in one process.

Workloads (the same work on both):
  A. a sequence of 1000 trivial actions;
  B. a WHILE counting to 10,000 with an IF/ELSE in its body.
taig_core is measured with no halt condition and no observers (the target: ≥5× cheaper per node
than py_trees per leaf), then with a halt condition and with the trace recorder on. Each figure
is the best of several repetitions; graphs are prepared (compiled, validated, bound) once, as a
robot running the same graph again would, and the preparation cost is printed separately.
The last row runs workload A through the thesis API, ``Manager.run()`` — a new executor per run
and the Manager's kept program (prepared on the first run only) — so it includes everything a
thesis-style caller pays per run.

Run: .venv/bin/python benchmarks/executor_bench.py [--repeat N]
"""
from __future__ import annotations

import argparse
import time

import py_trees

from taig_core import (
    ActionPrimitive,
    ConditionalPrimitive,
    DefaultMemory,
    Executor,
    Graph,
    Manager,
    Outcome,
    PrimitiveLibrary,
    TraceRecorder,
)

N_ACTIONS = 1000
COUNT_TO = 10_000


# --- taig_core -------------------------------------------------------------------------------
def _noop(memory):
    return None


def _inc(memory):
    memory.n += 1


def _less(memory, limit):
    return memory.n < limit


def _even(memory):
    return memory.n % 2 == 0


def _never(memory):
    return False


def taig_library() -> PrimitiveLibrary:
    return PrimitiveLibrary(
        [ActionPrimitive("noop", _noop), ActionPrimitive("inc", _inc)],
        [ConditionalPrimitive("less", _less), ConditionalPrimitive("even", _even),
         ConditionalPrimitive("never", _never)],
        name="bench")


def sequence_graph(halt: bool) -> Graph:
    g = Graph("sequence")
    for _ in range(N_ACTIONS):
        g.add_action("noop")
    if halt:
        g.set_halt_condition("never")
    return g


def loop_graph(halt: bool) -> Graph:
    g = Graph("loop")
    g.add_loop("less", args=[COUNT_TO])
    g.add_if("even")
    g.add_action("noop")
    g.add_else()
    g.add_action("noop")
    g.add_end_if()
    g.add_action("inc")
    g.add_end_loop()
    if halt:
        g.set_halt_condition("never")
    return g


class Counter(DefaultMemory):
    def __init__(self) -> None:
        super().__init__()
        self.n = 0


def time_taig(graph: Graph, repeat: int, observers=()) -> tuple[float, float]:
    """(best µs per executed node, µs to prepare the graph once)."""
    memory = Counter()
    executor = Executor(taig_library(), memory, observers=list(observers))
    t0 = time.perf_counter()
    prepared = executor.prepare(graph)
    prep = (time.perf_counter() - t0) * 1e6
    best = float("inf")
    for _ in range(repeat):
        memory.n = 0
        for obs in observers:
            obs.clear()
        t0 = time.perf_counter()
        result = executor.run(prepared)
        elapsed = time.perf_counter() - t0
        best = min(best, elapsed * 1e6 / result.steps)
    return best, prep


def time_manager(graph: Graph, repeat: int) -> tuple[float, float]:
    """(best µs per node of Manager.run() after the first run, best µs per node of a first run
    — a fresh Manager each time, so it validates, compiles, binds and sets up)."""
    first_us = float("inf")
    for _ in range(repeat):
        m = Manager(library=taig_library(), memory=Counter())
        m.ig = graph
        t0 = time.perf_counter()
        first = m.run()
        first_us = min(first_us, (time.perf_counter() - t0) * 1e6 / first.steps)
    best = float("inf")
    for _ in range(repeat):
        m.memory.n = 0
        t0 = time.perf_counter()
        result = m.run()
        elapsed = time.perf_counter() - t0
        assert result.outcome is Outcome.COMPLETED
        best = min(best, elapsed * 1e6 / result.steps)
    return best, first_us


# --- py_trees --------------------------------------------------------------------------------
class Noop(py_trees.behaviour.Behaviour):
    def update(self):
        return py_trees.common.Status.SUCCESS


class Inc(py_trees.behaviour.Behaviour):
    def __init__(self, state):
        super().__init__("inc")
        self.state = state

    def update(self):
        self.state["n"] += 1
        return py_trees.common.Status.SUCCESS


class Check(py_trees.behaviour.Behaviour):
    def __init__(self, name, state, test):
        super().__init__(name)
        self.state, self.test = state, test

    def update(self):
        ok = self.test(self.state["n"])
        return py_trees.common.Status.SUCCESS if ok else py_trees.common.Status.FAILURE


def time_pytrees_sequence(repeat: int) -> float:
    root = py_trees.composites.Sequence("seq", memory=True,
                                        children=[Noop(f"a{i}") for i in range(N_ACTIONS)])
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        root.tick_once()
        elapsed = time.perf_counter() - t0
        assert root.status == py_trees.common.Status.SUCCESS
        best = min(best, elapsed * 1e6 / N_ACTIONS)
    return best


def time_pytrees_loop(repeat: int) -> float:
    """WHILE n < N { IF even {noop} ELSE {noop}; inc }: one tick per iteration."""
    state = {"n": 0}
    if_else = py_trees.composites.Selector("if_else", memory=False, children=[
        py_trees.composites.Sequence("then", memory=False, children=[
            Check("even", state, lambda n: n % 2 == 0), Noop("then_noop")]),
        Noop("else_noop")])
    body = py_trees.composites.Sequence("body", memory=False, children=[
        Check("less", state, lambda n: n < COUNT_TO), if_else, Inc(state)])
    best = float("inf")
    for _ in range(repeat):
        state["n"] = 0
        leaves = 0
        t0 = time.perf_counter()
        while True:
            body.tick_once()
            if body.status != py_trees.common.Status.SUCCESS:
                leaves += 1  # the failing 'less' check
                break
            leaves += 5 if state["n"] % 2 == 1 else 4  # less, even, noop, inc (+ else leaf)
        elapsed = time.perf_counter() - t0
        assert state["n"] == COUNT_TO
        best = min(best, elapsed * 1e6 / leaves)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    r = args.repeat
    rows = []
    for label, build, pt in (("A. sequence of 1000 actions", sequence_graph, time_pytrees_sequence),
                             ("B. WHILE to 10,000 with IF/ELSE", loop_graph, time_pytrees_loop)):
        plain, prep = time_taig(build(False), r)
        halted, _ = time_taig(build(True), r)
        traced, _ = time_taig(build(False), r, [TraceRecorder()])
        leaf = pt(r)
        rows.append((label, plain, halted, traced, leaf, prep))
    print(f"{'workload':34} {'taig µs/node':>13} {'+halt cond':>11} {'+trace':>9} "
          f"{'py_trees µs/leaf':>17} {'ratio':>7} {'prepare µs':>11}")
    for label, plain, halted, traced, leaf, prep in rows:
        print(f"{label:34} {plain:13.3f} {halted:11.3f} {traced:9.3f} {leaf:17.3f} "
              f"{leaf / plain:6.1f}x {prep:11.0f}")
    kept, first = time_manager(sequence_graph(False), r)
    leaf = time_pytrees_sequence(r)
    print(f"{'A. via Manager.run() (thesis API)':34} {kept:13.3f} {'':>11} {'':>9} {leaf:17.3f} "
          f"{leaf / kept:6.1f}x {'(1st run':>7} {first:.3f} µs/node)")
    worst = min([leaf / kept] + [leaf / plain for _, plain, _, _, leaf, _ in rows])
    verdict = "meets" if worst >= 5 else "MISSES"
    print(f"\ntaig_core per node is {worst:.1f}x cheaper than py_trees per leaf at worst "
          f"({verdict} the 5x target).")


if __name__ == "__main__":
    main()
