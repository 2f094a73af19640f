"""Execution semantics of taig_core.Executor (see the executor module docstring)."""
from __future__ import annotations

import threading
import time

import pytest

from taig_core import (
    EventKind,
    Executor,
    Graph,
    GraphStructureError,
    Outcome,
    TraceRecorder,
    ValidationError,
)
from taig_ros.testing.waiting import poll, wait_for


def counting_loop(limit: int = 3) -> Graph:
    g = Graph("loop")
    g.add_action("set", args=["n", 0])
    g.add_loop("less", args=["n", limit])
    g.add_action("inc", args=["n"])
    g.add_end_loop()
    return g


def test_sequence_if_else_and_while(library, memory):
    g = counting_loop(3)
    g.add_if("less", args=["n", 3])
    g.add_action("log", args=["small"])
    g.add_else()
    g.add_action("log", args=["big"])
    g.add_end_if()
    result = Executor(library, memory).run(g)
    assert result.outcome is Outcome.COMPLETED
    assert memory.info["n"] == 3
    assert memory.calls[-1] == ("log", "big")
    # set, 4 loop tests, 3 incs, 1 if test, 1 log
    assert result.steps == 10


def test_negation_is_xor(library, memory):
    g = Graph("neg")
    g.add_action("set", args=["n", 5])
    g.add_if("less", args=["n", 3], negation=True)
    g.add_action("log", args=["not less"])
    g.add_end_if()
    g.add_loop("less", args=["n", 7], negation=True)  # NOT (5 < 7) is False: body never runs
    g.add_action("log", args=["never"])
    g.add_end_loop()
    Executor(library, memory).run(g)
    logs = [c for c in memory.calls if c[0] == "log"]
    assert logs == [("log", "not less")]


@pytest.mark.parametrize(
    "build, index, expected",
    [
        (lambda g: g.add_else(), 0, "an ACTION, IF or WHILE node"),
        (lambda g: (g.add_if("flag", ["a"]), g.add_end_loop()), 1, "ELSE or END_IF"),
        (lambda g: (g.add_loop("flag", ["a"]), g.add_end_if()), 1, "END_WHILE"),
        (lambda g: (g.add_if("flag", ["a"]), g.add_else(), g.add_else()), 2, "END_IF"),
        (lambda g: g.add_if("flag", ["a"]), None, "ELSE or END_IF"),
        (lambda g: g.add_loop("flag", ["a"]), None, "END_WHILE"),
    ],
)
def test_unbalanced_blocks_rejected_at_compile_time(build, index, expected):
    g = Graph("bad")
    build(g)
    with pytest.raises(GraphStructureError) as info:
        g.compile()
    assert info.value.index == index
    assert info.value.expected == expected


def test_invalid_graph_runs_nothing(library, memory):
    g = Graph("bad")
    g.add_action("log", args=["first"])
    g.add_action("no_such_primitive")
    g.add_if("log", args=["x"])  # an action used as a condition
    g.add_end_if()
    g.add_action("set", args=["only one"])  # arity
    with pytest.raises(ValidationError) as info:
        Executor(library, memory).run(g)
    codes = sorted(p.code for p in info.value.problems)
    assert codes == ["arity", "unknown_pid", "wrong_kind"]
    assert memory.calls == []


@pytest.mark.parametrize("validate_first", [True, False])
def test_unbalanced_graph_is_a_validation_error_from_run(library, memory, validate_first):
    """run() raises only ValidationError: an unbalanced graph is one too (its problem is the
    structure), with every other problem beside it when validation runs."""
    g = Graph("unbalanced")
    g.add_action("log", args=["first"])
    g.add_action("no_such_primitive")
    g.add_if("flag", args=["x"])
    with pytest.raises(ValidationError) as info:
        Executor(library, memory, validate_first=validate_first).run(g)
    codes = [p.code for p in info.value.problems]
    assert codes == (["structure", "unknown_pid"] if validate_first else ["structure"])
    assert "never closed" in str(info.value)
    assert memory.calls == []


def test_condition_returning_non_bool_fails(library, memory):
    g = Graph("nb")
    g.add_if("not_bool")
    g.add_end_if()
    result = Executor(library, memory).run(g)
    assert result.outcome is Outcome.FAILED
    assert "returned str 'yes', not a bool" in result.error


def test_primitive_raising_names_node_pid_args_and_cause(library, memory):
    g = Graph("explodes")
    g.add_action("log", args=["before"])
    g.add_action("boom", args=["disk on fire"])
    g.add_action("log", args=["after"])
    result = Executor(library, memory).run(g)
    assert result.outcome is Outcome.FAILED
    assert result.node_index == 1
    for part in ("node 1", "'explodes'", "'boom'", "['disk on fire']", "RuntimeError",
                 "disk on fire"):
        assert part in result.error
    assert ("log", "after") not in memory.calls


