"""A moving base's odometry: the simulator says how its base really moves (and when it stopped).

The simulated Pepper under the supervisor; a probe drives it on ``cmd_vel`` and reads ``odom``
(nav_msgs/Odometry). Event waits with timeouts; nothing is timed.
"""
from __future__ import annotations

import math
import threading

import pytest

from sim_robots.game_runner import game_node_specs
from taig_ros.supervisor import Supervisor

pytestmark = pytest.mark.ros


def test_odometry_reports_the_twist_the_base_moves_with_and_its_stop(out_dir):
    import rclpy
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from rclpy.context import Context

    from taig_ros.runtime import SpinThread

    sim = game_node_specs("pepper", seed=3, out_dir=str(out_dir))[0]
    with Supervisor(out_dir / "logs", handle_signals=False) as supervisor:
        supervisor.start(sim)
        context = Context()
        rclpy.init(context=context)
        node = rclpy.create_node("odom_probe", context=context)
        odoms: list = []
        changed = threading.Condition()

        def keep(msg) -> None:
            with changed:
                odoms.append(msg)
                changed.notify_all()

        def wait_for(predicate, timeout: float = 20.0):
            with changed:
                assert changed.wait_for(lambda: any(predicate(m) for m in odoms), timeout), \
                    odoms[-1:]
                return next(m for m in odoms if predicate(m))

        node.create_subscription(Odometry, "/pepper/odom", keep, 10)
        cmd = node.create_publisher(Twist, "/pepper/cmd_vel", 10)
        spin = SpinThread([node], context=context)
        try:
            still = wait_for(lambda m: True)
            assert (still.header.frame_id, still.child_frame_id) == ("pepper/odom",
                                                                      "pepper/base_link")
            assert still.twist.twist.linear.x == 0.0
            start = still.pose.pose.position
            twist = Twist()
            twist.linear.x, twist.linear.y, twist.angular.z = 0.2, 0.1, 0.3

            def moving(m) -> bool:
                cmd.publish(twist)  # re-sent while waiting: the base stops 0.5 s after the last
                t = m.twist.twist
                return (t.linear.x, t.linear.y, t.angular.z) == (0.2, 0.1, 0.3)

            wait_for(moving)
            with changed:
                odoms.clear()
            wait_for(lambda m: cmd.publish(twist) or m.pose.pose.position.x > start.x + 0.02)
            cmd.publish(Twist())
            stopped = wait_for(lambda m: m.twist.twist.linear.x == 0.0)
            t = stopped.twist.twist
            assert (t.linear.y, t.angular.z) == (0.0, 0.0)
            q = stopped.pose.pose.orientation
            assert math.isclose(q.x, 0.0) and math.isclose(q.y, 0.0)
            assert 2 * math.atan2(q.z, q.w) > 0.0  # it turned left, as commanded
            with changed:
                odoms.clear()
            after = wait_for(lambda m: True)  # and stays where it stopped
            assert after.pose.pose.position.x == stopped.pose.pose.position.x
        finally:
            spin.stop()
            node.destroy_node()
            context.try_shutdown()
