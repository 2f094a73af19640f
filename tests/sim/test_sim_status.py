"""The simulator node's status: its own clock beside the simulated one, and no camera work for
nobody (it renders only while someone subscribes, and re-sends a still scene's image)."""
from __future__ import annotations

import json
import threading

import pytest

from sim_robots.game_runner import game_node_specs
from taig_ros.supervisor import Supervisor

pytestmark = pytest.mark.ros


def test_the_status_tells_simulated_from_wall_time_and_renders_only_for_a_subscriber(out_dir):
    import rclpy
    from rclpy.context import Context
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    from taig_ros.runtime import SpinThread

    sim = game_node_specs("pepper", seed=3, out_dir=str(out_dir))[0]
    with Supervisor(out_dir / "logs", handle_signals=False) as supervisor:
        supervisor.start(sim)
        context = Context()
        rclpy.init(context=context)
        node = rclpy.create_node("status_probe", context=context)
        statuses: list[dict] = []
        images: list[float] = []
        changed = threading.Condition()

        def keep(into, value):
            with changed:
                into.append(value)
                changed.notify_all()

        def wait(predicate, timeout=30.0):
            with changed:
                assert changed.wait_for(predicate, timeout), (statuses[-1:], len(images))

        node.create_subscription(String, "/pepper/sim/status",
                                 lambda m: keep(statuses, json.loads(m.data)),
                                 QoSProfile(depth=5, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL))
        spin = SpinThread([node], context=context)
        try:
            wait(lambda: len(statuses) >= 3)
            first, last = statuses[0], statuses[-1]
            assert last["time"] > first["time"] and last["sim_time"] > first["sim_time"]
            assert last["sim_steps"] > first["sim_steps"] and last["real_time_factor"] > 0
            assert last["lag_max_s"] >= 0
            assert last["images"] == last["renders"] == 0  # nobody subscribed: nothing drawn
            node.create_subscription(Image, "/pepper/camera/image_raw",
                                     lambda m: keep(images, m.header.stamp.sec), 2)
            wait(lambda: len(images) >= 5)
            seen = len(statuses)
            wait(lambda: len(statuses) > seen + 1)
            streaming = statuses[-1]
            # a still table: the first image is drawn, the ones after it are re-sent
            assert streaming["images"] >= 5 and 1 <= streaming["renders"] < streaming["images"]
        finally:
            spin.stop()
            node.destroy_node()
            context.try_shutdown()
