"""The tidy-up task's primitives and memory.

The primitives talk to ``memory.room``, any object with ``floor() -> list[str]`` and
``put_away(item)``: here :class:`FakeRoom`; a robot would give a body of its own (as
``sim_robots/tasks/search_and_deliver/pepper.py`` does for its task).
"""
from __future__ import annotations

from taig_core import ActionPrimitive as Action
from taig_core import BaseMemory, BasePrimitiveLibrary
from taig_core import ConditionalPrimitive as Cond


class FakeRoom:
    """Items on a floor and a box to put them in."""

    def __init__(self, items: tuple[str, ...] = ("cup", "ball", "book")) -> None:
        self._floor = list(items)
        self.box: list[str] = []

    def floor(self) -> list[str]:
        return list(self._floor)

    def put_away(self, item: str) -> None:
        if item not in self._floor:
            raise ValueError(f"no {item!r} on the floor (there are: {', '.join(self._floor)})")
        self._floor.remove(item)
        self.box.append(item)


class TidyMemory(BaseMemory):
    """The task's state: the room, and what the robot said."""

    def __init__(self, room: FakeRoom | None = None) -> None:
        super().__init__()
        self.room = room or FakeRoom()
        self.said: list[str] = []

    def memory_name(self) -> str:
        return "Tidy_Memory"


class TidyLibrary(BasePrimitiveLibrary):
    """``put_away_next`` (returns the item), ``say text``, ``report`` and ``floor_clear``."""

    def library_name(self) -> str:
        return "Tidy_Library"

    def list_action_primitives(self) -> list[Action]:
        return [Action("put_away_next", put_away_next, "Put away next",
                       "Put the first item on the floor into the box."),
                Action("say", say, "Say", "Say a sentence."),
                Action("report", report, "Report", "What is in the box and what was said.")]

    def list_conditional_primitives(self) -> list[Cond]:
        return [Cond("floor_clear", floor_clear, "Floor clear", "Nothing is left on the floor.")]


def put_away_next(memory: TidyMemory) -> str:
    item = memory.room.floor()[0]
    memory.room.put_away(item)
    return item


def say(memory: TidyMemory, text: str) -> None:
    memory.said.append(text)


def report(memory: TidyMemory) -> dict:
    return {"box": memory.room.box, "floor": memory.room.floor(), "said": memory.said}


def floor_clear(memory: TidyMemory) -> bool:
    return not memory.room.floor()
