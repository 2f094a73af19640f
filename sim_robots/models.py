"""Procedural models: the Pepper-like, Baxter-like and TIAGo-like robots, the table, a card
and a person.

Everything is built from boxes, cylinders and spheres (see :mod:`sim_robots.urdf`). Each robot
names the link its camera sits on; the camera looks along that link's +x axis with +z up. Which
builder, camera link and arm belong to which robot is said once, in :mod:`sim_robots.profiles`.
"""
from __future__ import annotations

import math

from sim_robots.urdf import Joint, Link, Shape, urdf_text

WHITE = (0.95, 0.95, 0.95, 1.0)
LIGHT = (0.85, 0.86, 0.88, 1.0)
DARK = (0.15, 0.15, 0.17, 1.0)
BLACK = (0.02, 0.02, 0.02, 1.0)
RED = (0.7, 0.1, 0.1, 1.0)
SCREEN = (0.1, 0.2, 0.35, 1.0)

PEPPER_CAMERA_LINK = "camera_link"
BAXTER_CAMERA_LINK = "head_camera"
BAXTER_SCREEN_OFFSET = (0.0245, 0.0, 0.10)
"""Where the head screen's picture sits in the ``head`` link (just before the screen panel)."""
BAXTER_SCREEN_HALF_SIZE = (0.125, 0.075)

PEPPER_ARM_JOINTS = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw")
BAXTER_ARM_JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
TIAGO_CAMERA_LINK = "head_camera_link"
TIAGO_ARM_JOINTS = tuple(f"arm_{i}_joint" for i in range(1, 8))
TIAGO_ARM_LIMITS = ((-1.3, 2.7), (-1.5, 1.6), (-3.5, 1.5), (-0.3, 2.3), (-2.0, 2.0),
                    (-1.4, 1.4), (-2.0, 2.0))
"""(lower, upper) of each TIAGo-like arm joint, in the order of :data:`TIAGO_ARM_JOINTS`."""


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


def baxter_urdf() -> str:
    """The Baxter-like robot: fixed pedestal, torso, a panning head screen with a camera above
    it, two seven-joint arms with two-finger grippers. No speaker."""
    red = RED
    links = [
        Link("pedestal", [
            Shape("box", (0.6, 0.6, 0.05), DARK, xyz=(0, 0, 0.025)),
            Shape("cylinder", (0.08, 0.85, 0), DARK, xyz=(0, 0, 0.47)),
        ], mass=0.0),
        Link("torso", [Shape("box", (0.30, 0.36, 0.45), red, xyz=(0, 0, 0.22))], mass=8.0),
        Link("head", [
            Shape("box", (0.04, 0.30, 0.20), DARK, xyz=(0.0, 0, 0.10)),
            Shape("box", (0.004, 0.26, 0.16), SCREEN, xyz=(0.022, 0, 0.10), collide=False),
        ], mass=1.0),
        Link(BAXTER_CAMERA_LINK, [Shape("box", (0.02, 0.03, 0.02), BLACK, collide=False)],
             mass=0.01),
    ]
    joints = [
        Joint("torso_fixed", "fixed", "pedestal", "torso", xyz=(0, 0, 0.90)),
        Joint("head_pan", "revolute", "torso", "head", xyz=(0.06, 0, 0.52), axis=(0, 0, 1),
              lower=-1.4, upper=1.4),
        Joint("head_camera_fixed", "fixed", "head", BAXTER_CAMERA_LINK, xyz=(0.03, 0, 0.23)),
    ]
    for side, sign in (("left", 1.0), ("right", -1.0)):
        parent = "torso"
        offsets = [(0.05, sign * 0.22, 0.38), (0.07, 0, 0.05), (0.10, 0, 0), (0.27, 0, 0),
                   (0.10, 0, 0), (0.27, 0, 0), (0.10, 0, 0)]
        axes = [(0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0)]
        lengths = [0.07, 0.10, 0.27, 0.10, 0.27, 0.10, 0.08]
        for name, xyz, axis, length in zip(BAXTER_ARM_JOINTS, offsets, axes, lengths):
            child = f"{side}_{name}_link"
            shape = Shape("cylinder", (0.05, length, 0), red if name[0] != "w" else DARK,
                          xyz=(length / 2, 0, 0), rpy=(0, math.pi / 2, 0))
            links.append(Link(child, [shape], mass=1.0))
            joints.append(Joint(f"{side}_{name}", "revolute", parent, child, xyz=xyz,
                                axis=axis, lower=-3.0, upper=3.0))
            parent = child
        links.append(Link(f"{side}_gripper", [Shape("box", (0.04, 0.10, 0.03), DARK,
                                                    xyz=(0.02, 0, 0))], mass=0.2))
        joints.append(Joint(f"{side}_gripper_base", "fixed", parent, f"{side}_gripper",
                            xyz=(0.08, 0, 0)))
        for finger, fsign in (("l", 1.0), ("r", -1.0)):
            links.append(Link(f"{side}_gripper_{finger}_finger",
                              [Shape("box", (0.06, 0.01, 0.02), LIGHT, xyz=(0.03, 0, 0))],
                              mass=0.05))
            joints.append(Joint(f"{side}_gripper_{finger}_finger_joint", "prismatic",
                                f"{side}_gripper", f"{side}_gripper_{finger}_finger",
                                xyz=(0.04, fsign * 0.02, 0), axis=(0, fsign, 0),
                                lower=0.0, upper=0.03))
    return urdf_text("baxter_like", links, joints)


