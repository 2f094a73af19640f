"""``gpsr_sim``: the GPSR house simulator on ROS topics.

One process hosts the PyBullet house (:class:`~sim_robots.tasks.gpsr.house.HouseWorld`, built
from the ``arena``, ``map`` and ``scenario`` parameters), the robot's kinematic base, arms and
head in it (:class:`sim_robots.world.world.SimRobot`; what it has — its base kind, head joint,
camera, speaker and buttons — comes from its profile, :mod:`sim_robots.robots.profiles`), the
camera detector (:class:`~sim_robots.tasks.gpsr.detector.Detector`, the stand-in for the
thesis's YOLO) and the scenario's people (:mod:`sim_robots.tasks.gpsr.sim_node.people`, a node
of its own in this process). :class:`HouseSimNode` assembles the parts, one module each —
:mod:`.physics` (the clock and its thread), :mod:`.base` (driving and odometry),
:mod:`.followers`, :mod:`.handovers`, :mod:`.camera`, :mod:`.truth`, :mod:`.gestures`,
:mod:`.tablet`, :mod:`.snapshots` — on one node. A part is built from the shared :mod:`.state`
and its settings only (no ROS); its ``setup(node)`` puts its endpoints on the node; its
``on_tick()`` does its share of a physics tick, in the order :meth:`HouseSimNode.tick` gives.
The endpoints are those of :mod:`sim_robots.tasks.gpsr.topics` with the robot's own names
(:func:`~sim_robots.tasks.gpsr.topics.robot_topics`; below, the Pepper-like robot's), all
relative to the node's namespace (``-r __ns:=/pepper``):

``cmd_vel`` (geometry_msgs/Twist, in)
  base velocity in the base frame (a holonomic base takes linear.y, a differential one drops
  it); the base stops 0.5 s (sim time) after the last one, and at a wall it would drive into
  (a warning is logged).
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
  the robot's words (on its speaker's topic: ``tts`` on the TIAGo-like robot); the people's
  answers (:mod:`~sim_robots.tasks.gpsr.sim_node.people`: who follows the robot, and who
  carries what for it).
``tablet/show`` (JSON list of labels, in), ``tablet/touch`` (a label, in), ``tablet/buttons``
  (a label, out): the robot's buttons (its profile's ``buttons``: the tablet's here,
  ``buttons/show``, ``buttons/press``, ``buttons/pressed`` on the TIAGo-like robot); a press of
  a shown button is published; any other is refused with a warning.
``gesture`` (JSON, in)
  ``{"gesture": "point", "target": [x, y, z]}`` raises the pointing arm at a house-frame point
  and holds it; ``{"gesture": "rest"}`` lowers the arms; ``{"gesture": "head", "pitch": rad}``
  pitches the head camera to ``pitch`` (up positive, within the head's ``pitch_range``; the
  camera's default is :data:`~sim_robots.tasks.gpsr.detector.DEFAULT_CAMERA`'s): camera frames
  and detections from the next frame on are taken at it, while the head's pitch joint
  (``HeadPitch``; ``head_2_joint`` on the TIAGo-like robot) moves there;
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

Parameters (:mod:`.parameters`): ``arena`` (directory; '' = ``config/gpsr/arena``), ``map`` (file; '' =
``config/gpsr/map.yaml``), ``scenario`` (required: a file, or a name in
``config/gpsr/scenarios``), ``robot`` (a registered robot that has what the house needs:
a moving base, a speaker, a head that pitches its camera, buttons and an arm; '' = the robot
whose configured namespace the node's ends with, else the first such robot registered),
``time_scale`` (sim seconds per wall second,
default 1.0), ``odom_rate`` (physics ticks and odometry per sim second, 20), ``camera_rate``
(camera and detector frames per sim second, 5), ``snapshot_dir`` (out), ``renderer``
(tiny|egl|auto; default tiny: for the detector's 160x120 frames PyBullet's TinyRenderer took
about 7 ms a frame where EGL on a software GL took 34), ``hearing_distance`` (m, 3.0) and
``answer_delay`` (sim s, 0.3) of the people, ``publish_clock`` (true: the sim time on
``/clock``, for nodes run with ``use_sim_time:=true``) and ``voice`` (false; true: the people
speak on ``sim/voice/say`` for the room's microphone instead of typing on ``speech/text``,
:mod:`.people`).
A parameter or file that does not fit ends start-up with a clear error (exit status 2).

Time: the physics thread advances the sim clock one tick of ``1/odom_rate`` s at a time and
paces the ticks to ``time_scale``; camera and detector frames are taken on the same thread
when their sim time is due, so a busy machine slows the simulation down (it falls behind the
wall clock) instead of dropping frames a scan needs. Every stamp is sim time.

Everything that moves is kinematic (the base integrates its twist; followers are put behind
the robot each tick), and physics steps only while the arms move to a gesture: nothing of the
task needs wheel contacts, and sensors on the physics thread keep sim time, not the executor,
setting the pace.
"""
from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from sim_robots.robots.gestures import GesturePlayer
from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.detector import Detector
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.house_map import load_house_map
from sim_robots.tasks.gpsr.language.arena import load_arena
from sim_robots.tasks.gpsr.scenario import load_scenario
from sim_robots.tasks.gpsr.sim_node.base import Base
from sim_robots.tasks.gpsr.sim_node.camera import Camera
from sim_robots.tasks.gpsr.sim_node.followers import Followers
from sim_robots.tasks.gpsr.sim_node.gestures import Gestures
from sim_robots.tasks.gpsr.sim_node.handovers import Handovers
from sim_robots.tasks.gpsr.sim_node.parameters import HouseParameters, ParameterError
from sim_robots.tasks.gpsr.sim_node.people import PeopleNode
from sim_robots.tasks.gpsr.sim_node.physics import Physics
from sim_robots.tasks.gpsr.sim_node.snapshots import Snapshots
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.tablet import Tablet
from sim_robots.tasks.gpsr.sim_node.truth import Truth
from sim_robots.world.ros_main import run
from sim_robots.world.world import SimRobot

