"""The GPSR house's ROS endpoints: the one table the house simulator (``gpsr_sim``) serves and
the robot side (``RosGpsrWorld``) uses.

Every name is relative to the robot's namespace (its config's ``namespace``, ``/pepper`` for
the Pepper-like robot): ``odom`` is ``/pepper/odom``; only ``/clock`` is absolute, as ROS time
sources read it. The module's constants are the table with the default names; a robot's own
names come from its profile (:func:`robot_topics`: its speaker's topic, its buttons, its base
and camera topics), so every robot that has what GPSR needs (:func:`gpsr_needs`) plays it and no
module compares a robot's name.
JSON topics carry one typed message of :mod:`taig_interfaces_py.messages` in a wire envelope
(``payload``; read with :func:`taig_interfaces_py.wire.decode`); ``payload`` None is plain text
(or, for the ROS message types, the message itself).

QoS choices (presets of :mod:`taig_interfaces_py.names`, plus two for sensor streams here):

* ``cmd_vel`` and ``odom`` are a keep-last-10 reliable stream (:data:`STREAM`): a reader that is
  slow for a moment gets the newest, a twist is never silently lost on loopback;
* the camera image and its info keep only 2 (:data:`FRAMES`): an old picture is worth nothing;
* ``/clock`` is best effort, keep-last 1 (:data:`CLOCK_QOS`), as ROS simulators publish it;
* detections, speech, the tablet and gestures are reliable and volatile
  (:data:`~taig_interfaces_py.names.RELIABLE`): every utterance, touch and gesture counts;
* ``sim/house_truth`` is latched (:data:`~taig_interfaces_py.names.LATCHED_HISTORY`, keep-last
  20): a late referee gets the current truth at once, and one that is slow for a moment does not
  lose a change under the ones that follow it.

Design: one table module beside the task, after ``taig_interfaces_py.names`` (the model), and
not in ``names.ENDPOINTS``: these are the GPSR house's topics, not the TAIG nodes'.
"""
from __future__ import annotations

import posixpath
from dataclasses import dataclass, fields, replace

from sim_robots.robots.profiles import RobotProfile, profile, robot_names
from sim_robots.world.config import RobotConfig
from taig_interfaces_py import names
from taig_interfaces_py.messages import Detections, HouseTruth
from taig_interfaces_py.names import (
    LATCHED_HISTORY,
    RELIABLE,
    STRING,
    Endpoint,
    QosPreset,
)

STREAM = QosPreset("stream", "reliable", "volatile", 10)
"""Velocity commands and odometry: the newest counts, keep the last 10."""
FRAMES = QosPreset("frames", "reliable", "volatile", 2)
"""Camera images and their info: keep the last 2."""
CLOCK_QOS = QosPreset("clock", "best_effort", "volatile", 1)
"""The sim clock: only the newest counts (rclpy's time source reads ``/clock`` this way)."""

MAP_FRAME = "map"
"""The house frame: odometry poses and every position of the JSON messages are in it."""
BASE_FRAME = "base_link"
"""The robot base frame (odometry's child frame; ``cmd_vel`` is in it)."""

CMD_VEL = Endpoint(
    "cmd_vel", "topic", "geometry_msgs/msg/Twist", STREAM, None,
    "in: base velocity in the base frame (holonomic: linear.x, linear.y, angular.z; "
    "differential: linear.x, angular.z); the base stops 0.5 s (sim time) after the last one")
ODOM = Endpoint(
    "odom", "topic", "nav_msgs/msg/Odometry", STREAM, None,
    "out, 20 Hz of sim time: the base pose in the house frame (map) and its twist in "
    "base_link; stamps are sim time")
CAMERA_IMAGE = Endpoint(
    "camera/image_raw", "topic", "sensor_msgs/msg/Image", FRAMES, None,
    "out: the head camera (rgb8), rendered only while someone subscribes")
CAMERA_INFO = Endpoint(
    "camera/camera_info", "topic", "sensor_msgs/msg/CameraInfo", FRAMES, None,
    "out: the head camera's intrinsics, same stamp as its image")
