"""Recording a real run to MCAP and reading it back (topics, types, counts, times, replay)."""
from __future__ import annotations

import time

import pytest

from taig_core import Graph, save_graph
from taig_interfaces_py import decode, names, unbatch
from taig_ros.testing.context import ros_context
from taig_ros.testing.waiting import wait_for
from taig_ros.tools.recording.replay import format_timeline, read_timeline
from taig_ros.tools.recording.replay import main as replay_main
from tests.fleet import MEMORY, PEPPER, make_fleet

pytestmark = pytest.mark.ros


class _Host:
    """A recorder on its own node and context in this process, beside the probe."""

    def __init__(self, fleet, record_dir, robot_ns):
        from contextlib import ExitStack

        from rclpy.node import Node
        from sensor_msgs.msg import Image, JointState

        from taig_ros.nodes.recorder import RunRecorder
        from taig_ros.runtime import SpinThread

        self._stack = ExitStack()
        self.context = self._stack.enter_context(ros_context())
        self.node = Node("recorder_host", context=self.context)
        self.recorder = RunRecorder(self.node, record_dir, executor_ns=fleet.ns,
                                    robot_ns=robot_ns, linger=0.3, graph_dir=fleet.graph_dir)
        # the test stands in for the robot's camera and joints
        self.image_pub = self.node.create_publisher(Image, f"{robot_ns}/camera/image_raw", 2)
        self.joint_pub = self.node.create_publisher(JointState, f"{robot_ns}/joint_states", 10)
        self.spin = SpinThread([self.node], context=self.context)

    def publish_sensors(self):
        from sensor_msgs.msg import Image, JointState

        img = Image(height=2, width=2, encoding="rgb8", step=6, data=bytes(range(12)))
        self.image_pub.publish(img)
        self.joint_pub.publish(JointState(name=["head"], position=[0.5]))

    def close(self):
        self.recorder.close()
        self.spin.stop()
        self.node.destroy_node()
        self._stack.close()


