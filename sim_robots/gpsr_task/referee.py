"""A referee for GPSR commands in the house: what the robot reported, against the ground truth.

:func:`judge` takes a command's frame, the lines the robot said while serving it, and the house
as it was when the command was given (:class:`Truth`, taken by :func:`take_truth`), and gives a
:class:`Verdict`. Each family of frames has its rule (:data:`RULES`):

- *find* (``findobjcat``, ``retrieveobjfrom``, ``retrieveobj``): did the robot say it found the
  object (or one of the category) exactly when one was there?
- *count* (``count_objcat``, ``find_threecat``, ``countgp``): is the number it reported the
  number there?
- *extreme* (``findobjcatextreme``): did it name the object with the property, by the map's
  sizes and masses?
- *person* (``find_person_attr``): did it say it found a person with the attribute exactly when
  one was there? ``ngpperson`` (pose or gender): did it report the true value?
- *guide* (``guide``): is the person who waited at the beacon now in the destination's room?

Every other frame is reported unscored, with the reason. Design: the referee reads the robot's
words and the simulator's bodies, never the robot's memory, as a human referee would.
"""
from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from sim_robots.gpsr.arena import normalise
from sim_robots.gpsr.vocabulary import plural
from sim_robots.gpsr_task.primitives import DESIGNATED_START, EXTREMES
from sim_robots.gpsr_task.world_api import SeenObject
from taig_interfaces_py import Frame

_NUMBER = re.compile(r"\b(\d+)\b")
_FOUND = ("i found", "i see", "i have found")
_NOT_FOUND = ("cannot find", "could not find", "did not find", "couldn't find")


@dataclass(frozen=True)
class PersonTruth:
    """Where a person is and what they look like."""

    name: str
    location: str
    room: str
    gender: str
    pose: str
    gesture: str | None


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


@dataclass(frozen=True)
class Verdict:
    """A command's score: ``scored`` False when no rule covers its frame; ``success`` whether
    the robot got it right; ``why`` in words."""

    frame: str | None
    scored: bool
    success: bool
    why: str


def take_truth(house, people_locations: dict[str, str]) -> Truth:
    """The ground truth of a :class:`~sim_robots.gpsr_task.house.HouseWorld` now;
    ``people_locations`` maps each person to the location they are at."""
    rooms = {name: place.room for name, place in house.map.places.items()}
    objects = {}
    for obj in house.scenario.object_locations:
        where = house.where_is(obj)
        if where is not None:
            objects[obj] = (where, rooms[where])

    def room_of(where: str) -> str:  # a location, a room, or the start (a guided person)
        if where in rooms:
            return rooms[where]
        return house.map.start_room if where.lower() == DESIGNATED_START else where

    people = tuple(PersonTruth(q.name, people_locations[q.name], room_of(people_locations[q.name]),
                               q.gender, q.pose, q.gesture) for q in house.scenario.people)
    return Truth(objects, {o.name: o.category for o in house.arena.objects},
                 {n: (s.size, s.mass) for n, s in house.map.objects.items()}, people, rooms)


def _at(truth: Truth, where: str) -> list[str]:
    key = normalise(where)
    return [o for o, (place, room) in truth.objects.items()
            if key in (normalise(place), normalise(room))]


def _is(truth: Truth, obj: str, target: str) -> bool:
    key = normalise(target)
    return key in {normalise(obj), normalise(plural(obj)), normalise(truth.categories[obj]),
                   normalise(plural(truth.categories[obj]))}


def _claims_found(said: Sequence[str]) -> bool | None:
    lowered = [s.lower() for s in said]
    if any(n in s for s in lowered for n in _NOT_FOUND):
        return False
    if any(s.startswith(f) for s in lowered for f in _FOUND):
        return True
    return None


def _last_number(said: Sequence[str]) -> int | None:
    for line in reversed(said):
        if "found" in line.lower():
            numbers = _NUMBER.findall(line)
            if numbers:
                return int(numbers[0])
    return None


def _target(params: dict[str, str]) -> str:
    return params.get("object") or params.get("category") or ""


def _find(frame: Frame, said, truth: Truth) -> tuple[bool, str]:
    params = frame.parameters
    where = params.get("room") or params.get("placement")
    if where is None:  # retrieveobj: its default location
        obj = params.get("object", "")
        where = next((truth.objects[o][0] for o in truth.objects if _is(truth, o, obj)), "")
    there = [o for o in _at(truth, where) if _is(truth, o, _target(params))]
    claim = _claims_found(said)
    return claim is bool(there), f"{_target(params)} at {where}: {len(there)} there, " \
        f"robot said {'found' if claim else 'not found' if claim is False else 'nothing'}"


