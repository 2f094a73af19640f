"""A referee for GPSR commands in the house: what the robot reported, and where things and
people ended, against the ground truth.

:func:`judge` takes a command's frame, the lines the robot said while serving it, and the house
as it was when the command was given and after it (:class:`Truth`, taken by
:func:`take_truth`), and gives a :class:`Verdict`. Each family of frames has its rule
(:data:`RULES`):

- *find* (``findobjcat``): did the robot say it found the object (or one of the category)
  exactly when one was there?
- *bring* (``retrieveobj``, ``retrieveobjfrom``): did the object end with the operator (held in
  the start's room, or lying there)? When it was not there: did the robot say so?
- *deliver* (``deliverobjfrom``, ``deliverobjname``, ``deliverobjgesture``): did the object end
  in the hands of the person named (of a person with the gesture in the room)?
- *place* (``placeobj``, ``takeplaceobj``): did the object (the operator's own, for
  ``placeobj``) end on the destination?
- *count* (``count_objcat``, ``countgp``): is the number it reported the number there?
- *three* (``find_threecat``): did it name three objects of the category that are there (all
  of them when fewer are), and none that is not?
- *extreme* (``findobjcatextreme``, ``findthreecatextreme``): did it name the object(s) with
  the property, by the map's sizes and masses (ties count either way)?
- *person* (``find_person_attr``): did it say it found a person with the attribute exactly when
  one was there? ``ngpperson`` (pose or gender): did it report the true value?
- *name* (``nameperson``, ``ngpperson`` asking the name): is the name it told last that of a
  person at the place?
- *talk* (``talk_nameplace``, ``talkggpplace``): did it say the talk phrase's answer
  (talk.yaml at the command's time; numbers masked, the clock moves) exactly when the person
  was there?
- *guide* (``guide``, ``guidenostart``, ``guidenoend``, ``guidenothing``): did the person
  named — not just anyone at the beacon — move (unless told to go where they are), and end at
  the destination (in its room)? The
  operator answers a ``guidenoend`` or ``guidenothing`` robot's questions; the caller puts
  those answers in the frame it judges, else the command is not scored.
- *follow* (``follow``): did the person named move and end at the destination (with none
  given: anywhere else), and did the robot not say it lost them?

A chained command ("go to the kitchen then find a waving person and guide them to the
bedroom") is scored step by step (:func:`judge_chain`): each step gets its own mark
(:data:`MARKS`) and why on the score sheet (:attr:`Verdict.steps`), by its graph's rule on
what the robot said in that step; a step the robot gave up stops the rest (not attempted),
and the command succeeds only when every step did.

Wherever the thing or person was not where the command said, the right report is that the
robot could not find it. A command the robot did not serve — not understood, incomplete,
or answered with "I will wait for the next command" (the not-served graph) — is scored as
failed, the why saying which (:func:`unserved`). A frame without
a rule is listed in :data:`NOT_SCORED` with the reason; a rule can also find a command
unscorable (the why says what is missing). Design: the
referee reads the robot's words and the simulator's bodies (and what people hold), never the
robot's memory, as a human referee would.
"""
from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import datetime

from sim_robots.tasks.gpsr.fake_world import OPERATOR
from sim_robots.tasks.gpsr.frame_plans import PLANS, place_of, plan_of
from sim_robots.tasks.gpsr.language.arena import normalise
from sim_robots.tasks.gpsr.language.frames import Sequence as FrameSequence
from sim_robots.tasks.gpsr.looks import fits
from sim_robots.tasks.gpsr.primitives import (
    DESIGNATED_START,
    EXTREME_COUNT,
    EXTREMES,
    STEP_LINE,
    missed_places,
)
from sim_robots.tasks.gpsr.words import forms
from sim_robots.tasks.gpsr.world_api import SeenObject
from taig_interfaces_py import Frame

_NUMBER = re.compile(r"\b(\d+)\b")
Outcome = tuple[bool | None, str]
"""A rule's finding: success (None: cannot be scored) and why."""
_FOUND = ("i found", "i see", "i have found")
_NOT_FOUND = ("cannot find", "could not find", "did not find", "couldn't find",
              "not able to find")