DETECTIONS = Endpoint(
    "camera/detections", "topic", STRING, RELIABLE, Detections,
    "out, every detector frame (camera_rate): objects and people in the head camera's "
    "segmentation mask at the current pose (stand-in for the thesis's YOLO); never a name")
SPEECH = Endpoint(
    "speech", "topic", STRING, RELIABLE, None,
    "in: what the robot says, as plain text (the robot's speaker topic)")
SPEECH_TEXT = names.SPEECH_TEXT
"""out: what the robot hears (people's answers; the episode runner's commands come on it too):
the frame parser's input, the one endpoint of :mod:`taig_interfaces_py.names`."""
TABLET_SHOW = Endpoint(
    "tablet/show", "topic", STRING, RELIABLE, None,
    "in: the buttons the robot shows (on a tablet, or lit on a panel), a JSON list of labels "
    "([] hides them)")
TABLET_TOUCH = Endpoint(
    "tablet/touch", "topic", STRING, RELIABLE, None,
    "in: a touch by the operator, the label as plain text; a label not shown is refused with "
    "a warning")
TABLET_BUTTONS = Endpoint(
    "tablet/buttons", "topic", STRING, RELIABLE, None,
    "out: the label of a shown button that was pressed, as plain text")
GESTURE = Endpoint(
    "gesture", "topic", STRING, RELIABLE, None,
    'in: JSON {"gesture": "point", "target": [x, y, z]} (house frame), {"gesture": "rest"} '
    '(lower the arms), {"gesture": "head", "pitch": rad} (the head camera\'s pitch, up '
    'positive; detections follow it) or {"gesture": "head_init"}')
HOUSE_TRUTH = Endpoint(
    "sim/house_truth", "topic", STRING, LATCHED_HISTORY, HouseTruth,
    "out, latched, on every change: the house's ground truth FOR SCORING ONLY (no robot code "
    "reads it); referee.Truth via sim_robots.tasks.gpsr.truth_wire")
CLOCK = Endpoint(
    "/clock", "topic", "rosgraph_msgs/msg/Clock", CLOCK_QOS, None,
    "out, every physics tick (odom_rate per sim second): the sim time, for nodes run with "
    "use_sim_time:=true (parameter publish_clock; off when another simulator owns /clock)")
SNAPSHOT = Endpoint(
    "sim/snapshot", "service", "std_srvs/srv/Trigger", None, None,
    "write the top-down map with the robot's trail and the current camera view (PNGs) to the "
    "sim's snapshot_dir; the answer's message names the files")

HOUSE_ENDPOINTS: tuple[Endpoint, ...] = (
    CMD_VEL, ODOM, CAMERA_IMAGE, CAMERA_INFO, DETECTIONS, SPEECH, SPEECH_TEXT, TABLET_SHOW,
    TABLET_TOUCH, TABLET_BUTTONS, GESTURE, HOUSE_TRUTH, CLOCK, SNAPSHOT,
)
"""Every endpoint of the house simulator, for documentation and checks."""


@dataclass(frozen=True)
class RobotTopics:
    """The house's endpoints for one robot, under its ``namespace`` (names from its profile;
    the roles are the module's constants: ``speech`` is :data:`SPEECH` renamed, ``buttons_show``
    :data:`TABLET_SHOW`, ...)."""

    namespace: str
    cmd_vel: Endpoint
    odom: Endpoint
    camera_image: Endpoint
    camera_info: Endpoint
    detections: Endpoint
    speech: Endpoint
    speech_text: Endpoint
    buttons_show: Endpoint
    buttons_press: Endpoint
    buttons_pressed: Endpoint
    gesture: Endpoint
    house_truth: Endpoint
    clock: Endpoint
    snapshot: Endpoint

    @property
    def endpoints(self) -> tuple[Endpoint, ...]:
        """Every endpoint, in the order of :data:`HOUSE_ENDPOINTS`."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name != "namespace")

    def resolve(self, endpoint: Endpoint) -> str:
        """The absolute name of ``endpoint`` under this robot's namespace."""
        return endpoint.resolve(self.namespace)


