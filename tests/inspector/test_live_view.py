"""The live view's data (issue 20, "Live view"): halt said plainly, the dialogue's presence,
the robot's speech, and blocks read from the block registry (a registered REPEAT needs no
inspector code)."""
from __future__ import annotations

import pytest

from taig_core import Graph, graph_to_yaml
from taig_core.blocks import register_block, unregister_block
from taig_interfaces_py import ExecutionEvent, ExecutorStatus
from taig_ros.tools.inspector.graphs import _draw, describe_teaching
from taig_ros.tools.inspector.state import InspectorState, Item, shows_value
from tests.core.test_block_registry import RepeatBlock

CANCEL = ("cancelled by Executor.cancel(); graph 'slow_turn' stopped before node 0 (its "
          "primitive then raised RemotePrimitiveError: the server cancelled 'rotate')")


@pytest.fixture
def repeat():
    register_block(RepeatBlock)
    yield RepeatBlock
    unregister_block(RepeatBlock)


def _event(seq, kind, graph="slow_turn", **kw):
    return Item("event", ExecutionEvent(run_id="r1", seq=seq, kind=kind, graph=graph, **kw))


def _ended(state, error, outcome="cancelled"):
    state.apply(Item("status", ExecutorStatus(state="running", seq=1, run_id="r1",
                                              graph="slow_turn", stamp=10.0)))
    state.apply(_event(1, "graph_started"))
    state.apply(_event(2, "node_started", node_index=0, node_type="ACTION", pid="rotate",
                       args=(90,)))
    return state.apply(Item("status", ExecutorStatus(
        state="idle", seq=2, last_run_id="r1", last_graph="slow_turn", last_outcome=outcome,
        last_error=error, stamp=12.0)))["history"][0]


def test_a_halt_from_the_page_says_the_user_halted_the_run_and_where():
    state = InspectorState("/ns", "/ns")
    state.apply(Item("service", {"service": "halt", "success": True, "message": "halting"}))
    run = _ended(state, CANCEL)
    assert run["outcome"] == "cancelled"
    assert run["error"] == "You halted the run (Halt) in graph 'slow_turn' at node 0 (rotate [90])."
    assert run["detail"] == CANCEL  # the executor's own words stay available
    # a later cancel not asked for from this page is not called the user's
    state.run_starts.clear()
    state._seen_runs.clear()
    again = _ended(state, CANCEL)
    assert again["error"].startswith("The run was halted (executor/halt) in graph 'slow_turn'")


def test_other_errors_are_shown_as_they_are():
    state = InspectorState("/ns", "/ns")
    run = _ended(state, "VisionError: no face-down card is visible", outcome="failed")
    assert run["error"] == "VisionError: no face-down card is visible" and "detail" not in run


def test_no_dialogue_manager_gives_a_warning_once_and_a_manager_clears_it():
    state = InspectorState("/ns", "/im")
    assert state.snapshot()["dialogue_warning"] is None  # not known yet: no warning
    update = state.apply(Item("dialogue_presence", 0))
    assert update["type"] == "dialogue_warning" and "no dialogue manager runs in '/im'" in \
        update["warning"]
    assert state.apply(Item("dialogue_presence", 0)) is None  # no news, no update
    assert state.snapshot()["dialogue_warning"] == update["warning"]
    assert state.apply(Item("dialogue_presence", 1)) == {"type": "dialogue_warning",
                                                         "warning": None}
    assert InspectorState("/ns", "/im", live=False).dialogue_warning() is None


def test_the_robots_speech_joins_the_transcript():
    state = InspectorState("/ns", "/ns")
    update = state.apply(Item("speech", "Your turn!", 5.0))
    assert update == {"type": "dialogue", "line": {"who": "spoken", "text": "Your turn!",
                                                   "stamp": 5.0}}
    assert state.snapshot()["transcript"][-1]["who"] == "spoken"


def test_block_openers_carry_their_value_by_the_registry(repeat):
    assert shows_value("IF") and shows_value("WHILE") and shows_value("REPEAT")
    assert not shows_value("ACTION") and not shows_value("END_REPEAT") and not \
        shows_value("ELSE")
    assert shows_value("SOME_REMOTE_BLOCK")  # the executor's block, unknown here
    state = InspectorState("/ns", "/ns")
    update = state.apply(_event(1, "node_finished", graph="repeater", node_index=1,
                                node_type="REPEAT", result=2))
    assert update["event"]["value_shown"] is True
    assert state.conditions == {"repeater#1": 2}
    plain = state.apply(_event(2, "node_finished", graph="repeater", node_index=2,
                               node_type="ACTION", pid="inc", result=None))
    assert "value_shown" not in plain["event"]


def _repeater() -> Graph:
    g = Graph("repeater")
    g.add_action("set", args=["n", 0])
    g.add_node("REPEAT", args=[3])
    g.add_action("inc", args=["n"])
    return g


def test_a_registered_block_being_taught_is_closed_for_the_drawing(repeat):
    info = describe_teaching(graph_to_yaml(_repeater()))
    assert info.get("error") is None, info
    assert info["open_blocks"] == 1 and info["taught_nodes"] == 3
    assert [n["type"] for n in info["nodes"]] == ["ACTION", "REPEAT", "ACTION", "END_REPEAT"]


def test_a_registered_block_is_drawn_with_its_nodes_titled_for_the_highlight(repeat):
    g = _repeater()
    g.add_node("END_REPEAT")
    info = _draw(g, "repeater")
    if "svg" not in info:
        pytest.skip("Graphviz 'dot' is not installed")
    for index in range(3):  # the closing node is not drawn (as END_WHILE is not)
        assert f"<title>n{index}</title>" in info["svg"]
    assert "REPEAT 3x" in info["svg"]