@dataclass(frozen=True)
class PersonTruth:
    """Where a person is and what they look like."""

    name: str
    location: str
    room: str
    gender: str
    pose: str
    gesture: str | None
    colour: str | None = None
    """The colour of the clothes they wear (None: none listed)."""
    clothes: str | None = None
    """The type of the clothes they wear (``shirt``, ``jacket``)."""

    def fits(self, value: str | None) -> bool:
        """True when the description ``value`` (gesture, pose, gender, clothes) fits them, by
        the robot's own rule (:func:`~sim_robots.tasks.gpsr.looks.fits`)."""
        return fits(value, gender=self.gender, pose=self.pose, gesture=self.gesture,
                    colour=self.colour, clothes=self.clothes)


@dataclass(frozen=True)
class Truth:
    """The house when a command was given: each object's placement and room, each person."""

    objects: dict[str, tuple[str, str]]
    """object -> (placement, room)"""
    categories: dict[str, str]
    shapes: dict[str, tuple[tuple[float, float, float], float]]
    """object -> (size, mass), the map's"""
    people: tuple[PersonTruth, ...]
    rooms: dict[str, str]
    """location -> room"""
    held: dict[str, tuple[str, str]] = field(default_factory=dict)
    """object -> (who holds it, their room): what people carry (left out of ``objects``);
    the holder is a person's name or ``operator``"""
    operator_object: str | None = None
    """The placement the operator's own object was put on ("take this object from me")."""
    talk: dict[str, str] = field(default_factory=dict)
    """talk phrase -> what the robot should answer at the time (talk.yaml, filled in)"""
    start_room: str | None = None
    """The designated start's room (where the operator takes what is brought)."""
    spoken_to: tuple[str, ...] | None = None
    """Who heard each line the robot said to a person so far, in order (None: not known); a
    command's lines are those after its truth's."""


@dataclass(frozen=True)
class StepMark:
    """One step of a chained command on the score sheet: its number (from 1), the graph that
    served it, its mark (one of :data:`MARKS`) and why."""

    step: int
    graph: str | None
    mark: str
    why: str

    def to_json(self) -> dict:
        return {"step": self.step, "graph": self.graph, "mark": self.mark, "why": self.why}


MARKS = ("success", "failed", "not attempted", "not scored")
"""A step's marks: done right, done wrong (or not done: the robot gave up on it), never
begun (a step before it failed), or beyond the rules (the why says what is missing)."""


@dataclass(frozen=True)
class Verdict:
    """A command's score: ``scored`` False when no rule covers its frame; ``success`` whether
    the robot got it right; ``why`` in words; a chained command's ``steps`` each marked."""

    frame: str | None
    scored: bool
    success: bool
    why: str
    steps: tuple[StepMark, ...] = ()


def talk_answers(arena, now: datetime | None = None) -> dict[str, str]:
    """talk phrase -> what the robot should answer at ``now`` (default: the clock's), from
    ``arena``'s talk.yaml: :attr:`Truth.talk`, wherever the truth comes from."""
    return {t.phrase: t.say(now) for t in arena.talk}


def take_truth(house, people_locations: dict[str, str], *, held: dict[str, str] | None = None,
               operator_at: str = DESIGNATED_START, operator_object: str | None = None,
               now: datetime | None = None, spoken_to: Sequence[str] | None = None) -> Truth:
    """The ground truth of a :class:`~sim_robots.tasks.gpsr.house.HouseWorld` now;
    ``people_locations`` maps each person to the location they are at, ``held`` each carried
    object to its holder (a person, or ``operator`` at ``operator_at``),
    ``operator_object`` is where the operator's own object was put, ``spoken_to`` who heard
    the robot's lines so far; the talk answers are those of ``now`` (default: the clock's)."""
    rooms = {name: place.room for name, place in house.map.places.items()}
    held = dict(held or {})
    objects = {}
    for obj in house.scenario.object_locations:
        where = house.where_is(obj)
        if where is not None and obj not in held:
            objects[obj] = (where, rooms[where])

    def room_of(where: str) -> str:  # a location, a room, or the start (a guided person)
        if where in rooms:
            return rooms[where]
        return house.map.start_room if where.lower() == DESIGNATED_START else where

    people = tuple(PersonTruth(q.name, people_locations[q.name], room_of(people_locations[q.name]),
                               q.gender, q.pose, q.gesture,
                               q.clothes.colour if q.clothes else None,
                               q.clothes.type if q.clothes else None)
                   for q in house.scenario.people)
    holders = {**{q.name: q.room for q in people}, OPERATOR: room_of(operator_at)}
    return Truth(objects, {o.name: o.category for o in house.arena.objects},
                 {n: (s.size, s.mass) for n, s in house.map.objects.items()}, people, rooms,
                 held={o: (h, holders.get(h, "")) for o, h in held.items()
                       if o in house.scenario.object_locations},
                 operator_object=operator_object,
                 talk=talk_answers(house.arena, now),
                 start_room=house.map.start_room,
                 spoken_to=tuple(spoken_to) if spoken_to is not None else None)


