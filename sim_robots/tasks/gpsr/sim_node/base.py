"""The robot's kinematic base: it drives by ``cmd_vel``, stops at walls and when the commands
stop, keeps the trail it drove, and reports itself on ``odom``.

Kinematic, as the robot's profile says it moves: each tick the base integrates its twist (no
wheel contacts: nothing of the task needs them, and they would cost physics steps every tick);
a holonomic base takes ``linear.y`` too, a differential one drops it
(:meth:`sim_robots.world.world.SimRobot.set_twist`), so the robot side drives both alike
with ``linear.x`` and ``angular.z``. It never comes closer
than :data:`BASE_RADIUS` to a wall it drives toward, nor leaves the house.
"""
from __future__ import annotations

import math
from typing import Any

import pybullet as p

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.house import wall_segments
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.wiring import publisher, stamp, subscription
from sim_robots.world.world import WorldError

CMD_VEL_TIMEOUT_S = 0.5
"""A base whose last cmd_vel is older than this (sim seconds) stops."""
BASE_RADIUS = 0.22
"""The base's footprint radius, m: it does not drive closer than this to a wall (a base put
closer may still drive away)."""
TRAIL_STEP = 0.05
"""Metres the base moves before its trail gets another point."""


def point_distance(x: float, y: float, a: tuple[float, float], b: tuple[float, float]) -> float:
    """Distance (m) from (x, y) to the segment from ``a`` to ``b``."""
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy or 1.0)))
    return math.hypot(x - (ax + t * dx), y - (ay + t * dy))


class Base:
    """The base of ``state.robot`` in ``state.house`` (module doc)."""

    def __init__(self, state: HouseState) -> None:
        self.state = state
        self.trail: list[tuple[float, float]] = [tuple(state.config.base_pose[:2])]
        """Where the base has been (a point every :data:`TRAIL_STEP` m), for the snapshot."""
        self._walls = wall_segments(state.house.map)
        self._last_cmd_vel = -math.inf
        self._bumped = False
        self._node: Any = None
        self._rejections: Any = None

    def setup(self, node: Any, rejections: Any) -> None:
        """Create the ``odom`` publisher and the ``cmd_vel`` subscription (refusals counted in
        ``rejections``)."""
        from geometry_msgs.msg import Twist  # deferred: see wiring
        from nav_msgs.msg import Odometry

        self._node, self._rejections, self._odometry = node, rejections, Odometry
        names = self.state.topics
        self.odom_pub = publisher(node, names.odom, Odometry)
        subscription(node, names.cmd_vel, self.on_cmd_vel, Twist)

    def on_cmd_vel(self, msg: Any) -> None:
        """A ``cmd_vel`` arrived: drive at it (a twist the robot cannot take is refused)."""
        state = self.state
        try:
            with state.lock:
                state.robot.set_twist(msg.linear.x, msg.linear.y, msg.angular.z)
                self._last_cmd_vel = state.sim_time
        except WorldError as exc:
            from taig_ros.transport.endpoints import reject  # deferred: see wiring

            reject(self._node, self._rejections, state.topics.cmd_vel.name, str(exc), msg)

    def on_tick(self) -> None:
        """Move the base one tick (lock held, before the clock advances): stop it when its
        cmd_vel is stale, or when the step would take it into a wall or out of the house."""
        state, robot = self.state, self.state.robot
        if robot.twist == (0.0, 0.0, 0.0):
            return
        if state.sim_time - self._last_cmd_vel > CMD_VEL_TIMEOUT_S:
            robot.set_twist(0.0, 0.0, 0.0)
            return
        before = list(robot.pose)
        robot.integrate(state.dt)
        x, y, _ = robot.pose
        clearance = self.clearance(x, y)
        if (clearance < BASE_RADIUS and clearance < self.clearance(*before[:2])) \
                or state.house.map.room_at(x, y) is None:  # into a wall, or out of the house
            robot.pose = before
            robot.integrate(0.0)  # puts the body back at the pose before the step
            robot.set_twist(0.0, 0.0, 0.0)
            if not self._bumped:
                state.logger.warning(
                    f"the base stopped at ({before[0]:.2f}, {before[1]:.2f}): a wall is in "
                    "the way")
            self._bumped = True
            return
        self._bumped = False
        if math.dist(self.trail[-1], (x, y)) >= TRAIL_STEP:
            self.trail.append((x, y))

    def clearance(self, x: float, y: float) -> float:
        """Distance (m) from (x, y) to the nearest wall."""
        return min(point_distance(x, y, a, b) for a, b in self._walls)

    def place(self, x: float, y: float, yaw: float) -> None:
        """Put the base at (x, y) facing ``yaw``, at rest; ValueError outside the house."""
        state = self.state
        if state.house.map.room_at(x, y) is None:
            raise ValueError(f"({x}, {y}) is in no room of the house")
        with state.lock:
            state.robot.set_twist(0.0, 0.0, 0.0)
            state.robot.pose = [float(x), float(y), float(yaw)]
            p.resetBasePositionAndOrientation(state.robot.body, [x, y, 0],
                                              p.getQuaternionFromEuler([0, 0, yaw]),
                                              physicsClientId=state.house.client)
            self.trail.append((float(x), float(y)))

    def odometry(self) -> Any:
        """The nav_msgs/Odometry of the base now (lock held): the pose in ``map``, the twist in
        ``base_link``, stamped in sim time."""
        state = self.state
        (x, y, yaw), (vx, vy, wz) = state.robot.pose, state.robot.twist
        msg = self._odometry()
        msg.header.stamp = stamp(state.sim_time)
        msg.header.frame_id = topics.MAP_FRAME
        msg.child_frame_id = topics.BASE_FRAME
        msg.pose.pose.position.x, msg.pose.pose.position.y = float(x), float(y)
        msg.pose.pose.orientation.z = math.sin(yaw / 2.0)
        msg.pose.pose.orientation.w = math.cos(yaw / 2.0)
        msg.twist.twist.linear.x, msg.twist.twist.linear.y = vx, vy
        msg.twist.twist.angular.z = wz
        return msg
