"""Pictures of a GPSR house: the top-down map with the robot's trail, and its camera's views.

:func:`map_picture` draws the map (rooms, furniture, walls with their doors) with every object
and person where its body is now, the robot's trail and where it stands;
:func:`camera_views` puts side by side what the robot's head camera sees at a few headings;
:func:`save_pictures` writes both as PNGs. The house simulator's ``sim/snapshot`` service and
``make gpsr`` use them.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from sim_robots.tasks.gpsr.detector import Detector
from sim_robots.tasks.gpsr.house import HouseWorld, wall_segments

SCALE = 60
"""Pixels per metre of the map picture."""
MARGIN = 0.5
"""Metres of border around the house in the map picture."""
MAP_NAME, CAMERA_NAME = "gpsr_map.png", "gpsr_camera.png"
"""The file names :func:`save_pictures` writes."""


def map_picture(house: HouseWorld, trail: Sequence[tuple[float, float]],
                scale: float = SCALE) -> Image.Image:
    """The house from above, north up: rooms named, furniture, walls, objects (blue dots),
    people (magenta, named) where their bodies are, and the robot's ``trail`` (house-frame
    points, oldest first; a square at its last point)."""
    rooms = house.map.rooms.values()
    x0, y0 = min(r.x0 for r in rooms) - MARGIN, min(r.y0 for r in rooms) - MARGIN
    x1, y1 = max(r.x1 for r in rooms) + MARGIN, max(r.y1 for r in rooms) + MARGIN

    def to_px(x: float, y: float) -> tuple[float, float]:
        return ((x - x0) * scale, (y1 - y) * scale)

    image = Image.new("RGB", (int((x1 - x0) * scale), int((y1 - y0) * scale)), (250, 250, 245))
    draw = ImageDraw.Draw(image)
    for r in rooms:
        draw.text(to_px(r.x0 + 0.15, r.y1 - 0.15), r.name, fill=(90, 90, 90))
    for place in house.map.places.values():
        if place.furniture:
            draw.polygon([to_px(*c) for c in place.corners()], fill=(200, 170, 130),
                         outline=(120, 90, 60))
    for (ax, ay), (bx, by) in wall_segments(house.map):
        draw.line([to_px(ax, ay), to_px(bx, by)], fill=(40, 40, 40), width=4)
    for body, entry in house.bodies.items():
        if entry.kind in ("object", "person"):
            x, y, _ = house.position(body)
            u, v = to_px(x, y)
            r = 4 if entry.kind == "object" else 7
            colour = (30, 110, 200) if entry.kind == "object" else (200, 40, 140)
            draw.ellipse([u - r, v - r, u + r, v + r], fill=colour)
            if entry.kind == "person":
                draw.text((u + 8, v - 6), entry.name, fill=colour)
    points = [to_px(x, y) for x, y in trail]
    if len(points) > 1:
        draw.line(points, fill=(220, 60, 20), width=2)
    if points:
        u, v = points[-1]
        draw.rectangle([u - 5, v - 5, u + 5, v + 5], outline=(220, 60, 20), width=2)
    return image


def camera_views(detector: Detector, pose: Sequence[float], headings: int = 4) -> np.ndarray:
    """What the head camera of a robot at ``pose`` (x, y, yaw) sees facing ``yaw`` and then
    ``headings - 1`` more headings a turn's equal part apart, side by side (RGB uint8)."""
    if headings < 1:
        raise ValueError(f"headings must be at least 1, got {headings}")
    x, y, yaw = pose
    return np.concatenate([detector.render(x, y, yaw + 2 * math.pi * k / headings)
                           for k in range(headings)], axis=1)


def save_pictures(detector: Detector, trail: Sequence[tuple[float, float]],
                  pose: Sequence[float], out_dir: str | Path, headings: int = 4) -> list[Path]:
    """Write :func:`map_picture` and :func:`camera_views` of ``detector``'s house to
    ``out_dir`` (created) as :data:`MAP_NAME` and :data:`CAMERA_NAME`; their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / MAP_NAME, out / CAMERA_NAME]
    map_picture(detector.house, trail).save(paths[0])
    Image.fromarray(camera_views(detector, pose, headings)).save(paths[1])
    return paths