def _at(truth: Truth, where: str) -> list[str]:
    key = normalise(where)
    return [o for o, (place, room) in truth.objects.items()
            if key in (normalise(place), normalise(room))]


def _is(truth: Truth, obj: str, target: str) -> bool:
    key = normalise(target)
    return key in {normalise(f) for f in (*forms(obj), *forms(truth.categories[obj]))}


def _claims_found(said: Sequence[str]) -> bool | None:
    lowered = [s.lower() for s in said]
    if any(n in s for s in lowered for n in _NOT_FOUND):
        return False
    if any(s.startswith(f) for s in lowered for f in _FOUND):
        return True
    return None


def _claim_words(claim: bool | None) -> str:
    return "found" if claim else "not found" if claim is False else "nothing"


def _reported_missing(said: Sequence[str], what: str) -> Outcome:
    """Right when the robot said it could not find what was not there (``what``, in words)."""
    claim = _claims_found(said)
    return claim is False, f"{what}; robot said {_claim_words(claim)}"


def _objects_asked(frame: Frame, truth: Truth) -> tuple[str, str, list[str]]:
    """The object a bring or take command names, where it says it is (else where it lies),
    and the objects of that name there."""
    obj = frame.parameters.get("object", "")
    where = frame.parameters.get("placement") or next(
        (truth.objects[o][0] for o in truth.objects if _is(truth, o, obj)), "")
    return obj, where, [o for o in _at(truth, where) if _is(truth, o, obj)]


def _last_number(said: Sequence[str]) -> int | None:
    for line in reversed(said):
        if "found" in line.lower():
            numbers = _NUMBER.findall(line)
            if numbers:
                return int(numbers[0])
    return None


def _target(params: dict[str, str]) -> str:
    return params.get("object") or params.get("category") or ""


def _find(frame: Frame, said, truth: Truth, _after: Truth | None = None) -> Outcome:
    params = frame.parameters
    where = params.get("room") or params.get("placement")
    if where is None:  # retrieveobj: its default location
        obj = params.get("object", "")
        where = next((truth.objects[o][0] for o in truth.objects if _is(truth, o, obj)), "")
    there = [o for o in _at(truth, where) if _is(truth, o, _target(params))]
    claim = _claims_found(said)
    return claim is bool(there), f"{_target(params)} at {where}: {len(there)} there, " \
        f"robot said {_claim_words(claim)}"


def _count(frame: Frame, said, truth: Truth, _after: Truth | None = None) -> Outcome:
    params = frame.parameters
    if frame.frame == "countgp":
        value = params.get("gender") or params.get("pose")
        n = sum(1 for q in truth.people if normalise(q.room) == normalise(params["room"])
                and value and q.fits(value))
        what = f"people {value} in the {params['room']}"
    else:
        where = params.get("placement") or params.get("room")
        n = sum(1 for o in _at(truth, where) if _is(truth, o, _target(params)))
        what = f"{_target(params)} at {where}"
    claim = _last_number(said)
    return claim == n, f"{what}: {n} there, robot said {claim}"


def _extreme(frame: Frame, said, truth: Truth, _after: Truth | None = None) -> Outcome:
    params = frame.parameters
    where = params.get("placement") or params.get("room")
    measure, largest = EXTREMES[normalise(params["obj_property"])]
    candidates = [o for o in _at(truth, where)
                  if not _target(params) or _is(truth, o, _target(params))]
    if not candidates:
        return _reported_missing(said, f"nothing to compare at {where}")

    def value(o: str) -> float:
        size, mass = truth.shapes[o]
        return measure(SeenObject(o, truth.categories[o], where, (0, 0, 0), size, mass))
    ranked = sorted(candidates, key=value, reverse=largest)
    keep = min(EXTREME_COUNT.get(frame.frame, 1), len(ranked))
    bar = value(ranked[keep - 1])
    told = _named_in(said[-1] if said else "", candidates)
    good = all((value(o) >= bar) if largest else (value(o) <= bar) for o in told)
    return len(told) == keep and good, f"the {params['obj_property']} at {where}: " \
        f"{ranked[:keep]}; robot said {said[-1] if said else 'nothing'!r}"


