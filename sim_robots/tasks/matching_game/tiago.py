"""The TIAGo-like robot's memory and matching-game library.

TIAGo talks through its speaker: ``say`` publishes on ``tts`` (the robot's bridge speaks it
into a WAV with espeak-ng's ``en-us+f3`` voice when installed). It rests with its torso down,
its head level and its arm tucked, so ``initialize`` first raises the torso and tilts the head
at the table over ``joint_command``, and waits until the joints are there and a camera image
was taken from there: the board is calibrated from that view. Its arm points through the
bridge's ``gesture`` topic, but not during the game: from behind and below the head camera
the outstretched arm would cover the near row of cards while the partner turns one over.
"""
from __future__ import annotations

import time
from typing import Any

from sim_robots.robots.memory_parts import JointCommanding, Speaking
from sim_robots.tasks.matching_game.library import MatchingGameLibrary
from sim_robots.tasks.matching_game.memory import RobotMemory
from sim_robots.tasks.matching_game.primitives import format_with_fields
from taig_core import ActionPrimitive as Action

LOOK_AT_TABLE = {"torso_lift_joint": 0.20, "head_1_joint": 0.0, "head_2_joint": 0.84,
                 "arm_1_joint": 0.2, "arm_2_joint": 1.45, "arm_3_joint": 0.0,
                 "arm_4_joint": 0.0}
"""Torso raised, head tilted down at the board, arm tucked down by the side."""
JOINT_TOLERANCE = 0.02
"""A joint is "there" within this (rad or m) of its target."""


class TiagoMemory(RobotMemory, Speaking, JointCommanding):
    """Memory of the TIAGo-like robot (namespace ``/tiago`` unless the node says otherwise).

    Besides the camera (400x300 rgba8), it speaks (``tts``) and commands joints
    (``joint_command``) — the topics of its profile.
    """

    ROBOT = "tiago"

    def _setup(self, node: Any) -> None:
        self._setup_voice(node)
        self._setup_joint_command(node)

    def move_joints(self, targets: dict[str, float], timeout: float | None = None,
                    period: float = 0.05) -> None:
        """Command ``targets`` and wait (polling ``joint_states`` every ``period``) until every
        joint is within :data:`JOINT_TOLERANCE`; :class:`TimeoutError` after ``timeout``
        (default: the memory's frame timeout), naming the joints that did not get there."""
        timeout = self.frame_timeout if timeout is None else timeout
        deadline = time.monotonic() + timeout
        while True:
            self.command_joints(targets)
            with self._lock:
                positions = dict(self.joint_positions)
            off = [name for name, goal in targets.items()
                   if name not in positions or abs(positions[name] - goal) > JOINT_TOLERANCE]
            if not off:
                return
            if time.monotonic() >= deadline:
                raise TimeoutError(f"{', '.join(off)} did not reach the target within "
                                   f"{timeout:.1f} s")
            time.sleep(period)


def initialize(memory: TiagoMemory) -> None:
    """TIAGo: raise the torso and look at the table, then keep the camera's calibration and
    wait for an image taken from there (the board is calibrated from it)."""
    memory.move_joints(LOOK_AT_TABLE)
    memory.wait_for_camera()
    memory.latest_frame(newer_than=memory.now())


def say(memory: TiagoMemory, text: Any) -> None:
    """TIAGo: speak ``text`` through the speaker."""
    memory.speak(str(text))


def say_with_args(memory: TiagoMemory, template: Any, *keys: Any) -> None:
    """TIAGo: speak ``template`` with its ``{}`` slots filled from the named game fields."""
    memory.speak(format_with_fields(memory.game, str(template), tuple(str(k) for k in keys)))


class TiagoGameLibrary(MatchingGameLibrary):
    """The TIAGo-like robot's matching-game library."""

    def library_name(self) -> str:
        return "Tiago_Matching_Game_Library"

    def robot_action_primitives(self) -> list[Action]:
        return [
            Action("initialize", initialize, "Initialize TIAGo",
                   "Raise the torso, look at the table, keep the head camera's calibration."),
            Action("say", say, "Say", "Speak the text through the speaker."),
            Action("say_with_args", say_with_args, "Say With Args",
                   "Speak a template filled in with game fields."),
        ]
