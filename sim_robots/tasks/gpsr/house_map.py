"""The home world's map: where an arena's rooms, furniture and locations are (``map.yaml``).

The arena (:mod:`sim_robots.tasks.gpsr.language.arena`) says what a house holds; the map says where: a
rectangle per room, doors in the walls rooms share, a pose and size per location (furniture, or
a bare spot of height 0), where a person waits at each beacon, the robot's start, and each
object's size, mass and colour. :func:`load_house_map` reads the file and checks it against the
arena: every room, location and object of the arena is placed, nothing else is, and everything
fits (furniture inside its room, rooms apart, doors in a shared wall, spots clear of furniture).
Every problem raises :class:`MapError` naming the file and the entry.

The file format is documented at the top of ``config/gpsr/map.yaml``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.world.config import SimConfigError, config_dir, load_yaml

MAP_VERSION = 1
_EPS = 1e-6
_TOP_KEYS = {"taig_house_map", "wall", "start", "rooms", "doors", "locations", "objects"}


class MapError(ValueError):
    """A map file that cannot be read or does not fit its arena (the message names the entry)."""


@dataclass(frozen=True)
class Room:
    """An axis-aligned room rectangle, metres."""

    name: str
    x0: float
    y0: float
    x1: float
    y1: float

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True when (x, y) lies inside, at least ``margin`` from every wall."""
        return (self.x0 + margin - _EPS <= x <= self.x1 - margin + _EPS
                and self.y0 + margin - _EPS <= y <= self.y1 - margin + _EPS)

    @property
    def centre(self) -> tuple[float, float]:
        """The middle of the room."""
        return ((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)


@dataclass(frozen=True)
class Door:
    """A gap of ``width`` centred at ``at`` in the wall two rooms share; ``vertical`` when that
    wall runs along y (a constant x)."""

    rooms: tuple[str, str]
    at: tuple[float, float]
    width: float
    vertical: bool


@dataclass(frozen=True)
class Place:
    """A location of the arena placed in the house."""

    name: str
    room: str
    pose: tuple[float, float, float]
    size: tuple[float, float, float]
    beacon: bool
    placement: bool
    spot: tuple[float, float] | None = None

    @property
    def furniture(self) -> bool:
        """True when something stands there (a bare spot has height 0)."""
        return self.size[2] > 0

    def corners(self) -> list[tuple[float, float]]:
        """The footprint's corners in the house frame."""
        x, y, yaw = self.pose
        hl, hw = self.size[0] / 2, self.size[1] / 2
        c, s = math.cos(yaw), math.sin(yaw)
        return [(x + c * dx - s * dy, y + s * dx + c * dy)
                for dx, dy in ((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw))]

    def covers(self, x: float, y: float) -> bool:
        """True when (x, y) lies on this furniture's footprint."""
        if not self.furniture:
            return False
        px, py, yaw = self.pose
        c, s = math.cos(-yaw), math.sin(-yaw)
        dx, dy = c * (x - px) - s * (y - py), s * (x - px) + c * (y - py)
        return abs(dx) <= self.size[0] / 2 + _EPS and abs(dy) <= self.size[1] / 2 + _EPS


@dataclass(frozen=True)
class ObjectShape:
    """An object's extents (m), mass (kg) and colour."""

    size: tuple[float, float, float]
    mass: float
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True)
class HouseMap:
    """An arena's map (see the module doc)."""

    path: Path
    wall_thickness: float
    wall_height: float
    start_room: str
    start_pose: tuple[float, float, float]
    rooms: dict[str, Room]
    doors: tuple[Door, ...]
    places: dict[str, Place]
    objects: dict[str, ObjectShape]

    def room_at(self, x: float, y: float) -> str | None:
        """The room containing (x, y), or None outside the house."""
        return next((r.name for r in self.rooms.values() if r.contains(x, y)), None)


def default_map_path() -> Path:
    """The default arena's map, ``config/gpsr/map.yaml``."""
    return config_dir() / "gpsr" / "map.yaml"


