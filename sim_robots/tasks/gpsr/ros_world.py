"""The GPSR world interface over the house's ROS topics: the robot side of a GPSR episode over ROS.

:class:`RosGpsrWorld` implements :class:`~sim_robots.tasks.gpsr.world_api.GpsrWorld` on a host
rclpy node (the primitive server's, handed to the memory's ``setup``) with the endpoints of
:mod:`sim_robots.tasks.gpsr.topics` under the robot's own names
(:class:`~sim_robots.tasks.gpsr.topics.RobotTopics`; below, the Pepper-like robot's), all
relative to the node's namespace:

- moving: the robot knows the house from its map (``map.yaml``, loaded by the caller), plans
  with :class:`~sim_robots.tasks.gpsr.navigation.Planner` (stopping short of a beacon's waiting
  spot, so whoever waits there is in view) and follows the path with
  :func:`~sim_robots.tasks.gpsr.navigation.twist_towards`, one ``cmd_vel`` per new ``odom``
  message (20 Hz of sim time, so a faster-than-real-time house is followed as closely);
- looking: ``scan`` turns the base a full circle on the spot at each head pitch of
  :data:`~sim_robots.tasks.gpsr.detector.HEAD_PITCHES` (``gesture`` ``head``; the in-process
  robot's pitches) and unions the ``camera/detections`` that came while it turned; objects get the map location they lie on, people the beacon they stand
  near (the rules of :class:`~sim_robots.tasks.gpsr.detector.Detector`), and only what is in the
  robot's own room is reported; ``viewpoints`` and ``approach_person`` (drive up to someone and
  face them: whom the house's people take as addressed) plan on the map as in process;
- talking: ``say`` publishes on ``speech`` (the robot's speaker topic); ``listen`` sets the frame parser's frameset on
  ``speech/frameset`` and delivers the ``speech/frame`` frames heard from then on (``location``
  too: the parser serves it, :mod:`sim_robots.tasks.gpsr.language.location`); the parser
  answers a chained command with one frame per step, all with one ``raw``: the consecutive
  frames of one ``raw`` are gathered (until :data:`GATHER` s pass without another) and
  delivered as one :class:`~sim_robots.tasks.gpsr.language.frames.Sequence`, as in process;
- the robot's buttons (``tablet/show``, ``tablet/buttons``: its profile's ``buttons``) and the
  arms and head (``gesture``);
- following a person: ``track_person`` keeps the person in the ``camera/detections`` frames
  (the sighting that looks like them nearest to the last one, within a gate growing from
  :data:`TRACK_GATE` while they are out of sight), drives along the trail of their sightings
  and stops ``keep`` m short of them (the trail, not a straight line: they walked through the
  doors); out of sight, it goes to where they were seen last and looks around; done when they
  stood still in sight :data:`STILL_FOR` s, lost when unseen :data:`LOST_AFTER` s.

The base is driven with ``linear.x`` and ``angular.z`` only, so a differential base and a
holonomic one follow the same twists.

Threads: the callbacks only store what arrived and notify one condition; every wait happens on
the caller's thread (a primitive's), has a timeout, and returns when the cancel token fires.
Any move that ends — arrived, cancelled, timed out — ends with a zero twist.

Design: the controller runs in the primitive's thread, woken by odometry, not in a ROS timer,
so the primitive owns the motion and its cancel token stops it on the one path.
"""
from __future__ import annotations

import json
import math
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.detector import BEACON_REACH, HEAD_PITCHES
from sim_robots.tasks.gpsr.house_map import HouseMap
from sim_robots.tasks.gpsr.language.arena import Arena, normalise
from sim_robots.tasks.gpsr.language.frames import Sequence as FrameSequence
from sim_robots.tasks.gpsr.navigation import START_NAME as START
from sim_robots.tasks.gpsr.navigation import NavigationError, Planner, twist_towards
from sim_robots.tasks.gpsr.world_api import Position, Scan, SeenObject, SeenPerson
from taig_core import CancelToken
from taig_interfaces_py import Detections, Frame, names