def test_halt_condition_checked_before_every_node_including_conditions(library, memory):
    g = Graph("halting")
    g.set_halt_condition("flag", args=["stop"])
    g.add_action("set", args=["stop", False])
    g.add_loop("less", args=["n", 100])
    g.add_action("inc", args=["n"])
    g.add_if("less", args=["n", 2], negation=True)
    g.add_action("set", args=["stop", True])
    g.add_end_if()
    g.add_end_loop()
    g.add_action("log", args=["unreachable"])
    result = Executor(library, memory).run(g)
    assert result.outcome is Outcome.HALTED
    assert memory.info["n"] == 2
    assert ("log", "unreachable") not in memory.calls
    # the halt check ran before the WHILE re-evaluation that would have followed
    checks = [c for c in memory.calls if c[0] in ("flag", "less")]
    assert checks[-1] == ("flag", "stop")


def test_halted_child_returns_to_parent(library, memory, store):
    child = Graph("child")
    child.set_halt_condition("flag", args=["halt_child"])
    child.add_action("log", args=["child start"])
    child.add_action("set", args=["halt_child", True])
    child.add_action("log", args=["child never"])
    store.save("child", child)
    parent = Graph("parent")
    parent.add_action(library.run_ig_name, args=["child"])
    parent.add_action("log", args=["parent continues"])
    recorder = TraceRecorder()
    result = Executor(library, memory, store, observers=[recorder]).run(parent)
    assert result.outcome is Outcome.COMPLETED
    logs = [c[1] for c in memory.calls if c[0] == "log"]
    assert logs == ["child start", "parent continues"]
    halted = [e for e in recorder.events if e.kind is EventKind.HALTED]
    assert len(halted) == 1 and halted[0].graph == "child" and halted[0].depth == 1


def test_run_ig_queued_graph_and_shared_memory(library, memory, store):
    child = Graph("child")
    child.add_action("inc", args=["shared"])
    store.save("queued child", child)
    parent = Graph("parent")
    parent.add_action("queue", args=["queued child"])
    parent.add_action(library.run_ig_name)
    parent.add_action(library.run_ig_name)
    result = Executor(library, memory, store).run(parent)
    assert result.outcome is Outcome.COMPLETED
    assert memory.info["shared"] == 2


def test_run_ig_without_queue_fails_clearly(library, memory, store):
    parent = Graph("parent")
    parent.add_action(library.run_ig_name)
    result = Executor(library, memory, store).run(parent)
    assert result.outcome is Outcome.FAILED
    assert "no graph queued" in result.error


def test_self_recursion_hits_depth_limit_not_recursion_error(library, memory, store):
    g = Graph("ouroboros")
    g.add_action(library.run_ig_name, args=["ouroboros"])
    store.save("ouroboros", g)
    result = Executor(library, memory, store, max_depth=8).run(g)
    assert result.outcome is Outcome.FAILED
    assert "deeper than 8 levels" in result.error and "ouroboros" in result.error


def test_missing_child_graph_is_a_validation_problem(library, memory, store):
    g = Graph("p")
    g.add_action(library.run_ig_name, args=["ghost"])
    with pytest.raises(ValidationError, match="ghost"):
        Executor(library, memory, store).run(g)


def test_cancel_from_another_thread_stops_before_next_node(library, memory):
    g = Graph("forever")
    g.add_loop("less", args=["n", 10**12])
    g.add_action("inc", args=["n"])
    g.add_end_loop()
    executor = Executor(library, memory)
    timer = threading.Timer(0.05, executor.cancel)
    timer.start()
    result = executor.run(g)
    timer.join()
    assert result.outcome is Outcome.CANCELLED
    assert memory.info["n"] > 0


def _flag_polls(memory) -> int:
    return sum(1 for c in memory.calls if c[0] == "flag")


def _when(predicate, then) -> threading.Thread:
    """Run ``then()`` on a thread once ``predicate()`` holds (checked every 5 ms, for at most 30 s)."""

    def watch():
        if poll(predicate, 30.0, interval=0.005):
            then()

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


def test_empty_while_repolls_at_its_period_until_the_condition_holds(library, memory):
    g = Graph("wait")
    g.add_loop("flag", args=["heard"], negation=True)
    g.add_end_loop()
    g.add_action("log", args=["heard it"])
    # The condition turns true only after it was polled twice: the wait re-polls.
    _when(lambda: _flag_polls(memory) >= 2, lambda: memory.info.__setitem__("heard", True))
    result = Executor(library, memory, poll_period=0.01).run(g)
    assert result.outcome is Outcome.COMPLETED
    assert _flag_polls(memory) >= 3
    assert memory.calls[-1] == ("log", "heard it")