def _person(frame: Frame, said, truth: Truth, _after: Truth | None = None) -> Outcome:
    params = frame.parameters
    value = params.get("gesture") or params.get("pose") or params.get("gender") or ""
    there = [q for q in truth.people if normalise(q.room) == normalise(params["room"])
             and value and q.fits(value)]
    claim = _claims_found(said)
    return claim is bool(there), f"a person {value} in the {params['room']}: {len(there)} " \
        f"there, robot said {claim}"


def _gender_or_pose(frame: Frame, said, truth: Truth) -> Outcome:
    params = frame.parameters
    attr = normalise(params.get("person_attr", ""))
    where = params.get("beacon") or params.get("room") or ""
    there = [q for q in truth.people if normalise(where) in (normalise(q.location),
                                                             normalise(q.room))]
    if attr not in ("gender", "pose"):
        return None, f"attribute {attr!r} has no rule"
    if not there:
        return _reported_missing(said, f"nobody at {where}")
    values = {getattr(q, attr) for q in there}
    told = said[-1].lower() if said else ""
    return any(v in told for v in values), f"{attr} at {where}: {sorted(values)}; robot said " \
        f"{told!r}"


def _the_person(truth: Truth, name: str) -> PersonTruth | None:
    return next((q for q in truth.people if normalise(q.name) == normalise(name)), None)


def _is_at(q: PersonTruth | None, where: str | None) -> bool:
    return q is not None and (where is None or normalise(where) in (normalise(q.location),
                                                                   normalise(q.room)))


def _room(truth: Truth, where: str) -> str:
    """The room of a location, or ``where`` itself (a room)."""
    key = normalise(where)
    return next((room for place, room in truth.rooms.items() if normalise(place) == key), where)


def _named_in(line: str, names: Sequence[str]) -> list[str]:
    words = f" {normalise(line)} "
    return [n for n in names if f" {normalise(n)} " in words]


def _ended(after: Truth, obj: str) -> str:
    """Where ``obj`` is after the command, in words."""
    if obj in after.held:
        holder, room = after.held[obj]
        return f"held by {holder} in the {room}"
    if obj in after.objects:
        return f"on the {after.objects[obj][0]}"
    return "nowhere in the house"


def _bring(frame: Frame, said, before: Truth, after: Truth) -> Outcome:
    """retrieveobj, retrieveobjfrom: the object was there and ended with the operator (held in
    the start's room, or lying there); not there: the robot said it could not find it."""
    obj, where, there = _objects_asked(frame, before)
    if not there:
        return _reported_missing(said, f"no {obj} at {where}")
    home = before.start_room
    held = after.held.get(there[0])
    ok = (held is not None and (held[0] == OPERATOR or held[1] == home)) or (
        there[0] in after.objects and after.objects[there[0]][1] == home)
    return ok, f"{there[0]} was at {where}, ended {_ended(after, there[0])} (start: {home})"


def _deliver(frame: Frame, said, before: Truth, after: Truth) -> Outcome:
    """deliverobjfrom, deliverobjname, deliverobjgesture: the object ended in the hands of the
    person named (wherever they were: they may have moved on) or of one with the gesture in
    the room; when the object or the person was not there, the robot said it could not find
    them."""
    params = frame.parameters
    obj = params.get("object", "")
    if frame.frame == "deliverobjfrom":
        there = [o for o in _at(before, params["placement"]) if _is(before, o, obj)]
    else:  # anywhere in the house
        there = [o for o in [*before.objects, *before.held] if _is(before, o, obj)]
    if "gesture" in params:
        gesture = normalise(params["gesture"])
        takers = [q.name for q in before.people if normalise(q.gesture or "") == gesture
                  and normalise(q.room) == normalise(params["room"])]
        whom = f"a person {params['gesture']} in the {params['room']}"
    else:
        q = _the_person(before, params["name"])
        takers = [q.name] if _is_at(q, params["beacon"]) else []
        whom = f"{params['name']} at the {params['beacon']}"
    held = after.held.get(there[0]) if there else None
    if held is not None and normalise(held[0]) == normalise(params.get("name", "")):
        return True, f"{there[0]} for {whom}: ended {_ended(after, there[0])}"  # moved nearby
    if not there or not takers:
        return _reported_missing(said, f"no {obj}" if not there else f"nobody like {whom}")
    ok = held is not None and held[0] in takers
    return ok, f"{there[0]} for {whom}: ended {_ended(after, there[0])}"