GATHER = 0.3
"""Seconds after a ``speech/frame`` with no further frame of the same ``raw`` before the
frames heard are delivered (one frame, or the steps of a chained command)."""
ARRIVED = 0.1
"""Distance (m) at which a waypoint counts as reached."""
ARRIVED_FINAL = 0.05
"""Distance (m) at which the path's end counts as reached (a twist acts a little after the
odometry it answers, so closer than this the follower would circle)."""
MAX_SPEED = 0.5
"""The follower's top speed, m/s (a move may take three times its length at it, plus slack)."""
FACED = 0.08
"""Heading error (rad) within which the robot faces whom it turned to (a twist acts a little
after the odometry it answers)."""
SCAN_TURN = 0.8
"""Turn rate of a scan, rad/s (sim time): a full turn takes about 8 s."""
SETTLE = 0.5
"""Sim seconds the detector gets after a scan's turn, so the last heading is seen too (and
after a head command, before its frames count)."""


TRACK_GATE = 0.6
"""Metres a followed person may be off their last sighting and still be the same person (plus
:data:`PERSON_SPEED` for every second since it)."""
MAX_GATE = 2.5
"""The gate (m) grows no wider than this, however long the person was out of sight."""
PERSON_SPEED = 1.0
"""The fastest a followed person walks, m/s (sim time): how far the gate grows while unseen."""
START_WAIT = 6.0
"""Sim seconds a follow waits for the person to set off before a standing one counts as
stopped."""
TRAIL_STEP = 0.15
"""A sighting this far (m) from the last trail point is a new one (the person walked)."""
STILL_FOR = 2.0
"""Sim seconds a followed person stands still (in sight) before the follow ends."""
IN_SIGHT = 0.6
"""Sim seconds since the last sighting within which a followed person counts as in sight."""
LOST_AFTER = 8.0
"""Sim seconds without a sighting after which a followed person is lost."""
FOLLOW_BUDGET = 240.0
"""Sim seconds a follow may take at most."""


def _looks_like(seen: Any, person: SeenPerson) -> bool:
    """True when a detected person looks like ``person`` (gender and clothes, colour and type:
    what does not change while they walk), so a tracker does not jump to someone else on the
    way."""
    return (normalise(seen.gender), normalise(seen.shirt_colour or ""),
            normalise(seen.clothes or "")) == (
        normalise(person.gender), normalise(person.shirt_colour or ""),
        normalise(person.clothes or ""))


