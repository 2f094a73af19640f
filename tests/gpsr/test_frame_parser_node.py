"""The ``frame_parser`` node over real topics: text in, frames out, framesets switched by topic
and by parameter, bad input answered with null frames, a bad arena refused at start-up."""
from __future__ import annotations

import os
import threading
import time
import uuid

import pytest

pytest.importorskip("rclpy")

from taig_interfaces_py import decode, names  # noqa: E402
from taig_ros.runtime import SpinThread, configure_environment  # noqa: E402
from taig_ros.tools.supervisor import NodeSpec, Supervisor, SupervisorError  # noqa: E402

pytestmark = pytest.mark.ros
WAIT = 15.0


class FrameClient:
    """Publishes sentences and framesets to one frame_parser and collects its frames."""

    def __init__(self, domain_id: int, ns: str) -> None:
        configure_environment()
        import rclpy
        from rclpy.context import Context
        from std_msgs.msg import String

        self.String = String
        self.ns = ns
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node("frame_client", context=self.context)
        self.frames: list = []
        self.cond = threading.Condition()
        self.node.create_subscription(String, f"{ns}/{names.SPEECH_FRAME.name}", self._on_frame,
                                      names.SPEECH_FRAME.qos.to_profile())
        self.text = self.node.create_publisher(String, f"{ns}/{names.SPEECH_TEXT.name}",
                                               names.SPEECH_TEXT.qos.to_profile())
        self.frameset = self.node.create_publisher(
            String, f"{ns}/{names.SPEECH_FRAMESET.name}", names.SPEECH_FRAMESET.qos.to_profile())
        self.spin = SpinThread([self.node], context=self.context)

    def _on_frame(self, msg) -> None:
        with self.cond:
            self.frames.append(decode(msg.data, names.SPEECH_FRAME.payload))
            self.cond.notify_all()

    def ask(self, text: str, timeout: float = WAIT):
        """Publish ``text``; the frame that answers it (None on timeout)."""
        deadline = time.monotonic() + timeout
        while self.text.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        with self.cond:
            start = len(self.frames)
        self.text.publish(self.String(data=text))
        with self.cond:
            ok = self.cond.wait_for(lambda: any(f.raw == text for f in self.frames[start:]),
                                    max(0.0, deadline - time.monotonic()))
            return next(f for f in self.frames[start:] if f.raw == text) if ok else None

    def ask_until(self, text: str, frame: str | None, timeout: float = WAIT):
        """Ask ``text`` until it is answered with ``frame`` (a switch takes effect)."""
        deadline = time.monotonic() + timeout
        answer = None
        while time.monotonic() < deadline:
            answer = self.ask(text, max(0.5, deadline - time.monotonic()))
            if answer is not None and answer.frame == frame:
                return answer
            time.sleep(0.1)
        return answer

    def set_parameter(self, name: str, value: str):
        """Set one parameter of the node (as ``ros2 param set``); the SetParametersResult."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter

        client = self.node.create_client(SetParameters, f"{self.ns}/frame_parser/set_parameters")
        assert client.wait_for_service(timeout_sec=WAIT)
        request = SetParameters.Request(
            parameters=[Parameter(name, value=value).to_parameter_msg()])
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _f: done.set())
        assert done.wait(WAIT)
        return future.result().results[0]

    def close(self) -> None:
        self.spin.stop()
        self.node.destroy_node()
        self.context.try_shutdown()


@pytest.fixture(scope="module")
def running(tmp_path_factory):
    domain = int(os.environ["ROS_DOMAIN_ID"])
    ns = f"/g{uuid.uuid4().hex[:8]}"
    supervisor = Supervisor(tmp_path_factory.mktemp("frame_parser_logs"), domain_id=domain,
                            handle_signals=False)
    supervisor.start(NodeSpec("frame_parser", "frame_parser", ns, ready_topic="speech/frame",
                              ready_timeout=90.0))
    client = FrameClient(domain, ns)
    yield supervisor, client
    client.close()
    codes = {name: supervisor.stop(name) for name in list(supervisor.processes)}
    supervisor.shutdown()
    assert all(code == 0 for code in codes.values()), codes


def test_a_sentence_yields_its_frame(running):
    _supervisor, client = running
    frame = client.ask("Robot, bring me the orange from the counter!")
    assert frame is not None, "no frame on speech/frame"
    assert (frame.frame, frame.parameters, frame.incomplete) == (
        "retrieveobjfrom", {"object": "orange", "placement": "counter"}, False)
    frame = client.ask("find the largest apple in the bed")
    assert frame.unexpected == {"room": "bed"} and frame.incomplete


def test_frameset_switches_by_topic_and_by_parameter(running):
    supervisor, client = running
    client.frameset.publish(client.String(data="yesno"))
    assert client.ask_until("of course", "yes").frame == "yes"
    assert client.ask("bring me the orange").frame is None  # not a yes/no answer
    client.frameset.publish(client.String(data="gossip"))  # unknown: ignored, still yesno
    assert client.ask_until("nope", "no").frame == "no"
    managed = supervisor.processes["frame_parser"]
    deadline = time.monotonic() + WAIT
    while "ignored speech/frameset gossip" not in managed.output():
        assert time.monotonic() < deadline, managed.log_tail()
        time.sleep(0.1)
    refused = client.set_parameter("frameset", "gossip")
    assert not refused.successful and "unknown frameset 'gossip'" in refused.reason
    assert client.set_parameter("frameset", "names").successful
    assert client.ask("my name is Robin").parameters == {"name": "robin"}
    client.frameset.publish(client.String(data="gpsr"))
    assert client.ask_until("bring me the", "retrieveobj").missing == ("object",)


def test_bad_input_gets_a_null_frame_and_the_node_stays_up(running):
    supervisor, client = running
    client.frameset.publish(client.String(data="gpsr"))
    # (a NUL cannot be sent: a ROS string ends at it)
    for text in ("", "\x01\x7f\ufffd\u202e!?", "zz " * 5000, "bring " * 100, "\U0001f916 " * 50):
        frame = client.ask(text)
        assert frame is not None and frame.frame is None and frame.raw == text, repr(text[:20])
    supervisor.check()
    assert client.ask_until("meet charlie and guide them", "guidenothing") is not None


def test_the_arena_parameter_reloads_the_vocabulary(running, tmp_path):
    from arenas import TINY, write_arena

    _supervisor, client = running
    client.frameset.publish(client.String(data="gpsr"))
    assert client.ask_until("bring me the orange", "retrieveobj").parameters == {"object": "orange"}
    refused = client.set_parameter("arena", str(tmp_path / "missing"))
    assert not refused.successful and "not an arena directory" in refused.reason
    assert client.ask("bring me the orange").parameters == {"object": "orange"}  # kept the old
    assert client.set_parameter("arena", str(write_arena(tmp_path / "tiny", TINY))).successful
    assert client.ask("bring me the spatula").parameters == {"object": "spatula"}
    assert client.ask("bring me the orange").unexpected == {"object": "orange"}
    assert client.set_parameter("arena", "").successful  # back to the default arena
    assert client.ask("bring me the orange").parameters == {"object": "orange"}


def test_a_bad_arena_stops_the_node_at_start_up(tmp_path):
    with Supervisor(tmp_path, domain_id=int(os.environ["ROS_DOMAIN_ID"]),
                    handle_signals=False) as supervisor:
        spec = NodeSpec("bad_arena", "frame_parser", f"/g{uuid.uuid4().hex[:8]}",
                        {"arena": str(tmp_path / "no_such_arena")}, ready_topic="speech/frame",
                        ready_timeout=90.0)
        with pytest.raises(SupervisorError, match="exited with status 2") as info:
            supervisor.start(spec)
        assert "not an arena directory" in str(info.value)
