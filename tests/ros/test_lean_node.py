"""LeanNode: the project's nodes make endpoints without rclpy's default QoS event handlers."""
from __future__ import annotations

from taig_ros.transport.endpoints import LeanNode, subscription_events


def _endpoints(node):
    from std_msgs.msg import String

    pub = node.create_publisher(String, "lean_out", 10)
    sub = node.create_subscription(String, "lean_in", lambda _msg: None, 10)
    return pub, sub


def test_a_lean_node_adds_no_event_handlers_where_a_plain_node_adds_them(ros_context):
    from rclpy.node import Node

    plain = Node("plain", context=ros_context)
    lean = LeanNode("lean", context=ros_context)
    try:
        plain_pub, plain_sub = _endpoints(plain)
        assert plain_pub.event_handlers and plain_sub.event_handlers  # rclpy's defaults
        pub, sub = _endpoints(lean)
        assert pub.event_handlers == [] and sub.event_handlers == []
        assert list(lean.waitables) == []
    finally:
        plain.destroy_node()
        lean.destroy_node()


def test_event_callbacks_given_by_the_caller_are_kept(ros_context):
    from std_msgs.msg import String

    lean = LeanNode("lean_liveliness", context=ros_context)
    try:
        sub = lean.create_subscription(String, "lean_live", lambda _msg: None, 10,
                                       event_callbacks=subscription_events(
                                           liveliness=lambda _event: None))
        assert len(sub.event_handlers) == 1
    finally:
        lean.destroy_node()
