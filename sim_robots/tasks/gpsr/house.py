"""The home world in PyBullet: walls with doors, furniture, objects and people, built from an
arena's map and a scenario.

:class:`HouseWorld` connects its own headless client (``p.DIRECT``) like
:class:`sim_robots.world.world.World`, and reuses its renderer (:class:`sim_robots.world.world.Renderer`)
and URDF conventions. Walls are the union of the rooms' edges with the door gaps cut out, so a
wall two rooms share is one body. Every body is registered in :attr:`HouseWorld.bodies` with its
kind (``wall``, ``furniture``, ``object``, ``person``) and name: the ground truth a referee
reads, and what a segmentation-mask detector maps body ids back to.

Objects lie on their placement's top, spread along its length; a standing person waits on
their beacon's spot facing away from the furniture; a sitting one sits on its front edge and a
lying one lies on it (on the spot when the beacon is bare) — when it is low enough to sit or
lie on (:data:`SEAT_MAX`); at a table, desk or shelf they sit or lie on the floor at its spot,
not on its top among the objects.
"""
from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pybullet as p

from sim_robots.tasks.gpsr.house_map import HouseMap, Place
from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.tasks.gpsr.person_model import base_pitch, person_urdf
from sim_robots.tasks.gpsr.scenario import UNDRAWN, Person, Scenario
from sim_robots.world.world import Light, Renderer

WALL_RGBA = (0.9, 0.88, 0.82, 1.0)
FURNITURE_RGBA = (0.55, 0.4, 0.25, 1.0)
FLOOR_RGBA = (0.3, 0.28, 0.26, 1.0)
KINDS = ("wall", "furniture", "object", "person")
SEAT_MAX = 0.6
"""Furniture higher than this (m) is not sat or lain on (a bed, a couch are lower; a table, a
desk, a counter, a bookcase higher): a person lying on a dining table would hide everything on
it from every side, which no viewpoint could look past."""
LYING_HALF = 0.85
"""How far (m) a lying person's body origin is from the middle of what they lie on: half their
length, so they lie centred on it — less on furniture shorter than that, so the origin (where
the ground truth says they are) stays over it, never past a wall behind a short desk."""


@dataclass(frozen=True)
class Body:
    """A body of the house: its kind (one of :data:`KINDS`) and name."""

    kind: str
    name: str


def _intervals_minus(intervals: list[tuple[float, float]], gaps: list[tuple[float, float]]
                     ) -> list[tuple[float, float]]:
    """The union of ``intervals`` with ``gaps`` cut out (pieces shorter than 1 mm dropped)."""
    merged: list[list[float]] = []
    for lo, hi in sorted(intervals):
        if merged and lo <= merged[-1][1] + 1e-9:
            merged[-1][1] = max(merged[-1][1], hi)
        else:
            merged.append([lo, hi])
    pieces = [tuple(m) for m in merged]
    for glo, ghi in gaps:
        cut = []
        for lo, hi in pieces:
            cut += [(lo, min(hi, glo)), (max(lo, ghi), hi)] if glo < hi and ghi > lo \
                else [(lo, hi)]
        pieces = [(lo, hi) for lo, hi in cut if hi - lo > 1e-3]
    return pieces


