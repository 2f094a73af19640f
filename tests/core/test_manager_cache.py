"""Manager.run() keeps the validated, compiled program until the graph, library or store changes."""
from __future__ import annotations

import pytest

from taig_core import (
    ActionPrimitive,
    Executor,
    Manager,
    Node,
    NodeType,
    Outcome,
    PrimitiveLibrary,
    ValidationError,
)


@pytest.fixture
def prepares(monkeypatch):
    """How many times a graph was validated and compiled."""
    calls: list[str] = []
    original = Executor.prepare

    def counting(self, graph):
        calls.append(graph.name)
        return original(self, graph)

    monkeypatch.setattr(Executor, "prepare", counting)
    return calls


@pytest.fixture
def manager(library, memory, tmp_path) -> Manager:
    m = Manager(library=library, memory=memory, ig_dir=tmp_path)
    m.create_new_ig("g")
    m.ig.add_action("inc", args=["n"])
    return m


def test_unchanged_graph_is_prepared_once(manager, memory, prepares):
    for _ in range(3):
        assert manager.run().outcome is Outcome.COMPLETED
    assert memory.info["n"] == 3
    assert prepares == ["g"]


def test_every_kind_of_graph_edit_is_seen(manager, memory, prepares):
    manager.run()
    manager.ig.add_action("log", args=["builder method"])
    manager.run()
    manager.ig.nodes.append(Node(2, NodeType.ACTION, "log", ("list appended",)))
    manager.run()
    manager.ig.nodes[2] = Node(2, NodeType.ACTION, "log", ("list item replaced",))
    manager.run()
    manager.ig.set_halt_condition("flag", args=["stop"])
    memory.info["stop"] = True
    assert manager.run().outcome is Outcome.HALTED
    logs = [c[1] for c in memory.calls if c[0] == "log"]
    assert logs == ["builder method", "builder method", "list appended", "builder method",
                    "list item replaced"]
    assert len(prepares) == 5


def test_an_edit_that_breaks_the_graph_is_caught_before_anything_runs(manager, memory):
    manager.run()
    manager.ig.add_action("no_such_primitive")
    memory.calls.clear()
    with pytest.raises(ValidationError, match="no_such_primitive"):
        manager.run()
    assert memory.calls == []


def test_another_library_is_seen(manager, memory, prepares):
    manager.run()
    other = PrimitiveLibrary([ActionPrimitive("inc", lambda m, key: m.calls.append("other"))])
    manager.set_library(other)
    manager.run()
    assert memory.calls[-1] == "other"
    assert len(prepares) == 2


def test_store_changes_that_validation_depends_on_are_seen(manager, library, memory, prepares):
    child = manager.create_new_ig("child")
    child.add_action("log", args=["child ran"])
    manager.save_ig("child")
    manager.create_new_ig("parent")
    manager.ig.add_action(library.run_ig_name, args=["child"])
    assert manager.run().outcome is Outcome.COMPLETED
    manager.run()
    assert prepares == ["parent"]  # (a nested graph is loaded fresh on every run_ig)
    assert [c[1] for c in memory.calls if c[0] == "log"] == ["child ran", "child ran"]
    manager.store.delete("child")
    with pytest.raises(ValidationError, match="child"):  # refused up front, not FAILED midway
        manager.run()
    manager.ig_dir = manager.ig_dir / "elsewhere"  # another store
    with pytest.raises(ValidationError, match="child"):
        manager.run()
