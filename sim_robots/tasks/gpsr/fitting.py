"""Fitting a scenario to the commands it is played with: the people and objects the commands
ask about put where they ask (for the GPSR benchmark and ``make gpsr``).

A generated command names a person at a beacon, or an object on a placement, that the fixed
scenario may not have there; the robot would then be judged on a question without an answer.
:func:`fit_scenario` moves the named people to the beacons the commands say (one person per
beacon: whoever stood there moves to a free one), and, with the probabilities below, puts a
described person (gesture, pose, gender, clothes) in the room a command names and an asked-about object
on its placement — "most of the time", so that "it was not there" answers stay in the episode.
Seeded: the same ``rng`` gives the same scenario. :func:`scenario_yaml` writes the result as a
scenario file for the house simulator, which reads one.
"""
from __future__ import annotations

import random
from dataclasses import replace

import yaml

from sim_robots.tasks.gpsr.language.arena import Arena, normalise
from sim_robots.tasks.gpsr.scenario import Clothes, Person, Scenario, clothes_in
from taig_interfaces_py import Frame

PUT_OBJECT = 0.7
"""How often an object a command looks for at a placement (or in a room) is put there."""
PUT_PERSON = 0.5
"""How often a person with the gesture, pose, gender or clothes a command describes is put in
the room."""


def _spelled(arena: Arena, name: str) -> str:
    return next((n for n in arena.names if normalise(n) == normalise(name)), name)


def fit_scenario(arena: Arena, base: Scenario, frames: list[Frame], rng: random.Random
                 ) -> Scenario:
    """``base`` with the people and objects ``frames`` ask about put where they ask (module
    doc). A person moved off a beacon another needs goes to a free beacon."""
    people = {q.name: q for q in base.people}
    objects = dict(base.object_locations)
    beacons = [loc for loc in arena.locations if loc.beacon]
    needed: set[str] = set()

    def free_beacon(room: str | None = None) -> str:
        taken = {q.location for q in people.values()}
        pool = [b.name for b in beacons if (room is None or b.room == room)
                and b.name not in taken] or [b.name for b in beacons
                                             if room is None or b.room == room]
        return rng.choice(pool)

    def place(name: str, where: str, **looks) -> None:
        for other in list(people.values()):  # one person per beacon
            if other.location == where and other.name != name:
                people[other.name] = replace(other, location=free_beacon())
        if name in people:
            people[name] = replace(people[name], location=where, **looks)
        else:
            gender = looks.pop("gender", None) or rng.choice(sorted(arena.names[name]))
            clothes = looks.pop("clothes", None)
            worn = [Clothes(c, k) for c in sorted(arena.colours) for k in sorted(arena.clothes)]
            if clothes is None and worn:
                clothes = rng.choice(worn)
            people[name] = Person(name, gender, clothes,
                                  looks.pop("pose", None) or rng.choice(sorted(arena.poses)),
                                  looks.pop("gesture", None), where)
        needed.add(name)

    # people the commands say where they are first, then those they only name
    for frame in sorted(frames, key=lambda f: not f.parameters.get("beacon")):
        params = frame.parameters
        if params.get("name"):
            name = _spelled(arena, params["name"])
            if name not in needed:
                beacon = params.get("beacon")
                room = next((b.room for b in beacons
                             if normalise(b.room) == normalise(params.get("room", ""))), None)
                if beacon and arena.location(beacon):
                    where = beacon
                elif room is not None:  # "meet Linda in the kitchen": at a beacon there
                    where = people[name].location if name in people and arena.location(
                        people[name].location).room == room else free_beacon(room)
                else:
                    where = people[name].location if name in people else free_beacon()
                place(name, where)
        described: dict = {k: params[k] for k in ("gesture", "pose", "gender")
                           if params.get(k)}
        worn = clothes_in(arena, params["clothes"]) if params.get("clothes") else None
        if worn is not None:
            described["clothes"] = worn
        if described and params.get("room") and rng.random() < PUT_PERSON:
            genders = [g for g in ("female", "male") if described.get("gender") in (None, g)]
            gender = rng.choice(genders)
            pool = sorted(n for n, gs in arena.names.items() if gender in gs
                          and n not in people)
            if pool:
                place(rng.choice(pool), free_beacon(params["room"]), gender=gender,
                      **{k: v for k, v in described.items() if k != "gender"})
        obj = params.get("object")
        where = params.get("placement") or params.get("room")
        if obj and where and rng.random() < PUT_OBJECT:
            spots = [loc.name for loc in arena.locations if loc.placement
                     and normalise(where) in (normalise(loc.name), normalise(loc.room))]
            if spots and any(normalise(o.name) == normalise(obj) for o in arena.objects):
                objects[next(o.name for o in arena.objects
                             if normalise(o.name) == normalise(obj))] = rng.choice(spots)
    return Scenario(base.path, tuple(people.values()), objects)


def scenario_yaml(arena: Arena, scenario: Scenario) -> str:
    """``scenario`` as a scenario file (for the house simulator, which reads one)."""
    people = [{"name": q.name, "gender": q.gender,
               **({"clothes": str(q.clothes)} if q.clothes else {}), "pose": q.pose,
               "gesture": q.gesture or "none", "location": q.location, "helpful": q.helpful,
               "answers": q.answers} for q in scenario.people]
    absent = sorted(o.name for o in arena.objects if o.name not in scenario.object_locations)
    return yaml.safe_dump({"taig_gpsr_scenario": 1, "people": people,
                           "objects": dict(scenario.object_locations), "absent": absent},
                          sort_keys=False)
