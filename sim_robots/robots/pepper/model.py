"""The Pepper-like robot's body: its URDF model built from boxes, cylinders and spheres,
its camera link and its arm joints (its profile, :mod:`sim_robots.robots.pepper.profile`,
says which of these the world and the bridge use)."""
from __future__ import annotations

import math

from sim_robots.robots.colours import BLACK, DARK, LIGHT, SCREEN, WHITE
from sim_robots.robots.urdf import Joint, Link, Shape, urdf_text

PEPPER_CAMERA_LINK = "camera_link"
PEPPER_ARM_JOINTS = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw")
PEPPER_ARM_LIMIT = 2.0
"""Every Pepper-like arm joint moves within ±this (rad)."""


def pepper_arm_offsets(side: str) -> list[tuple[float, float, float]]:
    """Where each joint of the ``side`` (``"L"``/``"R"``) arm sits in its parent link, in the
    order of :data:`PEPPER_ARM_JOINTS` (the first in the torso)."""
    sign = 1.0 if side == "L" else -1.0
    return [(0, sign * 0.19, 0.30), (0, sign * 0.03, 0), (0.10, 0, 0), (0.08, 0, 0),
            (0.10, 0, 0)]


def pepper_urdf() -> str:
    """The Pepper-like robot: omni-wheeled base, hip, head yaw/pitch with camera, chest tablet,
    two five-joint arms for gesturing. Its base is moved kinematically (holonomic)."""
    links = [
        Link("base_link", [
            Shape("cylinder", (0.24, 0.30, 0), WHITE, xyz=(0, 0, 0.20)),
            Shape("sphere", (0.07, 0, 0), DARK, xyz=(0.14, 0.0, 0.07), collide=False),
            Shape("sphere", (0.07, 0, 0), DARK, xyz=(-0.07, 0.12, 0.07), collide=False),
            Shape("sphere", (0.07, 0, 0), DARK, xyz=(-0.07, -0.12, 0.07), collide=False),
        ], mass=10.0),
        Link("knee", [Shape("cylinder", (0.15, 0.25, 0), WHITE, xyz=(0, 0, 0.12))], mass=3.0),
        Link("torso", [
            Shape("box", (0.22, 0.30, 0.34), WHITE, xyz=(0, 0, 0.17)),
            Shape("box", (0.01, 0.22, 0.16), DARK, xyz=(0.112, 0, 0.16), collide=False),
            Shape("box", (0.004, 0.20, 0.14), SCREEN, xyz=(0.118, 0, 0.16), collide=False),
        ], mass=4.0),
        Link("neck", [Shape("cylinder", (0.04, 0.06, 0), LIGHT, xyz=(0, 0, 0.03))], mass=0.3),
        Link("head", [
            Shape("sphere", (0.11, 0, 0), WHITE, xyz=(0, 0, 0.10)),
            Shape("sphere", (0.02, 0, 0), BLACK, xyz=(0.095, 0.04, 0.12), collide=False),
            Shape("sphere", (0.02, 0, 0), BLACK, xyz=(0.095, -0.04, 0.12), collide=False),
        ], mass=1.0),
        Link(PEPPER_CAMERA_LINK, [Shape("box", (0.01, 0.02, 0.01), BLACK, collide=False)],
             mass=0.01),
    ]
    joints = [
        Joint("KneePitch", "revolute", "base_link", "knee", xyz=(0, 0, 0.35), axis=(0, 1, 0),
              lower=-0.5, upper=0.5),
        Joint("HipPitch", "revolute", "knee", "torso", xyz=(0, 0, 0.24), axis=(0, 1, 0),
              lower=-1.0, upper=1.0),
        Joint("HeadYaw", "revolute", "torso", "neck", xyz=(0, 0, 0.34), axis=(0, 0, 1),
              lower=-2.08, upper=2.08),
        Joint("HeadPitch", "revolute", "neck", "head", xyz=(0, 0, 0.06), axis=(0, 1, 0),
              lower=-0.7, upper=0.9),
        Joint("CameraFixed", "fixed", "head", PEPPER_CAMERA_LINK, xyz=(0.11, 0, 0.08)),
    ]
    for side in ("L", "R"):
        parent = "torso"
        offsets = pepper_arm_offsets(side)
        axes = [(0, 1, 0), (1, 0, 0), (1, 0, 0), (0, 0, 1), (1, 0, 0)]
        for i, (name, xyz, axis) in enumerate(zip(PEPPER_ARM_JOINTS, offsets, axes)):
            child = f"{side}{name}_link"
            shapes = [Shape("cylinder", (0.035, 0.10, 0), WHITE, xyz=(0.05, 0, 0),
                            rpy=(0, math.pi / 2, 0))]
            if i == len(PEPPER_ARM_JOINTS) - 1:
                shapes.append(Shape("sphere", (0.035, 0, 0), LIGHT, xyz=(0.11, 0, 0)))
            links.append(Link(child, shapes, mass=0.3))
            joints.append(Joint(f"{side}{name}", "revolute", parent, child, xyz=xyz, axis=axis,
                                lower=-PEPPER_ARM_LIMIT, upper=PEPPER_ARM_LIMIT))
            parent = child
    return urdf_text("pepper_like", links, joints)
