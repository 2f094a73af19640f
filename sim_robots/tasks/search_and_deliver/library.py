"""The search-and-deliver-message task of thesis §5.2 (Figure 5.2's nine primitives).

The primitives talk to ``memory.robot``, any object with ``rotate(direction, radians)``,
``move_forward(meters)``, ``say(text)`` and ``human_visible() -> bool``: the simulated Pepper-like
robot, or :class:`FakeRobot` (a turntable with a person at a fixed bearing) for tests and the
core demo. Arguments arrive as text from dialogue, so the functions convert them.
"""
from __future__ import annotations

import math
import time
from typing import Any

from taig_core import ActionPrimitive as Action
from taig_core import BaseMemory, BasePrimitiveLibrary
from taig_core import ConditionalPrimitive as Cond

NUMBER_WORDS = {"zero": 0.0, "half a": 0.5, "a": 1.0, "one": 1.0, "two": 2.0, "three": 3.0,
                "four": 4.0, "five": 5.0, "six": 6.0, "seven": 7.0, "eight": 8.0, "nine": 9.0,
                "ten": 10.0}
_NUMBER = r"(?:[0-9]*\.?[0-9]+|" + "|".join(NUMBER_WORDS) + ")"


def to_number(text: Any) -> float:
    """``"0.78"`` -> 0.78, ``"one"`` -> 1.0; a clear error otherwise."""
    if isinstance(text, (int, float)):
        return float(text)
    word = str(text).strip().lower()
    if word in NUMBER_WORDS:
        return NUMBER_WORDS[word]
    try:
        return float(word)
    except ValueError:
        raise ValueError(f"'{text}' is not a number") from None


class FakeRobot:
    """A robot on a turntable: it sees a person within ``fov`` radians of ``person_bearing``."""

    def __init__(self, person_bearing: float = 2.0, fov: float = 0.6) -> None:
        self.heading = 0.0
        self.position = 0.0
        self.person_bearing = person_bearing
        self.fov = fov
        self.said: list[str] = []

    def rotate(self, direction: str, radians: float) -> None:
        sign = 1.0 if direction.lower() == "left" else -1.0
        self.heading = (self.heading + sign * radians) % (2 * math.pi)

    def move_forward(self, meters: float) -> None:
        self.position += meters

    def say(self, text: str) -> None:
        self.said.append(text)

    def human_visible(self) -> bool:
        delta = (self.heading - self.person_bearing + math.pi) % (2 * math.pi) - math.pi
        return abs(delta) <= self.fov / 2


class SearchAndDeliverMemory(BaseMemory):
    """The robot, whether the person was found, and the meeting to remind them of."""

    def __init__(self, robot: Any = None, meeting_time: str = "3 pm") -> None:
        super().__init__()
        self.robot = robot if robot is not None else FakeRobot()
        self.person_found = False
        self.meeting_time = meeting_time

    def memory_name(self) -> str:
        return "Search_And_Deliver_Memory"


class SearchAndDeliverLibrary(BasePrimitiveLibrary):
    """Figure 5.2: seven actions and two conditions with their interactive metadata."""

    def library_name(self) -> str:
        return "Search_And_Deliver_Library"

    def list_action_primitives(self) -> list[Action]:
        return [
            Action("say", self.say, "Say", "Say the given text out loud.",
                   match_re_or_fn=r"^say (.+)", argparse_re_or_fn=r"^say (.+)",
                   parsed_description=lambda a: "say '%s'" % a[0]),
            Action("rotate", self.rotate, "Rotate", "Rotate in place by an angle in radians.",
                   match_re_or_fn=r"rotate (right|left) " + _NUMBER + r" radians?",
                   argparse_re_or_fn=r"rotate (right|left) (" + _NUMBER + r") radians?",
                   parsed_description=lambda a: "rotate %s %s radians" % (a[0], a[1])),
            Action("mark_person_found", self.mark_person_found, "Person Found",
                   "Remember that the person has been found.",
                   match_re_or_fn=r"mark person (?:as )?found",
                   parsed_description=lambda a: "mark person as found"),
            Action("move_forward", self.move_forward, "Move Forward",
                   "Move forward by a distance in meters.",
                   match_re_or_fn=r"move forward " + _NUMBER + r" meters?",
                   argparse_re_or_fn=r"move forward (" + _NUMBER + r") meters?",
                   parsed_description=lambda a: "move forward %s meters" % a[0]),
            Action("what_time", self.what_time, "What Time", "Say the current time.",
                   match_re_or_fn=r".*what time.*",
                   parsed_description=lambda a: "what time is it?"),
            Action("when_meeting", self.when_meeting, "When Meeting",
                   "Say when the person's next meeting is.",
                   match_re_or_fn=r"when is my meeting|(?:state |say )?(?:the )?meeting time",
                   parsed_description=lambda a: "when is my meeting?"),
            Action("thank_you", self.thank_you, "Thank You", "Answer thanks politely.",
                   match_re_or_fn=r"thank(?:s| you)",
                   parsed_description=lambda a: "you are welcome"),
        ]

    def list_conditional_primitives(self) -> list[Cond]:
        return [
            Cond("person_found", self.is_done_searching, "Person Found",
                 "True once the person has been marked as found.",
                 match_re_or_fn=r"^person (?:is )?found$",
                 parsed_description=lambda a: "person found"),
            Cond("human_visible", self.is_human_visible, "Human Visible",
                 "True when a human is in the camera's view.",
                 match_re_or_fn=r".*human.*visible.*",
                 parsed_description=lambda a: "a human is visible"),
        ]

    @staticmethod
    def say(memory: SearchAndDeliverMemory, text: str) -> None:
        memory.robot.say(str(text))

    @staticmethod
    def rotate(memory: SearchAndDeliverMemory, direction: str, radians: Any) -> None:
        if str(direction).lower() not in ("left", "right"):
            raise ValueError(f"direction must be left or right, not {direction!r}")
        memory.robot.rotate(str(direction).lower(), to_number(radians))

    @staticmethod
    def mark_person_found(memory: SearchAndDeliverMemory) -> None:
        memory.person_found = True

    @staticmethod
    def move_forward(memory: SearchAndDeliverMemory, meters: Any) -> None:
        memory.robot.move_forward(to_number(meters))

    @staticmethod
    def what_time(memory: SearchAndDeliverMemory) -> None:
        memory.robot.say("Current time is " + time.strftime("%H:%M"))

    @staticmethod
    def when_meeting(memory: SearchAndDeliverMemory) -> None:
        memory.robot.say(f"Your meeting is at {memory.meeting_time}.")

    @staticmethod
    def thank_you(memory: SearchAndDeliverMemory) -> None:
        memory.robot.say("You are welcome")

    @staticmethod
    def is_done_searching(memory: SearchAndDeliverMemory) -> bool:
        return bool(memory.person_found)

    @staticmethod
    def is_human_visible(memory: SearchAndDeliverMemory) -> bool:
        return bool(memory.robot.human_visible())
