"""The inspector's ROS side feeds the live view what it needs (issue 20, "Live view"): the
robot's speech and whether a dialogue manager answers. An InspectorNode in this process, on a
domain of its own, beside publishers that stand in for the robot and the manager."""
from __future__ import annotations

import time
import uuid

import pytest

pytestmark = pytest.mark.ros


def _wait_for(node, kind, want, timeout=20.0):
    """The payload of the first item of ``kind`` that ``want`` accepts (items are consumed)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        while node.items:
            item = node.items.popleft()
            if item.kind == kind and want(item.payload):
                return item.payload
        time.sleep(0.05)
    raise AssertionError(f"no {kind} item as wanted within {timeout} s")


def test_the_robots_speech_and_the_managers_presence_reach_the_view(ros_context):
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from std_msgs.msg import String

    from taig_ros.runtime import SpinThread  # deferred: rclpy only when the test runs
    from taig_ros.tools.inspector.ros_side import InspectorNode  # deferred: as above

    ns = f"/lv{uuid.uuid4().hex[:8]}"
    context = ros_context
    inspector = stand_in = spin = None
    try:
        inspector = InspectorNode(context=context, parameter_overrides=[
            Parameter("executor_ns", value=ns), Parameter("robot_ns", value=f"{ns}/pepper"),
            Parameter("camera_rate", value=0.0)])
        stand_in = Node("stand_in", context=context)
        spin = SpinThread([inspector, stand_in], context=context)
        assert _wait_for(inspector, "dialogue_presence", lambda n: True) == 0
        speaker = stand_in.create_publisher(String, f"{ns}/pepper/speech", 10)
        tts = stand_in.create_publisher(String, f"{ns}/pepper/tts", 10)
        stand_in.create_publisher(String, f"{ns}/dialogue/reply", 10)
        assert _wait_for(inspector, "dialogue_presence", lambda n: n == 1) == 1
        deadline = time.monotonic() + 20
        heard = set()
        while heard != {"Your turn!", "Hello"} and time.monotonic() < deadline:
            if speaker.get_subscription_count() and tts.get_subscription_count():
                speaker.publish(String(data="Your turn!"))
                tts.publish(String(data="Hello"))
            time.sleep(0.1)
            heard |= {item.payload for item in list(inspector.items) if item.kind == "speech"}
        assert heard == {"Your turn!", "Hello"}
    finally:
        if spin is not None:
            spin.stop()
        for node in (inspector, stand_in):
            if node is not None:
                node.destroy_node()