def _recorded_events(path):
    """The topics of the file at ``path`` and the execution events on its events topic."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    topics, events = set(), []
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _schema, channel, _message, ros_msg in reader.iter_decoded_messages():
            topics.add(channel.topic)
            if channel.topic.endswith("/executor/events"):
                events.extend(unbatch(decode(ros_msg.data, names.EXECUTOR_EVENTS.payload)))
    return topics, events


def _warm_up(fleet, host, timeout=90.0):
    """Run ``noop`` until its recording holds the run from its first event (seq 1) and the
    executor's status, and the probe heard that first event too: the executor's status and
    events writers have then matched the recorder's readers (and the probe's), so no event of
    a later run is lost to discovery. (That the recorder's node sees the executor's status
    publisher says only that the recorder discovered the executor, not the reverse.)"""
    events = fleet.probe.events
    status_topic = f"{fleet.ns}/executor/status"
    last = None

    def recorded_whole() -> bool:
        nonlocal last
        after = fleet.probe.run("noop")
        status = fleet.probe.wait_outcome(graph="noop", after=after, timeout=30)
        if status is None:
            return False
        run_id = status.last_run_id
        path = host.recorder.wait_for_file(run_id, timeout=15)
        heard_first = fleet.probe.wait_for(
            lambda r=run_id: any(e.run_id == r and e.seq == 1 for e in events), 15)
        if path is None:
            last = f"no recording of warm-up run {run_id}"
            return False
        topics, recorded = _recorded_events(path)
        if heard_first and status_topic in topics and \
                any(e.run_id == run_id and e.seq == 1 for e in recorded):
            return True
        last = f"warm-up run {run_id}: topics {sorted(topics)}, seqs " \
               f"{sorted(e.seq for e in recorded)}, probe heard seq 1: {bool(heard_first)}"
        return False

    wait_for(recorded_whole, timeout, lambda: f"the recorder to record a whole run: {last}\n"
             f"{fleet.logs()}", interval=0.01)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """Run ``recorded`` (count nested in it, then a sleep) with a recorder on; the fleet, the recorder
    host and the run's final status."""
    tmp = tmp_path_factory.mktemp("rec")
    fleet = make_fleet(tmp)
    g = Graph("recorded")  # nested graphs, then a pause during which the "camera" publishes
    g.add_action("run_ig", args=["count"])
    g.add_action("sleep", args=[2.0])  # the window in which the test publishes its sensors
    g.add_action("say", args=["recorded"])
    save_graph(fleet.graph_dir / "recorded.yaml", g)
    pepper = f"{fleet.ns}/pepper"
    fleet.server("pepper", pepper, PEPPER)
    fleet.start("executor", "executor", namespace=fleet.ns,
                params={"library": pepper, "graph_dir": str(fleet.graph_dir), "memory": MEMORY,
                        "record_dir": str(tmp / "by_executor")})
    fleet.ready_or_stopped()
    host = _Host(fleet, tmp / "record", pepper)
    events = fleet.probe.events
    try:
        _warm_up(fleet, host)
        # the "camera" and "joints" are the recorder's own node's publishers: matched locally
        assert fleet.probe.wait_for(lambda: host.image_pub.get_subscription_count() and
                                    host.joint_pub.get_subscription_count(), 30)
        start = len(events)
        after = fleet.probe.run("recorded")
        assert fleet.probe.wait_for(lambda: any(e.pid == "sleep" for e in events[start:]), 30)
        for _ in range(3):  # spaced: the camera's queue keeps 2, as a camera's would
            host.publish_sensors()
            time.sleep(0.15)  # paced as a camera publishes: not a wait for anything
        status = fleet.probe.wait_outcome(graph="recorded", after=after, timeout=30)
        assert status is not None and status.last_outcome == "completed", fleet.logs()
        # the events travel on their own topic: the run's last one may reach the probe after
        # the status that ends the run
        assert fleet.probe.wait_for(lambda: any(
            e.run_id == status.last_run_id and e.kind == "graph_finished" and e.depth == 0
            for e in events[start:]), 30), "the probe missed the run's last event"
        path = host.recorder.wait_for_file(status.last_run_id, timeout=15)
        assert path is not None, f"no recording; files {host.recorder.files}"
        run_events = [e for e in events[start:] if e.run_id == status.last_run_id]
        yield fleet, host, status, path, run_events
    finally:
        host.close()
        fleet.stop_all()


def test_the_file_is_named_by_run_id_and_holds_the_run(recorded):
    from mcap.reader import make_reader

    fleet, host, status, path, run_events = recorded
    assert path.name == f"{status.last_run_id}.mcap"
    assert not list(path.parent.glob(".*.part")), "a partial file was left"
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary.statistics is not None
        channels = {c.id: c for c in summary.channels.values()}
        schemas = {s.id: s for s in summary.schemas.values()}
        by_topic = {c.topic: schemas[c.schema_id].name for c in channels.values()}
        counts = {channels[cid].topic: n
                  for cid, n in summary.statistics.channel_message_counts.items()}
        assert all(c.message_encoding == "cdr" for c in channels.values())
        assert all(s.encoding == "ros2msg" for s in schemas.values())
        times = [msg.log_time for _s, _c, msg in reader.iter_messages(log_time_order=False)]
    ns, pepper = fleet.ns, f"{fleet.ns}/pepper"
    assert by_topic[f"{ns}/executor/events"] == "std_msgs/msg/String"
    assert by_topic[f"{ns}/executor/status"] == "std_msgs/msg/String"
    assert by_topic[f"{pepper}/camera/image_raw"] == "sensor_msgs/msg/Image"
    assert by_topic[f"{pepper}/joint_states"] == "sensor_msgs/msg/JointState"
    assert len(run_events) > 10  # events that queued up in the outbox are one batch message
    assert 0 < counts[f"{ns}/executor/events"] <= len(run_events)
    assert counts[f"{pepper}/camera/image_raw"] == 3 and counts[f"{pepper}/joint_states"] == 3
    assert times == sorted(times), "log times go backwards"
    assert times[0] >= int(host.recorder.started * 1e9)


