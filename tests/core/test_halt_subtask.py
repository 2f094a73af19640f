"""Executor.halt_subtask: halt only the innermost running nested graph (thesis §4.2.3)."""
from __future__ import annotations

import threading

from taig_core import (
    ActionPrimitive,
    DefaultMemory,
    Executor,
    Graph,
    GraphStore,
    Outcome,
    PrimitiveLibrary,
)
from taig_core.cancel import CancelToken

GUARD = 10.0


class Robot(DefaultMemory):
    def __init__(self) -> None:
        super().__init__()
        self.started = threading.Event()
        self.log: list[str] = []


def drive(memory: Robot, seconds: float, *, token: CancelToken) -> None:
    memory.started.set()
    memory.log.append("interrupted" if token.wait(seconds) else "drove")


def note(memory: Robot, text: str) -> None:
    memory.log.append(text)


def _executor(tmp_path) -> tuple[Executor, Robot]:
    library = PrimitiveLibrary([ActionPrimitive("drive", drive), ActionPrimitive("note", note)])
    store = GraphStore(tmp_path)
    child = Graph("child")
    child.add_action("drive", args=[60.0])
    child.add_action("note", args=["child went on"])
    store.save("child", child)
    robot = Robot()
    return Executor(library, robot, store), robot


def test_halt_subtask_halts_the_child_and_the_parent_goes_on(tmp_path):
    executor, robot = _executor(tmp_path)
    parent = Graph("parent")
    parent.add_action("run_ig", args=["child"])
    parent.add_action("note", args=["parent went on"])
    halted: list = []

    def halt_when_driving() -> None:
        assert robot.started.wait(GUARD)
        halted.append(executor.halt_subtask("test"))

    thread = threading.Thread(target=halt_when_driving)
    thread.start()
    result = executor.run(parent)
    thread.join(GUARD)
    assert halted == ["child"]
    assert result.outcome is Outcome.COMPLETED, result
    assert robot.log == ["interrupted", "parent went on"]


def test_halt_subtask_without_a_nested_graph_does_nothing(tmp_path):
    executor, robot = _executor(tmp_path)
    top = Graph("top")
    top.add_action("drive", args=[0.2])
    top.add_action("note", args=["done"])
    seen: list = []

    def try_halt() -> None:
        assert robot.started.wait(GUARD)
        seen.append(executor.halt_subtask())

    thread = threading.Thread(target=try_halt)
    thread.start()
    result = executor.run(top)
    thread.join(GUARD)
    assert seen == [None]
    assert result.outcome is Outcome.COMPLETED and robot.log == ["drove", "done"]
    assert executor.halt_subtask() is None  # nothing runs at all
