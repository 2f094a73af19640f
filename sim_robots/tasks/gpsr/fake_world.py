"""An in-process house for the GPSR primitives' tests: no simulator, no ROS.

:class:`FakeWorld` implements :class:`~sim_robots.tasks.gpsr.world_api.GpsrWorld` over plain
records: the arena's rooms and locations, :class:`FakeObject` and :class:`FakePerson` placed at
map locations, and an operator who speaks the commands (``operator``) in order and answers
the robot's other questions at the start (``operator_replies``, e.g. where a person is). Moving is instant (a fired
token stops it before it starts); a scan sees everything in the robot's room. Whoever the robot
addresses answers at once (:meth:`FakeWorld.speaker`): the operator at the start position, else
the person it approached last (:meth:`FakeWorld.approach_person`) while in its room, else the
first person at its location or in its room (a person scripted ``answers=False`` never answers;
``helpful=False`` says no). The fake has no geometry: no other viewpoints, no hearing range
(the PyBullet house's :class:`~sim_robots.tasks.gpsr.house_robot.HouseRobotWorld` has both). A person
who says yes follows the robot on its next move (guided, or carrying the object) — unless
the robot asked to follow *them* (:data:`LEAD_ME`, "I will follow you"): then they walk to the
place the robot named last (:func:`named_place`), and :meth:`FakeWorld.track_person` takes the
robot along behind them.

Carrying (the thesis's robot cannot pick things up; people carry for it): whoever says yes to
the robot takes up the object the robot named since it last listened (:func:`named_object`) —
a person only one lying in the robot's room, the operator one anywhere in the house (asked to
bring it, the operator knows where it is), else the operator's own object
(:data:`OPERATOR_OBJECT`, "take this object from me"). Carried objects go where their carrier
follows the robot. There the carrier gives them to the person the robot asks to take them
(:data:`HAND_OVER`: "please take it from my operator"), to the operator at the start, or
leaves them on the placement when the robot moves on; elsewhere keeps them. :attr:`FakeWorld.held`
says who holds what; the referee reads it with the house's bodies.

Speech is parsed as the robot's front end parses it: :class:`~sim_robots.tasks.gpsr.language.parser.FrameParser`
for the command and dialogue framesets, :func:`~sim_robots.tasks.gpsr.language.location.location_frame`
for ``location``. A reply may also be given as a ready :class:`Frame`.
"""
from __future__ import annotations

import zlib
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from sim_robots.tasks.gpsr.language.arena import Arena, normalise
from sim_robots.tasks.gpsr.language.location import location_frame
from sim_robots.tasks.gpsr.language.parser import FrameParser
from sim_robots.tasks.gpsr.primitives import DESIGNATED_START as START
from sim_robots.tasks.gpsr.scenario import Person
from sim_robots.tasks.gpsr.world_api import Position, Scan, SeenObject, SeenPerson
from taig_core import CancelToken
from taig_interfaces_py import Frame

OPERATOR = "operator"
"""The holder name of the operator (who has no body in the house)."""
HAND_OVER = ("take it from my", "take the object from my")
"""What the robot says (normalised) to ask the person it is with to take what was brought."""
LEAD_ME = ("i will follow you",)
"""What the robot says (normalised) to ask the person it addresses to walk ahead of it."""
OPERATOR_OBJECT = "the operator's object"
"""The object the operator hands over for "take this object from me" (``placeobj``)."""


def named_object(arena: Arena, words: Iterable[str]) -> str | None:
    """The arena object the robot named last in ``words`` (the longest name at that place),
    or None."""
    names = sorted((o.name for o in arena.objects), key=len, reverse=True)
    for text in reversed(list(words)):
        padded = f" {normalise(text)} "
        found = [(padded.rfind(f" {normalise(n)} "), n) for n in names]
        found = [(at, n) for at, n in found if at >= 0]
        if found:
            return max(found, key=lambda f: (f[0] + len(f[1]), len(f[1])))[1]
    return None


