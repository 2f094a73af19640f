"""The simulated detector: what the robot's camera frame shows, found in PyBullet's
segmentation mask. It stands in for the thesis's YOLO object and person detector.

One rendering of the robot's camera gives, per pixel, the id of the body seen there (and its
depth). A body is detected when at least ``min_pixels`` of it are visible: what is behind a
wall or another body has no pixels (occlusion), what is outside the image has none (field of
view), and nothing beyond the camera's far plane is drawn (range). Each detection carries its
pixel box and the position estimated from the depth of its own pixels — not the body's true
pose. The class comes from the house's body registry, as YOLO gives a class; a person's gender,
pose, gesture and clothes (colour and type) come from the scenario, standing in for the attribute
classifiers the thesis's team ran on each detected person. An object's size and mass are the
map's for its class (what the robot knows of apples, not a measurement).

Design: render once per heading and read the mask, so occlusion and the field of view are the
renderer's, not re-implemented here, and a body partly hidden counts by its visible pixels.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pybullet as p

from sim_robots.robots.profiles import RobotProfile
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.world_api import Scan, SeenObject, SeenPerson
from sim_robots.world.config import CameraSpec

DEFAULT_CAMERA = CameraSpec(width=160, height=120, vfov_deg=45.0, near=0.05, far=8.0,
                            frame_id="camera_link", pitch_rad=-0.25)
"""A small head camera: enough pixels to find a can at a few metres, cheap to render."""
HEAD_PITCHES = (DEFAULT_CAMERA.pitch_rad, -0.7, 0.35)
"""Head-camera pitches (rad, up positive) a scan turns a full circle at: ahead, down at low
furniture close by (a nightstand, a side table), up at high shelves (the bookcase's top). The
in-process robot and the robot over ROS (``gesture`` ``head``) scan at the same ones; a robot's
head reaches them (its profile's ``head.pitch_range``; :func:`robot_detector` refuses one that
does not)."""
CAMERA_HEIGHT = 1.15
"""Height of the head camera above the floor, m, of a detector made for no robot (a robot's
detector, :func:`robot_detector`, is at its head's ``camera_height``)."""
BEACON_REACH = 1.5
"""A person within this distance of a beacon's spot is reported at that beacon."""


@dataclass(frozen=True)
class Detection:
    """One body seen in one image: its id, kind and name, how many pixels of it are visible,
    its pixel box (u0, v0, u1, v1) and the position estimated from their depth."""

    body: int
    kind: str
    name: str
    pixels: int
    box: tuple[int, int, int, int]
    position: tuple[float, float, float]


def robot_detector(house: HouseWorld, robot: RobotProfile, pitch: float | None = None) -> Detector:
    """The detector of ``robot``'s head camera in ``house``: :data:`DEFAULT_CAMERA`'s image on the
    robot's camera link, at its head's height and offset ahead, pitched to ``pitch`` (None: the
    default pitch). ValueError for a robot without a head, or a pitch its head cannot reach."""
    head = robot.head
    if head is None:
        raise ValueError(f"robot {robot.name!r} has no head (its profile names none)")
    camera = DEFAULT_CAMERA if pitch is None else replace(DEFAULT_CAMERA, pitch_rad=pitch)
    low, high = head.pitch_range
    if not low <= camera.pitch_rad <= high:
        raise ValueError(f"robot {robot.name!r}: a camera pitch of {camera.pitch_rad} rad is out "
                         f"of its head's range [{low}, {high}]")
    return Detector(house, replace(camera, frame_id=robot.camera_link),
                    height=head.camera_height, ahead=head.camera_ahead)


class Detector:
    """Finds objects and people in the camera image of a :class:`HouseWorld` (module doc)."""

    def __init__(self, house: HouseWorld, camera: CameraSpec = DEFAULT_CAMERA,
                 min_pixels: int = 6, height: float = CAMERA_HEIGHT, ahead: float = 0.0) -> None:
        self.house = house
        self.camera = camera
        self.min_pixels = min_pixels
        self.height = height
        self.ahead = ahead
        """How far in front of the base centre the camera sits, m (a robot body is behind its
        head camera, never in its view)."""
        self._people = {q.name: q for q in house.scenario.people}

    def _matrices(self, x: float, y: float, yaw: float) -> tuple[list[float], list[float]]:
        pitch = self.camera.pitch_rad
        x, y = x + math.cos(yaw) * self.ahead, y + math.sin(yaw) * self.ahead
        eye = [x, y, self.height]
        ahead = [x + math.cos(yaw) * math.cos(pitch), y + math.sin(yaw) * math.cos(pitch),
                 self.height + math.sin(pitch)]
        view = p.computeViewMatrix(eye, ahead, [0, 0, 1])
        proj = p.computeProjectionMatrixFOV(self.camera.vfov_deg,
                                            self.camera.width / self.camera.height,
                                            self.camera.near, self.camera.far)
        return view, proj

    def render(self, x: float, y: float, yaw: float) -> np.ndarray:
        """The camera's picture (height x width x 3, uint8 RGB) of a robot at (x, y) facing
        ``yaw``: the view :meth:`detect` reads."""
        view, _ = self._matrices(x, y, yaw)
        return self.house.renderer.render(self.camera, view, self.house.light)

    def detect(self, x: float, y: float, yaw: float) -> list[Detection]:
        """The objects and people seen by the camera of a robot at (x, y) facing ``yaw``."""
        spec = self.camera
        view, proj = self._matrices(x, y, yaw)
        renderer = p.ER_BULLET_HARDWARE_OPENGL if self.house.renderer.name == "egl" \
            else p.ER_TINY_RENDERER
        _, _, _, depth, seg = p.getCameraImage(spec.width, spec.height, view, proj,
                                               renderer=renderer,
                                               physicsClientId=self.house.client)
        seg = np.asarray(seg, dtype=np.int64).reshape(spec.height, spec.width)
        depth = np.asarray(depth, dtype=np.float64).reshape(spec.height, spec.width)
        unproject = np.linalg.inv(np.array(proj).reshape(4, 4).T @ np.array(view).reshape(4, 4).T)
        found = []
        for body in np.unique(seg):
            entry = self.house.bodies.get(int(body))
            if entry is None or entry.kind not in ("object", "person"):
                continue
            vs, us = np.nonzero(seg == body)
            if len(us) < self.min_pixels:
                continue
            ndc = np.stack([(2 * us + 1) / spec.width - 1, 1 - (2 * vs + 1) / spec.height,
                            2 * depth[vs, us] - 1, np.ones(len(us))])
            world = unproject @ ndc
            points = (world[:3] / world[3]).T
            found.append(Detection(int(body), entry.kind, entry.name, len(us),
                                   (int(us.min()), int(vs.min()), int(us.max()), int(vs.max())),
                                   tuple(float(v) for v in np.median(points, axis=0))))
        return found

    def look_around(self, x: float, y: float, headings: int = 8) -> list[Detection]:
        """Everything seen turning a full circle at (x, y) in ``headings`` steps (each body
        once, from the view that showed most of it)."""
        best: dict[int, Detection] = {}
        for k in range(headings):
            for d in self.detect(x, y, 2 * math.pi * k / headings):
                if d.body not in best or d.pixels > best[d.body].pixels:
                    best[d.body] = d
        return sorted(best.values(), key=lambda d: (d.kind, d.name))

    def scan(self, x: float, y: float, headings: int = 8) -> Scan:
        """:meth:`look_around` as the GPSR primitives read it: what was seen in the robot's
        own room (a search is of the current room; what shows through a door is left out)."""
        house = self.house
        room = house.map.room_at(x, y) or ""
        objects, people = [], []
        categories = {o.name: o.category for o in house.arena.objects}
        for d in self.look_around(x, y, headings):
            px, py, _ = d.position
            if house.map.room_at(px, py) != room:
                continue
            if d.kind == "object":
                shape = house.map.objects[d.name]
                place = next((pl.name for pl in house.map.places.values()
                              if pl.covers(px, py)), room)
                objects.append(SeenObject(d.name, categories[d.name], place, d.position,
                                          shape.size, shape.mass))
            else:
                person = self._people[d.name]
                beacon = min(((math.dist(pl.spot, (px, py)), pl.name)
                              for pl in house.map.places.values() if pl.spot), default=None)
                near = beacon[1] if beacon and beacon[0] <= BEACON_REACH else None
                worn = person.clothes
                people.append(SeenPerson(person.gender, person.pose, person.gesture,
                                         worn.colour if worn else "", d.position, near,
                                         key=d.name, clothes=worn.type if worn else None))
        return Scan(room, tuple(objects), tuple(people))