__all__ = ["HouseSimNode", "ParameterError", "main"]


class HouseSimNode:
    """The house simulator on ``node`` (module doc), which it owns until :meth:`close`: it
    declares the parameters there, builds the house and its parts, then sets the parts up on
    the node, starts the people and the physics thread. Whoever made ``node`` destroys it after
    :meth:`close`. ``people=False``: no people node (nobody answers the robot)."""

    def __init__(self, node: Any, *, people: bool = True) -> None:
        self.node = node
        self.params = params = HouseParameters.declare(node)
        arena = load_arena(params.arena or None)
        house_map = load_house_map(arena, params.map or None)
        scenario = load_scenario(arena, params.scenario)
        try:
            config = topics.gpsr_robot(params.robot, node.get_namespace())
        except ValueError as exc:  # an unknown robot, or one that lacks what the house needs
            raise ParameterError(f"parameter 'robot': {exc}") from None
        self.config = replace(config, base_pose=house_map.start_pose,
                              namespace=node.get_namespace())
        self.house = HouseWorld(arena, house_map, scenario, renderer=params.renderer)
        self.people: PeopleNode | None = None
        try:
            self._build(people)
            self._setup()
        except Exception:
            if self.people is not None:
                self.people.shutdown()
            self.house.close()
            raise

    def _build(self, people: bool) -> None:
        """Build the parts around the shared state (PyBullet bodies, no ROS)."""
        robot = SimRobot(self.house.client, self.config, self.house.urdf_dir)
        self.state = state = HouseState(self.params, self.config, self.house, robot,
                                        self.node.get_logger())
        self.physics = Physics(state, self.tick)
        self.base = Base(state)
        self.following = Followers(state)
        self.handovers = Handovers(state, self.following)
        self.camera = Camera(state, self.handovers)
        self.truth = Truth(state, self.following, self.handovers)
        self.gesture = Gestures(state, self.camera.detector)
        self.tablet = Tablet(state)
        self.snapshots = Snapshots(state, self.camera.detector, self.base)
        self.people = PeopleNode(state, self.following, self.handovers) if people else None

    def _setup(self) -> None:
        """Put the parts' endpoints on the node, start the people, send the first truth and
        start the physics."""
        from taig_ros.transport.endpoints import Rejections  # deferred: see wiring

        node = self.node
        self.rejections = Rejections()
        """Refused input, per topic."""
        self.physics.setup(node)
        self.base.setup(node, self.rejections)
        self.camera.setup(node)
        self.truth.setup(node)
        self.tablet.setup(node, self.rejections)
        self.gesture.setup(node, self.rejections)
        self.snapshots.setup(node)
        if self.people is not None:
            self.people.setup(node)
        self.truth.publish(force=True)
        self.physics.start()
        house, params = self.house, self.params
        node.get_logger().info(
            f"GPSR house up: the {self.config.profile.title} robot "
            f"({self.config.profile.base.kind} base), scenario {house.scenario.path.name}, "
            f"{len(house.map.rooms)} "
            f"rooms, {len(house.scenario.people)} people, renderer {house.renderer.name}, "
            f"time_scale {params.time_scale}, camera {params.camera_rate} Hz (sim)")

    def tick(self) -> None:
        """One physics tick of ``dt`` sim seconds: move the base and the followers, play the
        gestures, publish odometry, camera frames when due, and the truth when it changed."""
        with self.state.lock:
            self.base.on_tick()
            self.physics.advance()
            self.following.on_tick()
            self.handovers.on_tick()
            if self.gesture.on_tick():
                self.physics.step()
            odom = self.base.odometry()
        self.physics.publish_clock(odom.header.stamp)
        self.base.odom_pub.publish(odom)
        self.camera.on_tick()
        self.truth.publish()

    def place_robot(self, x: float, y: float, yaw: float) -> None:
        """Put the base at (x, y) facing ``yaw``, at rest (a test's or an episode's set-up);
        ValueError outside the house."""
        self.base.place(x, y, yaw)

    def placement_here(self) -> str | None:
        """The placement the robot is at (:meth:`.handovers.Handovers.placement_here`)."""
        return self.handovers.placement_here()

    def snapshot(self) -> list[Path]:
        """Write the map and the camera's views (:meth:`.snapshots.Snapshots.snapshot`)."""
        return self.snapshots.snapshot()

    # ---- views of the parts' state, for tests and tools -------------------------------------
    @property
    def lock(self) -> Any:
        """Held for every read or change of the simulated state."""
        return self.state.lock

    @property
    def sim_time(self) -> float:
        """Sim seconds since start."""
        return self.state.sim_time

    @property
    def dt(self) -> float:
        """Sim seconds per physics tick."""
        return self.state.dt

    @property
    def robot(self) -> SimRobot:
        """The robot in the house."""
        return self.state.robot

    @property
    def detector(self) -> Detector:
        """The head camera's detector."""
        return self.camera.detector

    @property
    def image_pub(self) -> Any:
        """The ``camera/image_raw`` publisher."""
        return self.camera.image_pub

    @property
    def info_pub(self) -> Any:
        """The ``camera/camera_info`` publisher."""
        return self.camera.info_pub

    @property
    def frames(self) -> int:
        """Camera images rendered and published."""
        return self.camera.frames

    @property
    def followers(self) -> dict[str, tuple[float, float]]:
        """Who follows the robot, with where it was when they began to."""
        return self.following.who

    @property
    def held(self) -> dict[str, str]:
        """What people carry for the robot: object -> holder."""
        return self.handovers.held

    @property
    def shown(self) -> tuple[str, ...]:
        """The tablet's buttons shown now."""
        return self.tablet.shown

    @property
    def gestures(self) -> GesturePlayer:
        """The gestures being played."""
        return self.gesture.player

    @property
    def head_pitch(self) -> float:
        """The head camera's pitch now (rad, up positive)."""
        return self.gesture.head_pitch

    def close(self) -> None:
        """Stop the people and the physics thread, and release the simulator (idempotent)."""
        self.physics.stop()
        if self.people is not None:
            self.people.shutdown()
            self.people = None
        self.physics.join()
        with self.state.lock:
            self.house.close()


def main(argv: Sequence[str] | None = None) -> int:
    """Console script ``gpsr_sim``."""
    return run("gpsr_sim", HouseSimNode, None if argv is None else list(argv))


if __name__ == "__main__":
    sys.exit(main())
