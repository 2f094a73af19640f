"""A test-side client of one ``frame_parser`` node: it publishes sentences and framesets on the
node's topics and collects the frames it answers with, in arrival order.

It has an rclpy context of its own in the test process's domain
(:mod:`taig_ros.testing.context`) and spins in a background thread; every wait has a timeout.
"""
from __future__ import annotations

import threading
import time
from contextlib import ExitStack
from typing import Any

from taig_interfaces_py import decode, names
from taig_ros.runtime import SpinThread
from taig_ros.testing.context import ros_context
from taig_ros.testing.waiting import poll, unchanged_for, wait_for

WAIT = 15.0
"""Seconds a question waits for its frame, unless told otherwise."""


class FrameClient:
    """Talks to the frame_parser in namespace ``ns``; ``frames`` fills as they come."""

    def __init__(self, ns: str) -> None:
        import rclpy
        from std_msgs.msg import String

        self.String = String
        self.ns = ns
        self._stack = ExitStack()
        self.context = self._stack.enter_context(ros_context())
        self.node = rclpy.create_node("frame_client", context=self.context)
        self.frames: list[Any] = []
        self.cond = threading.Condition()
        self.node.create_subscription(String, f"{ns}/{names.SPEECH_FRAME.name}", self._on_frame,
                                      names.SPEECH_FRAME.qos.to_profile())
        self.text = self.node.create_publisher(String, f"{ns}/{names.SPEECH_TEXT.name}",
                                               names.SPEECH_TEXT.qos.to_profile())
        self.frameset = self.node.create_publisher(
            String, f"{ns}/{names.SPEECH_FRAMESET.name}", names.SPEECH_FRAMESET.qos.to_profile())
        self.spin = SpinThread([self.node], context=self.context)

    def _on_frame(self, msg: Any) -> None:
        with self.cond:
            self.frames.append(decode(msg.data, names.SPEECH_FRAME.payload))
            self.cond.notify_all()

    def wait_reader(self, timeout: float = 30.0) -> None:
        """Wait until the frame parser subscribes to ``speech/text``."""
        wait_for(lambda: self.text.get_subscription_count() > 0, timeout,
                 "the frame parser to subscribe to speech/text")

    def ask(self, text: str, timeout: float = WAIT) -> Any:
        """Publish ``text`` once the parser listens; the frame that answers it (None on
        timeout)."""
        deadline = time.monotonic() + timeout  # one budget for both waits
        poll(lambda: self.text.get_subscription_count() > 0, timeout)
        with self.cond:
            start = len(self.frames)
        self.text.publish(self.String(data=text))
        return poll(lambda: next((f for f in self.frames[start:] if f.raw == text), None),
                    max(0.0, deadline - time.monotonic()), changed=self.cond)

    def ask_until(self, text: str, frame: str | None, timeout: float = WAIT) -> Any:
        """Ask ``text`` until it is answered with ``frame`` (a switch takes effect); the last
        answer."""
        deadline = time.monotonic() + timeout
        answer = None

        def answered() -> bool:
            nonlocal answer
            answer = self.ask(text, max(0.5, deadline - time.monotonic()))
            return answer is not None and answer.frame == frame

        poll(answered, timeout, interval=0.1)
        return answer

    def wait_frames(self, count: int, timeout: float, stall: float = 30.0) -> list[Any]:
        """The frames received so far once there are ``count``, or once ``timeout`` passed or
        no frame came for ``stall`` seconds."""
        quiet = unchanged_for(lambda: len(self.frames), stall)
        poll(lambda: len(self.frames) >= count or quiet(), timeout, changed=self.cond)
        with self.cond:
            return list(self.frames)

    def set_parameter(self, name: str, value: str) -> Any:
        """Set one parameter of the node (as ``ros2 param set``); the SetParametersResult."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter

        client = self.node.create_client(SetParameters, f"{self.ns}/frame_parser/set_parameters")
        assert client.wait_for_service(timeout_sec=WAIT), "no frame_parser/set_parameters"
        request = SetParameters.Request(
            parameters=[Parameter(name, value=value).to_parameter_msg()])
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _f: done.set())
        assert done.wait(WAIT), f"no answer to setting {name}"
        return future.result().results[0]

    def close(self) -> None:
        self.spin.stop()
        self.node.destroy_node()
        self._stack.close()
