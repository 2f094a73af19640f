"""Preemptible primitives: cancel tokens, halt conditions polled while a primitive runs.

Every wait here is on an event with a timeout, so a broken preemption fails the test instead of
hanging it; "interrupted long before its 60 s" is shown by the token having fired (the
primitive's ``token.wait`` returned True), never by a stopwatch.
"""
from __future__ import annotations

import logging
import threading

import pytest

from taig_core import (
    ActionPrimitive,
    ConditionalPrimitive,
    DefaultMemory,
    EventKind,
    Executor,
    Graph,
    GraphStore,
    Outcome,
    PrimitiveLibrary,
    TraceRecorder,
)
from taig_core.cancel import CancelToken, PrimitiveCancelled, current_token, takes_token

LONG = 60.0  # what a cooperative primitive would wait if nobody stopped it
GUARD = 10.0  # how long a test waits for something that should happen at once


class Robot(DefaultMemory):
    def __init__(self) -> None:
        super().__init__()
        self.started = threading.Event()
        self.release = threading.Event()
        self.log: list[str] = []
        self.interrupted: list[bool] = []
        self.tokens: list[CancelToken | None] = []


def drive(memory: Robot, seconds: float, *, token: CancelToken) -> None:
    """A cooperative 60 s primitive: waits on its token instead of sleeping."""
    memory.tokens.append(token)
    memory.started.set()
    memory.interrupted.append(token.wait(seconds))


def drive_via_context(memory: Robot, seconds: float) -> None:
    """Cooperative without a token parameter: asks for the current token."""
    token = current_token()
    memory.tokens.append(token)
    memory.started.set()
    memory.interrupted.append(token.wait(seconds))


def stubborn(memory: Robot) -> None:
    """Ignores every token: returns only when the test releases it."""
    memory.tokens.append(current_token())
    memory.started.set()
    memory.release.wait(GUARD)
    memory.log.append("stubborn returned")


def abort_by_raising(memory: Robot, *, token: CancelToken) -> None:
    memory.started.set()
    token.wait(LONG)
    token.raise_if_cancelled()


def log(memory: Robot, text: str) -> None:
    memory.log.append(text)


def flag(memory: Robot, key: str) -> bool:
    return bool(memory.info.get(key, False))


def broken_flag(memory: Robot) -> bool:
    if memory.started.is_set():
        raise RuntimeError("sensor unplugged")
    return False


def waiting_condition(memory: Robot, *, token: CancelToken) -> bool:
    memory.started.set()
    memory.interrupted.append(token.wait(LONG))
    return True


@pytest.fixture
def library() -> PrimitiveLibrary:
    return PrimitiveLibrary(
        [ActionPrimitive("drive", drive), ActionPrimitive("drive_ctx", drive_via_context),
         ActionPrimitive("stubborn", stubborn), ActionPrimitive("abort", abort_by_raising),
         ActionPrimitive("log", log)],
        [ConditionalPrimitive("flag", flag), ConditionalPrimitive("broken", broken_flag),
         ConditionalPrimitive("waiting", waiting_condition)],
        name="robot")


@pytest.fixture
def robot() -> Robot:
    return Robot()


def once_started(memory: Robot, action) -> threading.Thread:
    """Do ``action()`` on another thread as soon as the primitive has started."""
    def go() -> None:
        assert memory.started.wait(GUARD)
        action()
    thread = threading.Thread(target=go)
    thread.start()
    return thread


def run_while(executor: Executor, graph: Graph, memory: Robot, action) -> object:
    """Run ``graph``, doing ``action()`` on another thread once its primitive has started."""
    thread = once_started(memory, action)
    try:
        return executor.run(graph)
    finally:
        thread.join(GUARD)


def drive_graph(halt: str | None = "stop", pid: str = "drive") -> Graph:
    g = Graph("drive")
    if halt:
        g.set_halt_condition("flag", args=[halt])
    g.add_action("log", args=["before"])
    g.add_action(pid, args=[LONG] if pid.startswith("drive") else [])
    g.add_action("log", args=["after"])
    return g


