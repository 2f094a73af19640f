"""The Baxter-like robot's body: its URDF model built from boxes, cylinders and spheres,
its camera link and its arm joints (its profile, :mod:`sim_robots.robots.baxter.profile`,
says which of these the world and the bridge use)."""
from __future__ import annotations

import math

from sim_robots.robots.colours import BLACK, DARK, LIGHT, RED, SCREEN
from sim_robots.robots.urdf import Joint, Link, Shape, urdf_text

BAXTER_CAMERA_LINK = "head_camera"
BAXTER_SCREEN_OFFSET = (0.0245, 0.0, 0.10)
"""Where the head screen's picture sits in the ``head`` link (just before the screen panel)."""
BAXTER_SCREEN_HALF_SIZE = (0.125, 0.075)
BAXTER_ARM_JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")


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
