"""An in-process house for the GPSR primitives' tests: no simulator, no ROS.

:class:`FakeWorld` implements :class:`~sim_robots.gpsr_task.world_api.GpsrWorld` over plain
records: the arena's rooms and locations, :class:`FakeObject` and :class:`FakePerson` placed at
map locations, and an operator who speaks the commands (``operator``) in order and answers
the robot's other questions at the start (``operator_replies``, e.g. where a person is). Moving is instant (a fired
token stops it before it starts); a scan sees everything in the robot's room. Whoever the robot
listens to answers at once: the operator at the start position, else the first person in the
room (a person scripted ``answers=False`` never answers; ``helpful=False`` says no). A person
who says yes follows the robot on its next move (guided, or carrying the object).

Speech is parsed as the robot's front end parses it: :class:`~sim_robots.gpsr.parser.FrameParser`
for the command and dialogue framesets, :func:`~sim_robots.gpsr_task.primitives.location_frame`
for ``location``. A reply may also be given as a ready :class:`Frame`.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from sim_robots.gpsr.arena import Arena, normalise
from sim_robots.gpsr.parser import FrameParser
from sim_robots.gpsr_task.primitives import DESIGNATED_START as START
from sim_robots.gpsr_task.primitives import location_frame
from sim_robots.gpsr_task.scenario import Person
from sim_robots.gpsr_task.world_api import Position, Scan, SeenObject, SeenPerson
from taig_core import CancelToken
from taig_interfaces_py import Frame


@dataclass
class FakeObject:
    """An object lying at a map location."""

    name: str
    category: str
    location: str
    size: tuple[float, float, float] = (0.07, 0.07, 0.12)
    mass: float = 0.3
    position: Position = (0.0, 0.0, 0.0)


@dataclass
class FakePerson:
    """A person at a map location, with what a detector reads and how they answer."""

    name: str
    gender: str
    location: str
    pose: str = "standing"
    gesture: str | None = None
    shirt_colour: str = "blue"
    helpful: bool = True
    answers: bool = True
    question: str | None = None
    position: Position = (0.0, 0.0, 0.0)

    @classmethod
    def of(cls, person: Person) -> FakePerson:
        """The scenario's ``person`` at their beacon, as the dialogue rules know them."""
        return cls(person.name, person.gender, person.location, person.pose, person.gesture,
                   person.shirt, person.helpful, person.answers)

    def answer(self, frameset: str) -> str | None:
        """What this person says when the robot, listening in ``frameset``, asks them (None:
        no answer): yes or no by ``helpful``, their name, their scripted question; nothing at
        all when scripted ``answers=False``. The one dialogue rule of the fake world and the
        simulated house's people (:mod:`sim_robots.gpsr_task.people_node`)."""
        if not self.answers:
            return None
        if frameset == "yesno":
            return "yes" if self.helpful else "no"
        if frameset == "names":
            return f"my name is {self.name}"
        if frameset == "questions":
            return self.question
        return None

    def follows(self, frameset: str) -> bool:
        """True when answering in ``frameset`` means agreeing to follow the robot."""
        return frameset == "yesno" and self.answers and self.helpful


@dataclass
class FakeWorld:
    """The house (see the module doc)."""

    arena: Arena
    parser: FrameParser | None = None
    objects: list[FakeObject] = field(default_factory=list)
    people: list[FakePerson] = field(default_factory=list)
    operator: list[str | Frame] = field(default_factory=list)
    operator_replies: list[str | Frame] = field(default_factory=list)
    start_room: str = "corridor"
    place: str = START
    said: list[str] = field(default_factory=list)
    path: list[str] = field(default_factory=list)
    pointed: list[Position] = field(default_factory=list)
    shown: tuple[str, ...] = ()
    pressed: set[str] = field(default_factory=set)
    followers: list[FakePerson] = field(default_factory=list)
    on_say: Callable[[str], None] | None = None

    # --- map ---------------------------------------------------------------------------------
    def _room_of(self, place: str) -> str | None:
        if place.lower() == START:
            return self.start_room
        key = normalise(place)
        room = next((r for r in self.arena.rooms if normalise(r) == key), None)
        if room is not None:
            return room
        location = self.arena.location(place)
        return location.room if location is not None else None

    def knows(self, place: str) -> bool:
        return self._room_of(place) is not None

    def current_room(self) -> str:
        room = self._room_of(self.place)
        assert room is not None  # only known places are ever entered
        return room

    # --- abilities ---------------------------------------------------------------------------
    def say(self, text: str) -> None:
        self.said.append(text)
        if self.on_say is not None:
            self.on_say(text)

    def go_to(self, place: str, *, token: CancelToken | None) -> bool:
        if token is not None and token.cancelled:
            return False
        if not self.knows(place):
            return False
        self.place = place
        self.path.append(place)
        location = self.arena.location(place)
        for person in self.followers:
            person.location = location.name if location is not None else place
        self.followers = []
        return True

    def scan(self, *, token: CancelToken | None) -> Scan:
        room = self.current_room()
        here = [o for o in self.objects if self._room_of(o.location) == room]
        people = [p for p in self.people if self._room_of(p.location) == room]
        return Scan(room=room, objects=tuple(
            SeenObject(o.name, o.category, o.location, o.position, o.size, o.mass) for o in here),
            people=tuple(SeenPerson(p.gender, p.pose, p.gesture, p.shirt_colour, p.position,
                                    p.location, key=p.name) for p in people))

    def approach(self, position: Position, *, token: CancelToken | None) -> bool:
        return not (token is not None and token.cancelled)

    def point_at(self, position: Position) -> None:
        self.pointed.append(position)

    def lower_arms(self) -> None:
        """Nothing to lower in a fake."""

    def init_head(self) -> None:
        """No head in a fake."""

    def show_buttons(self, labels: Sequence[str]) -> None:
        self.shown = tuple(labels)
        self.pressed = set()

    def pressed_buttons(self) -> frozenset[str]:
        return frozenset(self.pressed & set(self.shown))

    def press(self, label: str) -> None:
        """The operator presses a tablet button (ignored unless it is shown)."""
        if label in self.shown:
            self.pressed.add(label)

    # --- dialogue ----------------------------------------------------------------------------
    def listen(self, frameset: str, deliver: Callable[[Frame], None]) -> None:
        reply = self._reply(frameset)
        if reply is not None:
            deliver(reply if isinstance(reply, Frame) else self.parse(reply, frameset))

    def parse(self, text: str, frameset: str) -> Frame:
        """``text`` as the robot's front end hears it in ``frameset``."""
        if frameset == "location":
            return location_frame(self.arena, text)
        if self.parser is None:
            raise ValueError(f"FakeWorld has no FrameParser to parse {text!r}; give one, or "
                             "script the reply as a Frame")
        return self.parser.parse(text, frameset)

    def _reply(self, frameset: str) -> str | Frame | None:
        if self.place.lower() == START:
            queue = self.operator if frameset == "gpsr" else self.operator_replies
            return queue.pop(0) if queue else None
        person = next(iter(self.present()), None)
        if person is None:
            return None
        if person.follows(frameset):
            self.followers.append(person)
        return person.answer(frameset)

    def present(self) -> Iterable[FakePerson]:
        """The people in the robot's room, those at its location first."""
        room = self.current_room()
        here = [p for p in self.people if self._room_of(p.location) == room]
        return sorted(here, key=lambda p: normalise(p.location) != normalise(self.place))