@pytest.mark.timeout(30)
def test_halt_condition_interrupts_a_60s_cooperative_primitive(library, robot):
    recorder = TraceRecorder()
    executor = Executor(library, robot, poll_period=0.01, observers=[recorder])
    result = run_while(executor, drive_graph(), robot, lambda: robot.info.__setitem__("stop", True))
    assert result.outcome is Outcome.HALTED
    assert robot.interrupted == [True]  # token.wait returned because the token fired
    assert robot.tokens[0].reason == "halted"
    assert robot.log == ["before"]
    assert "held while its node 1 ran" in result.error
    halted = [e for e in recorder.events if e.kind is EventKind.HALTED]
    assert len(halted) == 1 and halted[0].graph == "drive"


@pytest.mark.timeout(30)
@pytest.mark.parametrize("pid", ["drive", "drive_ctx"])
def test_cancel_interrupts_a_60s_cooperative_primitive(library, robot, pid):
    executor = Executor(library, robot, poll_period=0.01)
    result = run_while(executor, drive_graph(halt=None, pid=pid), robot, executor.cancel)
    assert result.outcome is Outcome.CANCELLED
    assert robot.interrupted == [True]
    assert robot.tokens[0].reason == "cancelled"
    assert robot.log == ["before"]
    assert current_token() is None  # the context token is gone after the run


@pytest.mark.timeout(30)
def test_nested_childs_primitive_halted_and_parent_continues(library, robot, tmp_path):
    store = GraphStore(tmp_path)
    child = Graph("child")
    child.set_halt_condition("flag", args=["halt_child"])
    child.add_action("drive", args=[LONG])
    child.add_action("log", args=["child never"])
    store.save("child", child)
    parent = Graph("parent")
    parent.add_action(library.run_ig_name, args=["child"])
    parent.add_action("log", args=["parent continues"])
    recorder = TraceRecorder()
    executor = Executor(library, robot, store, poll_period=0.01, observers=[recorder])
    result = run_while(executor, parent, robot, lambda: robot.info.__setitem__("halt_child", True))
    assert result.outcome is Outcome.COMPLETED
    assert robot.interrupted == [True]
    assert robot.log == ["parent continues"]
    halted = [e for e in recorder.events if e.kind is EventKind.HALTED]
    assert [(e.graph, e.depth) for e in halted] == [("child", 1)]
    assert not executor.token.cancelled  # the run itself was never cancelled


@pytest.mark.timeout(30)
@pytest.mark.parametrize("after", [True, False])
def test_parents_halt_condition_interrupts_a_nested_childs_primitive(library, robot, tmp_path,
                                                                     after):
    """The parent's run_ig node is one of its primitives: its halt condition (an e-stop, say) is
    polled while the child runs, the child's primitive is told, and the parent halts too —
    also when run_ig was its last node."""
    store = GraphStore(tmp_path)
    child = Graph("child")
    child.add_action("drive", args=[LONG])
    child.add_action("log", args=["child never"])
    store.save("child", child)
    parent = Graph("parent")
    parent.set_halt_condition("flag", args=["estop"])
    parent.add_action(library.run_ig_name, args=["child"])
    if after:
        parent.add_action("log", args=["parent never"])
    recorder = TraceRecorder()
    executor = Executor(library, robot, store, poll_period=0.01, observers=[recorder])
    result = run_while(executor, parent, robot, lambda: robot.info.__setitem__("estop", True))
    assert result.outcome is Outcome.HALTED
    assert robot.interrupted == [True] and robot.tokens[0].reason is Outcome.HALTED
    assert robot.log == []
    assert "graph 'parent' held while its node 0 ran" in result.error
    halted = [(e.graph, e.depth) for e in recorder.events if e.kind is EventKind.HALTED]
    assert halted == [("child", 1), ("parent", 0)]


@pytest.mark.timeout(30)
@pytest.mark.parametrize("last", [False, True])
def test_primitive_ignoring_the_token_ends_the_run_when_it_returns(library, robot, last):
    """Cancelled while a stubborn primitive runs: nothing after it runs, outcome CANCELLED —
    also when it was the last node (the run must not report COMPLETED)."""
    g = Graph("stubborn")
    g.add_action("stubborn")
    if not last:
        g.add_action("log", args=["after"])
    executor = Executor(library, robot)

    def cancel_then_release() -> None:
        executor.cancel()
        assert robot.tokens[0].wait(GUARD)
        robot.release.set()

    result = run_while(executor, g, robot, cancel_then_release)
    assert result.outcome is Outcome.CANCELLED
    assert robot.log == ["stubborn returned"]


