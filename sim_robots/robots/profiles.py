"""Robot profiles: everything that differs between the simulated robots, one entry per robot.

A :class:`RobotProfile` says what a robot *is* — its model builder, the link its camera sits on,
how its base moves, how it talks (a speaker, a screen, or both), the arm that points and the
gesture it makes while talking, its head (the joint that pitches its camera, and where the
camera is), the buttons an operator presses, the topics of each of these, and the classes of its
memory and primitive library. The robot's YAML file (``config/sim/<name>.yaml``, loaded as
:class:`~sim_robots.world.config.RobotConfig`) gives the numbers an operator tunes: the camera's
resolution, field of view (hence intrinsics), encoding and rate, the base pose and the rest
joints. World, bridge, config loader, human partner, game runner, demo and the GPSR house all
ask :func:`profile` and never branch on a robot's name; a name nobody registered is an
:class:`UnknownRobotError`.

Design (GPSR's use of the head and buttons: docs/decisions/gpsr-on-any-robot.md): one frozen
dataclass per robot, registered here by the robot's ``profile.py``, over
(a) subclasses of a robot base class with overridable hooks, or (b) everything in YAML.
Subclasses spread one robot over the world, the bridge and the partner; YAML cannot hold the
model builder or the kinematics. The camera's numbers stay in YAML, as a real camera's
calibration file does in ROS: they change (a rate, a resolution) without code;
:attr:`RobotConfig.profile <sim_robots.world.config.RobotConfig.profile>` joins the two. The
memory and library are named as ``module:Class`` strings, as the primitive server's parameters
take them, so reading a profile imports neither rclpy nor the game.
Adding a robot is a folder ``sim_robots/robots/<name>/``: ``model.py`` (its body), a solver
in :mod:`sim_robots.robots.pointing` if it points, ``profile.py`` with one :func:`register`
call, and one import line in :mod:`sim_robots.robots`; then a memory and library module for
each task it plays and a YAML file (docs/recipes.md).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sim_robots.robots.gestures import Gesture
from sim_robots.robots.pointing import PanTiltPointer, ShoulderElbowPointer
from taig_core import import_object

Pose = dict[str, float]


class UnknownRobotError(ValueError):
    """A robot name that no profile was registered for."""


BASE_KINDS = ("fixed", "holonomic", "differential")
"""fixed: no cmd_vel; holonomic: linear.x, linear.y and angular.z; differential: linear.x and
angular.z (linear.y is ignored, as a differential-drive controller does)."""


@dataclass(frozen=True)
class Base:
    """How the robot's base moves, the topic that moves it and the one its odometry
    (nav_msgs/Odometry: pose and the twist the simulated base really has) goes out on; both
    None for a fixed base."""

    kind: str
    cmd_vel_topic: str | None = "cmd_vel"
    odom_topic: str | None = "odom"

    def __post_init__(self) -> None:
        if self.kind not in BASE_KINDS:
            raise ValueError(f"base kind must be one of {', '.join(BASE_KINDS)}, "
                             f"got {self.kind!r}")
        fixed = self.kind == "fixed"
        if fixed != (self.cmd_vel_topic is None) or fixed != (self.odom_topic is None):
            raise ValueError("a fixed base has no cmd_vel or odom topic and a moving base "
                             "needs both")

    @property
    def moves(self) -> bool:
        """Whether the base takes velocity commands."""
        return self.kind != "fixed"


@dataclass(frozen=True)
class Speaker:
    """A speaker: text on ``topic`` (std_msgs/String) is spoken with espeak-ng's
    ``espeak_voice``; ``gesture`` gives the arm movement that goes with a sentence."""

    topic: str
    espeak_voice: str = "en"
    gesture: Callable[[str, Pose], Gesture] | None = None


@dataclass(frozen=True)
class Screen:
    """A screen on ``link``: text on ``text_topic`` (std_msgs/String) and the rendered picture
    on ``image_topic`` (sensor_msgs/Image); the picture sits at ``offset`` in the link, facing
    its +x axis, ``half_size`` (m) wide and high."""

    link: str
    offset: tuple[float, float, float]
    half_size: tuple[float, float]
    text_topic: str = "display/text"
    image_topic: str = "display/image"


@dataclass(frozen=True)
class Tablet:
    """A touch screen with buttons: a touch arrives on ``touch_topic`` and the pressed button
    is published on ``buttons_topic``; the buttons come from the robot's YAML
    (``tablet_buttons``)."""

    touch_topic: str = "tablet/touch"
    buttons_topic: str = "tablet/buttons"
    default_buttons: tuple[str, ...] = ("yes", "no")


@dataclass(frozen=True)
class Buttons:
    """Labelled buttons an operator presses (a tablet's, or a panel's): the labels the robot
    offers arrive on ``show_topic`` (a JSON list), a press by the operator on ``press_topic``
    (the label), and a press of an offered button goes out on ``pressed_topic`` (the label).
    A task's "stop" button (GPSR's Stop Subtask) is one of them."""

    show_topic: str
    press_topic: str
    pressed_topic: str


@dataclass(frozen=True)
class Head:
    """The head that carries the camera: ``pitch_joint`` tilts it (None: it does not tilt),
    ``yaw_joint`` turns it (None: it does not turn). The joint's angle for a camera pitch
    (rad, up positive) is ``pitch_sign * (pitch - pitch_at_zero)``: ``pitch_sign`` -1 for a
    joint whose positive angle looks down, ``pitch_at_zero`` the camera's pitch with the joint
    at zero. ``pitch_range`` is the camera pitch (low, high) the head reaches. The camera is
    ``camera_height`` m above the floor and, for a task's detector, ``camera_ahead`` m ahead of
    the base centre (where none of the robot's own body is in its view)."""

    pitch_joint: str | None
    yaw_joint: str | None
    camera_height: float
    camera_ahead: float = 0.0
    pitch_sign: float = -1.0
    pitch_at_zero: float = 0.0
    pitch_range: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        if self.pitch_sign not in (-1.0, 1.0):
            raise ValueError(f"head pitch_sign must be 1 or -1, got {self.pitch_sign!r}")
        low, high = self.pitch_range
        if not low <= high:
            raise ValueError(f"head pitch_range must be (low, high), got {self.pitch_range}")
        if self.pitch_joint is None and low != high:
            raise ValueError("a head without a pitch joint has one pitch (low == high)")
        if not self.camera_height > 0:
            raise ValueError(f"head camera_height must be positive, got {self.camera_height}")

    def pitch_joint_angle(self, pitch: float) -> float:
        """The pitch joint's angle (rad) that puts the camera at ``pitch`` (rad, up positive)."""
        return self.pitch_sign * (pitch - self.pitch_at_zero)


@dataclass(frozen=True)
class Arm:
    """The arm that points: its solver (:mod:`sim_robots.robots.pointing`), the topic of pointing
    commands (std_msgs/String JSON ``{"gesture": "point", "pixel": [u, v]}``) and the joints of
    every arm (``rest_joints``), which a rest gesture puts back to the robot's rest pose."""

    pointer: ShoulderElbowPointer | PanTiltPointer
    gesture_topic: str = "gesture"
    rest_joints: tuple[str, ...] = ()


@dataclass(frozen=True)
class RobotProfile:
    """One robot: see the module docstring. ``name`` is the registry key, the ``robot``
    parameter of the nodes, the default namespace and the YAML file's name."""

    name: str
    title: str
    model: Callable[[], str]
    camera_link: str
    base: Base
    library: str
    memory: str
    speaker: Speaker | None = None
    screen: Screen | None = None
    tablet: Tablet | None = None
    arm: Arm | None = None
    head: Head | None = None
    buttons: Buttons | None = None
    joint_command_topic: str | None = None
    camera_topics: tuple[str, str] = ("camera/image_raw", "camera/camera_info")
    joint_states_topic: str = "joint_states"

    def __post_init__(self) -> None:
        if self.speaker is None and self.screen is None:
            raise ValueError(f"robot {self.name!r} needs a speaker or a screen to talk with")

    @property
    def talk_topic(self) -> str:
        """Where the robot's words go (std_msgs/String): its speaker's topic, else its screen's
        text topic. A partner listens here."""
        return self.speaker.topic if self.speaker is not None else self.screen.text_topic

    def make_library(self) -> Any:
        """A new instance of the robot's matching-game library (imports its module)."""
        return import_object(self.library)()

    def topics(self) -> dict[str, str]:
        """Every robot topic the bridge serves, by role (relative to the robot's namespace)."""
        roles = {"camera_image": self.camera_topics[0], "camera_info": self.camera_topics[1],
                 "joint_states": self.joint_states_topic}
        optional = {
            "cmd_vel": self.base.cmd_vel_topic,
            "odom": self.base.odom_topic,
            "speaker": self.speaker and self.speaker.topic,
            "display_text": self.screen and self.screen.text_topic,
            "display_image": self.screen and self.screen.image_topic,
            "tablet_touch": self.tablet and self.tablet.touch_topic,
            "tablet_buttons": self.tablet and self.tablet.buttons_topic,
            "gesture": self.arm and self.arm.gesture_topic,
            "joint_command": self.joint_command_topic,
        }
        return {**roles, **{role: name for role, name in optional.items() if name}}


_PROFILES: dict[str, RobotProfile] = {}


def register(robot: RobotProfile) -> RobotProfile:
    """Add ``robot`` to the registry; a name registered twice is a ``ValueError``."""
    if robot.name in _PROFILES:
        raise ValueError(f"robot {robot.name!r} is already registered")
    _PROFILES[robot.name] = robot
    return robot


def profile(name: str) -> RobotProfile:
    """The profile of robot ``name``; :class:`UnknownRobotError` names the known robots."""
    try:
        return _PROFILES[name]
    except (KeyError, TypeError):
        what = f"unknown robot {name!r}" if name else "no robot given"
        raise UnknownRobotError(f"{what}; known robots: {', '.join(_PROFILES)}") from None


def robot_names() -> tuple[str, ...]:
    """The registered robots, in registration order (the demo plays them in this order)."""
    return tuple(_PROFILES)
