"""The inspector's view as data, its commands, its camera encoding and its refusal to listen
beyond loopback unless told."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

from taig_interfaces_py import ExecutionEvent, ExecutorStatus, MemorySnapshot
from taig_ros.tools.inspector.server import InspectorServer, image_to_jpeg
from taig_ros.tools.inspector.state import InspectorState, Item
from tests.inspector.fake_node import FakeNode


def _status(seq, state="idle", **kw):
    return Item("status", ExecutorStatus(state=state, seq=seq, **kw))


def _event(seq, kind, **kw):
    return Item("event", ExecutionEvent(run_id="r1", seq=seq, kind=kind, graph="g", **kw))


def test_a_run_goes_into_the_history_once_with_its_duration():
    state = InspectorState("/ns", "/ns")
    state.apply(Item("presence", 1))
    state.apply(_status(1, "running", run_id="r1", graph="g", stamp=100.0))
    state.apply(_event(1, "graph_started"))
    state.apply(_event(2, "node_finished", node_index=3, node_type="WHILE", pid="c",
                       result=False))
    end = state.apply(_status(2, last_run_id="r1", last_graph="g", last_outcome="failed",
                              last_error="<script>boom</script>", last_steps=4, stamp=101.5))
    state.apply(_status(3, last_run_id="r1", last_graph="g", last_outcome="failed",
                        last_error="<script>boom</script>", last_steps=4, stamp=102.0))
    assert end["history"] == [{"run_id": "r1", "graph": "g", "outcome": "failed", "steps": 4,
                               "error": "<script>boom</script>", "duration": 1.5,
                               "ended": 101.5}]
    assert len(state.history) == 1
    assert state.conditions == {"g#3": False}
    assert state.banner() is None
    hello = state.snapshot()
    assert hello["type"] == "hello" and hello["status"]["seq"] == 3 and len(hello["events"]) == 2
    json.dumps(hello)  # the page gets it as JSON


def test_banners_for_a_missing_a_gone_and_a_silent_executor_and_for_garbage(monkeypatch):
    # the state's clock is faked: whether dead_after has passed is then the test's say, not the
    # scheduler's (a thread descheduled for dead_after on a loaded machine)
    from types import SimpleNamespace

    from taig_ros.tools.inspector import state as state_module
    now = [1000.0]
    monkeypatch.setattr(state_module, "time",
                        SimpleNamespace(monotonic=lambda: now[0], time=time.time))
    state = InspectorState("/ns", "/ns", dead_after=3.5)
    now[0] += 3.4
    assert state.banner()["level"] == "info"
    now[0] += 0.2
    assert "no executor answers in '/ns'" in state.banner()["text"]
    state.apply(Item("presence", 1))
    state.apply(_status(1, "running", run_id="r1", graph="g"))
    now[0] += 3.4
    assert state.banner() is None
    now[0] += 0.2
    assert "has sent no status" in state.banner()["text"]
    state.apply(Item("presence", 0))
    assert "is gone" in state.banner()["text"]
    state.apply(Item("presence", 1))
    state.apply(_status(2, last_run_id="r1", last_outcome="completed"))
    now[0] += 60.0  # idle: silence is no news
    assert state.banner() is None
    state.apply(Item("malformed", "/ns/executor/events: not JSON"))
    assert state.banner() == {"level": "warning", "text": "1 malformed message(s) ignored; "
                              "last: /ns/executor/events: not JSON"}
    with pytest.raises(ValueError, match="unknown inspector item kind 'nonsense'"):
        state.apply(Item("nonsense", None))


def test_dialogue_and_memory_are_kept_as_data():
    state = InspectorState("", "")
    state.apply(Item("utterance", "<b>hi</b>", 1.0))
    state.apply(Item("reply", "hello", 2.0))
    state.apply(Item("memory", MemorySnapshot(server="/p", memory="M", seq=1,
                                              values={"x": [1, 2]})))
    assert [line["who"] for line in state.transcript] == ["person", "robot"]
    assert state.transcript[0]["text"] == "<b>hi</b>"
    assert state.memory["values"] == {"x": [1, 2]}


def test_commands_dispatch_by_op_and_refuse_the_rest():
    node = FakeNode()
    server = InspectorServer(node)
    assert server._command('{"op": "run", "graph": "count"}')["notice"]["success"]
    assert server._command('{"op": "halt"}')["notice"]["success"]
    assert server._command('{"op": "halt_subtask"}')["notice"]["success"]
    assert server._command('{"op": "say", "text": "hi"}')["notice"]["success"]
    assert node.calls == [("run", "count"), ("halt",), ("halt_subtask",), ("say", "hi")]
    bad = server._command('{"op": "reboot"}')["notice"]
    assert not bad["success"] and "unknown op 'reboot'" in bad["message"]
    assert not server._command("nope")["notice"]["success"]
    assert not server._command('{"op": "run"}')["notice"]["success"]
    assert not server._command('{"op": "say", "text": "' + "x" * 3000 + '"}')["notice"]["success"]


def test_a_flood_of_events_reaches_the_page_as_one_bounded_batch():
    node = FakeNode()
    server = InspectorServer(node)
    for seq in range(1, 2001):
        node.items.append(_event(seq, "node_started", node_index=0, node_type="ACTION", pid="a"))
    updates = server.drain()
    assert updates[0] == {"type": "skipped", "count": 1500}
    assert updates[-2]["event"]["seq"] == 2000 and server.state.event_count == 2000
    assert not node.items


def test_camera_images_become_jpeg():
    from sensor_msgs.msg import Image

    msg = Image(height=2, width=3, encoding="bgr8", step=9, data=bytes(range(18)))
    jpeg = image_to_jpeg(msg)
    assert jpeg[:2] == b"\xff\xd8"
    assert image_to_jpeg(Image(height=1, width=1, encoding="32FC1", step=4, data=bytes(4))) is None


def test_the_inspector_refuses_a_public_address_unless_allowed():
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    proc = subprocess.run(
        [sys.executable, "-c", "import sys; from taig_ros.tools.inspector.node import main; "
         "sys.exit(main())", "--ros-args", "-p", "host:=0.0.0.0"],
        capture_output=True, text=True, timeout=60, env=env)
    assert proc.returncode == 2
    assert "not a loopback address; set allow_remote:=true" in proc.stderr