def named_place(arena: Arena, words: Iterable[str]) -> str | None:
    """The room or map location the robot named last in ``words`` (the longest name at that
    place), or None: where a person asked to lead walks to."""
    names = sorted([*(loc.name for loc in arena.locations), *arena.rooms], key=len,
                   reverse=True)
    for text in reversed(list(words)):
        padded = f" {normalise(text)} "
        found = [(padded.rfind(f" {normalise(n)} "), n) for n in names]
        found = [(at, n) for at, n in found if at >= 0]
        if found:
            return max(found, key=lambda f: (f[0] + len(f[1]), len(f[1])))[1]
    return None


def lead_goal(arena: Arena, words: Iterable[str], name: str, room: str) -> str | None:
    """Where the person called ``name``, in ``room``, walks when asked to lead the robot: the
    place the robot named last in ``words`` (:func:`named_place`), unless that is in their own
    room ("follow James from the cabinet" names only where he is) — then a beacon of another
    room of their own choosing, the same for that name in every house and mode. None: nowhere
    to go (no other room has a beacon)."""
    named = named_place(arena, words)
    if named is not None and normalise(_room_of_place(arena, named)) != normalise(room):
        return named
    away = sorted(loc.name for loc in arena.locations
                  if loc.beacon and normalise(loc.room) != normalise(room))
    return away[zlib.crc32(normalise(name).encode("utf-8")) % len(away)] if away else None


def _room_of_place(arena: Arena, place: str) -> str:
    """The room of a map location, or ``place`` itself (a room)."""
    location = arena.location(place)
    return location.room if location is not None else place


def carrier_is_taker(carriers: Iterable[str], words: Iterable[str]) -> bool:
    """True when the robot, in ``words`` (its request to hand over), asks one of ``carriers``
    by name to take what was brought ("You must be Mary ... please take it from my helper",
    Mary being the helper): the one it was for carried it, and keeps it. The one rule of the
    fake world and the simulated house (:mod:`sim_robots.tasks.gpsr.sim_node.handovers`)."""
    said = f" {normalise(' '.join(words))} "
    return any(f" {normalise(c)} " in said for c in carriers if c != OPERATOR)


def asked_to_lead(words: Iterable[str]) -> bool:
    """True when the robot, in ``words``, asked the person it addresses to walk ahead
    (:data:`LEAD_ME`)."""
    return any(phrase in normalise(text) for text in words for phrase in LEAD_ME)


