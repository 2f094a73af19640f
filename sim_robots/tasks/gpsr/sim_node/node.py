"""``gpsr_sim``: the GPSR house simulator on ROS topics — the sim side of issue 12.

One process hosts the PyBullet house (:class:`~sim_robots.tasks.gpsr.house.HouseWorld`, built
from the ``arena``, ``map`` and ``scenario`` parameters), the Pepper-like robot's kinematic
base and arms in it (:class:`sim_robots.world.world.SimRobot`), the camera detector
(:class:`~sim_robots.tasks.gpsr.detector.Detector`, the stand-in for the thesis's YOLO) and the
scenario's people (:mod:`sim_robots.tasks.gpsr.sim_node.people`, a node of its own in this
process). The endpoints are those of :mod:`sim_robots.tasks.gpsr.topics`, all relative to the
node's namespace (``-r __ns:=/pepper``):

``cmd_vel`` (geometry_msgs/Twist, in)
  base velocity in the base frame (holonomic); the base stops 0.5 s (sim time) after the last
  one, and at a wall it would drive into (a warning is logged).
``odom`` (nav_msgs/Odometry, out)
  once per physics tick (``odom_rate`` Hz of sim time): the base pose in ``map``, the twist in
  ``base_link``, stamped in sim time.
``/clock`` (rosgraph_msgs/Clock, out)
  the sim time at every physics tick, for nodes run with ``use_sim_time:=true`` (parameter
  ``publish_clock``).
``camera/image_raw``, ``camera/camera_info`` (sensor_msgs, out)
  the head camera (the detector's view, rgb8), at ``camera_rate`` Hz of sim time, rendered only
  while someone subscribes.
``camera/detections`` (:class:`~taig_interfaces_py.Detections`, out)
  what the detector finds in the same view, at ``camera_rate``, while someone subscribes.
``speech`` (in), ``speech/text`` (out)
  the robot's words; the people's answers (:mod:`~sim_robots.tasks.gpsr.sim_node.people`: who
  follows the robot, and who carries what for it).
``tablet/show`` (JSON list of labels, in), ``tablet/touch`` (a label, in), ``tablet/buttons``
  (a label, out): a touch of a shown button is published; any other is refused with a warning.
``gesture`` (JSON, in)
  ``{"gesture": "point", "target": [x, y, z]}`` raises the pointing arm at a house-frame point
  and holds it; ``{"gesture": "rest"}`` lowers the arms; ``{"gesture": "head", "pitch": rad}``
  pitches the head camera to ``pitch`` (up positive, within
  :data:`~sim_robots.tasks.gpsr.detector.HEAD_PITCH_RANGE`; the camera's default is
  :data:`~sim_robots.tasks.gpsr.detector.DEFAULT_CAMERA`'s): camera frames and detections from
  the next frame on are taken at it, while the ``HeadPitch`` joint moves there;
  ``{"gesture": "head_init"}`` faces the head forward (the default pitch).
``sim/house_truth`` (:class:`~taig_interfaces_py.HouseTruth`, out, latched)
  the ground truth for scoring, republished on every change: a person's location, room or
  following changes, the robot enters another room, or comes to rest somewhere new (not while
  it drives: its pose then changes every tick), or what people hold changes. An object moves
  only in a carrier's hands (it is then not detected: the detector reports what lies about).
``sim/snapshot`` (std_srvs/Trigger)
  writes ``gpsr_map.png`` (top-down, the robot's trail) and ``gpsr_camera.png`` (four
  headings) to ``snapshot_dir`` (:mod:`sim_robots.tasks.gpsr.pictures`).

Malformed input on a JSON or text topic is refused with a log line naming the topic and the
reason, and counted in :attr:`HouseSimNode.rejections`; the node carries on.

Parameters: ``arena`` (directory; '' = ``config/gpsr/arena``), ``map`` (file; '' =
``config/gpsr/map.yaml``), ``scenario`` (required: a file, or a name in
``config/gpsr/scenarios``), ``robot`` (pepper), ``time_scale`` (sim seconds per wall second,
default 1.0), ``odom_rate`` (physics ticks and odometry per sim second, 20), ``camera_rate``
(camera and detector frames per sim second, 5), ``snapshot_dir`` (out), ``renderer``
(tiny|egl|auto; default tiny: for the detector's 160x120 frames PyBullet's TinyRenderer took
about 7 ms a frame where EGL on a software GL took 34), ``hearing_distance`` (m, 3.0) and
``answer_delay`` (sim s, 0.3) of the people, and ``publish_clock`` (true: the sim time on
``/clock``, for nodes run with ``use_sim_time:=true``).
A parameter or file that does not fit ends start-up with a clear error (exit status 2).

Time: the physics thread advances the sim clock one tick of ``1/odom_rate`` s at a time and
paces the ticks to ``time_scale``; camera and detector frames are taken on the same thread
when their sim time is due, so a busy machine slows the simulation down (it falls behind the
wall clock) instead of dropping frames a scan needs. Every stamp is sim time.

Design: everything that moves is kinematic (the base integrates its twist; followers are put
behind the robot each tick), and physics steps only while the arms move to a gesture. Dropped:
a dynamic base with wheel contacts (nothing of the task needs it, and it would cost steps at
every tick) and a ROS timer per sensor (the executor would set the pace, not sim time).
"""
from __future__ import annotations