def _place(frame: Frame, said, before: Truth, after: Truth) -> Outcome:
    """placeobj: the operator's object ended on the destination; takeplaceobj: the object
    ended on the destination (not where it was: the robot said it could not find it)."""
    params = frame.parameters
    goal = normalise(params["destination"])
    if frame.frame == "placeobj":
        ended = after.operator_object
        return ended is not None and goal in (normalise(ended), normalise(_room(after, ended))), \
            f"the operator's object ended on {ended or 'nothing (still held)'}"
    obj, where, there = _objects_asked(frame, before)
    if not there:
        return _reported_missing(said, f"no {obj} at {where}")
    lying = after.objects.get(there[0])
    ok = lying is not None and there[0] not in after.held and goal in (
        normalise(lying[0]), normalise(lying[1]))
    return ok, f"{there[0]} from {where} to {params['destination']}: ended " \
        f"{_ended(after, there[0])}"


_DIGITS = re.compile(r"\d+")


def _told(said: Sequence[str], answer: str) -> bool:
    """Whether a line said holds ``answer`` (numbers masked: the time may have moved on)."""
    key = _DIGITS.sub("#", normalise(answer))
    return any(key in _DIGITS.sub("#", normalise(line)) for line in said)


def _talk(frame: Frame, said, before: Truth, _after: Truth | None = None) -> Outcome:
    """talk_nameplace, talkggpplace: the robot said the talk phrase's answer (talk.yaml, at the
    command's time) exactly when the person was there, and to them: when the truth says who
    heard the robot (:attr:`Truth.spoken_to`), one who heard it is the person named, or fits
    the description ("the person wearing a red shirt")."""
    params = frame.parameters
    value = ""
    answer = next((a for t, a in before.talk.items()
                   if normalise(t) == normalise(params["talk"])), None)
    if "question" in normalise(params["talk"]):
        return None, "answering a person's own question is not scored (the truth does not " \
            "hold the people's questions)"
    if answer is None and before.talk:  # no talk phrase ("hello", a greeting): said as given
        answer = params["talk"]
    if answer is None:
        return None, f"the truth has no answer for {params['talk']!r} (talk.yaml)"
    if frame.frame == "talk_nameplace":
        there = _is_at(_the_person(before, params["name"]), params["beacon"])
        whom = f"{params['name']} at the {params['beacon']}"
    else:
        value = params.get("gesture") or params.get("pose") or params.get("gender") or ""
        there = any(normalise(q.room) == normalise(params["room"])
                    and bool(value) and q.fits(value) for q in before.people)
        whom = f"a person {value} in the {params['room']}"
    told = _told(said, answer)
    why = f"{whom}: {'there' if there else 'not there'}; the answer {answer!r} " \
        f"{'was' if told else 'was not'} said"
    heard = _heard_by(before, _after)
    if told and there and heard is not None:
        right = [n for n in heard if (q := _the_person(before, n)) is not None and (
            normalise(n) == normalise(params.get("name", "")) if frame.frame == "talk_nameplace"
            else q.fits(value))]
        if not right:
            return False, f"{why}, but to {', '.join(sorted(set(heard))) or 'nobody'}, not " \
                f"to {whom}"
        why += f" to {right[0]}"
    return told is there, why


def _heard_by(before: Truth, after: Truth | None) -> list[str] | None:
    """Who heard the robot's lines to a person during the command (None: not known)."""
    if after is None or after.spoken_to is None or before.spoken_to is None:
        return None
    return list(after.spoken_to[len(before.spoken_to):])


def _name(frame: Frame, said, before: Truth, _after: Truth | None = None) -> Outcome:
    """nameperson (and ngpperson asking the name): the last name the robot said (its report to
    the operator) is the name of a person at the place; nobody there: the robot said it found
    nobody."""
    where = frame.parameters.get("beacon") or frame.parameters.get("room") or ""
    there = [q.name for q in before.people if _is_at(q, where)]
    if not there:
        return _reported_missing(said, f"nobody at {where}")
    names = [q.name for q in before.people]
    told = next((found for line in reversed(said) if (found := _named_in(line, names))), [])
    return bool(told) and set(told) <= set(there), f"at {where}: {there}; robot told " \
        f"{told or 'no name'}"