def tiago_urdf() -> str:
    """The TIAGo-like mobile manipulator: a round differential-drive base, a torso on a
    prismatic lift, a pan/tilt head with an RGB camera, and one seven-joint arm with a
    two-finger gripper on its right.

    The arm's first two joints (yaw, then pitch) share one origin and the links after them lie
    along x, so at zero the arm is straight and the two joints point it anywhere
    (:class:`sim_robots.pointing.PanTiltPointer`)."""
    grey = (0.55, 0.56, 0.58, 1.0)
    links = [
        Link("base_link", [
            Shape("cylinder", (0.27, 0.26, 0), WHITE, xyz=(0, 0, 0.17)),
            Shape("cylinder", (0.09, 0.04, 0), DARK, xyz=(0, 0.20, 0.09), rpy=(math.pi / 2, 0, 0),
                  collide=False),
            Shape("cylinder", (0.09, 0.04, 0), DARK, xyz=(0, -0.20, 0.09),
                  rpy=(math.pi / 2, 0, 0), collide=False),
            Shape("sphere", (0.04, 0, 0), DARK, xyz=(0.19, 0, 0.04), collide=False),
            Shape("sphere", (0.04, 0, 0), DARK, xyz=(-0.19, 0, 0.04), collide=False),
        ], mass=20.0),
        Link("torso_fixed_link", [Shape("box", (0.20, 0.26, 0.55), grey, xyz=(-0.04, 0, 0.275))],
             mass=5.0),
        Link("torso_lift_link", [
            Shape("box", (0.22, 0.30, 0.30), WHITE, xyz=(-0.03, 0, 0.15)),
            Shape("box", (0.18, 0.24, 0.30), grey, xyz=(-0.04, 0, -0.15), collide=False),
        ], mass=4.0),
        Link("head_1_link", [Shape("cylinder", (0.04, 0.08, 0), DARK, xyz=(0, 0, 0.04))],
             mass=0.3),
        Link("head_2_link", [
            Shape("box", (0.16, 0.22, 0.13), WHITE, xyz=(0.0, 0, 0.06)),
            Shape("box", (0.01, 0.16, 0.04), BLACK, xyz=(0.082, 0, 0.06), collide=False),
        ], mass=1.0),
        Link(TIAGO_CAMERA_LINK, [Shape("box", (0.01, 0.03, 0.01), BLACK, collide=False)],
             mass=0.01),
    ]
    joints = [
        Joint("torso_fixed_joint", "fixed", "base_link", "torso_fixed_link", xyz=(-0.06, 0, 0.30)),
        Joint("torso_lift_joint", "prismatic", "torso_fixed_link", "torso_lift_link",
              xyz=(0, 0, 0.55), axis=(0, 0, 1), lower=0.0, upper=0.35, effort=2000.0,
              velocity=0.07),
        Joint("head_1_joint", "revolute", "torso_lift_link", "head_1_link", xyz=(0, 0, 0.30),
              axis=(0, 0, 1), lower=-1.24, upper=1.24),
        Joint("head_2_joint", "revolute", "head_1_link", "head_2_link", xyz=(0, 0, 0.08),
              axis=(0, 1, 0), lower=-0.98, upper=1.2),
        Joint("head_camera_joint", "fixed", "head_2_link", TIAGO_CAMERA_LINK, xyz=(0.09, 0, 0.06)),
    ]
    # (offset of the joint in its parent, axis, length of the link after it)
    arm = [((0.02, -0.19, 0.20), (0, 0, 1), 0.0), ((0, 0, 0), (0, 1, 0), 0.20),
           ((0.20, 0, 0), (1, 0, 0), 0.03), ((0.03, 0, 0), (0, 1, 0), 0.17),
           ((0.17, 0, 0), (1, 0, 0), 0.03), ((0.03, 0, 0), (0, 1, 0), 0.03),
           ((0.03, 0, 0), (1, 0, 0), 0.04)]
    parent = "torso_lift_link"
    for i, (name, (xyz, axis, length), (lower, upper)) in enumerate(
            zip(TIAGO_ARM_JOINTS, arm, TIAGO_ARM_LIMITS), start=1):
        child = f"arm_{i}_link"
        shapes = [Shape("cylinder", (0.045, length, 0), WHITE if i % 2 else grey,
                        xyz=(length / 2, 0, 0), rpy=(0, math.pi / 2, 0))] if length else \
            [Shape("sphere", (0.055, 0, 0), grey)]
        links.append(Link(child, shapes, mass=0.8))
        joints.append(Joint(name, "revolute", parent, child, xyz=xyz, axis=axis, lower=lower,
                            upper=upper))
        parent = child
    links.append(Link("gripper_link", [Shape("box", (0.04, 0.09, 0.05), DARK,
                                             xyz=(0.02, 0, 0))], mass=0.2))
    joints.append(Joint("gripper_joint", "fixed", parent, "gripper_link", xyz=(0.04, 0, 0)))
    for finger, sign in (("left", 1.0), ("right", -1.0)):
        links.append(Link(f"gripper_{finger}_finger_link",
                          [Shape("box", (0.07, 0.01, 0.025), LIGHT, xyz=(0.035, 0, 0))],
                          mass=0.05))
        joints.append(Joint(f"gripper_{finger}_finger_joint", "prismatic", "gripper_link",
                            f"gripper_{finger}_finger_link", xyz=(0.04, sign * 0.015, 0),
                            axis=(0, sign, 0), lower=0.0, upper=0.04))
    return urdf_text("tiago_like", links, joints)