import json
import math
import sys
import threading
import time
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from sim_robots.robots.gestures import POINT_REACH_S, Gesture, GesturePlayer
from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.detector import DEFAULT_CAMERA, HEAD_PITCH_RANGE, Detector
from sim_robots.tasks.gpsr.fake_world import OPERATOR, OPERATOR_OBJECT
from sim_robots.tasks.gpsr.house import HouseWorld, wall_segments
from sim_robots.tasks.gpsr.house_map import load_house_map
from sim_robots.tasks.gpsr.language.arena import load_arena
from sim_robots.tasks.gpsr.navigation import STAND_OFF
from sim_robots.tasks.gpsr.pictures import save_pictures
from sim_robots.tasks.gpsr.scenario import load_scenario, scenarios_dir
from sim_robots.tasks.gpsr.truth_wire import house_truth, person_location
from sim_robots.world.bridge import answer_snapshot, camera_info
from sim_robots.world.config import RobotConfig
from sim_robots.world.world import SimRobot, WorldError
from taig_interfaces_py import DetectedObject, DetectedPerson, Detections

CMD_VEL_TIMEOUT_S = 0.5
"""A base whose last cmd_vel is older than this (sim seconds) stops."""
BASE_RADIUS = 0.22
"""The base's footprint radius, m: it does not drive closer than this to a wall (a base put
closer may still drive away)."""
FOLLOW_BEHIND = 0.7
"""How far behind the robot a follower walks, m."""
START_REACH = 1.0
"""Within this distance (m) of the map's start pose the robot is at the designated start, where
the operator (not a person of the house) answers it."""
PLACE_REACH = 1.0
"""Carriers who stopped following the robot leave what they hold on the placement whose
footprint is within this distance (m) of the robot."""
SPOT_REACH = 0.4
"""A beacon placement whose waiting spot is this close (m) to where the robot faces is the
placement at hand."""
LEAVE_AFTER = 0.5
"""Metres the robot moves on from where carriers stopped before they leave what they still
hold on the placement there."""
SETTLE_S = 1.0
"""Sim seconds physics keeps stepping after a gesture, so the arm reaches its last pose."""
MAX_LAG_S = 1.0
"""Wall seconds the physics may fall behind its pace before it stops trying to catch up."""
HEAD_FORWARD = {"HeadYaw": 0.0, "HeadPitch": 0.0}
"""The head's joints facing forward (``head_init``)."""
ARM_JOINTS = ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
              "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw")
"""The arm joints ``rest`` returns to the robot's rest pose (those the model has)."""


class ParameterError(ValueError):
    """A parameter of the house simulator that does not fit (the message names it)."""