def _three(frame: Frame, said, truth: Truth, _after: Truth | None = None) -> Outcome:
    """find_threecat: the robot's report (its last line saying "found") names three objects of
    the category that are there — all of them when fewer are — and no other object."""
    params = frame.parameters
    category = _target(params)
    where = params.get("room") or params.get("placement") or ""
    there = sorted(o for o in _at(truth, where) if _is(truth, o, category))
    want = min(3, len(there))
    report = next((line for line in reversed(said) if "found" in line.lower()), "")
    told = _named_in(report, sorted(truth.categories))
    wrong = [o for o in told if o not in there]
    what = f"three {category} in the {where}: {there or 'none'} there"
    if want == 0:
        claim = _claims_found(said)
        ok = not told and (claim is False or _last_number(said) == 0)
        return ok, f"{what}; robot said {report or 'nothing'!r}"
    ok = len(told) == want and not wrong
    return ok, f"{what}, {want} to name; robot named {told or 'none'}" + (
        f" ({', '.join(wrong)} not there)" if wrong else "")


def _guide(frame: Frame, said, before: Truth, after: Truth) -> Outcome:
    """guide, guidenostart, guidenoend, guidenothing: the person named — or, for a person
    described ("the person wearing a red shirt", the graph's ``gesture``), one who fits the
    description — where the command (or the operator) said they were, moved and ended at the
    destination (in its room); follow also with no destination (they moved), and the robot
    did not say it lost them. Not there: the robot said it could not find them."""
    params = frame.parameters
    following = frame.frame == "follow"
    if not params.get("destination") and not following:
        return None, "no destination to check (the operator's answer was not given)"
    beacon = params.get("beacon")
    asked = _asked_people(before, params)
    if not asked:
        return _reported_missing(said, f"{params.get('name') or 'nobody like that'} was not "
                                       f"at {beacon or 'any place'}")
    outcomes = [_guided(q, params, said, before, after, following) for q in asked]
    return next((o for o in outcomes if o[0]), outcomes[0])


def _asked_people(before: Truth, params: dict[str, str]) -> list[PersonTruth]:
    """The people a guide or follow is about, where the command says they are: the one named,
    or those who fit the description the graph got (``gesture``)."""
    beacon = params.get("beacon")
    q = _the_person(before, params.get("name", ""))
    if q is not None:
        return [q] if _is_at(q, beacon) else []
    value = params.get("gesture")
    if not value:
        return []
    return [q for q in before.people if q.fits(value) and (beacon is None or _is_at(
        q, beacon) or normalise(q.room) == normalise(_room(before, beacon)))]


def _guided(q: PersonTruth, params: dict[str, str], said, before: Truth, after: Truth,
            following: bool) -> Outcome:
    """Whether ``q`` was guided (followed) where the command said (see :func:`_guide`)."""
    moved = _the_person(after, q.name)
    went = moved is not None and (moved.location, moved.room) != (q.location, q.room)
    ended = f"after: at the {moved.location} in the {moved.room}" if moved else "after: gone"
    goal = params.get("destination")
    if not went and goal is not None and normalise(goal) == normalise(q.location):
        return True, f"{q.name} was at the {q.location}, already the destination; {ended}"
    if not went:
        return False, f"{q.name} was at the {q.location} and did not move ({ended}); " \
            f"nobody was {'followed' if following else 'guided'}"
    if goal is not None and normalise(_room(before, goal)) != normalise(moved.room):
        return False, f"{q.name} was at the {q.location}; {ended} (goal: the {goal})"
    lost = next((line for line in said if any(w in line.lower() for w in _LOST)), None)
    if lost is not None:
        return False, f"{q.name} went from the {q.location}; {ended}; but the robot said " \
            f"{lost!r}"
    return True, f"{q.name} was at the {q.location}; {ended} (goal: the {goal or 'anywhere'})"


_LOST = ("i lost", "could not follow", "cannot follow", "did not come along",
         "could not guide")
"""What a robot says when it did not follow a person all the way, or saw that the person it
guided did not come along."""


def _attribute(frame: Frame, said, truth: Truth, after: Truth | None = None) -> Outcome:
    if normalise(frame.parameters.get("person_attr", "")) == "name":
        return _name(frame, said, truth, after)
    return _gender_or_pose(frame, said, truth)