def test_empty_while_waits_out_its_period_and_wakes_on_cancel(library, memory):
    g = Graph("wait")
    g.add_loop("flag", args=["heard"], negation=True)
    g.add_end_loop()
    g.add_action("log", args=["never"])
    # An hour-long period: a busy spin would poll again at once, and a wait that ignored cancel
    # would hang until the suite's timeout fails the test.
    slow = Executor(library, memory, poll_period=3600.0)
    polls_at_cancel: list[int] = []

    def cancel_after_a_pause():
        time.sleep(0.2)  # the behaviour under test: the period is waited out, no poll meanwhile
        polls_at_cancel.append(_flag_polls(memory))
        slow.cancel()

    _when(lambda: _flag_polls(memory) >= 1, cancel_after_a_pause)
    result = slow.run(g)
    assert result.outcome is Outcome.CANCELLED
    assert polls_at_cancel == [1]
    assert ("log", "never") not in memory.calls


def test_observers_get_every_step_with_depth_and_graph(library, memory, store):
    child = Graph("kid")
    child.add_action("log", args=["in kid"])
    store.save("kid", child)
    g = Graph("top")
    g.add_if("flag", args=["x"], negation=True)
    g.add_action(library.run_ig_name, args=["kid"])
    g.add_end_if()
    recorder = TraceRecorder()
    Executor(library, memory, store, observers=[recorder]).run(g)
    kinds = recorder.kinds()
    assert kinds[0] is EventKind.GRAPH_STARTED and kinds[-1] is EventKind.GRAPH_FINISHED
    cond = [e for e in recorder.events if e.kind is EventKind.NODE_FINISHED and e.pid == "flag"]
    assert cond[0].result is True  # False XOR negate
    kid_events = [e for e in recorder.events if e.graph == "kid"]
    assert kid_events and all(e.depth == 1 for e in kid_events)
    assert recorder.executed_pids() == ["flag", library.run_ig_name, "log"]
    assert "in kid" in recorder.format()


def test_one_run_at_a_time(library, memory):
    g = Graph("w")
    g.add_loop("flag", args=["go"], negation=True)
    g.add_end_loop()
    executor = Executor(library, memory, poll_period=0.01)
    thread = threading.Thread(target=executor.run, args=(g,))
    thread.start()
    wait_for(lambda: executor.running, 5, "the first run to start")
    with pytest.raises(Exception, match="already running"):
        executor.run(g)
    executor.cancel()
    thread.join(5)
    assert not thread.is_alive()


def test_graph_prepared_for_library_a_runs_library_bs_functions_under_b(memory):
    """Regression: a compiled graph carried the functions it was bound to, so an executor for
    library B ran library A's functions."""
    from taig_core import ActionPrimitive, PrimitiveLibrary

    def lib(tag: str) -> PrimitiveLibrary:
        return PrimitiveLibrary([ActionPrimitive("act", lambda m: m.calls.append(tag))],
                                name=f"library {tag}")

    library_a, library_b = lib("A"), lib("B")
    g = Graph("shared")
    g.add_action("act")
    prepared = Executor(library_a, memory).prepare(g)
    assert Executor(library_b, memory).run(prepared).outcome is Outcome.COMPLETED
    assert Executor(library_a, memory).run(prepared).outcome is Outcome.COMPLETED
    assert memory.calls == ["B", "A"]  # each executor ran its own library's function


def test_an_observer_that_raises_is_logged_dropped_and_counted(library, memory, store, caplog):
    child = Graph("kid")
    child.add_action("log", args=["in kid"])
    store.save("kid", child)
    g = Graph("top")
    g.add_action("log", args=["one"])
    g.add_action(library.run_ig_name, args=["kid"])
    g.add_action("boom")
    seen: list[EventKind] = []

    def fragile(event):
        seen.append(event.kind)
        if event.kind is EventKind.NODE_STARTED:
            raise RuntimeError("observer bug")

    recorder = TraceRecorder()
    with caplog.at_level("ERROR", logger="taig_core.executor"):
        result = Executor(library, memory, store, observers=[fragile, recorder]).run(g)
    # run() kept its promise: the primitive's failure is reported, nothing raised
    assert result.outcome is Outcome.FAILED and "kaboom" in result.error
    assert result.observer_errors == 1
    assert seen == [EventKind.GRAPH_STARTED, EventKind.NODE_STARTED]  # dropped after raising
    assert [c[1] for c in memory.calls if c[0] == "log"] == ["one", "in kid"]
    assert recorder.kinds()[-2:] == [EventKind.FAILED, EventKind.GRAPH_FINISHED]
    assert "observer bug" in caplog.text
    # the next run gets the observer again (it was dropped for one run, not forgotten)
    memory.calls.clear()
    again = Executor(library, memory, store, observers=[fragile]).run(child)
    assert again.outcome is Outcome.COMPLETED and again.observer_errors == 1
