"""A tiny URDF writer for robots built from boxes, cylinders and spheres.

The simulated robots have no meshes: every link is a set of primitive shapes, so the model
text is generated here and handed to PyBullet. Only the URDF subset PyBullet reads is covered.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

Vec3 = tuple[float, float, float]
Rgba = tuple[float, float, float, float]


@dataclass(frozen=True)
class Shape:
    """One visual (and optionally collision) primitive of a link.

    ``kind`` is ``box`` (``size`` = x, y, z extents), ``cylinder`` (``size`` = radius, length, -)
    or ``sphere`` (``size`` = radius, -, -). ``xyz``/``rpy`` place it in the link frame.
    """

    kind: str
    size: Vec3
    rgba: Rgba = (0.8, 0.8, 0.8, 1.0)
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    collide: bool = True

    def __post_init__(self) -> None:
        if self.kind not in ("box", "cylinder", "sphere"):
            raise ValueError(f"unknown shape kind {self.kind!r} (box, cylinder or sphere)")
        if any(s < 0 for s in self.size):
            raise ValueError(f"shape sizes must be non-negative, got {self.size}")

    def geometry_xml(self) -> str:
        """The ``<geometry>`` element of this shape."""
        if self.kind == "box":
            return f'<geometry><box size="{_v(self.size)}"/></geometry>'
        if self.kind == "cylinder":
            return (f'<geometry><cylinder radius="{self.size[0]:g}" '
                    f'length="{self.size[1]:g}"/></geometry>')
        return f'<geometry><sphere radius="{self.size[0]:g}"/></geometry>'


@dataclass
class Link:
    """A rigid link: its shapes and its mass (inertia is a small solid-box approximation)."""

    name: str
    shapes: list[Shape] = field(default_factory=list)
    mass: float = 0.5


@dataclass(frozen=True)
class Joint:
    """A joint between two links; ``kind`` is a URDF joint type (revolute, prismatic, fixed,
    continuous)."""

    name: str
    kind: str
    parent: str
    child: str
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 = (0.0, 0.0, 1.0)
    lower: float = -3.14
    upper: float = 3.14
    effort: float = 50.0
    velocity: float = 2.0


def _v(values: tuple[float, ...]) -> str:
    return " ".join(f"{x:g}" for x in values)


def _link_xml(link: Link, material_ids: dict[Rgba, str]) -> str:
    parts = [f"  <link name={quoteattr(link.name)}>"]
    box = 0.1
    inertia = link.mass * box * box / 6.0 if link.mass > 0 else 0.0
    parts.append(
        f'    <inertial><origin xyz="0 0 0"/><mass value="{link.mass:g}"/>'
        f'<inertia ixx="{inertia:g}" ixy="0" ixz="0" iyy="{inertia:g}" iyz="0" '
        f'izz="{inertia:g}"/></inertial>'
    )
    for shape in link.shapes:
        origin = f'<origin xyz="{_v(shape.xyz)}" rpy="{_v(shape.rpy)}"/>'
        parts.append(
            f"    <visual>{origin}{shape.geometry_xml()}"
            f'<material name="{material_ids[shape.rgba]}"/></visual>'
        )
        if shape.collide:
            parts.append(f"    <collision>{origin}{shape.geometry_xml()}</collision>")
    parts.append("  </link>")
    return "\n".join(parts)


def _joint_xml(joint: Joint) -> str:
    text = (
        f"  <joint name={quoteattr(joint.name)} type={quoteattr(joint.kind)}>"
        f"<parent link={quoteattr(joint.parent)}/><child link={quoteattr(joint.child)}/>"
        f'<origin xyz="{_v(joint.xyz)}" rpy="{_v(joint.rpy)}"/>'
    )
    if joint.kind != "fixed":
        text += f'<axis xyz="{_v(joint.axis)}"/>'
        text += (f'<limit lower="{joint.lower:g}" upper="{joint.upper:g}" '
                 f'effort="{joint.effort:g}" velocity="{joint.velocity:g}"/>')
    return text + "</joint>"


def urdf_text(robot_name: str, links: list[Link], joints: list[Joint]) -> str:
    """Serialise links and joints into URDF text.

    Raises ``ValueError`` when a joint names a missing link, a link name repeats, or the
    links do not form a single tree rooted at the first link.
    """
    names = [link.name for link in links]
    if len(set(names)) != len(names):
        raise ValueError(f"duplicate link names in {robot_name}")
    known = set(names)
    children = set()
    for joint in joints:
        for end in (joint.parent, joint.child):
            if end not in known:
                raise ValueError(f"joint {joint.name} of {robot_name} names unknown link {end!r}")
        if joint.child in children:
            raise ValueError(f"link {joint.child!r} of {robot_name} has two parents")
        children.add(joint.child)
    if names and (names[0] in children or len(children) != len(names) - 1):
        raise ValueError(f"links of {robot_name} do not form one tree rooted at {names[0]!r}")
    colours = sorted({shape.rgba for link in links for shape in link.shapes})
    material_ids = {rgba: f"m{i}" for i, rgba in enumerate(colours)}
    materials = [
        f'  <material name="{material_ids[rgba]}"><color rgba="{_v(rgba)}"/></material>'
        for rgba in colours
    ]
    body = [_link_xml(link, material_ids) for link in links] + [_joint_xml(j) for j in joints]
    return (f'<?xml version="1.0"?>\n<robot name={quoteattr(robot_name)}>\n'
            + "\n".join(materials + body) + "\n</robot>\n")
