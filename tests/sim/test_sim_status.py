"""The simulator node's status: its own clock beside the simulated one, and no camera work for
nobody (it renders only while someone subscribes, and re-sends a still scene's image)."""
from __future__ import annotations

import json

import pytest

pytestmark = pytest.mark.ros


def test_the_status_tells_simulated_from_wall_time_and_renders_only_for_a_subscriber(pepper_sim):
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    sim, node = pepper_sim, pepper_sim.node
    statuses: list[dict] = []
    images: list[float] = []

    def wait(predicate):
        sim.wait(predicate, what=lambda: (statuses[-1:], len(images)))

    node.create_subscription(String, "/pepper/sim/status",
                             lambda m: sim.keep(statuses, json.loads(m.data)),
                             QoSProfile(depth=5, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL))
    wait(lambda: len(statuses) >= 3)
    first, last = statuses[0], statuses[-1]
    assert last["time"] > first["time"] and last["sim_time"] > first["sim_time"]
    assert last["sim_steps"] > first["sim_steps"] and last["real_time_factor"] > 0
    assert last["lag_max_s"] >= 0
    assert last["images"] == last["renders"] == 0  # nobody subscribed: nothing drawn
    assert last["camera_busy_s"] == 0.0
    node.create_subscription(Image, "/pepper/camera/image_raw",
                             lambda m: sim.keep(images, m.header.stamp.sec), 2)
    wait(lambda: len(images) >= 5)
    seen = len(statuses)
    wait(lambda: len(statuses) > seen + 1)
    streaming = statuses[-1]
    # a still table: the first image is drawn, the ones after it are re-sent
    assert streaming["images"] >= 5 and 1 <= streaming["renders"] < streaming["images"]
    assert 0.0 < streaming["camera_busy_s"] < streaming["time"]


def test_the_camera_stops_when_its_last_subscriber_leaves_and_starts_for_the_next(pepper_sim):
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    sim, node = pepper_sim, pepper_sim.node
    statuses: list[dict] = []
    images: list[int] = []

    def wait(predicate):
        sim.wait(predicate, what=lambda: (statuses[-2:], len(images)))

    node.create_subscription(String, "/pepper/sim/status",
                             lambda m: sim.keep(statuses, json.loads(m.data)),
                             QoSProfile(depth=5, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL))
    subscription = node.create_subscription(Image, "/pepper/camera/image_raw",
                                            lambda m: sim.keep(images, 1), 2)
    wait(lambda: len(images) >= 3)
    node.destroy_subscription(subscription)
    # the camera's timer is stopped: two statuses in a row count the same images
    wait(lambda: len(statuses) >= 2 and statuses[-1]["images"] == statuses[-2]["images"]
         and statuses[-1]["images"] > 0)
    stopped, seen = statuses[-1]["images"], len(statuses)
    wait(lambda: len(statuses) >= seen + 2)
    assert statuses[-1]["images"] == stopped
    node.create_subscription(Image, "/pepper/camera/image_raw", lambda m: sim.keep(images, 2), 2)
    wait(lambda: 2 in images and statuses[-1]["images"] > stopped)