@pytest.mark.timeout(30)
def test_halt_seen_while_a_stubborn_primitive_runs_is_reported_when_it_returns(library, robot):
    g = drive_graph(pid="stubborn")
    executor = Executor(library, robot, poll_period=0.01)

    def halt_then_release() -> None:
        robot.info["stop"] = True
        assert robot.tokens[0].wait(GUARD)  # the poller saw the halt while it ran
        robot.info["stop"] = False  # no longer true when the executor checks between nodes
        robot.release.set()

    result = run_while(executor, g, robot, halt_then_release)
    assert result.outcome is Outcome.HALTED
    assert robot.log == ["before", "stubborn returned"]


@pytest.mark.timeout(30)
def test_primitive_raising_after_its_token_fired_is_cancelled_not_failed(library, robot):
    executor = Executor(library, robot)
    result = run_while(executor, drive_graph(halt=None, pid="abort"), robot, executor.cancel)
    assert result.outcome is Outcome.CANCELLED
    assert "PrimitiveCancelled" in result.error


@pytest.mark.timeout(30)
def test_condition_primitives_get_the_token_too(library, robot):
    g = Graph("cond")
    g.add_if("waiting")
    g.add_action("log", args=["then"])
    g.add_end_if()
    executor = Executor(library, robot)
    result = run_while(executor, g, robot, executor.cancel)
    assert result.outcome is Outcome.CANCELLED
    assert robot.interrupted == [True] and robot.log == []


@pytest.mark.timeout(30)
def test_halt_condition_raising_while_polled_fails_the_run(library, robot):
    g = Graph("broken")
    g.set_halt_condition("broken")
    g.add_action("stubborn")
    g.add_action("log", args=["after"])
    executor = Executor(library, robot, poll_period=0.01)

    def release_when_fired() -> None:
        assert robot.tokens[0].wait(GUARD)
        robot.release.set()

    result = run_while(executor, g, robot, release_when_fired)
    assert result.outcome is Outcome.FAILED
    assert "sensor unplugged" in result.error and robot.log == ["stubborn returned"]


def test_thesis_style_primitives_get_no_token(library, robot):
    def positional_named_token(memory, token):  # an ordinary argument that happens to be named so
        memory.log.append(token)

    assert takes_token(drive) and not takes_token(positional_named_token) and not takes_token(log)
    lib = PrimitiveLibrary([ActionPrimitive("p", positional_named_token)])
    g = Graph("plain")
    g.add_action("p", args=["an argument"])
    assert Executor(lib, robot).run(g).outcome is Outcome.COMPLETED
    assert robot.log == ["an argument"]


def test_token_callbacks_children_and_reasons(caplog):
    root = CancelToken()
    child = CancelToken(root)
    seen: list[str] = []
    remove = child.add_callback(lambda t: seen.append(f"first {t.reason}"))
    child.add_callback(lambda t: 1 / 0)  # logged, does not stop the others
    child.add_callback(lambda t: seen.append("second"))
    removed = child.add_callback(lambda t: seen.append("removed"))
    removed()
    assert not child.cancelled and not child.wait(0)
    with caplog.at_level(logging.ERROR, logger="taig_core.cancel"):
        assert root.cancel("halted", "because")
    assert not root.cancel("cancelled")  # fires once
    assert child.cancelled and child.reason == "halted" and child.message == "because"
    assert seen == ["first halted", "second"]
    assert "ZeroDivisionError" in caplog.text
    late: list[str] = []
    child.add_callback(lambda t: late.append("at once"))
    assert late == ["at once"]
    remove()  # harmless after firing
    with pytest.raises(PrimitiveCancelled, match="because"):
        child.raise_if_cancelled()
    born_late = CancelToken(root)  # a child of a fired token starts fired
    assert born_late.cancelled and born_late.reason == "halted"


def test_detached_child_is_not_cancelled_with_its_parent():
    root = CancelToken()
    child = CancelToken(root)
    sibling = CancelToken(root)
    child.detach()
    root.cancel()
    assert sibling.cancelled and not child.cancelled
