"""The house's ground truth on the wire: :class:`~taig_interfaces_py.HouseTruth` from a
:class:`~sim_robots.tasks.gpsr.house.HouseWorld` (the simulator's side), and the referee's
:class:`~sim_robots.tasks.gpsr.referee.Truth` from a received one (the scorer's side).

Where a thing is, in words, comes from where its body is: an object lies on the placement
whose footprint is under it (:meth:`HouseWorld.where_is`), a person is at the beacon furniture
they sit or lie on, or else at the beacon whose waiting spot (for a bare beacon, its pose) is
within :data:`~sim_robots.tasks.gpsr.detector.BEACON_REACH` of them — the nearest — and
otherwise just in the room they stand in. So a guided person who was left in the destination's room counts
as there, whichever spot they were left on.
"""
from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from datetime import datetime

from sim_robots.tasks.gpsr.detector import BEACON_REACH
from sim_robots.tasks.gpsr.fake_world import OPERATOR
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.house_map import HouseMap
from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.tasks.gpsr.referee import PersonTruth, Truth, talk_answers
from taig_interfaces_py import HouseObject, HousePerson, HouseTruth


def person_location(house_map: HouseMap, x: float, y: float) -> tuple[str, str] | None:
    """(location, room) of a person at (x, y): the beacon furniture they sit or lie on, else
    the nearest beacon within :data:`BEACON_REACH` of its waiting spot, else the room itself;
    None outside the house."""
    room = house_map.room_at(x, y)
    if room is None:
        return None
    on = next((pl.name for pl in house_map.places.values() if pl.beacon and pl.covers(x, y)),
              None)
    if on is not None:  # sitting or lying on it
        return on, room
    near = min(((math.dist(pl.spot or pl.pose[:2], (x, y)), pl.name)
                for pl in house_map.places.values() if pl.beacon and pl.room == room),
               default=None)
    if near is not None and near[0] <= BEACON_REACH:
        return near[1], room
    return room, room


def house_truth(house: HouseWorld, *, seq: int, stamp: float, robot_pose: Sequence[float],
                following: Collection[str] = (), held: Mapping[str, str] | None = None,
                operator_room: str | None = None,
                operator_object: str | None = None,
                spoken_to: Sequence[str] = ()) -> HouseTruth:
    """The truth of ``house`` now, with the robot at ``robot_pose`` (x, y, yaw), the people
    named in ``following`` following it, ``held`` what people carry (object -> holder), the
    operator in ``operator_room`` (None: at the start) and their own object put on
    ``operator_object``. A person outside every room (never, unless a test moved them there)
    is at the designated start's room."""
    hmap = house.map
    held = dict(held or {})
    categories = {o.name: o.category for o in house.arena.objects}
    objects = []
    for name in sorted(house.scenario.object_locations):
        position = house.position(house.body_of("object", name))
        placement = None if name in held else house.where_is(name)
        shape = hmap.objects[name]
        objects.append(HouseObject(name, categories[name], placement,
                                   hmap.places[placement].room if placement else None,
                                   position, shape.size, shape.mass))
    people = []
    for q in house.scenario.people:
        position = house.position(house.body_of("person", q.name))
        location, room = person_location(hmap, position[0], position[1]) or (
            hmap.start_room, hmap.start_room)
        worn = q.clothes
        people.append(HousePerson(q.name, location, room, position, q.gender, q.pose, q.gesture,
                                  worn.colour if worn else None, following=q.name in following,
                                  clothes=worn.type if worn else None))
    return HouseTruth(seq=seq, stamp=stamp, robot_pose=tuple(robot_pose),
                      robot_room=hmap.room_at(robot_pose[0], robot_pose[1]),
                      start_room=hmap.start_room,
                      rooms={name: pl.room for name, pl in hmap.places.items()},
                      objects=tuple(objects), people=tuple(people), held=held,
                      operator_room=operator_room, operator_object=operator_object,
                      spoken_to=tuple(spoken_to))


def referee_truth(truth: HouseTruth, arena: Arena, now: datetime | None = None) -> Truth:
    """The referee's :class:`Truth` of a received :class:`HouseTruth` (objects on no placement
    are left out of ``objects``, as :func:`~sim_robots.tasks.gpsr.referee.take_truth` does; a
    held object is with its holder, in the holder's room), with the answers to ``arena``'s
    talk phrases at ``now`` (default: the clock's; the house does not know the clock's
    words)."""
    rooms = {q.name: q.room for q in truth.people}
    rooms[OPERATOR] = truth.operator_room or truth.start_room
    return Truth(
        objects={o.name: (o.placement, o.room) for o in truth.objects if o.placement},
        categories={o.name: o.category for o in truth.objects},
        shapes={o.name: (o.size, o.mass) for o in truth.objects},
        people=tuple(PersonTruth(name=q.name, location=q.location, room=q.room, gender=q.gender,
                                 pose=q.pose, gesture=q.gesture, colour=q.shirt_colour,
                                 clothes=q.clothes)
                     for q in truth.people),
        rooms=dict(truth.rooms),
        held={obj: (holder, rooms.get(holder, truth.start_room))
              for obj, holder in truth.held.items()},
        operator_object=truth.operator_object, talk=talk_answers(arena, now),
        start_room=truth.start_room, spoken_to=tuple(truth.spoken_to))
