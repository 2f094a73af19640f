"""A simulated person for the home world: a body in a pose (standing, sitting, lying) with its
arms in a gesture, in its shirt colour, built from primitive shapes (:mod:`sim_robots.robots.urdf`).

The person faces +x of their frame, their left is +y. Each gesture of Gestures.xml is a pair of
arm states (:data:`GESTURE_ARMS`); an arm state is the roll of the arm about the shoulder's x
axis from hanging down (:data:`ARM_ROLL`). Lying is the standing body on its back (the caller
turns the base, :func:`base_pitch`). A fixed body, not jointed arms: people hold one gesture
per episode, and a fixed body costs no simulation steps.
"""
from __future__ import annotations

import math

from sim_robots.robots.urdf import Link, Shape, urdf_text

SKIN = (0.85, 0.65, 0.5, 1.0)
TROUSERS = (0.2, 0.2, 0.3, 1.0)
HEIGHT = 1.7
SHOULDER_Z = 1.42
ARM_LENGTH = 0.6
SHOULDER_Y = 0.26

ARM_ROLL = {"down": 0.0, "side": math.pi / 2, "wave": 2.5, "up": math.pi}
"""Each arm state: its roll (rad) outward from hanging down (up is overhead)."""
GESTURE_ARMS: dict[str | None, tuple[str, str]] = {
    None: ("down", "down"),
    "waving": ("down", "wave"),
    "raising their left arm": ("up", "down"),
    "raising their right arm": ("down", "up"),
    "pointing to the left": ("side", "down"),
    "pointing to the right": ("down", "side"),
}
"""(left arm, right arm) per gesture."""
POSES = ("standing", "sitting", "lying")


def _arm(side: int, state: str, shoulder_z: float, rgba) -> Shape:
    roll = side * ARM_ROLL[state]
    centre = (0.0, side * SHOULDER_Y + math.sin(roll) * ARM_LENGTH / 2,
              shoulder_z - math.cos(roll) * ARM_LENGTH / 2)
    return Shape("box", (0.08, 0.08, ARM_LENGTH), rgba, xyz=centre, rpy=(roll, 0.0, 0.0))


def person_urdf(pose: str, gesture: str | None, shirt_rgba: tuple[float, float, float, float],
                seat_height: float = 0.45) -> str:
    """The person's URDF: ``pose`` one of :data:`POSES`, ``gesture`` a key of
    :data:`GESTURE_ARMS`; a sitting person's hips are at ``seat_height``."""
    if pose not in POSES:
        raise ValueError(f"unknown pose {pose!r} (known: {', '.join(POSES)})")
    if gesture not in GESTURE_ARMS:
        raise ValueError(f"unknown gesture {gesture!r} (known: "
                         f"{', '.join(str(g) for g in GESTURE_ARMS if g)})")
    hips = seat_height if pose == "sitting" else 0.85
    legs = ([Shape("box", (0.45, 0.3, 0.15), TROUSERS, xyz=(0.2, 0, hips - 0.05)),
             Shape("box", (0.12, 0.3, hips - 0.1), TROUSERS, xyz=(0.4, 0, (hips - 0.1) / 2))]
            if pose == "sitting" else
            [Shape("box", (0.22, 0.32, hips), TROUSERS, xyz=(0, 0, hips / 2))])
    shoulder = hips + SHOULDER_Z - 0.85
    left, right = GESTURE_ARMS[gesture]
    shapes = [*legs,
              Shape("box", (0.25, 0.42, shoulder - hips + 0.08), shirt_rgba,
                    xyz=(0, 0, (hips + shoulder + 0.08) / 2)),
              Shape("sphere", (0.12, 0, 0), SKIN, xyz=(0, 0, shoulder + 0.2)),
              _arm(1, left, shoulder, shirt_rgba), _arm(-1, right, shoulder, shirt_rgba)]
    return urdf_text("person", [Link("person", shapes, mass=0.0)], [])


def base_pitch(pose: str) -> float:
    """The pitch (rad) the person's base is turned by: on their back when lying."""
    return -math.pi / 2 if pose == "lying" else 0.0