def gpsr_needs(robot: RobotProfile) -> list[str]:
    """What ``robot`` lacks to play GPSR in the house (empty: nothing): a moving base, a
    speaker, a head that pitches its camera, buttons for Stop Subtask, an arm that points."""
    missing = []
    if not robot.base.moves:
        missing.append("a moving base (a holonomic base or a differential one)")
    if robot.speaker is None:
        missing.append("a speaker")
    if robot.head is None or robot.head.pitch_joint is None:
        missing.append("a head that pitches its camera")
    if robot.buttons is None:
        missing.append("buttons for Stop Subtask")
    if robot.arm is None:
        missing.append("an arm that points")
    return missing


def gpsr_robots() -> tuple[str, ...]:
    """The registered robots that can play GPSR, in registration order."""
    return tuple(name for name in robot_names() if not gpsr_needs(profile(name)))


def gpsr_robot(name: str = "", namespace: str = "") -> RobotConfig:
    """The config of the robot that plays GPSR: ``name``'s when given; else the robot whose
    configured namespace ends ``namespace`` (``/pepper``, or a test's ``/t1/pepper``); else the
    first robot that can play it (:func:`gpsr_robots`). ValueError names what a robot lacks, or
    the robots there are."""
    if not name.strip():
        ns = "/" + namespace.strip("/")
        by_namespace = [n for n in robot_names()
                        if (ns + "/").endswith(RobotConfig.load(n).namespace.rstrip("/") + "/")]
        playable = gpsr_robots()
        if by_namespace:
            name = by_namespace[0]
        elif playable:
            name = playable[0]
        else:
            raise ValueError("no registered robot can play GPSR")
    config = RobotConfig.load(name.strip())
    missing = gpsr_needs(config.profile)
    if missing:
        lacks = ", no ".join(m.removeprefix("a ").removeprefix("an ") for m in missing)
        raise ValueError(f"robot {config.robot!r} cannot play GPSR in the house: it has no "
                         f"{lacks} (robots that can: {', '.join(gpsr_robots()) or 'none'})")
    return config


def robot_topics(robot: RobotProfile, namespace: str) -> RobotTopics:
    """The house's endpoints with ``robot``'s own names, under ``namespace``; ValueError when
    the robot cannot play GPSR (:func:`gpsr_needs`)."""
    missing = gpsr_needs(robot)
    if missing:
        raise ValueError(f"robot {robot.name!r} cannot play GPSR: it has no {', '.join(missing)}")
    image, info = robot.camera_topics
    buttons = robot.buttons

    def named(endpoint: Endpoint, name: str) -> Endpoint:
        return endpoint if endpoint.name == name else replace(endpoint, name=name)

    return RobotTopics(
        namespace="/" + namespace.strip("/"),
        cmd_vel=named(CMD_VEL, robot.base.cmd_vel_topic),
        odom=named(ODOM, robot.base.odom_topic),
        camera_image=named(CAMERA_IMAGE, image), camera_info=named(CAMERA_INFO, info),
        detections=named(DETECTIONS, posixpath.join(posixpath.dirname(image), "detections")),
        speech=named(SPEECH, robot.speaker.topic), speech_text=SPEECH_TEXT,
        buttons_show=named(TABLET_SHOW, buttons.show_topic),
        buttons_press=named(TABLET_TOUCH, buttons.press_topic),
        buttons_pressed=named(TABLET_BUTTONS, buttons.pressed_topic),
        gesture=named(GESTURE, robot.arm.gesture_topic),
        house_truth=HOUSE_TRUTH, clock=CLOCK, snapshot=SNAPSHOT)


def topics_of(config: RobotConfig) -> RobotTopics:
    """The house's endpoints of the robot ``config`` configures, under its namespace."""
    return robot_topics(config.profile, config.namespace)