def question_of(arena: Arena, name: str) -> str | None:
    """The question the person called ``name`` asks when the robot asks for one: one of the
    arena's questions, the same for that name in every house and mode (None: the arena has
    none)."""
    questions = arena.questions
    if not questions:
        return None
    return questions[zlib.crc32(normalise(name).encode("utf-8")) % len(questions)].text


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
    """The colour of their clothes ('' for none)."""
    helpful: bool = True
    answers: bool = True
    question: str | None = None
    position: Position = (0.0, 0.0, 0.0)
    clothes: str | None = None
    """The type of their clothes (``shirt``, ``jacket``); None: unknown to the detector."""

    @classmethod
    def of(cls, person: Person, arena: Arena | None = None) -> FakePerson:
        """The scenario's ``person`` at their beacon, as the dialogue rules know them. With
        ``arena``, they have a question of its own to ask (:func:`question_of`), so that "meet
        Linda and answer her question" has one to answer."""
        worn = person.clothes
        return cls(person.name, person.gender, person.location, person.pose, person.gesture,
                   worn.colour if worn else "", person.helpful, person.answers,
                   question_of(arena, person.name) if arena is not None else None,
                   clothes=worn.type if worn else None)

    def seen(self) -> SeenPerson:
        """What a detector reads of them where they are."""
        return SeenPerson(self.gender, self.pose, self.gesture, self.shirt_colour,
                          self.position, self.location, key=self.name, clothes=self.clothes)

    def answer(self, frameset: str) -> str | None:
        """What this person says when the robot, listening in ``frameset``, asks them (None:
        no answer): yes or no by ``helpful``, their name, their scripted question; nothing at
        all when scripted ``answers=False``. The one dialogue rule of the fake world and the
        simulated house's people (:mod:`sim_robots.tasks.gpsr.sim_node.people`)."""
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
    held: dict[str, str] = field(default_factory=dict)
    """object -> who holds it (a person's name or :data:`OPERATOR`)."""
    leaders: dict[str, str] = field(default_factory=dict)
    """person -> where they walk, the robot following them (:data:`LEAD_ME`)."""
    operator_follows: bool = False
    operator_at: str = START
    """Where the operator is (they follow the robot when they agreed to help)."""
    operator_object_at: str | None = None
    """The placement the operator's own object was put on (None: not given up)."""
    addressed: str | None = None
    """The person the robot approached last (it addresses them), until it moves on."""
    spoken_to: list[str] = field(default_factory=list)
    """Who heard each line the robot said to a person (:meth:`speaker` then), in order: what
    the referee reads to check the robot spoke to the person the command described."""
    _asked_from: int = field(default=0, init=False, repr=False)
    _brought: tuple[str, set[str]] | None = field(default=None, init=False, repr=False)
    _brought_at: int = field(default=0, init=False, repr=False)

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
        who = None if self.place.lower() == START else self.speaker()
        if who is not None:
            self.spoken_to.append(who.name)
        if self._brought is not None and any(h in normalise(text) for h in HAND_OVER):
            self._hand_over()
        if self.on_say is not None:
            self.on_say(text)

    def go_to(self, place: str, *, token: CancelToken | None) -> bool:
        if token is not None and token.cancelled:
            return False
        if not self.knows(place):
            return False
        self._leave()
        self.place = place
        self.path.append(place)
        self.addressed = None
        location = self.arena.location(place)
        carriers = {p.name for p in self.followers} | (
            {OPERATOR} if self.operator_follows else set())
        for person in self.followers:
            person.location = location.name if location is not None else place
        if self.operator_follows:
            self.operator_at = location.name if location is not None else place
        self.followers = []
        self.operator_follows = False
        self._arrive(place, carriers)
        return True

    # --- carrying (module doc) -----------------------------------------------------------------
    def _arrive(self, place: str, carriers: set[str]) -> None:
        """Carriers followed the robot to ``place``: at the start the operator takes what they
        carry; elsewhere they wait to be told whom to give it to (:data:`HAND_OVER`), else
        leave it on the placement when the robot moves on (:meth:`_leave`)."""
        carried = [o for o, holder in self.held.items() if holder in carriers]
        if place.lower() == START:
            for obj in carried:
                self.held[obj] = OPERATOR
            self._brought = None
        elif carried:
            self._brought = (place, carriers)
            self._brought_at = len(self.said)

    def _hand_over(self) -> None:
        """The robot asked the person here to take what its carriers brought: the one its words
        since they came name or describe (name, gesture, pose), else the first one here."""
        _, carriers = self._brought or ("", set())
        if carrier_is_taker(carriers, self.said[-1:]):
            self._brought = None  # the one it was for carried it: they keep it
            return
        words = f" {normalise(' '.join(self.said[self._brought_at:]))} "
        here = [p for p in self.present() if p.name not in carriers]

        def said(phrase: str | None) -> bool:
            return bool(phrase) and f" {normalise(phrase)} " in words
        taker = next((p.name for p in here if said(p.name)), None) or next(
            (p.name for p in here if said(p.gesture) or said(p.pose)),
            here[0].name if here else None)
        if taker is not None:
            for obj, holder in list(self.held.items()):
                if holder in carriers:
                    self.held[obj] = taker

    def _leave(self) -> None:
        """The robot moves on: what its carriers still hold is left on the placement there (in
        a room they stay with it, as the robot searches the room)."""
        place, carriers = self._brought or ("", set())
        location = self.arena.location(place)
        if location is None or not location.placement:
            return
        self._brought = None
        for obj, holder in list(self.held.items()):
            if holder in carriers:
                del self.held[obj]
                if obj == OPERATOR_OBJECT:
                    self.operator_object_at = location.name
                else:
                    self._put_object(obj, location.name)

    def _take_up(self, holder: str) -> None:
        """``holder`` agreed to help: they take up the object the robot asked about."""
        obj = named_object(self.arena, self.said[self._asked_from:])
        if obj is not None and obj not in self.held and (
                holder == OPERATOR or self._object_room(obj) == self.current_room()):
            self.held[obj] = holder
        elif holder == OPERATOR and OPERATOR_OBJECT not in self.held:
            self.held[OPERATOR_OBJECT] = OPERATOR

    def _object_room(self, obj: str) -> str | None:
        """The room the object lies in (None when held or absent)."""
        if obj in self.held:
            return None
        lying = next((o for o in self.objects if o.name == obj), None)
        return self._room_of(lying.location) if lying is not None else None

    def _put_object(self, obj: str, placement: str) -> None:
        """Lay ``obj`` on ``placement``."""
        for lying in self.objects:
            if lying.name == obj:
                lying.location = placement

    def scan(self, *, token: CancelToken | None) -> Scan:
        room = self.current_room()
        here = [o for o in self.objects
                if o.name not in self.held and self._room_of(o.location) == room]
        people = [p for p in self.people if self._room_of(p.location) == room]
        return Scan(room=room, objects=tuple(
            SeenObject(o.name, o.category, o.location, o.position, o.size, o.mass) for o in here),
            people=tuple(p.seen() for p in people))

    def approach(self, position: Position, *, token: CancelToken | None) -> bool:
        return not (token is not None and token.cancelled)

    def approach_person(self, person: SeenPerson, *, token: CancelToken | None) -> bool:
        if (token is not None and token.cancelled) or not any(
                q.name == person.key for q in self.present()):
            return False
        self.addressed = person.key
        return True

    def viewpoints(self, place: str, occluders: Sequence[Position]) -> list[Position]:
        """None: the fake's camera sees everything in the room."""
        return []

    def track_person(self, person: SeenPerson, keep: float, *,
                     token: CancelToken | None) -> SeenPerson | None:
        """The person keyed ``person.key`` walks where they agreed to lead the robot (a person
        who did not stands where they are), the robot behind them; None when they are not in
        the robot's room (out of sight) or the token fired."""
        who = next((q for q in self.people if q.name == person.key), None)
        if (token is not None and token.cancelled) or who is None \
                or self._room_of(who.location) != self.current_room():
            return None
        goal = self.leaders.pop(who.name, None)
        if goal is not None:
            self.followers.append(who)  # they walk ahead; where they stop, the robot is too
            if not self.go_to(goal, token=token):
                return None
        return who.seen()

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
        at_start = self.place.lower() == START
        speaker = None if at_start else self.speaker()
        reply = self._reply(frameset)
        if reply is not None:
            frame = reply if isinstance(reply, Frame) else self.parse(reply, frameset)
            if frameset == "yesno" and frame.frame == "yes" and (at_start or speaker):
                if at_start:
                    self.operator_follows = True
                self._take_up(OPERATOR if at_start else speaker.name)
            self._asked_from = len(self.said)
            deliver(frame)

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
        person = self.speaker()
        if person is None:
            return None
        if person.follows(frameset):
            words = self.said[self._asked_from:]
            goal = lead_goal(self.arena, words, person.name, self._room_of(person.location)) \
                if asked_to_lead(words) else None
            if goal is not None:
                self.leaders[person.name] = goal
            else:
                self.followers.append(person)
        return person.answer(frameset)

    def speaker(self) -> FakePerson | None:
        """The person who answers the robot away from the start (module doc), or None."""
        here = list(self.present())
        chosen = next((q for q in here if q.name == self.addressed), None)
        return chosen or next(iter(here), None)

    def present(self) -> Iterable[FakePerson]:
        """The people in the robot's room, those at its location first."""
        room = self.current_room()
        here = [p for p in self.people if self._room_of(p.location) == room]
        return sorted(here, key=lambda p: normalise(p.location) != normalise(self.place))