class _Reader:
    """Reads one map file, every error naming the file and the entry."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def error(self, entry: str, problem: str) -> MapError:
        return MapError(f"{self.path}: {entry}: {problem}")

    def numbers(self, entry: str, value: Any, n: int, positive: bool = False,
                non_negative: bool = False) -> tuple[float, ...]:
        if (not isinstance(value, list) or len(value) != n
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
            raise self.error(entry, f"expected a list of {n} numbers, got {value!r}")
        out = tuple(float(v) for v in value)
        if not all(math.isfinite(v) for v in out):
            raise self.error(entry, f"numbers must be finite, got {value!r}")
        if positive and min(out) <= 0:
            raise self.error(entry, f"every value must be positive, got {value!r}")
        if non_negative and min(out) < 0:
            raise self.error(entry, f"no value may be negative, got {value!r}")
        return out

    def mapping(self, entry: str, value: Any, keys: set[str], required: set[str]) -> dict:
        if not isinstance(value, dict):
            raise self.error(entry, f"expected a mapping, got {value!r}")
        unknown = set(value) - keys
        if unknown:
            raise self.error(entry, f"unknown field(s) {sorted(unknown)} (known: {sorted(keys)})")
        missing = required - set(value)
        if missing:
            raise self.error(entry, f"missing field(s) {sorted(missing)}")
        return value


def _same_names(reader: _Reader, kind: str, placed: set[str], known: set[str]) -> None:
    if placed - known:
        name = sorted(placed - known)[0]
        raise reader.error(f"{kind} {name!r}", f"not a {kind} of the arena (arena {kind}s: "
                           f"{', '.join(sorted(known))})")
    if known - placed:
        raise reader.error(kind + "s", f"the arena's {kind} {sorted(known - placed)[0]!r} is "
                           "not placed")


def _named(reader: _Reader, entry: str, data: Any) -> dict[str, Any]:
    """``data`` checked to be a mapping of names (anything may be named; the caller checks
    the names against the arena)."""
    if not isinstance(data, dict) or not all(isinstance(k, str) for k in data):
        raise reader.error(entry, f"expected a mapping of names, got {data!r}")
    return data


def _read_rooms(reader: _Reader, data: Any, arena: Arena) -> dict[str, Room]:
    data = _named(reader, "rooms", data)
    _same_names(reader, "room", set(data), set(arena.rooms))
    rooms = {}
    for name, value in data.items():
        x0, y0, x1, y1 = reader.numbers(f"room {name!r}", value, 4)
        if x1 - x0 <= 0 or y1 - y0 <= 0:
            raise reader.error(f"room {name!r}", f"[x0, y0, x1, y1] must have x0 < x1 and "
                               f"y0 < y1, got {value!r}")
        rooms[name] = Room(name, x0, y0, x1, y1)
    ordered = list(rooms.values())
    for i, a in enumerate(ordered):
        for b in ordered[i + 1:]:
            if min(a.x1, b.x1) - max(a.x0, b.x0) > _EPS and min(a.y1, b.y1) - max(a.y0, b.y0) > _EPS:
                raise reader.error(f"room {b.name!r}", f"overlaps room {a.name!r}")
    return rooms


def _read_door(reader: _Reader, index: int, value: Any, rooms: dict[str, Room]) -> Door:
    entry = f"door {index}"
    value = reader.mapping(entry, value, {"rooms", "at", "width"}, {"rooms", "at", "width"})
    pair = value["rooms"]
    if not (isinstance(pair, list) and len(pair) == 2 and all(r in rooms for r in pair)):
        raise reader.error(entry, f"rooms must name two rooms of the map, got {pair!r}")
    x, y = reader.numbers(entry + " at", value["at"], 2)
    (width,) = reader.numbers(entry + " width", [value["width"]], 1, positive=True)
    a, b = rooms[pair[0]], rooms[pair[1]]
    half = width / 2
    for vertical, wall in ((True, x), (False, y)):
        shared = ({a.x0, a.x1} & {b.x0, b.x1}) if vertical else ({a.y0, a.y1} & {b.y0, b.y1})
        if not any(abs(wall - s) < _EPS for s in shared):
            continue
        lo = max(a.y0, b.y0) if vertical else max(a.x0, b.x0)
        hi = min(a.y1, b.y1) if vertical else min(a.x1, b.x1)
        along = y if vertical else x
        if lo - _EPS <= along - half and along + half <= hi + _EPS:
            return Door((pair[0], pair[1]), (x, y), width, vertical)
    raise reader.error(entry, f"a {width:g} m door at ({x:g}, {y:g}) is not in a wall that "
                       f"{pair[0]!r} and {pair[1]!r} share")


def _read_place(reader: _Reader, name: str, value: Any, arena: Arena,
                rooms: dict[str, Room]) -> Place:
    entry = f"location {name!r}"
    value = reader.mapping(entry, value, {"pose", "size", "spot"}, {"pose", "size"})
    location = arena.location(name)
    room = rooms[location.room]
    pose = reader.numbers(entry + " pose", value["pose"], 3)
    size = reader.numbers(entry + " size", value["size"], 3, non_negative=True)
    spot = reader.numbers(entry + " spot", value["spot"], 2) if "spot" in value else None
    place = Place(name, room.name, pose, size, location.beacon, location.placement, spot)
    for cx, cy in place.corners():
        if not room.contains(cx, cy):
            raise reader.error(entry, f"its footprint reaches ({cx:.2f}, {cy:.2f}), outside "
                               f"its room {room.name!r} [{room.x0:g}, {room.y0:g}, {room.x1:g}, "
                               f"{room.y1:g}]")
    if location.beacon and spot is None:
        raise reader.error(entry, "a beacon needs a spot [x, y] where a person waits")
    if location.placement and not place.furniture:
        raise reader.error(entry, "a placement needs a height (objects lie on it)")
    if spot is not None and not room.contains(*spot):
        raise reader.error(entry, f"spot {list(spot)} is outside its room {room.name!r}")
    return place


def load_house_map(arena: Arena, path: str | Path | None = None) -> HouseMap:
    """Read the map of ``arena`` (default: :func:`default_map_path`) and check it fits."""
    path = Path(path) if path is not None else default_map_path()
    reader = _Reader(path)
    try:
        data = load_yaml(path)
    except SimConfigError as exc:
        raise MapError(str(exc)) from exc
    reader.mapping("top level", data, _TOP_KEYS, _TOP_KEYS)
    if data["taig_house_map"] != MAP_VERSION:
        raise reader.error("taig_house_map", f"version {data['taig_house_map']!r} is not "
                           f"supported (this reader knows version {MAP_VERSION})")
    wall = reader.mapping("wall", data["wall"], {"thickness", "height"}, {"thickness", "height"})
    thickness, height = reader.numbers("wall", [wall["thickness"], wall["height"]], 2,
                                       positive=True)
    rooms = _read_rooms(reader, data["rooms"], arena)
    if not isinstance(data["doors"], list):
        raise reader.error("doors", f"expected a list, got {data['doors']!r}")
    doors = tuple(_read_door(reader, i, d, rooms) for i, d in enumerate(data["doors"]))
    locations = _named(reader, "locations", data["locations"])
    _same_names(reader, "location", set(locations), {loc.name for loc in arena.locations})
    places = {name: _read_place(reader, name, value, arena, rooms)
              for name, value in locations.items()}
    for place in places.values():
        if place.spot is None:
            continue
        blocker = next((o for o in places.values() if o.covers(*place.spot)), None)
        if blocker is not None:
            raise reader.error(f"location {place.name!r}", f"spot {list(place.spot)} is on "
                               f"the {blocker.name!r}")
    start = reader.mapping("start", data["start"], {"room", "pose"}, {"room", "pose"})
    if start["room"] not in rooms:
        raise reader.error("start", f"room {start['room']!r} is not a room of the map")
    start_pose = reader.numbers("start pose", start["pose"], 3)
    if not rooms[start["room"]].contains(*start_pose[:2]):
        raise reader.error("start", f"pose {list(start_pose)} is outside room {start['room']!r}")
    _check_reachable(reader, start["room"], rooms, doors)
    objects = _read_objects(reader, data["objects"], arena)
    return HouseMap(path, thickness, height, start["room"], start_pose, rooms, doors, places,
                    objects)


def _check_reachable(reader: _Reader, start: str, rooms: dict[str, Room],
                     doors: tuple[Door, ...]) -> None:
    """Every room can be walked into from the start room through the doors (a room with no
    door would be planned to and never reached)."""
    reached, frontier = {start}, [start]
    while frontier:
        here = frontier.pop()
        for door in doors:
            if here in door.rooms:
                there = door.rooms[1] if door.rooms[0] == here else door.rooms[0]
                if there not in reached:
                    reached.add(there)
                    frontier.append(there)
    for name in rooms:
        if name not in reached:
            doorless = not any(name in door.rooms for door in doors)
            raise reader.error(f"room {name!r}", "has no door, so the robot could not enter "
                               "it" if doorless else f"has no way in from the start room "
                               f"{start!r} through the doors")


def _read_objects(reader: _Reader, data: Any, arena: Arena) -> dict[str, ObjectShape]:
    data = _named(reader, "objects", data)
    _same_names(reader, "object", set(data), {o.name for o in arena.objects})
    shapes = {}
    for name, value in data.items():
        entry = f"object {name!r}"
        value = reader.mapping(entry, value, {"size", "mass", "rgba"}, {"size", "mass", "rgba"})
        size = reader.numbers(entry + " size", value["size"], 3, positive=True)
        (mass,) = reader.numbers(entry + " mass", [value["mass"]], 1, positive=True)
        rgba = reader.numbers(entry + " rgba", value["rgba"], 4, non_negative=True)
        if max(rgba) > 1:
            raise reader.error(entry, f"rgba values must lie in [0, 1], got {value['rgba']!r}")
        shapes[name] = ObjectShape(size, mass, rgba)
    return shapes
