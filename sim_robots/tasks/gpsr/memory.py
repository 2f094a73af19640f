"""The GPSR memory object: what the thesis's GPSR primitives read and write (thesis §4.2).

:class:`GpsrMemory` holds the world interface (:class:`~sim_robots.tasks.gpsr.world_api.GpsrWorld`),
the arena (the language front end's :class:`~sim_robots.tasks.gpsr.language.arena.Arena`), the graph store
``load_gpsr_by_frame`` looks subtask graphs up in, and the task state: the last frame heard, the
current subtask, the ``say_args`` the templates are filled from, the counter, the destinations,
and what the last search found.

Frames arrive through :meth:`GpsrMemory.hear`, from whatever thread the speech front end
delivers on (the ``speech/frame`` subscription under ROS, the fake world's replies in tests);
the fields the conditions poll are guarded by one lock.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any

from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.tasks.gpsr.world_api import GpsrWorld, SeenObject, SeenPerson
from taig_core import BaseMemory
from taig_interfaces_py import Frame


@dataclass
class Subtask:
    """The command being served: its frame name, its parameters, and its route."""

    frame: str
    parameters: dict[str, str]
    destinations: list[str] = field(default_factory=list)
    next_destination: int = 0


class GpsrMemory(BaseMemory):
    """Memory of the GPSR task (see the module doc)."""

    def __init__(self, world: GpsrWorld, arena: Arena, store: Any,
                 frame_titles: dict[str, str] | None = None,
                 start: str = "designated_start") -> None:
        super().__init__()
        self.world = world
        self.arena = arena
        self.store = store
        """Where ``load_gpsr_by_frame`` finds subtask graphs (``exists(name)``)."""
        self.frame_titles = dict(frame_titles or {})
        """Each command frame's title in words (what the robot says it understood)."""
        self.start = start
        """The map location the robot returns to between commands."""
        self._lock = threading.Lock()
        self.frameset: str | None = None
        self._frame: Frame | None = None
        self.last_question_frame: Frame | None = None
        self.subtask: Subtask | None = None
        self.say_args: list[Any] = []
        self.said: list[str] = []
        self.counter = 0
        self.place: str | None = None
        """The place the robot last went to by name, None at the start position."""
        self.found_objects: list[SeenObject] = []
        self.found_people: list[SeenPerson] = []
        self.persons_of_interest: list[SeenPerson] = []
        self.helper: SeenPerson | None = None
        self.extreme: SeenObject | None = None
        self.count: int | None = None
        self.learned_name: str | None = None
        self.human_attr: str | None = None
        self.answer: str | None = None
        self.followed: bool = False
        """Whether the last person followed (``follow_person``) stopped where the command said."""
        self.buttons: tuple[str, ...] = ()

    def memory_name(self) -> str:
        return "gpsr_memory"

    # --- speech ------------------------------------------------------------------------------
    def hear(self, frame: Frame) -> None:
        """A frame heard while listening (any thread); ignored when not listening."""
        with self._lock:
            if self.frameset is not None:
                self._frame = frame

    def begin_listening(self, frameset: str) -> None:
        """Forget the last frame and listen in ``frameset``."""
        with self._lock:
            self._frame = None
            self.frameset = frameset
        self.world.listen(frameset, self.hear)

    @property
    def frame(self) -> Frame | None:
        """The frame heard since listening last began, or None."""
        with self._lock:
            return self._frame

    # --- subtask state -------------------------------------------------------------------------
    def clear_subtask(self) -> None:
        """Forget everything of the subtask just served (``clear_subtask_info``)."""
        self.subtask = None
        self.say_args = []
        self.found_objects, self.found_people, self.persons_of_interest = [], [], []
        self.helper = self.extreme = None
        self.count = None
        self.learned_name = self.human_attr = self.answer = None
        self.followed = False
        self.clear_queued_ig()