@dataclass(frozen=True)
class HouseParameters:
    """The simulator's parameters, checked (module doc)."""

    arena: str
    map: str
    scenario: str
    robot: str
    time_scale: float
    odom_rate: float
    camera_rate: float
    snapshot_dir: str
    renderer: str
    hearing_distance: float
    answer_delay: float
    publish_clock: bool = True

    def __post_init__(self) -> None:
        if not self.scenario.strip():
            known = ", ".join(sorted(p.stem for p in scenarios_dir().glob("*.yaml")))
            raise ParameterError(f"parameter 'scenario' is required: a scenario file, or one of "
                                 f"{known} in {scenarios_dir()}")
        for name in ("time_scale", "odom_rate", "camera_rate", "hearing_distance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ParameterError(f"parameter {name!r} must be a positive number, got {value}")
        if not (math.isfinite(self.answer_delay) and self.answer_delay >= 0):
            raise ParameterError(f"parameter 'answer_delay' must be >= 0, got "
                                 f"{self.answer_delay}")
        if self.renderer not in ("auto", "egl", "tiny"):
            raise ParameterError(f"parameter 'renderer' must be auto, egl or tiny, got "
                                 f"{self.renderer!r}")

    @classmethod
    def declare(cls, node: Any) -> HouseParameters:
        """Declare the parameters on ``node`` and read them (defaults: the module doc)."""
        defaults: dict[str, Any] = {
            "arena": "", "map": "", "scenario": "", "robot": "pepper", "time_scale": 1.0,
            "odom_rate": 20.0, "camera_rate": 5.0, "snapshot_dir": "out", "renderer": "tiny",
            "hearing_distance": 3.0, "answer_delay": 0.3, "publish_clock": True}
        values: dict[str, Any] = {}
        for name, default in defaults.items():
            value = node.declare_parameter(name, default).value
            if isinstance(default, bool):
                values[name] = value  # rclpy refuses a value of another type, naming it
            else:
                values[name] = float(value) if isinstance(default, float) else str(value)
        return cls(**values)


def _stamp(sim_time: float) -> Any:
    from builtin_interfaces.msg import Time

    sec = int(sim_time)
    return Time(sec=sec, nanosec=min(999_999_999, int(round((sim_time - sec) * 1e9))))


def _point_distance(x: float, y: float, a: tuple[float, float], b: tuple[float, float]) -> float:
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy or 1.0)))
    return math.hypot(x - (ax + t * dx), y - (ay + t * dy))


