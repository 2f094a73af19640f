"""The GPSR world interface over the PyBullet house: the robot's body that drives along
planned paths, its head camera's detector, and the scenario's people to talk to — in process,
no ROS. The robot is any that can play GPSR (:func:`~sim_robots.tasks.gpsr.topics.gpsr_robot`):
its profile gives the body, the base kind (a differential base drives as the follower's
twists ask; a holonomic one would take a sideways speed it is never given) and the head camera
(:func:`~sim_robots.tasks.gpsr.detector.robot_detector`).

:class:`HouseRobotWorld` is a :class:`~sim_robots.tasks.gpsr.fake_world.FakeWorld` whose body
and eyes are real: ``go_to`` plans on the map (:class:`~sim_robots.tasks.gpsr.navigation.Planner`)
and drives the robot's kinematic base (:class:`sim_robots.world.world.SimRobot`, the robot's profile
and config) with the follower's twists, a step of ``dt`` simulated seconds at a time, checking
the cancel token every step; ``scan`` turns the camera detector
(:class:`~sim_robots.tasks.gpsr.detector.Detector`) around where the robot stands, once per head
pitch of :data:`~sim_robots.tasks.gpsr.detector.HEAD_PITCHES` (at one pitch the camera sees over a nightstand next to it and
under a bookcase's top); other viewpoints of a placement and the person who answers are the
map's rules (:meth:`~sim_robots.tasks.gpsr.navigation.Planner.viewpoints`,
:func:`~sim_robots.tasks.gpsr.navigation.addressee`: the person faced within
``hearing_distance``), as in the simulated house. Dialogue,
the tablet and the operator are the fake world's, its people made from the scenario's; a person
who agreed to follow is moved to the robot's destination, and what people carry for the robot
(:attr:`~sim_robots.tasks.gpsr.fake_world.FakeWorld.held`) moves with them: a held object's body
is put beside its holder (the operator's beside the robot), one put down on the placement's
top. ``pace`` wall seconds are waited
(on the token, so a stop wakes it) per step: 0 runs as fast as the machine allows.

Over ROS the robot side is :class:`~sim_robots.tasks.gpsr.ros_world.RosGpsrWorld` and the
house is the ``gpsr_sim`` node (:mod:`sim_robots.tasks.gpsr.sim_node`).
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence

import pybullet as p

from sim_robots.tasks.gpsr.detector import HEAD_PITCHES, robot_detector
from sim_robots.tasks.gpsr.fake_world import OPERATOR, FakePerson, FakeWorld
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.language.parser import FrameParser
from sim_robots.tasks.gpsr.navigation import (
    HEARING_DISTANCE,
    NavigationError,
    Planner,
    addressee,
    twist_towards,
)
from sim_robots.tasks.gpsr.primitives import union_scans
from sim_robots.tasks.gpsr.topics import gpsr_robot
from sim_robots.tasks.gpsr.world_api import Position, Scan, SeenPerson
from sim_robots.world.world import SimRobot
from taig_core import CancelToken
from taig_interfaces_py import Frame

ARRIVED = 0.1
"""Distance (m) at which a waypoint counts as reached (the last one: a quarter of it)."""
FACED = 0.05
"""Heading error (rad) within which the robot faces whom it turned to."""
MAX_STEPS = 20000
"""Most follower steps one move may take (a stuck follower ends the move as failed)."""


class HouseRobotWorld(FakeWorld):
    """The robot in the PyBullet house (see the module doc); ``robot`` names it ('' = the
    first registered robot that can play GPSR)."""

    def __init__(self, house: HouseWorld, parser: FrameParser | None = None,
                 operator: list[str | Frame] | None = None, *, robot: str = "",
                 dt: float = 0.05, pace: float = 0.0, planner: Planner | None = None,
                 hearing_distance: float = HEARING_DISTANCE) -> None:
        people = [FakePerson.of(q, house.arena) for q in house.scenario.people]
        super().__init__(house.arena, parser, people=people, operator=list(operator or []),
                         start_room=house.map.start_room)
        self.house = house
        self.planner = planner or Planner(house.map)
        config = dataclasses.replace(gpsr_robot(robot), base_pose=house.map.start_pose)
        self.profile = config.profile
        """The robot's profile (its base, head, camera, voice and buttons)."""
        self.detector = robot_detector(house, self.profile)
        self.head_detectors = [robot_detector(house, self.profile, pitch)
                               for pitch in HEAD_PITCHES[1:]]
        """The detector at the other head pitches of a scan (:data:`~sim_robots.tasks.gpsr.detector.HEAD_PITCHES`)."""
        self.robot = SimRobot(house.client, config, house.urdf_dir)
        self.dt = dt
        self.pace = pace
        self.hearing_distance = hearing_distance
        self.trace: list[tuple[float, float]] = [tuple(config.base_pose[:2])]
        self.sim_time = 0.0
        self.on_step: Callable[[], None] | None = None
        """Called after every drive step (a test's or a referee's hook)."""

    @property
    def xy(self) -> tuple[float, float]:
        """Where the robot's base is."""
        return (self.robot.pose[0], self.robot.pose[1])

    def current_room(self) -> str:
        return self.house.map.room_at(*self.xy) or super().current_room()

    def _drive(self, path: list[tuple[float, float]], token: CancelToken | None) -> bool:
        target = 1
        for _ in range(MAX_STEPS):
            if token is not None and (token.cancelled or (self.pace and token.wait(self.pace))):
                self.robot.set_twist(0.0, 0.0, 0.0)
                return False
            final = target == len(path) - 1
            if math.dist(self.xy, path[target]) < (ARRIVED / 4 if final else ARRIVED):
                if final:
                    self.robot.set_twist(0.0, 0.0, 0.0)
                    return True
                target += 1
                continue
            v, w = twist_towards(tuple(self.robot.pose), path[target], final=final)
            self.robot.set_twist(v, 0.0, w)
            self.robot.integrate(self.dt)
            self.sim_time += self.dt
            self.trace.append(self.xy)
            if self.on_step is not None:
                self.on_step()
        self.robot.set_twist(0.0, 0.0, 0.0)
        return False

    def go_to(self, place: str, *, token: CancelToken | None) -> bool:
        if (token is not None and token.cancelled) or not self.knows(place):
            return False
        try:
            path = self.planner.stand_off(self.planner.path_to(self.xy, place), place,
                                          near=ARRIVED)
        except NavigationError:
            return False
        if not self._drive(path, token):
            return False
        guided = list(self.followers)
        super().go_to(place, token=token)
        behind = (self.xy[0] - 0.6 * math.cos(self.robot.pose[2]),
                  self.xy[1] - 0.6 * math.sin(self.robot.pose[2]))
        for person in guided:
            self.house.move_body(self.house.body_of("person", person.name), behind)
        for obj, holder in self.held.items():
            if obj in self.house.scenario.object_locations:
                at = behind if holder == OPERATOR else self.house.position(
                    self.house.body_of("person", holder))[:2]
                self.house.move_body(self.house.body_of("object", obj), at)
        return True

    def _object_room(self, obj: str) -> str | None:
        if obj in self.held or obj not in self.house.scenario.object_locations:
            return None
        where = self.house.where_is(obj)
        return self.house.map.places[where].room if where is not None else None

    def _put_object(self, obj: str, placement: str) -> None:
        place, body = self.house.map.places[placement], self.house.body_of("object", obj)
        _, quat = p.getBasePositionAndOrientation(body, physicsClientId=self.house.client)
        top = place.size[2] + self.house.map.objects[obj].size[2] / 2
        p.resetBasePositionAndOrientation(body, [place.pose[0], place.pose[1], top], quat,
                                          physicsClientId=self.house.client)

    def scan(self, *, token: CancelToken | None) -> Scan:
        scan = self.detector.scan(*self.xy)
        for detector in self.head_detectors:
            scan = union_scans(scan, detector.scan(*self.xy))
        return scan

    def speaker(self) -> FakePerson | None:
        """The person the robot faces within hearing range (the map's rule), or None."""
        house = self.house
        where = {q.name: tuple(house.position(house.body_of("person", q.name))[:2])
                 for q in self.people}
        name = addressee(house.map, tuple(self.robot.pose), where, self.hearing_distance)
        return next((q for q in self.people if q.name == name), None)

    def approach_person(self, person: SeenPerson, *, token: CancelToken | None) -> bool:
        target = tuple(person.position[:2])
        try:
            path = self.planner.stand_before(self.xy, target)
        except NavigationError:
            return False
        if len(path) > 1 and not self._drive(path, token):
            return False
        return self._face(target, token)

    def _face(self, target: tuple[float, float], token: CancelToken | None) -> bool:
        """Turn on the spot until facing ``target``."""
        for _ in range(MAX_STEPS):
            if token is not None and token.cancelled:
                self.robot.set_twist(0.0, 0.0, 0.0)
                return False
            x, y, yaw = self.robot.pose
            error = math.atan2(target[1] - y, target[0] - x) - yaw
            if abs(math.atan2(math.sin(error), math.cos(error))) < FACED:
                break
            self.robot.set_twist(0.0, 0.0, twist_towards(tuple(self.robot.pose), target)[1])
            self.robot.integrate(self.dt)
            self.sim_time += self.dt
            if self.on_step is not None:
                self.on_step()
        self.robot.set_twist(0.0, 0.0, 0.0)
        return True

    def viewpoints(self, place: str, occluders: Sequence[Position]) -> list[Position]:
        return [(x, y, 0.0) for x, y in self.planner.viewpoints(
            place, self.xy, [o[:2] for o in occluders])]

    def approach(self, position: Position, *, token: CancelToken | None) -> bool:
        try:
            goal = self.planner.centre(self.planner._nearest_free(position[0], position[1]))
            return self._drive(self.planner.plan(self.xy, goal), token)
        except NavigationError:
            return False
