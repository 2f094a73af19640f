"""The spin thread keeps spinning while other threads create and destroy entities."""
from __future__ import annotations

import threading
import time

import pytest
from ros_fleet import next_domain_id

from taig_ros.runtime import SpinThread

pytestmark = pytest.mark.ros


def test_spinning_survives_subscriptions_destroyed_from_another_thread():
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    context = Context()
    rclpy.init(context=context, domain_id=next_domain_id())
    node = Node("spin_churn", context=context)
    latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
    pub = node.create_publisher(String, "churn", latched)
    pub.publish(String(data="x"))
    spin = SpinThread([node], num_threads=2, context=context)
    try:
        # Churn hard enough that a destruction lands inside a wait-set build (it did within a
        # hundred rounds before the spin loop tolerated it).
        for _ in range(120):
            sub = node.create_subscription(String, "churn", lambda _m: None, latched)
            time.sleep(0.001)
            node.destroy_subscription(sub)
        assert spin._thread.is_alive(), "the spin thread died"
        got = threading.Event()
        node.create_subscription(String, "churn", lambda _m: got.set(), latched)
        assert got.wait(10), "callbacks stopped being served after the churn"
    finally:
        spin.stop()
        node.destroy_node()
        context.try_shutdown()