def table_urdf(length: float, width: float, height: float,
               rgba: tuple[float, float, float, float]) -> str:
    """A four-legged table whose top surface is at ``height``."""
    top = 0.04
    legs = [Shape("box", (0.05, 0.05, height - top), DARK,
                  xyz=(sx * (length / 2 - 0.05), sy * (width / 2 - 0.05), (height - top) / 2))
            for sx in (-1, 1) for sy in (-1, 1)]
    link = Link("table", [Shape("box", (length, width, top), rgba, xyz=(0, 0, height - top / 2)),
                          *legs], mass=0.0)
    return urdf_text("table", [link], [])


def card_urdf(size: tuple[float, float], thickness: float,
              face_rgba: tuple[float, float, float, float]) -> str:
    """A card: its face (+z half) in ``face_rgba``; its back (-z half) white with a black
    mark in the middle, so a face-down card is bright with a dark centre."""
    length, width = size
    half = thickness / 2
    face = Link("card", [Shape("box", (length, width, half), face_rgba, xyz=(0, 0, half / 2))],
                mass=0.01)
    back = Link("back", [
        Shape("box", (length, width, half), WHITE, xyz=(0, 0, -half / 2)),
        Shape("box", (length * 0.45, width * 0.45, 0.0005), BLACK,
              xyz=(0, 0, -half - 0.00025), collide=False),
    ], mass=0.01)
    return urdf_text("card", [face, back], [Joint("back_fixed", "fixed", "card", "back")])


def person_urdf(shirt_rgba: tuple[float, float, float, float]) -> str:
    """A standing person, about 1.7 m tall, for the teaching demo's search."""
    skin = (0.85, 0.65, 0.5, 1.0)
    body = Link("person", [
        Shape("box", (0.25, 0.35, 0.85), (0.2, 0.2, 0.3, 1.0), xyz=(0, 0, 0.425)),
        Shape("box", (0.28, 0.45, 0.60), shirt_rgba, xyz=(0, 0, 1.15)),
        Shape("sphere", (0.12, 0, 0), skin, xyz=(0, 0, 1.58)),
    ], mass=0.0)
    return urdf_text("person", [body], [])