def yaw_of(q: Any) -> float:
    """The heading (rad) of a ROS quaternion."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def place_of(house_map: HouseMap, x: float, y: float, room: str) -> str:
    """The map location whose furniture covers (x, y), else ``room``."""
    return next((pl.name for pl in house_map.places.values() if pl.covers(x, y)), room)


def beacon_near(house_map: HouseMap, x: float, y: float) -> str | None:
    """The beacon within :data:`BEACON_REACH` of (x, y) nearest to it, or None."""
    best = min(((math.dist(pl.spot, (x, y)), pl.name) for pl in house_map.places.values()
                if pl.spot), default=None)
    return best[1] if best is not None and best[0] <= BEACON_REACH else None


def scan_of(house_map: HouseMap, room: str, frames: Sequence[Detections]) -> Scan:
    """What ``frames`` saw in ``room``, each object (by class) and person (by key) once, from
    their latest sighting."""
    objects: dict[str, SeenObject] = {}
    people: dict[str, SeenPerson] = {}
    for frame in frames:
        for o in frame.objects:
            x, y, _ = o.position
            if house_map.room_at(x, y) == room:
                objects[o.name] = SeenObject(o.name, o.category, place_of(house_map, x, y, room),
                                             o.position, o.size, o.mass)
        for q in frame.people:
            x, y, _ = q.position
            if house_map.room_at(x, y) == room:
                people[q.key] = SeenPerson(q.gender, q.pose, q.gesture, q.shirt_colour or "",
                                           q.position, beacon_near(house_map, x, y), key=q.key,
                                           clothes=q.clothes)
    return Scan(room, tuple(objects[k] for k in sorted(objects)),
                tuple(people[k] for k in sorted(people)))


class RosGpsrWorld:
    """The robot in the simulated house, over ROS (see the module doc).

    ``node`` hosts every subscription and publisher (in ``callback_group``, default a
    reentrant group of this world's); ``arena`` and ``house_map`` are the robot's knowledge;
    ``robot_topics`` the endpoints' names (default: those of the robot the node's namespace
    names, :func:`~sim_robots.tasks.gpsr.topics.gpsr_robot`).
    ``odom_timeout``: wall seconds without odometry after which a move or a scan gives up (the
    house is gone); ``move_slack``: sim seconds a move may take beyond three times its length
    at full speed. :meth:`close` removes everything this world created on the node.
    """

    def __init__(self, node: Any, arena: Arena, house_map: HouseMap, *,
                 planner: Planner | None = None, callback_group: Any = None,
                 robot_topics: topics.RobotTopics | None = None,
                 odom_timeout: float = 5.0, move_slack: float = 30.0) -> None:
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from rclpy.callback_groups import ReentrantCallbackGroup
        from std_msgs.msg import String

        # deferred: rclpy only in a ROS world
        from taig_ros.transport.endpoints import Rejections, envelope_subscription

        if odom_timeout <= 0 or move_slack < 0:
            raise ValueError("odom_timeout must be positive and move_slack non-negative")
        self.node = node
        self.topics = ends = robot_topics or topics.topics_of(
            topics.gpsr_robot("", node.get_namespace()))
        """The endpoints' names (the robot's own)."""
        self.arena = arena
        self.map = house_map
        self.planner = planner or Planner(house_map)
        self.odom_timeout = odom_timeout
        self.move_slack = move_slack
        self._twist, self._string = Twist, String
        self._cond = threading.Condition()
        self._pose: tuple[float, float, float] | None = None
        self._stamp = 0.0
        self._odom_seq = 0
        self._room = house_map.start_room
        self._scan_frames: list[Detections] | None = None
        self._track_frames: list[Detections] | None = None
        self._scan_since = 0.0
        self._listening: tuple[str, Callable[[Frame], None]] | None = None
        self._gathered: list[Frame] = []
        self._gather_seq = 0
        self._shown: tuple[str, ...] = ()
        self._pressed: set[str] = set()
        self.said: list[str] = []
        """Everything the robot said, in order."""
        self.trace: list[tuple[float, float]] = []
        """The base positions odometry reported while the robot moved."""
        self.on_say: Callable[[str], None] | None = None
        self.rejections = Rejections()

        group = callback_group or ReentrantCallbackGroup()
        before_subs, before_pubs = list(node.subscriptions), list(node.publishers)

        def pub(endpoint: names.Endpoint, msg_type: Any = String) -> Any:
            return node.create_publisher(msg_type, endpoint.name, endpoint.qos.to_profile())

        def sub(endpoint: names.Endpoint, callback: Callable[[Any], None],
                msg_type: Any = String) -> Any:
            return node.create_subscription(msg_type, endpoint.name, callback,
                                            endpoint.qos.to_profile(), callback_group=group)

        self._cmd_vel = pub(ends.cmd_vel, Twist)
        self._speech = pub(ends.speech)
        self._frameset = pub(names.SPEECH_FRAMESET)
        self._tablet = pub(ends.buttons_show)
        self._gesture = pub(ends.gesture)
        sub(ends.odom, self._on_odom, Odometry)
        sub(ends.buttons_pressed, self._on_button)
        envelope_subscription(node, ends.detections, self._on_detections, self.rejections,
                              callback_group=group)
        envelope_subscription(node, names.SPEECH_FRAME, self._on_frame, self.rejections,
                              callback_group=group)
        self._subscriptions = [s for s in node.subscriptions if s not in before_subs]
        self._publishers = [p for p in node.publishers if p not in before_pubs]

    def close(self) -> None:
        """Stop the base and remove this world's subscriptions and publishers from the node."""
        subscriptions, self._subscriptions = self._subscriptions, []
        publishers, self._publishers = self._publishers, []
        if publishers and self.node.context.ok():
            self._stop_base()
        for subscription in subscriptions:
            self.node.destroy_subscription(subscription)
        for publisher in publishers:
            self.node.destroy_publisher(publisher)

    # --- callbacks (store and notify only) --------------------------------------------------------
    def _on_odom(self, msg: Any) -> None:
        p = msg.pose.pose
        pose = (p.position.x, p.position.y, yaw_of(p.orientation))
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        with self._cond:
            self._pose, self._stamp = pose, stamp
            self._odom_seq += 1
            room = self.map.room_at(pose[0], pose[1])
            if room is not None:
                self._room = room
            self._cond.notify_all()

    def _on_detections(self, msg: Detections) -> None:
        with self._cond:
            if self._scan_frames is not None and msg.stamp >= self._scan_since:
                self._scan_frames.append(msg)
            if self._track_frames is not None:
                self._track_frames.append(msg)

    def _on_button(self, msg: Any) -> None:
        label = msg.data.strip()
        with self._cond:
            if label in self._shown:
                self._pressed.add(label)

    def _on_frame(self, frame: Frame) -> None:
        with self._cond:  # a frame of another raw: what was gathered is whole
            ready = self._take_gathered() if self._gathered and \
                self._gathered[-1].raw != frame.raw else None
            self._gathered.append(frame)
            self._gather_seq += 1
            seq = self._gather_seq
        if ready is not None:
            self._deliver(ready)
        timer = threading.Timer(GATHER, self._gather_done, (seq,))
        timer.daemon = True
        timer.start()

    def _gather_done(self, seq: int) -> None:
        with self._cond:
            if seq != self._gather_seq or not self._gathered:
                return  # another frame came meanwhile: its timer delivers
            ready = self._take_gathered()
        self._deliver(ready)

    def _take_gathered(self) -> Frame | FrameSequence:
        """The frames gathered (under the lock): one frame, or the steps of one command."""
        steps, self._gathered = self._gathered, []
        return steps[0] if len(steps) == 1 else FrameSequence(steps[0].raw, tuple(steps))

    def _deliver(self, frame: Frame | FrameSequence) -> None:
        with self._cond:
            deliver = self._listening[1] if self._listening is not None else None
        if deliver is not None:
            deliver(frame)  # type: ignore[arg-type]

    # --- waiting -----------------------------------------------------------------------------------
    @contextmanager
    def _woken_by(self, token: CancelToken | None) -> Iterator[None]:
        """While inside, a firing ``token`` wakes whoever waits on the condition."""
        if token is None:
            yield
            return

        def wake(_token: CancelToken) -> None:
            with self._cond:
                self._cond.notify_all()
        remove = token.add_callback(wake)
        try:
            yield
        finally:
            remove()

    def _next_odom(self, seen: int, token: CancelToken | None
                   ) -> tuple[tuple[float, float, float], float, int] | None:
        """The first odometry newer than number ``seen``: (pose, stamp, number); None when the
        token fired or none came within :attr:`odom_timeout`."""
        deadline = time.monotonic() + self.odom_timeout
        with self._cond:
            while self._odom_seq <= seen or self._pose is None:
                left = deadline - time.monotonic()
                if (token is not None and token.cancelled) or left <= 0:
                    return None
                self._cond.wait(min(left, 0.5))
            return self._pose, self._stamp, self._odom_seq

    def wait_for_odometry(self, timeout: float) -> bool:
        """Wait (at most ``timeout`` s) until odometry has come; True when it has."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._pose is None:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(min(left, 0.5))
            return True

    @property
    def pose(self) -> tuple[float, float, float] | None:
        """The base pose (x, y, yaw) of the latest odometry, None before the first."""
        with self._cond:
            return self._pose

    # --- the base ----------------------------------------------------------------------------------
    def _send(self, forward: float, turn: float) -> None:
        msg = self._twist()
        msg.linear.x, msg.angular.z = float(forward), float(turn)
        self._cmd_vel.publish(msg)

    def _stop_base(self) -> None:
        self._send(0.0, 0.0)

    def _follow(self, path: list[tuple[float, float]], token: CancelToken | None) -> bool:
        """Drive along ``path`` (from where the robot stands); True when at its end."""
        length = sum(math.dist(a, b) for a, b in zip(path, path[1:]))
        budget = 3.0 * length / MAX_SPEED + self.move_slack
        target, seen, started = 1, 0, None
        with self._woken_by(token):
            try:
                while True:
                    got = self._next_odom(seen, token)
                    if got is None:
                        return False
                    pose, stamp, seen = got
                    started = stamp if started is None else started
                    if stamp - started > budget:
                        self.node.get_logger().warning(
                            f"move not done in {budget:.0f} s (sim); giving up")
                        return False
                    self.trace.append(pose[:2])
                    while True:
                        final = target == len(path) - 1
                        if math.dist(pose[:2], path[target]) >= (ARRIVED_FINAL if final
                                                                 else ARRIVED):
                            break
                        if final:
                            return True
                        target += 1
                    self._send(*twist_towards(pose, path[target], max_speed=MAX_SPEED,
                                              final=final))
            finally:
                self._stop_base()

    def _plan(self, goal_of: Callable[[tuple[float, float]], list[tuple[float, float]]],
              token: CancelToken | None) -> bool:
        if token is not None and token.cancelled:
            return False
        got = self._next_odom(-1, token)
        if got is None:
            self.node.get_logger().warning("no odometry: the robot cannot move")
            return False
        try:
            path = goal_of(got[0][:2])
        except NavigationError as exc:
            self.node.get_logger().warning(f"no path: {exc}")
            return False
        return self._follow(path, token)

    # --- GpsrWorld -----------------------------------------------------------------------------
    def say(self, text: str) -> None:
        self.said.append(text)
        self._speech.publish(self._string(data=text))
        if self.on_say is not None:
            self.on_say(text)

    def listen(self, frameset: str, deliver: Callable[[Frame], None]) -> None:
        with self._cond:
            self._listening = (frameset, deliver)
        self._frameset.publish(self._string(data=frameset))

    def knows(self, place: str) -> bool:
        if place.strip().lower() == START:
            return True
        key = normalise(place)
        return any(normalise(r) == key for r in self.map.rooms) or \
            any(normalise(p) == key for p in self.map.places)

    def go_to(self, place: str, *, token: CancelToken | None) -> bool:
        if not self.knows(place):
            return False
        planner = self.planner
        return self._plan(lambda here: planner.stand_off(planner.path_to(here, place), place,
                                                         near=ARRIVED), token)

    def approach(self, position: Position, *, token: CancelToken | None) -> bool:
        planner = self.planner
        return self._plan(lambda here: planner.plan(here, planner.centre(
            planner._nearest_free(position[0], position[1]))), token)

    def approach_person(self, person: SeenPerson, *, token: CancelToken | None) -> bool:
        target = tuple(person.position[:2])
        planner = self.planner

        def path(here: tuple[float, float]) -> list[tuple[float, float]]:
            way = planner.stand_before(here, target)
            return way if len(way) > 1 else [tuple(here), tuple(here)]  # there: just face
        if not self._plan(path, token):
            return False
        return self._face(target, token)

    def _face(self, target: tuple[float, float], token: CancelToken | None) -> bool:
        """Turn on the spot until facing ``target`` (within :data:`FACED`); False when the
        token fired, odometry stopped or the turn took over :attr:`move_slack` s."""
        seen, started = 0, None
        with self._woken_by(token):
            try:
                while True:
                    got = self._next_odom(seen, token)
                    if got is None:
                        return False
                    (x, y, yaw), stamp, seen = got
                    started = stamp if started is None else started
                    error = math.atan2(target[1] - y, target[0] - x) - yaw
                    if abs(math.atan2(math.sin(error), math.cos(error))) < FACED:
                        return True
                    if stamp - started > self.move_slack:
                        return False
                    self._send(0.0, twist_towards((x, y, yaw), target)[1])
            finally:
                self._stop_base()

    def viewpoints(self, place: str, occluders: Sequence[Position]) -> list[Position]:
        pose = self.pose
        if pose is None:
            return []
        return [(x, y, 0.0) for x, y in self.planner.viewpoints(
            place, pose[:2], [o[:2] for o in occluders])]

    def current_room(self) -> str:
        with self._cond:
            return self._room

    def scan(self, *, token: CancelToken | None) -> Scan:
        room = self.current_room()
        got = self._next_odom(-1, token)
        if got is None:
            return Scan(room)
        frames: list[Detections] = []
        with self._woken_by(token):
            try:
                for pitch in HEAD_PITCHES:
                    if not self._turn_at(pitch, token, frames):
                        break
            finally:
                self._stop_base()
                self._look(HEAD_PITCHES[0])
        scan = scan_of(self.map, room, frames)
        people = [(q.key, q.location, [round(v, 2) for v in q.position]) for q in scan.people]
        self.node.get_logger().info(
            f"scan in the {room} at ({got[0][0]:.2f}, {got[0][1]:.2f}): {len(frames)} detector "
            f"frames; objects {[o.name for o in scan.objects]}, people {people}")
        return scan

    def track_person(self, person: SeenPerson, keep: float, *,
                     token: CancelToken | None) -> SeenPerson | None:
        if keep <= 0:
            raise ValueError(f"track_person: keep must be positive, got {keep}")
        got = self._next_odom(-1, token)
        if got is None:
            return None
        trail = [tuple(person.position[:2])]
        last: Any = None
        seen_at = still_since = started = None
        seen, walked = got[2], False
        with self._cond:
            self._track_frames = []
        try:
            with self._woken_by(token):
                while True:
                    got = self._next_odom(seen, token)
                    if got is None:
                        return None
                    pose, stamp, seen = got
                    started = stamp if started is None else started
                    seen_at = stamp if seen_at is None else seen_at
                    still_since = stamp if still_since is None else still_since
                    if stamp - started > FOLLOW_BUDGET or stamp - seen_at > LOST_AFTER:
                        self.node.get_logger().warning(
                            f"lost the person followed near {trail[-1]}")
                        return None
                    with self._cond:
                        frames, self._track_frames = self._track_frames or [], []
                    for frame in frames:
                        here = last.position[:2] if last is not None else trail[-1]
                        sighting = min(((math.dist(q.position[:2], here), q)
                                        for q in frame.people if _looks_like(q, person)),
                                       default=None, key=lambda d: d[0])
                        gate = min(MAX_GATE, TRACK_GATE
                                   + PERSON_SPEED * max(0.0, frame.stamp - seen_at))
                        if sighting is None or sighting[0] > gate:
                            continue
                        last, seen_at = sighting[1], max(seen_at, frame.stamp)
                        if math.dist(last.position[:2], trail[-1]) >= TRAIL_STEP:
                            trail.append(tuple(last.position[:2]))
                            still_since, walked = stamp, True
                    ahead = math.dist(pose[:2], trail[-1])
                    in_sight = stamp - seen_at <= IN_SIGHT
                    if last is not None and in_sight and stamp - still_since >= STILL_FOR \
                            and (walked or stamp - started >= START_WAIT) \
                            and ahead <= keep + 0.5:
                        x, y, _ = last.position
                        self.trace.append(pose[:2])
                        self.node.get_logger().info(
                            f"followed a person {len(trail)} trail points to ({x:.2f}, "
                            f"{y:.2f}); they stood still {STILL_FOR} s")
                        return SeenPerson(last.gender, last.pose, last.gesture,
                                          last.shirt_colour or "", last.position,
                                          beacon_near(self.map, x, y), key=last.key,
                                          clothes=last.clothes)
                    while len(trail) > 1 and math.dist(pose[:2], trail[0]) < 2 * ARRIVED:
                        trail.pop(0)
                    self.trace.append(pose[:2])
                    if not in_sight and ahead <= 2 * ARRIVED:  # where last seen: look around
                        self._send(0.0, SCAN_TURN)
                    elif in_sight and ahead <= keep:  # close enough: face them and wait
                        self._send(0.0, twist_towards(pose, trail[-1])[1])
                    else:
                        self._send(*twist_towards(pose, trail[0], max_speed=MAX_SPEED))
        finally:
            self._stop_base()
            with self._cond:
                self._track_frames = None

    def _look(self, pitch: float) -> None:
        self._gesture.publish(self._string(data=json.dumps({"gesture": "head",
                                                            "pitch": float(pitch)})))

    def _turn_at(self, pitch: float, token: CancelToken | None,
                 frames: list[Detections]) -> bool:
        """Pitch the head to ``pitch`` and turn the base a full circle on the spot, adding the
        detector frames taken meanwhile to ``frames``; False when the token fired or odometry
        stopped. Frames count from :data:`SETTLE` s after the head command: the house has it by
        then (it is a reliable topic on loopback) and the detector looks at the new pitch."""
        self._look(pitch)
        got = self._next_odom(-1, token)
        if got is None:
            return False
        (_, _, yaw), stamp, seen = got
        since = stamp + SETTLE
        with self._cond:
            self._scan_frames, self._scan_since = [], since
        turned, budget, settled = 0.0, 2 * (2 * math.pi / SCAN_TURN) + self.move_slack, None
        try:
            while True:
                got = self._next_odom(seen, token)
                if got is None:
                    return False
                (_, _, now), stamp, seen = got
                turned += abs(math.atan2(math.sin(now - yaw), math.cos(now - yaw)))
                yaw = now
                if stamp < since:
                    continue
                if turned >= 2 * math.pi or stamp - since > budget:
                    self._stop_base()
                    settled = stamp if settled is None else settled
                    if stamp - settled >= SETTLE:
                        return True
                else:
                    self._send(0.0, SCAN_TURN)
        finally:
            self._stop_base()
            with self._cond:
                frames.extend(self._scan_frames or [])
                self._scan_frames = None

    def point_at(self, position: Position) -> None:
        self._gesture.publish(self._string(data=json.dumps(
            {"gesture": "point", "target": [float(v) for v in position]})))

    def lower_arms(self) -> None:
        self._gesture.publish(self._string(data=json.dumps({"gesture": "rest"})))

    def init_head(self) -> None:
        self._gesture.publish(self._string(data=json.dumps({"gesture": "head_init"})))

    def show_buttons(self, labels: Sequence[str]) -> None:
        with self._cond:
            self._shown, self._pressed = tuple(labels), set()
        self._tablet.publish(self._string(data=json.dumps(list(labels))))

    def pressed_buttons(self) -> frozenset[str]:
        with self._cond:
            return frozenset(self._pressed & set(self._shown))