def _go(frame: Frame, said, before: Truth, _after: Truth | None = None) -> Outcome:
    """go (ours): the robot did not say it could not get to the destination."""
    goal = frame.parameters.get("destination", "")
    failed = next(iter(missed_places(said, [goal])), None)
    return failed is None, f"to the {goal}: robot said " + (
        repr(failed) if failed else "nothing of not getting there")


def _meet(frame: Frame, said, before: Truth, _after: Truth | None = None) -> Outcome:
    """meet (ours): the robot said it met the person named exactly when they were at the
    place, and greeted them (when the truth says who heard it)."""
    params = frame.parameters
    where = params.get("beacon") or params.get("room")
    q = _the_person(before, params["name"])
    there = _is_at(q, where)
    met = any(line.lower().startswith("hello") and normalise(params["name"]) in normalise(line)
              for line in said)
    why = f"{params['name']} at the {where}: {'there' if there else 'not there'}; robot " \
        f"{'greeted them' if met else 'did not greet them'}"
    heard = _heard_by(before, _after)
    if met and there and heard is not None and q.name not in heard:
        return False, f"{why}, but spoke to {', '.join(sorted(set(heard))) or 'nobody'}"
    return met is there, why


Rule = Callable[[Frame, Sequence[str], Truth, Truth], Outcome]
RULES: dict[str, Rule] = {
    "findobjcat": _find, "retrieveobjfrom": _bring, "retrieveobj": _bring,
    "count_objcat": _count, "find_threecat": _three, "countgp": _count,
    "findobjcatextreme": _extreme, "findthreecatextreme": _extreme,
    "find_person_attr": _person, "ngpperson": _attribute, "nameperson": _name,
    "deliverobjfrom": _deliver, "deliverobjname": _deliver, "deliverobjgesture": _deliver,
    "placeobj": _place, "takeplaceobj": _place,
    "talk_nameplace": _talk, "talkggpplace": _talk,
    "guide": _guide, "guidenostart": _guide, "guidenoend": _guide, "guidenothing": _guide,
    "follow": _guide, "go": _go, "meet": _meet,
}
"""Each scored frame's rule: (frame, said, truth before, truth after) -> (success, why), the
success None when this command cannot be scored (the why says what is missing)."""

NOT_SCORED: dict[str, str] = {
    "tellinfo": "telling a person what the robot learned of another is not scored yet (the "
                "referee would need to know who heard which line)",
}
"""Command frames the referee does not score, and why (every frame of the command grammar is
in :data:`RULES` or here; ``tests/gpsr_task/test_referee.py`` checks it)."""


NOT_SERVED_SAYS = "i will wait for the next command"
"""What the robot says (lower case) of a command it does not serve (``gpsr_not_served``)."""


def unserved(frame: Frame, said: Sequence[str]) -> str | None:
    """Why the robot did not serve the command (not understood, incomplete, refused in words),
    or None when it served it (or never took it: every rule then finds it failed, for nothing
    changed and nothing was said)."""
    if frame.frame is None:
        return "not served: the command was not understood (no task matches it)"
    if frame.incomplete:
        gaps = [*frame.missing, *frame.unexpected]
        return f"not served: the command was incomplete (missing or unexpected: " \
            f"{', '.join(gaps) or 'parts'})"
    refusal = next((line for line in said if NOT_SERVED_SAYS in line.lower()), None)
    if refusal is not None:
        return f"not served: the robot said {refusal!r}"
    return None


def judge(frame: Frame | FrameSequence, said: Sequence[str], before: Truth,
          after: Truth) -> Verdict:
    """The verdict on one command (see the module doc); a chained command step by step
    (:func:`judge_chain`)."""
    if isinstance(frame, FrameSequence):
        return judge_chain(frame, said, before, after)
    name = frame.frame
    why = unserved(frame, said)
    if why is not None:
        return Verdict(name, True, False, why)
    if name in PLANS:  # a frame of the current set: judged as the graph that served it
        plan = plan_of(frame)
        if plan.frame is None:
            return Verdict(name, True, False, f"not served: {plan.problem}")
        frame = plan.frame
    rule = RULES.get(frame.frame)
    if rule is None:
        why = NOT_SCORED.get(frame.frame, f"no referee rule for {frame.frame!r}")
        return Verdict(name, False, False, why)
    ok, why = rule(frame, list(said), before, after)
    if ok is None:
        return Verdict(name, False, False, why)
    return Verdict(name, True, ok, why)


