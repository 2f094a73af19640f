"""The TIAGo-like robot's body: its URDF model built from boxes, cylinders and spheres,
its camera link and its arm joints (its profile, :mod:`sim_robots.robots.tiago.profile`,
says which of these the world and the bridge use)."""
from __future__ import annotations

import math

from sim_robots.robots.colours import BLACK, DARK, LIGHT, WHITE
from sim_robots.robots.urdf import Joint, Link, Shape, urdf_text

TIAGO_CAMERA_LINK = "head_camera_link"
TIAGO_ARM_JOINTS = tuple(f"arm_{i}_joint" for i in range(1, 8))
TIAGO_ARM_LIMITS = ((-1.3, 2.7), (-1.5, 1.6), (-3.5, 1.5), (-0.3, 2.3), (-2.0, 2.0),
                    (-1.4, 1.4), (-2.0, 2.0))
"""(lower, upper) of each TIAGo-like arm joint, in the order of :data:`TIAGO_ARM_JOINTS`."""


def tiago_urdf() -> str:
    """The TIAGo-like mobile manipulator: a round differential-drive base, a torso on a
    prismatic lift, a pan/tilt head with an RGB camera, and one seven-joint arm with a
    two-finger gripper on its right.

    The arm's first two joints (yaw, then pitch) share one origin and the links after them lie
    along x, so at zero the arm is straight and the two joints point it anywhere
    (:class:`sim_robots.robots.pointing.PanTiltPointer`)."""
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
