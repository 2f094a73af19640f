"""The Pepper-like robot's memory and matching-game library.

Pepper talks: ``say`` publishes on ``speech`` (the robot's bridge also speaks it into a WAV
through espeak-ng when installed). When it asks for the card it chose, it also points at it, at
the card's position in its own camera image (``gesture``). Its memory also holds the ``cmd_vel``
publisher and the buttons pressed on its chest tablet.
"""
from __future__ import annotations

import threading
import time
from typing import Any

from sim_robots.robots.memory_parts import Pointing, Speaking
from sim_robots.tasks.matching_game.library import MatchingGameLibrary
from sim_robots.tasks.matching_game.memory import RobotMemory
from sim_robots.tasks.matching_game.primitives import format_with_fields
from taig_core import ActionPrimitive as Action
from taig_core import BasePrimitiveLibrary, current_token


class PepperMemory(RobotMemory, Speaking, Pointing):
    """Memory of the Pepper-like robot (namespace ``/pepper`` unless the node says otherwise).

    Besides the camera, it speaks (``speech``), points (``gesture``), drives (``cmd_vel``) and
    records the buttons pressed on its tablet (``tablet/buttons``) — the topics of its profile.
    """

    ROBOT = "pepper"

    def _setup(self, node: Any) -> None:
        from geometry_msgs.msg import Twist
        from std_msgs.msg import String

        self._setup_voice(node)
        self._setup_pointing(node)
        self._twist = Twist
        self.cmd_vel_pub = node.create_publisher(Twist, self.profile.base.cmd_vel_topic, 10)
        self.buttons: list[str] = []
        self._buttons_lock = threading.Lock()
        node.create_subscription(String, self.profile.tablet.buttons_topic, self._on_button, 10)

    def _on_button(self, msg: Any) -> None:
        with self._buttons_lock:
            self.buttons.append(msg.data)

    def drive(self, vx: float = 0.0, vy: float = 0.0, wz: float = 0.0) -> None:
        """Command the holonomic base (robot frame, m/s and rad/s)."""
        msg = self._twist()
        msg.linear.x, msg.linear.y, msg.angular.z = float(vx), float(vy), float(wz)
        self.cmd_vel_pub.publish(msg)

    def drive_for(self, seconds: float, vx: float = 0.0, vy: float = 0.0,
                  wz: float = 0.0) -> None:
        """Drive with a constant twist for ``seconds`` (re-sent at 20 Hz), then stop.

        Halt aware: when the running call's cancel token (:func:`taig_core.current_token`)
        fires, the base is stopped at once."""
        if seconds < 0 or seconds > 60:
            raise ValueError(f"drive duration must be within 0..60 s, got {seconds}")
        token = current_token()
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.drive(vx, vy, wz)
            pause = min(0.05, max(0.0, end - time.monotonic()))
            if token is not None and token.wait(pause):
                break
            if token is None:
                time.sleep(pause)
        for _ in range(3):
            self.drive()


def initialize(memory: PepperMemory) -> None:
    """Pepper: wait for the head camera, keep its calibration, and stand still."""
    memory.wait_for_camera()
    memory.drive()


def say(memory: PepperMemory, text: Any) -> None:
    """Pepper: speak ``text`` aloud."""
    memory.speak(str(text))


def say_with_args(memory: PepperMemory, template: Any, *keys: Any) -> None:
    """Pepper: speak ``template`` with its ``{}`` slots filled from the named game fields,
    pointing at the card when the sentence names the one it chose (``next_card``)."""
    names = tuple(str(k) for k in keys)
    text = format_with_fields(memory.game, str(template), names)
    if "next_card" in names and memory.game.next_card is not None:
        memory.point_at_slot(memory.game.next_card)
    memory.speak(text)


class PepperGameLibrary(MatchingGameLibrary):
    """The Pepper-like robot's matching-game library."""

    def library_name(self) -> str:
        return "Pepper_Matching_Game_Library"

    def robot_action_primitives(self) -> list[Action]:
        return [
            Action("initialize", initialize, "Initialize Pepper",
                   "Connect to the head camera and keep its calibration."),
            Action("say", say, "Say", "Speak the text aloud."),
            Action("say_with_args", say_with_args, "Say With Args",
                   "Speak a template filled in with game fields."),
        ]


def drive_for(memory: PepperMemory, seconds: Any, vx: Any = 0.0, wz: Any = 0.0) -> None:
    """Pepper: drive with a constant twist (m/s forward, rad/s turning) for ``seconds``
    (at most 60); a halt stops the base at once (:meth:`PepperMemory.drive_for`)."""
    memory.drive_for(float(seconds), vx=float(vx), wz=float(wz))


class PepperDriveLibrary(BasePrimitiveLibrary):
    """Pepper's base as one primitive, ``drive_for seconds vx wz``: what the halt benchmarks
    (``benchmarks/halt_bench.py``) and the halt-over-ROS tests drive."""

    def library_name(self) -> str:
        return "Pepper_Drive_Library"

    def list_action_primitives(self) -> list[Action]:
        return [Action("drive_for", drive_for, "Drive For",
                       "Drive the base with a constant twist for some seconds.")]

    def list_conditional_primitives(self) -> list:
        return []
