"""What the GPSR primitives need of a robot in a house: the world interface.

The primitives of :mod:`sim_robots.tasks.gpsr.primitives` never touch PyBullet, ROS or a fake
directly: they call a :class:`GpsrWorld` held by the memory. The simulated robot implements it
over its topics; :class:`~sim_robots.tasks.gpsr.fake_world.FakeWorld` implements it in process
for tests that need no simulator. What the robot perceives comes back as :class:`SeenObject`
and :class:`SeenPerson` records, with the attributes a detector can read (never a person's
name: that is learned by asking).

Design: one narrow protocol of robot abilities (speak, listen, move, scan and other viewpoints,
approaching a person, point, arms, head, tablet buttons, following a person), each long one taking the cancel token. It offers no ground truth: the
referee reads that, the robot must not.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from sim_robots.tasks.gpsr.looks import fits, wearing
from taig_core import CancelToken
from taig_interfaces_py import Frame

Position = tuple[float, float, float]
"""A point in the house frame, metres."""


@dataclass(frozen=True)
class SeenObject:
    """An object the robot's detector reported: its class, where it lies, and the size and
    mass estimates the extreme-property searches compare (``size``: x, y, z extents, m)."""

    name: str
    category: str
    location: str
    position: Position
    size: tuple[float, float, float]
    mass: float


@dataclass(frozen=True)
class SeenPerson:
    """A person the robot's detector reported, with what it can read of them."""

    gender: str
    pose: str
    gesture: str | None
    shirt_colour: str
    """The colour of the clothes they wear ('' when the detector reads none)."""
    position: Position
    location: str | None = None
    """The map location nearest to them (a beacon), when there is one."""
    key: str = ""
    """The world's handle for this person (to speak to them), not something the robot reads."""
    clothes: str | None = None
    """The type of clothes they wear (``shirt``, ``t shirt``), when the detector reads one."""

    @property
    def wearing(self) -> str | None:
        """Their clothes in words (``red shirt``), or None."""
        return wearing(self.shirt_colour, self.clothes)

    def fits(self, value: str | None) -> bool:
        """True when the description ``value`` fits them (:func:`~sim_robots.tasks.gpsr.looks.fits`)."""
        return fits(value, gender=self.gender, pose=self.pose, gesture=self.gesture,
                    colour=self.shirt_colour, clothes=self.clothes)


@dataclass(frozen=True)
class Scan:
    """What one look around (a full turn) saw in the current room."""

    room: str
    objects: tuple[SeenObject, ...] = ()
    people: tuple[SeenPerson, ...] = ()


@runtime_checkable
class GpsrWorld(Protocol):
    """The robot's abilities the GPSR primitives use."""

    def say(self, text: str) -> None:
        """Speak ``text`` (and let whoever is near hear it)."""

    def listen(self, frameset: str, deliver: Callable[[Frame], None]) -> None:
        """Listen for speech parsed in ``frameset`` (a front-end frameset, or ``location``);
        each frame heard is passed to ``deliver``, possibly later and from another thread."""

    def knows(self, place: str) -> bool:
        """True when ``place`` is a room or a location of the map (any case)."""

    def go_to(self, place: str, *, token: CancelToken | None) -> bool:
        """Drive to ``place`` (a room or a location of the map); True when there, False when
        it cannot be reached or the token fired on the way."""

    def current_room(self) -> str:
        """The room the robot is in."""

    def scan(self, *, token: CancelToken | None) -> Scan:
        """Turn around once where it stands and report what the detector saw."""

    def approach(self, position: Position, *, token: CancelToken | None) -> bool:
        """Drive up to ``position`` (an object in front of it); False when it could not."""

    def approach_person(self, person: SeenPerson, *, token: CancelToken | None) -> bool:
        """Drive up to ``person`` (as last seen) and face them, so that they are the one the
        robot addresses next (only they answer it); False when it could not."""

    def viewpoints(self, place: str, occluders: Sequence[Position]) -> list[Position]:
        """Other spots to look at the placement ``place`` from, when ``occluders`` (people
        seen in front of it) may hide what lies on it: the map's
        (:meth:`~sim_robots.tasks.gpsr.navigation.Planner.viewpoints`), nearest first."""

    def track_person(self, person: SeenPerson, keep: float, *,
                     token: CancelToken | None) -> SeenPerson | None:
        """Follow ``person`` (as last seen) with the camera while they walk, staying about
        ``keep`` m behind them, until they stand still; then what the camera sees of them
        there (their ``location``: the beacon they stopped near). None when they were lost
        from sight, or the token fired."""

    def point_at(self, position: Position) -> None:
        """Point an arm at ``position``."""

    def lower_arms(self) -> None:
        """Lower any raised arm."""

    def init_head(self) -> None:
        """Face the head forward and up."""

    def show_buttons(self, labels: Sequence[str]) -> None:
        """Show buttons with these labels on the tablet (replacing the ones shown)."""

    def pressed_buttons(self) -> frozenset[str]:
        """Labels of the buttons pressed since they were shown."""