def test_messages_decode_with_their_ros_types(recorded):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    fleet, _host, status, path, run_events = recorded
    seen_events = []
    images = []
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _schema, channel, _message, ros_msg in reader.iter_decoded_messages():
            if channel.topic.endswith("/executor/events"):
                seen_events.extend(unbatch(decode(ros_msg.data, names.EXECUTOR_EVENTS.payload)))
            if channel.topic.endswith("/camera/image_raw"):
                images.append(ros_msg)
    assert sorted(e.seq for e in seen_events) == sorted(e.seq for e in run_events)
    assert images[0].encoding == "rgb8" and bytes(images[0].data) == bytes(range(12))


def test_replay_reproduces_the_node_sequence(recorded, capsys):
    _fleet, _host, status, path, run_events = recorded
    expected = [(e.graph, e.node_index, e.pid) for e in sorted(run_events, key=lambda e: e.seq)
                if e.kind == "node_started"]
    timeline = read_timeline(path)
    assert timeline.node_sequence() == expected
    assert [pid for _g, _i, pid in expected][:3] == ["run_ig", "set_counter", "counter_less"]
    assert expected[-2:] == [("recorded", 1, "sleep"), ("recorded", 2, "say")]
    assert timeline.outcome == "completed" and timeline.run_id == status.last_run_id
    assert all(s.duration is not None and s.duration >= 0 for s in timeline.steps)
    assert replay_main([str(path)]) == 0
    out = capsys.readouterr().out
    assert out.strip() == format_timeline(timeline)
    assert "outcome: completed" in out and "[count] #" in out


def test_replay_of_a_file_that_is_not_mcap_says_so(tmp_path, capsys):
    bad = tmp_path / "bad.mcap"
    bad.write_text("not a recording")
    assert replay_main([str(bad)]) == 2
    assert "not a readable MCAP recording" in capsys.readouterr().err


def test_taig_cli_dispatches_replay_through_its_entry_point(tmp_path, capsys):
    from taig_core.cli import main as taig_main

    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n")
    assert taig_main(["replay", str(bad)]) == 2
    assert "taig replay:" in capsys.readouterr().err


def test_the_replay_server_rebuilds_the_view_at_any_time(recorded):
    from taig_ros.tools.inspector.replay_server import ReplayServer

    fleet, _host, status, path, run_events = recorded
    server = ReplayServer(path)  # the graphs come from the recording itself
    assert server.graph_source == "recording"
    assert sorted(server.catalog.names()) == ["count", "recorded"]
    assert server.hello()["replay"]["t"] == server.start  # it opens at the start
    end = server.seek(server.end)
    assert end["replay"]["t"] == server.end
    assert end["history"][0]["run_id"] == status.last_run_id
    assert end["history"][0]["outcome"] == "completed" and end["banner"] is None
    middle = server.seek(server.start + (server.end - server.start) / 2)
    assert middle["status"]["state"] == "running"
    assert status.last_run_id not in [run["run_id"] for run in middle["history"]]
    seen = [e["seq"] for e in middle["events"]]
    assert seen and max(seen) < max(e.seq for e in run_events)
    notice = server._command('{"op": "run", "graph": "count"}')["notice"]
    assert not notice["success"] and "recording" in notice["message"]
    assert server._command('{"op": "seek", "t": "soon"}')["notice"]["success"] is False


def test_the_executor_records_too_when_its_record_dir_is_set(recorded):
    fleet, _host, status, path, run_events = recorded
    own = path.parent.parent / "by_executor" / path.name
    assert fleet.probe.wait_for(own.exists, 15), sorted(own.parent.glob("*"))
    assert read_timeline(own).node_sequence() == read_timeline(path).node_sequence()
    from taig_ros.tools.inspector.replay_server import read_recording  # deferred: aiohttp

    assert sorted(read_recording(own).graphs) == ["count", "recorded"]  # its graph_dir's
