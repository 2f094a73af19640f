"""Regression tests of issue 19 (hostile input and faults): one file per numbered item."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "gpsr"))  # arenas.py
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros"))  # the ROS test helpers


class FrameClient:
    """Publishes sentences to one ``frame_parser`` and collects its frames, in arrival order."""

    def __init__(self, domain_id: int, ns: str) -> None:
        import threading

        import rclpy
        from rclpy.context import Context
        from std_msgs.msg import String

        from taig_interfaces_py import names
        from taig_ros.runtime import SpinThread, configure_environment

        configure_environment()
        self.String = String
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node("frame_client", context=self.context)
        self.frames: list = []
        self.cond = threading.Condition()
        self._payload = names.SPEECH_FRAME.payload
        self.node.create_subscription(String, f"{ns}/{names.SPEECH_FRAME.name}", self._on_frame,
                                      names.SPEECH_FRAME.qos.to_profile())
        self.text = self.node.create_publisher(String, f"{ns}/{names.SPEECH_TEXT.name}",
                                               names.SPEECH_TEXT.qos.to_profile())
        self.spin = SpinThread([self.node], num_threads=2, context=self.context)

    def _on_frame(self, msg) -> None:
        from taig_interfaces_py import decode

        with self.cond:
            self.frames.append(decode(msg.data, self._payload))
            self.cond.notify_all()

    def wait_reader(self, timeout: float = 30.0) -> None:
        import time

        deadline = time.monotonic() + timeout
        while self.text.get_subscription_count() == 0:
            assert time.monotonic() < deadline, "the frame parser never subscribed"
            time.sleep(0.05)

    def wait_frames(self, count: int, timeout: float, stall: float = 30.0) -> list:
        """The frames received so far once there are ``count``, or once ``timeout`` passed or
        no frame came for ``stall`` seconds."""
        import time

        deadline = time.monotonic() + timeout
        with self.cond:
            while len(self.frames) < count and time.monotonic() < deadline:
                seen = len(self.frames)
                self.cond.wait_for(lambda: len(self.frames) >= count, stall)
                if len(self.frames) == seen:
                    break
            return list(self.frames)

    def close(self) -> None:
        self.spin.stop()
        self.node.destroy_node()
        self.context.try_shutdown()


@pytest.fixture(scope="module")
def frame_parser(tmp_path_factory):
    """(supervisor, client) of one frame_parser in a namespace of its own."""
    import os
    import uuid

    pytest.importorskip("rclpy")
    from taig_ros.tools.supervisor import NodeSpec, Supervisor

    domain = int(os.environ["ROS_DOMAIN_ID"])
    ns = f"/h{uuid.uuid4().hex[:8]}"
    supervisor = Supervisor(tmp_path_factory.mktemp("frame_parser_logs"), domain_id=domain,
                            handle_signals=False)
    supervisor.start(NodeSpec("frame_parser", "frame_parser", ns, ready_topic="speech/frame",
                              ready_timeout=90.0))
    client = FrameClient(domain, ns)
    client.wait_reader()
    yield supervisor, client
    client.close()
    codes = {name: supervisor.stop(name) for name in list(supervisor.processes)}
    supervisor.shutdown()
    assert all(code == 0 for code in codes.values()), codes
