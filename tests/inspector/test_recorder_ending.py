"""When a run's file is finished: after both the status that ends the run and the run's last
event, which may come later on its own topic — never at a fixed time after the status."""
from __future__ import annotations

import time

import pytest

from taig_interfaces_py import ExecutionEvent, ExecutorStatus, encode, names
from taig_ros.nodes import recorder as recorder_module
from taig_ros.nodes.recorder import LINGER, RunRecorder, topic_name

pytestmark = pytest.mark.ros
NS = "/rec"


@pytest.fixture
def recorder(tmp_path, ros_context):
    """A recorder on a node of its own context; messages are handed to it with ``feed``."""
    from rclpy.node import Node

    node = Node("recorder_host", context=ros_context)
    rec = RunRecorder(node, tmp_path, executor_ns=NS, robot_ns="/rec_robot")
    try:
        yield rec
    finally:
        rec.close()
        node.destroy_node()


def feed(rec: RunRecorder, endpoint, message) -> None:
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    rec.record(topic_name(NS, endpoint.name), "std_msgs/msg/String",
               serialize_message(String(data=encode(message))))


def _events_in(path) -> list[tuple[int, str]]:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    from taig_interfaces_py import decode, unbatch

    found = []
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _schema, channel, _message, ros_msg in reader.iter_decoded_messages():
            if channel.topic == topic_name(NS, names.EXECUTOR_EVENTS.name):
                found += [(e.seq, e.kind) for e in
                          unbatch(decode(ros_msg.data, names.EXECUTOR_EVENTS.payload))]
    return found


def _run(rec: RunRecorder, run_id: str) -> None:
    feed(rec, names.EXECUTOR_STATUS, ExecutorStatus(state="running", seq=1, graph="g",
                                                    run_id=run_id))
    feed(rec, names.EXECUTOR_EVENTS, ExecutionEvent(run_id=run_id, seq=1, kind="graph_started",
                                                    graph="g"))


def _ended(rec: RunRecorder, run_id: str) -> None:
    feed(rec, names.EXECUTOR_STATUS, ExecutorStatus(state="idle", seq=2, last_run_id=run_id,
                                                    last_graph="g", last_outcome="completed"))


def test_the_last_event_lands_in_the_file_when_it_comes_well_after_the_final_status(recorder):
    _run(recorder, "late_end")
    _ended(recorder, "late_end")
    time.sleep(3 * LINGER)  # the behaviour under test: the last event is held up (a busy
    # machine) while time passes, and the file stays open
    assert recorder.wait_for_file("late_end", 0.0) is None  # still open, waiting for it
    feed(recorder, names.EXECUTOR_EVENTS, ExecutionEvent(
        run_id="late_end", seq=2, kind="graph_finished", graph="g", result="completed"))
    path = recorder.wait_for_file("late_end", 30.0)
    assert path is not None and path.is_file()
    assert _events_in(path) == [(1, "graph_started"), (2, "graph_finished")]


def test_a_run_whose_last_event_never_comes_is_still_finished(recorder, monkeypatch):
    monkeypatch.setattr(recorder_module, "MAX_LINGER", 2 * LINGER)
    _run(recorder, "no_end")
    _ended(recorder, "no_end")
    path = recorder.wait_for_file("no_end", 30.0)
    assert path is not None and _events_in(path) == [(1, "graph_started")]


def test_the_next_run_finishes_the_file_of_the_one_before(recorder):
    _run(recorder, "first")
    _ended(recorder, "first")
    _run(recorder, "second")
    assert recorder.wait_for_file("first", 30.0) is not None


def test_a_file_holds_the_dialogue_before_its_run_and_the_graphs_it_runs(tmp_path, ros_context):
    from mcap.reader import make_reader
    from rclpy.node import Node
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    from taig_core import Graph, save_graph
    from taig_ros.nodes.recorder import GRAPH_ATTACHMENT

    graphs = tmp_path / "graphs"
    graphs.mkdir()
    outer = Graph("g")
    outer.add_action("run_ig", args=["inner"])
    inner = Graph("inner")
    inner.add_action("wave")
    save_graph(graphs / "g.yaml", outer)
    save_graph(graphs / "inner.yaml", inner)
    node = Node("recorder_host", context=ros_context)
    rec = RunRecorder(node, tmp_path / "out", executor_ns=NS, graph_dir=graphs)
    try:
        for endpoint, text in ((names.DIALOGUE_UTTERANCE, "teach g"),
                               (names.DIALOGUE_REPLY, "what should g do?")):
            rec.record(topic_name(NS, endpoint.name), "std_msgs/msg/String",
                       serialize_message(String(data=text)))
        _run(rec, "taught")
        feed(rec, names.EXECUTOR_EVENTS, ExecutionEvent(
            run_id="taught", seq=2, kind="graph_finished", graph="g", result="completed"))
        _ended(rec, "taught")
        path = rec.wait_for_file("taught", 30.0)
    finally:
        rec.close()
        node.destroy_node()
    assert path is not None
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        topics = [channel.topic for _s, channel, _m in reader.iter_messages(log_time_order=True)]
        attached = {a.name: a.data for a in reader.iter_attachments()}
    # the dialogue that came while no run was recorded opens the run's file, in its order
    assert topics[:2] == [f"{NS}/dialogue/utterance", f"{NS}/dialogue/reply"]
    assert attached == {GRAPH_ATTACHMENT.format("g"): (graphs / "g.yaml").read_bytes(),
                        GRAPH_ATTACHMENT.format("inner"): (graphs / "inner.yaml").read_bytes()}
