"""The Pepper-like robot's base behind the key-door primitives, over ROS.

:class:`PepperKeyDoorMemory` is :class:`~sim_robots.tasks.key_door.library.KeyDoorMemory` with
the simulated robot's holonomic base: it follows ``odom`` (the base's pose on the floor) and
drives with ``cmd_vel``, the topics of the robot's profile. A move is closed-loop: the twist
points at the move's end point in the robot's frame, at most ``room.speed`` and slowing within
a fifth of a second of it, re-sent at 50 Hz until the base is within ``room.tolerance`` of it;
then the base is stopped and the pose read from an ``odom`` message that came after the stop.
So a learned policy's one-unit moves land where the field says, whatever the ROS latencies.
After every move the episode's summary (goal reached, collision, steps, the key, the door, the
base's path) is published on ``key_door/episode`` (std_msgs/String JSON, latched). The camera is
not used (the simulator renders it only for subscribers).

    primitive_server --ros-args -r __ns:=/pepper \\
        -p library:=sim_robots.tasks.key_door.library:KeyDoorLibrary \\
        -p memory:=sim_robots.tasks.key_door.pepper:PepperKeyDoorMemory
"""
from __future__ import annotations

import json
import math
import threading
import time
from typing import Any

from sim_robots.robots.profiles import profile
from sim_robots.tasks.key_door.field import KeyDoorLayout, KeyDoorTask
from sim_robots.tasks.key_door.library import KeyDoorMemory
from taig_core import SetupContext, TaigError, current_token

CONTROL_PERIOD = 0.02
"""s between twists while moving."""
SLOW_DOWN_S = 0.15
"""The speed falls below its top this many seconds' travel from the end point."""
ODOM_TIMEOUT = 20.0
"""s to wait for the first odometry message."""
REPORT_TOPIC = "key_door/episode"
"""Where the memory publishes the episode's summary after each move (JSON, latched)."""


class RosBase:
    """The base of a robot (by profile name) on the host node's ``odom`` and ``cmd_vel``."""

    def __init__(self, node: Any, robot: str, speed: float, tolerance: float,
                 move_timeout: float) -> None:
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from rclpy.callback_groups import MutuallyExclusiveCallbackGroup

        base = profile(robot).base
        if not base.moves:
            raise TaigError(f"the {robot} robot's base is fixed: it cannot play the key-door task")
        self.holonomic = base.kind == "holonomic"
        self.speed, self.tolerance, self.move_timeout = speed, tolerance, move_timeout
        self._twist = Twist
        self._changed = threading.Condition()
        self._pose: tuple[float, float, float] | None = None
        self._seq = 0
        self.node = node
        self.publisher = node.create_publisher(Twist, base.cmd_vel_topic, 10)
        self.subscription = node.create_subscription(
            Odometry, base.odom_topic, self._on_odom, 10,
            callback_group=MutuallyExclusiveCallbackGroup())

    def _on_odom(self, msg: Any) -> None:
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        yaw = 2.0 * math.atan2(q.z, q.w)
        with self._changed:
            self._pose = (float(p.x), float(p.y), yaw)
            self._seq += 1
            self._changed.notify_all()

    def _wait_pose(self, after: int = -1, timeout: float = ODOM_TIMEOUT):
        with self._changed:
            if not self._changed.wait_for(lambda: self._pose is not None and self._seq > after,
                                          timeout):
                raise TaigError(f"no odometry from the robot within {timeout:g} s")
            return self._pose, self._seq

    def pose(self) -> tuple[float, float]:
        (x, y, _), _ = self._wait_pose()
        return (x, y)

    def _send(self, vx: float = 0.0, vy: float = 0.0, wz: float = 0.0) -> None:
        msg = self._twist()
        msg.linear.x, msg.linear.y, msg.angular.z = float(vx), float(vy), float(wz)
        self.publisher.publish(msg)

    def stop(self) -> None:
        for _ in range(3):
            self._send()

    def drive_to(self, x: float, y: float) -> None:
        """Drive until the base is within the tolerance of ``(x, y)``; stop; wait for a pose
        taken after the stop. A halt (the running call's cancel token) stops the base at once."""
        token = current_token()
        deadline = time.monotonic() + self.move_timeout
        try:
            while True:
                (px, py, yaw), _ = self._wait_pose()
                ex, ey = x - px, y - py
                dist = math.hypot(ex, ey)
                if dist <= self.tolerance:
                    break
                if time.monotonic() > deadline:
                    raise TaigError(f"the base did not reach ({x:.3f}, {y:.3f}) within "
                                    f"{self.move_timeout:g} s (at {dist:.3f} m)")
                v = min(self.speed, dist / SLOW_DOWN_S)
                c, s = math.cos(yaw), math.sin(yaw)
                fx, fy = (c * ex + s * ey) / dist * v, (-s * ex + c * ey) / dist * v
                if self.holonomic:
                    self._send(fx, fy)
                else:  # turn toward the point, then drive
                    heading = math.atan2(fy, fx)
                    self._send(v if abs(heading) < 0.2 else 0.0, 0.0, 2.0 * heading)
                if token is not None and token.wait(CONTROL_PERIOD):
                    break
                if token is None:
                    time.sleep(CONTROL_PERIOD)
        finally:
            self.stop()
        _, seq = self._wait_pose()
        self._wait_pose(after=seq + 1)  # a pose from after the stop

    def close(self) -> None:
        self.node.destroy_subscription(self.subscription)
        self.node.destroy_publisher(self.publisher)


class PepperKeyDoorMemory(KeyDoorMemory):
    """The key-door memory on the Pepper-like robot's base (host parameter ``key_door_layout``
    picks another layout file)."""

    ROBOT = "pepper"

    def __init__(self, layout: str = "key_door_room") -> None:
        super().__init__(None, layout)
        self._layout_name = layout

    def memory_name(self) -> str:
        return "pepper_key_door_memory"

    def setup(self, context: SetupContext) -> None:
        node = context.node
        if node is None:
            raise TaigError(f"{type(self).__name__} needs a ROS node: host it in a primitive "
                            "server (-p memory:=module:Class)")
        name = node.declare_parameter("key_door_layout", self._layout_name).value \
            if not node.has_parameter("key_door_layout") \
            else node.get_parameter("key_door_layout").value
        if name != self._layout_name:
            self.layout = KeyDoorLayout.load(name)
            self.task = KeyDoorTask(self.layout)
        lay = self.layout
        from rclpy.qos import QoSDurabilityPolicy, QoSProfile
        from std_msgs.msg import String

        self._string = String
        self._node = node
        self._report_pub = node.create_publisher(
            String, REPORT_TOPIC,
            QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL))
        self.base = RosBase(node, self.ROBOT, lay.speed, lay.tolerance, lay.move_timeout)

    def report(self) -> None:
        """Publish the episode's :meth:`summary` on ``key_door/episode`` (latched JSON)."""
        publisher = getattr(self, "_report_pub", None)
        if publisher is not None:
            publisher.publish(self._string(data=json.dumps(self.summary())))

    def shutdown(self) -> None:
        base, self.base = self.base, None
        publisher, self._report_pub = getattr(self, "_report_pub", None), None
        if isinstance(base, RosBase):
            try:
                base.stop()
            except Exception:  # noqa: BLE001 - the host's context may already be shut down
                pass
            base.close()
        if publisher is not None:
            self._node.destroy_publisher(publisher)