_CONSUMED = {"retrieveobjfrom": "findobjcat", "retrieveobj": "findobjcat"}
"""A step that fetches an object a later step of the chain takes on ("take a cup from the
counter and deliver it to Robin"): judged by whether the robot found it as it said (where the
object ends is the later step's), by the rule of the graph named here."""
_TAKES_ON = frozenset({"deliverobjname", "deliverobjgesture", "deliverobjfrom", "takeplaceobj",
                       "placeobj"})
"""Graphs of a later step that take on the object an earlier step fetched."""


def step_lines(said: Sequence[str], steps: int) -> list[list[str] | None]:
    """What the robot said in each of ``steps`` steps of a chained command (from its line
    :data:`~sim_robots.tasks.gpsr.primitives.STEP_SAYS` to the next step's), None for a step
    it never began."""
    parts: list[list[str] | None] = [None] * steps
    current = None
    for line in said:
        begun = STEP_LINE.match(line)
        if begun is not None and 1 <= int(begun.group(1)) <= steps:
            current = int(begun.group(1)) - 1
            parts[current] = []
        elif current is not None:
            parts[current].append(line)
    return parts


def _stopped_at(lines: Sequence[str], number: int) -> str | None:
    """What the robot said when it gave up the chain at step ``number``, or None."""
    start = f"I could not complete step {number} "
    return next((line for line in lines if line.startswith(start)), None)


def judge_chain(command: FrameSequence, said: Sequence[str], before: Truth,
                after: Truth) -> Verdict:
    """A chained command, step by step: each step is planned as the robot plans it
    (:func:`~sim_robots.tasks.gpsr.frame_plans.plan_of`, the place of the step before standing
    in for a place it leaves out) and judged by its graph's rule on what the robot said in it
    (:func:`step_lines`); a step whose object a later step takes on is judged by whether it
    was found (:data:`_CONSUMED`). A step the robot gave up ("I could not complete step 2
    ...") fails, and the steps after it are not attempted. The command succeeds when every
    step did; it is scored when a step failed or every step could be scored."""
    name = command.frame
    steps = command.steps
    why = unserved(command, said)
    if why is not None:
        marks = tuple(StepMark(i + 1, None, "not attempted", why) for i in range(len(steps)))
        return Verdict(name, True, False, why, marks)
    plans, here = [], None
    for step in steps:
        plan = plan_of(step, here)
        plans.append(plan)
        here = place_of(plan.frame) or here if plan.frame is not None else here
    parts = step_lines(said, len(steps))
    marks: list[StepMark] = []
    stop: str | None = None
    for i, (plan, lines) in enumerate(zip(plans, parts)):
        graph = plan.graph
        if stop is not None or lines is None:
            marks.append(StepMark(i + 1, graph, "not attempted",
                                  stop or "the robot never began it"))
            continue
        gave_up = _stopped_at(lines, i + 1)
        mark, why = _step_mark(plan, lines, before, after,
                               any(p.graph in _TAKES_ON for p in plans[i + 1:]))
        if gave_up is not None and mark != "failed":
            mark, why = "failed", f"{why}; but the robot gave up: {gave_up!r}"
        marks.append(StepMark(i + 1, graph, mark, why))
        if gave_up is not None:
            stop = f"step {i + 1} failed, so the robot stopped"
    ok = all(m.mark == "success" for m in marks)
    scored = any(m.mark == "failed" for m in marks) or all(
        m.mark in ("success", "failed") for m in marks)
    summary = "; ".join(f"step {m.step} ({m.graph or 'no graph'}) {m.mark}: {m.why}"
                        for m in marks)
    return Verdict(name, scored, ok and scored, summary, tuple(marks))


def _step_mark(plan, lines: list[str], before: Truth, after: Truth,
               handed_on: bool) -> tuple[str, str]:
    """The mark and why of one step served as ``plan`` (see :func:`judge_chain`)."""
    if plan.frame is None:
        return "failed", f"not served: {plan.problem}"
    frame = plan.frame
    graph = _CONSUMED.get(frame.frame, frame.frame) if handed_on else frame.frame
    rule = RULES.get(graph)
    if rule is None:
        return "not scored", NOT_SCORED.get(graph, f"no referee rule for {graph!r}")
    if graph != frame.frame:  # found, then handed on: judged as a find at the placement
        frame = Frame(frame=graph, raw=frame.raw, parameters=dict(frame.parameters))
    ok, why = rule(frame, lines, before, after)
    if ok is None:
        return "not scored", why
    return ("success" if ok else "failed"), why