class HouseSimNode:
    """The house simulator (module doc). Build it with an rclpy node; :meth:`close` it."""

    def __init__(self, node: Any, *, people: bool = True) -> None:
        self.node = node
        self.params = params = HouseParameters.declare(node)
        arena = load_arena(params.arena or None)
        house_map = load_house_map(arena, params.map or None)
        scenario = load_scenario(arena, params.scenario)
        self.config = replace(RobotConfig.load(params.robot), base_pose=house_map.start_pose)
        if self.config.profile.base.kind != "holonomic" or self.config.profile.tablet is None:
            raise ParameterError(f"parameter 'robot': the house needs a holonomic base and a "
                                 f"tablet (Pepper-like), {params.robot!r} has not")
        self.house = HouseWorld(arena, house_map, scenario, renderer=params.renderer)
        self.people: Any = None
        try:
            self._start(people)
        except Exception:
            if self.people is not None:
                self.people.close()
            self.house.close()
            raise

    def _start(self, people: bool) -> None:
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import CameraInfo, Image
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        from taig_ros.transport.endpoints import Rejections, envelope_publisher

        node, params, house_map = self.node, self.params, self.house.map
        self._msg = {"Odometry": Odometry, "Image": Image, "CameraInfo": CameraInfo,
                     "String": String, "Clock": Clock}
        self.robot = SimRobot(self.house.client, self.config, self.house.urdf_dir)
        self.detector = Detector(self.house, ahead=0.3)
        self.lock = threading.RLock()
        """Held for every read or change of the simulated state (physics, ROS, people)."""
        self.rejections = Rejections()
        self.sim_time = 0.0
        self.frames = 0
        """Camera images rendered and published."""
        self.dt = 1.0 / params.odom_rate
        self.trail: list[tuple[float, float]] = [tuple(self.config.base_pose[:2])]
        self.shown: tuple[str, ...] = ()
        self.followers: dict[str, tuple[float, float]] = {}
        """Who follows the robot (a person, or :data:`OPERATOR`), with where the robot was
        when they began to."""
        self.held: dict[str, str] = {}
        """What people carry for the robot: object (or :data:`OPERATOR_OBJECT`) -> holder."""
        self.operator_room: str | None = None
        """Where the operator is when not at the start (they followed the robot there)."""
        self.operator_object_at: str | None = None
        """The placement the operator's own object was put on."""
        self._brought: tuple[tuple[float, float], str | None, set[str]] | None = None
        """Where carriers stopped following, the placement at hand there, and who they are."""
        self.gestures = GesturePlayer()
        self._walls = wall_segments(house_map)
        self._last_cmd_vel = -math.inf
        self._settle_until = 0.0
        self._next_frame = 0.0
        self._truth_seq = 0
        self._truth_key: Any = None
        self._bumped = False
        self._stop = threading.Event()

        def sub(endpoint: topics.Endpoint, callback: Callable[[Any], None], cls: Any = String):
            return node.create_subscription(cls, endpoint.name, callback,
                                            endpoint.qos.to_profile())

        def pub(endpoint: topics.Endpoint, cls: Any = String):
            return node.create_publisher(cls, endpoint.name, endpoint.qos.to_profile())

        self.odom_pub = pub(topics.ODOM, Odometry)
        self.image_pub = pub(topics.CAMERA_IMAGE, Image)
        self.info_pub = pub(topics.CAMERA_INFO, CameraInfo)
        self.detections_pub = envelope_publisher(node, topics.DETECTIONS)
        self.truth_pub = envelope_publisher(node, topics.HOUSE_TRUTH)
        self.buttons_pub = pub(topics.TABLET_BUTTONS)
        self.clock_pub = pub(topics.CLOCK, Clock) if params.publish_clock else None
        sub(topics.CMD_VEL, self._on_cmd_vel, Twist)
        sub(topics.TABLET_SHOW, self._guard(topics.TABLET_SHOW, self._on_show))
        sub(topics.TABLET_TOUCH, self._guard(topics.TABLET_TOUCH, self._on_touch))
        sub(topics.GESTURE, self._guard(topics.GESTURE, self._on_gesture))
        node.create_service(Trigger, topics.SNAPSHOT.name, self._on_snapshot)
        self._camera_info = camera_info(self.detector.camera)
        if people:
            from sim_robots.tasks.gpsr.sim_node.people import PeopleNode

            self.people = PeopleNode.start(self)
        self._publish_truth(force=True)
        self._stepper = threading.Thread(target=self._step_loop, name="house-physics",
                                         daemon=True)
        self._stepper.start()
        node.get_logger().info(
            f"GPSR house up: scenario {self.house.scenario.path.name}, {len(house_map.rooms)} "
            f"rooms, {len(self.house.scenario.people)} people, renderer {self.house.renderer.name}, "
            f"time_scale {params.time_scale}, camera {params.camera_rate} Hz (sim)")

    # ---- the physics thread -----------------------------------------------------------------
    def _step_loop(self) -> None:
        pace = self.dt / self.params.time_scale
        due = time.monotonic()
        while not self._stop.is_set():
            try:
                self.tick()
            except Exception as exc:  # noqa: BLE001 - a bad tick is logged; the house goes on
                self.node.get_logger().error(f"physics tick failed: {type(exc).__name__}: {exc}")
            due += pace
            now = time.monotonic()
            if now - due > MAX_LAG_S:
                due = now  # too far behind to catch up: the simulation runs slower than asked
            self._stop.wait(max(0.0, due - now))

    def tick(self) -> None:
        """One physics tick of ``dt`` sim seconds: move the base and the followers, play the
        gestures, publish odometry, camera frames when due, and the truth when it changed."""
        with self.lock:
            self._move_base()
            self.sim_time += self.dt
            self._move_followers()
            if self._brought is not None and math.dist(
                    self._brought[0], self.robot.pose[:2]) >= LEAVE_AFTER:
                self._leave()
            pose = self.gestures.targets(self.sim_time)
            if pose is not None:
                self.robot.set_joint_targets(pose)
                self._settle_until = self.sim_time + SETTLE_S
            if self.sim_time <= self._settle_until:
                self.house_step()
            odom = self._odometry()
        if self.clock_pub is not None:
            self.clock_pub.publish(self._msg["Clock"](clock=odom.header.stamp))
        self.odom_pub.publish(odom)
        if self.sim_time + 1e-9 >= self._next_frame:
            self._next_frame = self.sim_time + 1.0 / self.params.camera_rate
            self._publish_frames()
        self._publish_truth()

    def house_step(self) -> None:
        """Step PyBullet for one tick (the arms' motors move toward their targets)."""
        import pybullet as p

        for _ in range(max(1, round(self.dt * self.config.sim_rate_hz))):
            p.stepSimulation(physicsClientId=self.house.client)

    def _move_base(self) -> None:
        robot = self.robot
        if robot.twist == (0.0, 0.0, 0.0):
            return
        if self.sim_time - self._last_cmd_vel > CMD_VEL_TIMEOUT_S:
            robot.set_twist(0.0, 0.0, 0.0)
            return
        before = list(robot.pose)
        robot.integrate(self.dt)
        x, y, _ = robot.pose
        clearance = self._clearance(x, y)
        if (clearance < BASE_RADIUS and clearance < self._clearance(*before[:2])) \
                or self.house.map.room_at(x, y) is None:  # into a wall, or out of the house
            robot.pose = before
            robot.integrate(0.0)  # puts the body back at the pose before the step
            robot.set_twist(0.0, 0.0, 0.0)
            if not self._bumped:
                self.node.get_logger().warning(
                    f"the base stopped at ({before[0]:.2f}, {before[1]:.2f}): a wall is in "
                    "the way")
            self._bumped = True
            return
        self._bumped = False
        if math.dist(self.trail[-1], (x, y)) >= 0.05:
            self.trail.append((x, y))

    def _clearance(self, x: float, y: float) -> float:
        """Distance (m) from (x, y) to the nearest wall."""
        return min(_point_distance(x, y, a, b) for a, b in self._walls)

    def _move_followers(self) -> None:
        if not (self.followers or self.held):
            return
        x, y, yaw = self.robot.pose
        behind = (x - FOLLOW_BEHIND * math.cos(yaw), y - FOLLOW_BEHIND * math.sin(yaw))
        for name in self.followers:
            if name != OPERATOR:
                self.house.move_body(self.house.body_of("person", name), behind)
        for obj, holder in self.held.items():  # in the carrier's hands
            if obj not in self.house.scenario.object_locations or (
                    holder == OPERATOR and OPERATOR not in self.followers):
                continue  # the operator's own object, or the operator stays put
            at = behind if holder == OPERATOR else self.house.position(
                self.house.body_of("person", holder))[:2]
            self.house.move_body(self.house.body_of("object", obj), at)

    def _odometry(self) -> Any:
        (x, y, yaw), (vx, vy, wz) = self.robot.pose, self.robot.twist
        msg = self._msg["Odometry"]()
        msg.header.stamp = _stamp(self.sim_time)
        msg.header.frame_id = topics.MAP_FRAME
        msg.child_frame_id = topics.BASE_FRAME
        msg.pose.pose.position.x, msg.pose.pose.position.y = float(x), float(y)
        msg.pose.pose.orientation.z = math.sin(yaw / 2.0)
        msg.pose.pose.orientation.w = math.cos(yaw / 2.0)
        msg.twist.twist.linear.x, msg.twist.twist.linear.y = vx, vy
        msg.twist.twist.angular.z = wz
        return msg

    # ---- camera, detector, truth -----------------------------------------------------------
    def _publish_frames(self) -> None:
        from sim_robots.world.image_encoding import from_rgb
        from taig_ros.transport.endpoints import publish

        want_image = (self.image_pub.get_subscription_count() > 0
                      or self.info_pub.get_subscription_count() > 0)
        want_detections = self.detections_pub.get_subscription_count() > 0
        if not (want_image or want_detections):
            return
        with self.lock:
            stamp, pose = self.sim_time, tuple(self.robot.pose)
            detections = self.detections(*pose) if want_detections else None
            rgb = self.detector.render(*pose) if want_image else None
        if detections is not None:
            publish(self.detections_pub, Detections(stamp=stamp, pose=pose, **detections))
        if rgb is not None:
            image = self._msg["Image"]()
            image.header.stamp = self._camera_info.header.stamp = _stamp(stamp)
            image.header.frame_id = self.detector.camera.frame_id
            image.height, image.width = rgb.shape[:2]
            image.encoding, image.is_bigendian = "rgb8", 0
            image.data, image.step = from_rgb(rgb, "rgb8")
            self.image_pub.publish(image)
            self.info_pub.publish(self._camera_info)
            self.frames += 1

    def detections(self, x: float, y: float, yaw: float) -> dict[str, tuple]:
        """The objects and people the detector sees from (x, y, yaw), as the fields of a
        :class:`Detections` (a person's key is their body's handle, never their name)."""
        house = self.house
        categories = {o.name: o.category for o in house.arena.objects}
        people = {q.name: q for q in house.scenario.people}
        objects, seen = [], []
        for d in self.detector.detect(x, y, yaw):
            if d.kind == "object" and d.name in self.held:
                continue  # in someone's hands: the detector reports what lies about
            if d.kind == "object":
                shape = house.map.objects[d.name]
                objects.append(DetectedObject(d.name, categories[d.name], d.position,
                                              shape.size, shape.mass))
            else:
                q = people[d.name]
                seen.append(DetectedPerson(f"person-{d.body}", q.gender, q.pose, q.gesture,
                                           q.shirt, d.position))
        return {"objects": tuple(objects), "people": tuple(seen)}

    def _truth_now(self) -> tuple[Any, Any]:
        x, y, yaw = self.robot.pose
        moving = self.robot.twist != (0.0, 0.0, 0.0)
        people = []
        for q in self.house.scenario.people:
            px, py, _ = self.house.position(self.house.body_of("person", q.name))
            people.append((q.name, person_location(self.house.map, px, py),
                           q.name in self.followers))
        key = (self.house.map.room_at(x, y), None if moving else (round(x, 2), round(y, 2),
                                                                   round(yaw, 2)), tuple(people),
               tuple(sorted(self.held.items())), self._operator_room(), self.operator_object_at)
        return key, (x, y, yaw)

    def _operator_room(self) -> str | None:
        if OPERATOR in self.followers:
            return self.house.map.room_at(*self.robot.pose[:2])
        return self.operator_room

    def _publish_truth(self, force: bool = False) -> None:
        from taig_ros.transport.endpoints import publish

        with self.lock:
            key, pose = self._truth_now()
            if key == self._truth_key and not force:
                return
            self._truth_key = key
            self._truth_seq += 1
            truth = house_truth(self.house, seq=self._truth_seq, stamp=self.sim_time,
                                robot_pose=pose,
                                following=tuple(n for n in self.followers if n != OPERATOR),
                                held=self.held, operator_room=self._operator_room(),
                                operator_object=self.operator_object_at)
        publish(self.truth_pub, truth)

    def place_robot(self, x: float, y: float, yaw: float) -> None:
        """Put the base at (x, y) facing ``yaw``, at rest (a test's or an episode's set-up);
        ValueError outside the house."""
        import pybullet as p

        if self.house.map.room_at(x, y) is None:
            raise ValueError(f"({x}, {y}) is in no room of the house")
        with self.lock:
            self.robot.set_twist(0.0, 0.0, 0.0)
            self.robot.pose = [float(x), float(y), float(yaw)]
            p.resetBasePositionAndOrientation(self.robot.body, [x, y, 0],
                                              p.getQuaternionFromEuler([0, 0, yaw]),
                                              physicsClientId=self.house.client)
            self.trail.append((float(x), float(y)))

    # ---- what the people node uses ---------------------------------------------------------
    def addressed_person(self, reach: float, besides: Collection[str] = ()) -> str | None:
        """The scenario person in the robot's room, within ``reach`` m of it, nearest the spot
        it faces (:data:`~sim_robots.tasks.gpsr.navigation.STAND_OFF` ahead: where it stops to
        talk to whoever waits at a beacon), but those named in ``besides`` (None)."""
        with self.lock:
            x, y, yaw = self.robot.pose
            room = self.house.map.room_at(x, y)
            faced = (x + STAND_OFF * math.cos(yaw), y + STAND_OFF * math.sin(yaw))
            best = None
            for q in (q for q in self.house.scenario.people if q.name not in besides):
                px, py, _ = self.house.position(self.house.body_of("person", q.name))
                if math.dist((x, y), (px, py)) > reach:
                    continue
                d = math.dist(faced, (px, py))
                if self.house.map.room_at(px, py) == room and (best is None or d < best[0]):
                    best = (d, q.name)
            return best[1] if best else None

    def follow(self, name: str) -> None:
        """``name`` follows the robot from now on, until :meth:`release_followers`."""
        with self.lock:
            self.followers[name] = tuple(self.robot.pose[:2])
            self.node.get_logger().info(f"{name} follows the robot")

    def release_followers(self, after: float) -> list[str]:
        """Stop the people (and the operator) who have followed the robot for at least
        ``after`` m (straight line from where they began) following it; they keep what they
        carry for the robot to hand over (:meth:`_arrive`). Their names."""
        with self.lock:
            here = tuple(self.robot.pose[:2])
            done = [n for n, start in self.followers.items() if math.dist(start, here) >= after]
            for name in done:
                del self.followers[name]
                self.node.get_logger().info(f"{name} stops following the robot")
            if OPERATOR in done:
                self.operator_room = None if self.at_start() else self.house.map.room_at(*here)
            if done:
                self._arrive(set(done))
        return done

    def at_start(self) -> bool:
        """True when the robot is at the designated start (within :data:`START_REACH`)."""
        with self.lock:
            return math.dist(self.robot.pose[:2], self.house.map.start_pose[:2]) <= START_REACH

    def operator_back(self) -> None:
        """The operator is at the start again (to give the next command)."""
        with self.lock:
            self.followers.pop(OPERATOR, None)
            self.operator_room = None

    def take_up(self, holder: str, obj: str | None) -> None:
        """``holder`` (a person, or :data:`OPERATOR`) agreed to help: they take up ``obj``,
        the object the robot asked about, when it lies in the robot's room (the operator knows
        where everything is); else the operator hands over their own object."""
        with self.lock:
            hmap = self.house.map
            lying = obj in self.house.scenario.object_locations and obj not in self.held
            where = self.house.where_is(obj) if lying else None
            here = hmap.room_at(*self.robot.pose[:2])
            if where is not None and (holder == OPERATOR or hmap.places[where].room == here):
                taken = obj
            elif holder == OPERATOR and OPERATOR_OBJECT not in self.held:
                taken = OPERATOR_OBJECT
            else:
                return
            self.held[taken] = holder
            self.node.get_logger().info(f"{holder} takes up {taken}")

    def placement_here(self) -> str | None:
        """The placement the robot is at: a beacon placement whose waiting spot it faces from
        :data:`~sim_robots.tasks.gpsr.navigation.STAND_OFF` short (where ``go_to`` it stops),
        within :data:`SPOT_REACH`; else the placement nearest the robot within
        :data:`PLACE_REACH` of its footprint. So a robot sent to the bookcase that stops
        nearer the tv stand's edge leaves things on the bookcase, as the fake world leaves
        them on the location it went to."""
        x, y, yaw = self.robot.pose
        faced = (x + STAND_OFF * math.cos(yaw), y + STAND_OFF * math.sin(yaw))
        spots = [(math.dist(place.spot, faced), place.name)
                 for place in self.house.map.places.values()
                 if place.placement and place.spot is not None]
        spots = [s for s in spots if s[0] <= SPOT_REACH]
        if spots:
            return min(spots)[1]
        near = []
        for place in self.house.map.places.values():
            if place.placement and place.furniture:
                corners = place.corners()
                gap = 0.0 if place.covers(x, y) else min(
                    _point_distance(x, y, a, b) for a, b in zip(corners, corners[1:] + corners[:1]))
                if gap <= PLACE_REACH:
                    near.append((gap, place.name))
        return min(near)[1] if near else None

    def _arrive(self, carriers: set[str]) -> None:
        """``carriers`` followed the robot here: at the start the operator takes what they
        carry; elsewhere they wait to be asked to hand it over (:meth:`hand_over`), else leave
        it on the placement at hand when the robot moves on (the fake world's rules)."""
        carried = [o for o, holder in self.held.items() if holder in carriers]
        if self.at_start():
            for obj in carried:
                self.held[obj] = OPERATOR
            self._brought = None
        elif carried:
            self._brought = (tuple(self.robot.pose[:2]), self.placement_here(), carriers)

    def hand_over(self) -> None:
        """The robot asked the person it is with to take what its carriers brought."""
        with self.lock:
            if self._brought is None:
                return
            _, _, carriers = self._brought
            taker = self.addressed_person(self.params.hearing_distance, besides=carriers)
            for obj, holder in list(self.held.items()):
                if taker is not None and holder in carriers:
                    self.held[obj] = taker
                    self.node.get_logger().info(f"{holder} hands {obj} to {taker}")

    def _leave(self) -> None:
        """The robot moved on from where carriers stopped: what they still hold is left on the
        placement there (elsewhere they keep it)."""
        _, placement, carriers = self._brought
        self._brought = None
        if placement is None:
            return
        for obj, holder in list(self.held.items()):
            if holder in carriers:
                del self.held[obj]
                if obj == OPERATOR_OBJECT:
                    self.operator_object_at = placement
                else:
                    self.house.put_on(obj, placement)
                self.node.get_logger().info(f"{holder} leaves {obj} on the {placement}")

    # ---- subscriptions ---------------------------------------------------------------------
    def _guard(self, endpoint: topics.Endpoint,
               handle: Callable[[str], None]) -> Callable[[Any], None]:
        """A String callback that refuses (logs, counts) what ``handle`` raises ValueError at."""
        from taig_ros.transport.endpoints import reject

        def on_message(msg: Any) -> None:
            try:
                handle(msg.data)
            except (ValueError, TypeError, KeyError, WorldError) as exc:
                reject(self.node, self.rejections, endpoint.name, str(exc), msg.data)
        return on_message

    def _on_cmd_vel(self, msg: Any) -> None:
        try:
            with self.lock:
                self.robot.set_twist(msg.linear.x, msg.linear.y, msg.angular.z)
                self._last_cmd_vel = self.sim_time
        except WorldError as exc:
            from taig_ros.transport.endpoints import reject

            reject(self.node, self.rejections, topics.CMD_VEL.name, str(exc), msg)

    def _on_show(self, text: str) -> None:
        labels = json.loads(text)
        if not (isinstance(labels, list) and all(isinstance(b, str) and b.strip()
                                                 for b in labels)):
            raise ValueError("expected a JSON list of button labels (non-empty strings)")
        with self.lock:
            self.shown = tuple(b.strip() for b in labels)
        self.node.get_logger().info(f"tablet shows: {', '.join(self.shown) or 'nothing'}")

    def _on_touch(self, text: str) -> None:
        label = text.strip()
        with self.lock:
            shown = self.shown
        if label not in shown:
            raise ValueError(f"no button {label!r} is shown (shown: "
                             f"{', '.join(shown) or 'none'})")
        self.buttons_pub.publish(self._msg["String"](data=label))

    def _on_gesture(self, text: str) -> None:
        command = json.loads(text)
        if not isinstance(command, dict) or command.get("gesture") not in GESTURES:
            raise ValueError(f"expected {{\"gesture\": one of {', '.join(GESTURES)}, ...}}")
        name = command["gesture"]
        extra = set(command) - {"gesture"} - GESTURE_FIELDS.get(name, set())
        if extra:
            raise ValueError(f"unknown field(s) {sorted(extra)} for gesture {name!r}")
        with self.lock:
            target = GESTURES[name](self, command)
            start = {j: self.robot.targets[j] for j in target}
            self.gestures.play(Gesture(name, ((0.0, start), (POINT_REACH_S, target))),
                               self.sim_time)

    def _point_pose(self, command: dict) -> dict[str, float]:
        target = command.get("target")
        if not (isinstance(target, list) and len(target) == 3 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                for v in target)):
            raise ValueError(f"point needs a target [x, y, z] of finite numbers, got {target!r}")
        return self.robot.point_pose([float(v) for v in target])

    def _rest_pose(self, command: dict) -> dict[str, float]:
        rest = self.config.joints
        return {j: float(rest.get(j, 0.0)) for j in ARM_JOINTS if j in self.robot.joint_index}

    def _head_pose(self, command: dict) -> dict[str, float]:
        self.detector.camera = replace(self.detector.camera, pitch_rad=DEFAULT_CAMERA.pitch_rad)
        return {j: v for j, v in HEAD_FORWARD.items() if j in self.robot.joint_index}

    def _head_pitch_pose(self, command: dict) -> dict[str, float]:
        pitch = command.get("pitch")
        low, high = HEAD_PITCH_RANGE
        if not (isinstance(pitch, (int, float)) and not isinstance(pitch, bool)
                and math.isfinite(pitch) and low <= pitch <= high):
            raise ValueError(f"head needs a pitch (rad) in [{low}, {high}], got {pitch!r}")
        self.detector.camera = replace(self.detector.camera, pitch_rad=float(pitch))
        # Pepper's HeadPitch is positive looking down; 0 is the camera's default pitch.
        joint = {"HeadPitch": DEFAULT_CAMERA.pitch_rad - float(pitch)}
        return {j: v for j, v in joint.items() if j in self.robot.joint_index}

    @property
    def head_pitch(self) -> float:
        """The head camera's pitch now (rad, up positive)."""
        with self.lock:
            return self.detector.camera.pitch_rad

    def snapshot(self) -> list[Path]:
        """Write the map with the robot's trail and the camera's views to ``snapshot_dir``
        (:func:`~sim_robots.tasks.gpsr.pictures.save_pictures`); their paths."""
        with self.lock:
            return save_pictures(self.detector, list(self.trail), tuple(self.robot.pose),
                                 self.params.snapshot_dir)

    def _on_snapshot(self, request: Any, response: Any) -> Any:
        return answer_snapshot(self.snapshot, response)

    def close(self) -> None:
        """Stop the people and the physics thread, and release the simulator (idempotent)."""
        self._stop.set()
        if self.people is not None:
            self.people.close()
            self.people = None
        if self._stepper.is_alive():
            self._stepper.join(timeout=5.0)
        with self.lock:
            self.house.close()


GESTURES: dict[str, Callable[[HouseSimNode, dict], dict[str, float]]] = {
    "point": HouseSimNode._point_pose,
    "rest": HouseSimNode._rest_pose,
    "head_init": HouseSimNode._head_pose,
    "head": HouseSimNode._head_pitch_pose,
}
"""The gestures of the ``gesture`` topic, and the joint targets each moves to (held)."""
GESTURE_FIELDS: dict[str, set[str]] = {"point": {"target"}, "head": {"pitch"}}
"""The fields a gesture takes besides ``gesture`` (none where not named)."""


def main(argv: Sequence[str] | None = None) -> int:
    """Console script ``gpsr_sim``."""
    from sim_robots.world.ros_main import run

    return run("gpsr_sim", HouseSimNode, None if argv is None else list(argv))


if __name__ == "__main__":
    sys.exit(main())

