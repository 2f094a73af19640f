"""Who is with the robot: the person it addresses, who follows it, where the operator is, and
whether the robot is at the designated start (where the operator answers it).

Followers are kinematic: each tick they are put :data:`FOLLOW_BEHIND` m behind the robot,
but while it turns on the spot (it looks around; they stand still). The
operator (:data:`~sim_robots.tasks.gpsr.fake_world.OPERATOR`) may follow too; they have no body.
A person the robot asked to lead (:func:`~sim_robots.tasks.gpsr.fake_world.asked_to_lead`)
walks a planned path to the place named, :data:`WALK_SPEED` m/s, the robot following them.
"""
from __future__ import annotations

import math
from collections.abc import Collection

from sim_robots.tasks.gpsr.fake_world import OPERATOR
from sim_robots.tasks.gpsr.navigation import NavigationError, Planner, addressee
from sim_robots.tasks.gpsr.sim_node.state import HouseState

FOLLOW_BEHIND = 0.7
"""How far behind the robot a follower walks, m."""
WALK_SPEED = 0.35
"""How fast (m/s, sim time) a person who leads the robot walks."""
START_REACH = 1.0
"""Within this distance (m) of the map's start pose the robot is at the designated start, where
the operator (not a person of the house) answers it."""


class Followers:
    """The people with the robot in ``state.house`` (module doc)."""

    def __init__(self, state: HouseState) -> None:
        self.state = state
        self.who: dict[str, tuple[float, float]] = {}
        """Who follows the robot (a person, or :data:`OPERATOR`), with where the robot was
        when they began to."""
        self.operator_room: str | None = None
        """Where the operator is when not at the start (they followed the robot there)."""
        self.leading: dict[str, list[tuple[float, float]]] = {}
        """Who walks ahead of the robot, with the rest of their path."""
        self._planner: Planner | None = None

    def behind(self) -> tuple[float, float]:
        """Where a follower walks: :data:`FOLLOW_BEHIND` m behind the robot."""
        x, y, yaw = self.state.robot.pose
        return (x - FOLLOW_BEHIND * math.cos(yaw), y - FOLLOW_BEHIND * math.sin(yaw))

    def lead(self, name: str, place: str) -> None:
        """``name`` walks to ``place`` from now on (a path planned on the map), the robot
        following; a place with no path is logged and they stay."""
        with self.state.lock:
            house = self.state.house
            if self._planner is None:
                self._planner = Planner(house.map)
            x, y, _ = house.position(house.body_of("person", name))
            try:
                self.leading[name] = self._planner.path_to((x, y), place)[1:]
            except NavigationError as exc:
                self.state.logger.warning(f"{name} cannot walk to {place}: {exc}")
                return
            self.state.logger.info(f"{name} walks to {place}, the robot following")

    def _walk(self) -> None:
        """Move the people who lead one tick along their paths (lock held)."""
        house, step = self.state.house, WALK_SPEED * self.state.dt
        for name, path in list(self.leading.items()):
            body = house.body_of("person", name)
            x, y, _ = house.position(body)
            while path and math.dist((x, y), path[0]) <= step:
                x, y = path.pop(0)
            if path:
                d = math.dist((x, y), path[0])
                x, y = x + (path[0][0] - x) * step / d, y + (path[0][1] - y) * step / d
            house.move_body(body, (x, y))
            if not path:
                del self.leading[name]
                self.state.logger.info(f"{name} stops walking")

    def on_tick(self) -> None:
        """Walk the people who lead; put the followers behind the robot (lock held), but while
        it turns on the spot (looking around): then they stand where they are, as people do,
        and do not circle behind its camera."""
        if self.leading:
            self._walk()
        vx, vy, wz = self.state.robot.twist
        if not self.who or ((vx, vy) == (0.0, 0.0) and wz != 0.0):
            return
        house, behind = self.state.house, self.behind()
        for name in self.who:
            if name != OPERATOR:
                house.move_body(house.body_of("person", name), behind)

    def addressed_person(self, reach: float, besides: Collection[str] = ()) -> str | None:
        """The scenario person who answers the robot: in its room, within ``reach`` m of it,
        nearest the spot it faces, but those named in ``besides`` (None: nobody) — the map's
        one rule, :func:`~sim_robots.tasks.gpsr.navigation.addressee`, as in process."""
        house = self.state.house
        with self.state.lock:
            where = {q.name: tuple(house.position(house.body_of("person", q.name))[:2])
                     for q in house.scenario.people}
            return addressee(house.map, tuple(self.state.robot.pose), where, reach, besides)

    def follow(self, name: str) -> None:
        """``name`` follows the robot from now on, until :meth:`release`."""
        with self.state.lock:
            self.who[name] = tuple(self.state.robot.pose[:2])
            self.state.logger.info(f"{name} follows the robot")

    def release(self, after: float) -> list[str]:
        """Stop the people (and the operator) who have followed the robot for at least
        ``after`` m (straight line from where they began) following it. Their names."""
        with self.state.lock:
            here = tuple(self.state.robot.pose[:2])
            done = [n for n, start in self.who.items() if math.dist(start, here) >= after]
            for name in done:
                del self.who[name]
                self.state.logger.info(f"{name} stops following the robot")
            if OPERATOR in done:
                self.operator_room = (None if self.at_start()
                                      else self.state.house.map.room_at(*here))
        return done

    def at_start(self) -> bool:
        """True when the robot is at the designated start (within :data:`START_REACH`)."""
        with self.state.lock:
            start = self.state.house.map.start_pose
            return math.dist(self.state.robot.pose[:2], start[:2]) <= START_REACH

    def operator_back(self) -> None:
        """The operator is at the start again (to give the next command)."""
        with self.state.lock:
            self.who.pop(OPERATOR, None)
            self.operator_room = None

    def operator_room_now(self) -> str | None:
        """Where the operator is: the robot's room while they follow it, else where they
        stayed (None: at the start)."""
        if OPERATOR in self.who:
            return self.state.house.map.room_at(*self.state.robot.pose[:2])
        return self.operator_room
