"""The rover's body: a wheeled box with a mast, a head that pans and a camera on the head."""
from __future__ import annotations

from sim_robots.robots.colours import BLACK, DARK, RED, WHITE
from sim_robots.robots.urdf import Joint, Link, Shape, urdf_text

ROVER_CAMERA_LINK = "camera_link"
ROVER_PAN_JOINT = "head_pan"


def rover_urdf() -> str:
    """The rover: base box with two wheels, a mast, a panning head carrying the camera."""
    links = [
        Link("base_link", [
            Shape("box", (0.40, 0.30, 0.15), WHITE, xyz=(0, 0, 0.12)),
            Shape("cylinder", (0.06, 0.04, 0), DARK, xyz=(0, 0.17, 0.06), rpy=(1.5708, 0, 0),
                  collide=False),
            Shape("cylinder", (0.06, 0.04, 0), DARK, xyz=(0, -0.17, 0.06), rpy=(1.5708, 0, 0),
                  collide=False),
        ], mass=8.0),
        Link("mast", [Shape("cylinder", (0.03, 0.90, 0), WHITE, xyz=(0, 0, 0.45))], mass=1.0),
        Link("head", [Shape("box", (0.10, 0.16, 0.08), RED)], mass=0.5),
        Link(ROVER_CAMERA_LINK, [Shape("box", (0.01, 0.03, 0.02), BLACK, collide=False)],
             mass=0.01),
    ]
    joints = [
        Joint("mast_fixed", "fixed", "base_link", "mast", xyz=(0, 0, 0.20)),
        Joint(ROVER_PAN_JOINT, "revolute", "mast", "head", xyz=(0, 0, 0.94), axis=(0, 0, 1),
              lower=-1.5, upper=1.5),
        Joint("camera_fixed", "fixed", "head", ROVER_CAMERA_LINK, xyz=(0.06, 0, 0)),
    ]
    return urdf_text("rover", links, joints)