def wall_segments(house: HouseMap) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The walls as (start, end) segments: every room edge, merged where rooms share it, with
    the doors cut out."""
    edges: dict[tuple[bool, float], list[tuple[float, float]]] = {}
    for r in house.rooms.values():
        for vertical, at, lo, hi in ((True, r.x0, r.y0, r.y1), (True, r.x1, r.y0, r.y1),
                                     (False, r.y0, r.x0, r.x1), (False, r.y1, r.x0, r.x1)):
            edges.setdefault((vertical, round(at, 6)), []).append((lo, hi))
    segments = []
    for (vertical, at), intervals in sorted(edges.items()):
        gaps = [((d.at[1] if vertical else d.at[0]) - d.width / 2,
                 (d.at[1] if vertical else d.at[0]) + d.width / 2)
                for d in house.doors if d.vertical == vertical
                and abs((d.at[0] if vertical else d.at[1]) - at) < 1e-6]
        for lo, hi in _intervals_minus(intervals, gaps):
            segments.append(((at, lo), (at, hi)) if vertical else ((lo, at), (hi, at)))
    return segments


def _quat(yaw: float, pitch: float = 0.0) -> list[float]:
    return list(p.getQuaternionFromEuler([0.0, pitch, yaw]))


class HouseWorld:
    """A headless PyBullet house (see the module doc). Close it (or use ``with``)."""

    def __init__(self, arena: Arena, house: HouseMap, scenario: Scenario, *,
                 renderer: str = "auto") -> None:
        self.arena = arena
        self.map = house
        self.scenario = scenario
        self.client = p.connect(p.DIRECT)
        self._tmp = tempfile.TemporaryDirectory(prefix="taig_house_")
        self.urdf_dir = Path(self._tmp.name)
        """Where the house's generated URDF files live (for bodies added later, e.g. a robot)."""
        self.bodies: dict[int, Body] = {}
        self.renderer: Renderer | None = None
        try:
            p.setGravity(0, 0, -9.81, physicsClientId=self.client)
            self.renderer = Renderer(self.client, renderer)
            self.light = Light()
            self._build()
        except Exception:
            self.close()
            raise

    # --- building ----------------------------------------------------------------------------
    def _box(self, kind: str, name: str, half: tuple[float, float, float],
             xyz: tuple[float, float, float], yaw: float, rgba, mass: float = 0.0) -> int:
        c = self.client
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=list(half), rgbaColor=list(rgba),
                                     specularColor=[0, 0, 0], physicsClientId=c)
        collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(half), physicsClientId=c)
        body = p.createMultiBody(mass, collision, visual, list(xyz), _quat(yaw),
                                 physicsClientId=c)
        if kind != "floor":
            self.bodies[body] = Body(kind, name)
        return body

    def _build(self) -> None:
        rooms = self.map.rooms.values()
        x0, y0 = min(r.x0 for r in rooms), min(r.y0 for r in rooms)
        x1, y1 = max(r.x1 for r in rooms), max(r.y1 for r in rooms)
        self._box("floor", "floor", ((x1 - x0) / 2 + 1, (y1 - y0) / 2 + 1, 0.01),
                  ((x0 + x1) / 2, (y0 + y1) / 2, -0.01), 0.0, FLOOR_RGBA)
        t, h = self.map.wall_thickness, self.map.wall_height
        for i, ((ax, ay), (bx, by)) in enumerate(wall_segments(self.map)):
            length = math.hypot(bx - ax, by - ay)
            self._box("wall", f"wall {i}", (length / 2 + t / 2, t / 2, h / 2),
                      ((ax + bx) / 2, (ay + by) / 2, h / 2), math.atan2(by - ay, bx - ax),
                      WALL_RGBA)
        for place in self.map.places.values():
            if place.furniture:
                length, depth, height = place.size
                self._box("furniture", place.name, (length / 2, depth / 2, height / 2),
                          (place.pose[0], place.pose[1], height / 2), place.pose[2],
                          FURNITURE_RGBA)
        by_place: dict[str, list[str]] = {}
        for obj, where in sorted(self.scenario.object_locations.items()):
            by_place.setdefault(where, []).append(obj)
        for where, objects in by_place.items():
            for i, obj in enumerate(objects):
                self._put_object(obj, self.map.places[where], i, len(objects))
        for person in self.scenario.people:
            self._put_person(person)

    def _put_object(self, name: str, place: Place, index: int, count: int) -> None:
        shape = self.map.objects[name]
        x, y, yaw = place.pose
        along = ((index + 1) / (count + 1) - 0.5) * place.size[0]
        position = (x + math.cos(yaw) * along, y + math.sin(yaw) * along,
                    place.size[2] + shape.size[2] / 2)
        self._box("object", name, tuple(s / 2 for s in shape.size), position, yaw, shape.rgba)

    def _floor_lying(self, place: Place, spot: tuple[float, float], away: float
                     ) -> tuple[float, tuple[float, float]]:
        """(facing, origin) of a person lying on the floor at ``place``'s ``spot``: along its
        front, centred on the spot or as near it as the whole body stays in the place's room
        (a lying body lies along -facing from its origin, 2 x :data:`LYING_HALF` m), never
        through a wall into the next room, its origin nearer this beacon than any other (the
        ground truth's rule); straight out from the spot when no such fits."""
        along = place.pose[2]
        options = [(along, shift * math.cos(along), shift * math.sin(along))
                   for shift in (0.0, 0.3, -0.3, 0.6, -0.6, LYING_HALF, -LYING_HALF)]
        options.append((away + math.pi, math.cos(away) * LYING_HALF,
                        math.sin(away) * LYING_HALF))
        for facing, dx, dy in options:
            cx, cy = spot[0] + dx, spot[1] + dy
            ends = [(cx + math.cos(facing) * d, cy + math.sin(facing) * d)
                    for d in (-LYING_HALF, 0.0, LYING_HALF)]
            origin = (cx + math.cos(facing) * LYING_HALF, cy + math.sin(facing) * LYING_HALF)
            if all(self.map.room_at(x, y) == place.room for x, y in ends) \
                    and self._beacon_near(origin, place.room) == place.name:
                return facing, origin
        return along, (spot[0] + math.cos(along) * LYING_HALF,
                       spot[1] + math.sin(along) * LYING_HALF)

    def _beacon_near(self, xy: tuple[float, float], room: str, reach: float = 1.2
                     ) -> str | None:
        """The beacon of ``room`` whose spot is nearest ``xy``, within ``reach`` m: where the
        ground truth (``truth_wire.person_location``, from the body's origin) puts a person
        lying there."""
        near = min(((math.dist(pl.spot or pl.pose[:2], xy), pl.name)
                    for pl in self.map.places.values() if pl.beacon and pl.room == room),
                   default=None)
        return near[1] if near is not None and near[0] <= reach else None

    def _put_person(self, person: Person) -> None:
        place = self.map.places[person.location]
        spot = place.spot or place.pose[:2]
        facing = math.atan2(spot[1] - place.pose[1], spot[0] - place.pose[0]) \
            if spot != place.pose[:2] else place.pose[2]
        on_it = place.furniture and place.size[2] <= SEAT_MAX
        seat = place.size[2] if on_it and person.pose == "sitting" else 0.45
        if person.pose == "standing" or not on_it:
            xy = spot
        else:  # on the furniture: sitting on its front edge, lying along it
            reach = place.size[1] / 2 - 0.25 if person.pose == "sitting" else -0.85
            xy = (place.pose[0] + math.cos(facing) * reach, place.pose[1]
                  + math.sin(facing) * reach)
        if person.pose == "lying" and (on_it or not place.furniture):
            facing = place.pose[2]  # centred along it, the body's origin kept over it
            along = min(LYING_HALF, place.size[0] / 2 - 0.05) if on_it else LYING_HALF
            xy = (place.pose[0] + math.cos(facing) * along, place.pose[1]
                  + math.sin(facing) * along)
        elif person.pose == "lying":  # at high furniture: on the floor in front of it
            facing, xy = self._floor_lying(place, spot, facing)
        z = (place.size[2] if on_it else 0.0) + 0.2 if person.pose == "lying" else 0.0
        path = self.urdf_dir / f"person_{person.name}.urdf"
        path.write_text(person_urdf(person.pose, person.gesture,
                                    person.clothes.rgba if person.clothes else UNDRAWN,
                                    seat), encoding="utf-8")
        body = p.loadURDF(str(path), [xy[0], xy[1], z], _quat(facing, base_pitch(person.pose)),
                          useFixedBase=True, physicsClientId=self.client)
        self.bodies[body] = Body("person", person.name)

    # --- ground truth ------------------------------------------------------------------------
    def body_of(self, kind: str, name: str) -> int:
        """The body id of the ``kind`` called ``name``; KeyError naming it when absent."""
        for body, entry in self.bodies.items():
            if entry == Body(kind, name):
                return body
        raise KeyError(f"no {kind} called {name!r} in this house")

    def position(self, body: int) -> tuple[float, float, float]:
        """Where ``body`` is now."""
        xyz, _ = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return tuple(xyz)

    def move_body(self, body: int, xy: tuple[float, float]) -> None:
        """Put ``body`` at ``xy`` keeping its height and orientation (a guided person)."""
        (_, _, z), quat = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        p.resetBasePositionAndOrientation(body, [xy[0], xy[1], z], quat,
                                          physicsClientId=self.client)

    def put_on(self, obj: str, placement: str) -> None:
        """Lay the object on the middle of ``placement``'s top (put down by whoever carried
        it); KeyError naming an unknown one."""
        place, body = self.map.places[placement], self.body_of("object", obj)
        _, quat = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        top = place.size[2] + self.map.objects[obj].size[2] / 2
        p.resetBasePositionAndOrientation(body, [place.pose[0], place.pose[1], top], quat,
                                          physicsClientId=self.client)

    def where_is(self, obj: str) -> str | None:
        """The location the object lies on now (the furniture under it), or None."""
        x, y, _ = self.position(self.body_of("object", obj))
        return next((pl.name for pl in self.map.places.values() if pl.covers(x, y)), None)

    def close(self) -> None:
        """Disconnect the client and remove the URDF files (idempotent)."""
        if self.client is not None and p.isConnected(self.client):
            if self.renderer is not None:
                self.renderer.close()
            p.disconnect(self.client)
        self.client = None
        self._tmp.cleanup()

    def __enter__(self) -> HouseWorld:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