def _count(frame: Frame, said, truth: Truth) -> tuple[bool, str]:
    params = frame.parameters
    if frame.frame == "countgp":
        value = params.get("gender") or params.get("pose")
        n = sum(1 for q in truth.people if normalise(q.room) == normalise(params["room"])
                and normalise(value or "") in (q.gender, q.pose))
        what = f"people {value} in the {params['room']}"
    else:
        where = params.get("placement") or params.get("room")
        n = sum(1 for o in _at(truth, where) if _is(truth, o, _target(params)))
        what = f"{_target(params)} at {where}"
    claim = _last_number(said)
    return claim == n, f"{what}: {n} there, robot said {claim}"


def _extreme(frame: Frame, said, truth: Truth) -> tuple[bool, str]:
    params = frame.parameters
    where = params.get("placement") or params.get("room")
    measure, largest = EXTREMES[normalise(params["obj_property"])]
    candidates = [o for o in _at(truth, where)
                  if not _target(params) or _is(truth, o, _target(params))]
    if not candidates:
        claim = _claims_found(said)
        return claim is False, f"nothing to compare at {where}; robot said {claim}"
    def seen(o: str) -> SeenObject:
        size, mass = truth.shapes[o]
        return SeenObject(o, truth.categories[o], where, (0, 0, 0), size, mass)
    best = (max if largest else min)(candidates, key=lambda o: measure(seen(o)))
    return bool(said) and best in said[-1], f"the {params['obj_property']} at {where} is " \
        f"{best}; robot said {said[-1] if said else 'nothing'!r}"


def _person(frame: Frame, said, truth: Truth) -> tuple[bool, str]:
    params = frame.parameters
    value = params.get("gesture") or params.get("pose") or params.get("gender") or ""
    there = [q for q in truth.people if normalise(q.room) == normalise(params["room"])
             and normalise(value) in (q.gender, q.pose, normalise(q.gesture or ""))]
    claim = _claims_found(said)
    return claim is bool(there), f"a person {value} in the {params['room']}: {len(there)} " \
        f"there, robot said {claim}"


def _attribute(frame: Frame, said, truth: Truth) -> tuple[bool, str]:
    params = frame.parameters
    attr = normalise(params.get("person_attr", ""))
    where = params.get("beacon") or params.get("room") or ""
    there = [q for q in truth.people if normalise(where) in (normalise(q.location),
                                                             normalise(q.room))]
    if attr not in ("gender", "pose"):
        return False, f"attribute {attr!r} has no rule"
    if not there:
        claim = _claims_found(said)
        return claim is False, f"nobody at {where}; robot said {claim}"
    values = {getattr(q, attr) for q in there}
    told = said[-1].lower() if said else ""
    return any(v in told for v in values), f"{attr} at {where}: {sorted(values)}; robot said " \
        f"{told!r}"


def _guide(frame: Frame, said, truth: Truth, after: Truth) -> tuple[bool, str]:
    params = frame.parameters
    waiting = [q.name for q in truth.people if normalise(q.location) == normalise(
        params["beacon"])]
    goal_room = truth.rooms.get(params["destination"], params["destination"])
    arrived = [q.name for q in after.people if q.name in waiting and q.room == goal_room]
    return bool(waiting) == bool(arrived) and (not waiting or arrived == waiting), \
        f"waiting at {params['beacon']}: {waiting}; in the {goal_room} after: {arrived}"


Rule = Callable[..., tuple[bool, str]]
RULES: dict[str, Rule] = {
    "findobjcat": _find, "retrieveobjfrom": _find, "retrieveobj": _find,
    "count_objcat": _count, "find_threecat": _count, "countgp": _count,
    "findobjcatextreme": _extreme, "find_person_attr": _person, "ngpperson": _attribute,
}
"""Each scored frame's rule (``guide`` also needs the house after the command: :func:`judge`)."""


def judge(frame: Frame, said: Sequence[str], before: Truth, after: Truth) -> Verdict:
    """The verdict on one command (see the module doc)."""
    name = frame.frame
    if name is None or frame.incomplete:
        return Verdict(name, False, False, "the command was not understood or incomplete")
    if name == "guide":
        ok, why = _guide(frame, said, before, after)
    elif name in RULES:
        ok, why = RULES[name](frame, said, before)
    else:
        return Verdict(name, False, False, f"no referee rule for {name!r} yet")
    return Verdict(name, True, ok, why)
