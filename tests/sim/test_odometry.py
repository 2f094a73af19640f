"""A moving base's odometry: the simulator says how its base really moves (and when it stopped).

The simulated Pepper under the supervisor; a probe drives it on ``cmd_vel`` and reads ``odom``
(nav_msgs/Odometry). Event waits with timeouts; nothing is timed.
"""
from __future__ import annotations

import math
import time

import pytest

pytestmark = pytest.mark.ros


def test_odometry_reports_the_twist_the_base_moves_with_and_its_stop(pepper_sim):
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry

    from taig_ros.transport.endpoints import wait_for_reader

    sim, node = pepper_sim, pepper_sim.node
    odoms: list = []

    def first(predicate):
        """The first odometry message (since the list was last cleared) that matches."""
        return sim.wait(lambda: next((m for m in odoms if predicate(m)), None),
                        what=lambda: odoms[-1:])

    def clear() -> None:
        with sim.changed:
            odoms.clear()

    node.create_subscription(Odometry, "/pepper/odom", lambda m: sim.keep(odoms, m), 10)
    cmd = node.create_publisher(Twist, "/pepper/cmd_vel", 10)
    still = first(lambda m: True)
    assert (still.header.frame_id, still.child_frame_id) == ("pepper/odom", "pepper/base_link")
    assert still.twist.twist.linear.x == 0.0
    start = still.pose.pose.position
    hostile = Twist()
    hostile.linear.x, hostile.angular.z = math.nan, math.inf
    assert wait_for_reader(cmd, time.time() + 20)
    clear()
    cmd.publish(hostile)  # refused with a log line; the physics goes on (checked below)
    sim.wait(lambda: len(odoms) >= 5, what=lambda: odoms)  # a few physics steps later
    assert all(m.twist.twist.linear.x == 0.0 and m.twist.twist.angular.z == 0.0
               for m in odoms), odoms
    twist = Twist()
    twist.linear.x, twist.linear.y, twist.angular.z = 0.2, 0.1, 0.3

    def moving(m) -> bool:
        cmd.publish(twist)  # re-sent while waiting: the base stops 0.5 s after the last one
        t = m.twist.twist
        return (t.linear.x, t.linear.y, t.angular.z) == (0.2, 0.1, 0.3)

    first(moving)
    clear()
    first(lambda m: cmd.publish(twist) or m.pose.pose.position.x > start.x + 0.02)  # it moves
    cmd.publish(Twist())
    stopped = first(lambda m: m.twist.twist.linear.x == 0.0)
    t = stopped.twist.twist
    assert (t.linear.y, t.angular.z) == (0.0, 0.0)
    q = stopped.pose.pose.orientation
    assert math.isclose(q.x, 0.0) and math.isclose(q.y, 0.0)
    assert 2 * math.atan2(q.z, q.w) > 0.0  # it turned left, as commanded
    clear()
    after = first(lambda m: True)  # and it stays where it stopped
    assert after.pose.pose.position.x == stopped.pose.pose.position.x
