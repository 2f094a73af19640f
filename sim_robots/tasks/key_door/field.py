"""The key-door task's rules in field units, with no robot and no ROS (issue 21 item 6).

The learned TAIGs of ``RobotNavigationKeyDoor-v0`` (``cqi_learning/envs/key_door.py``) move
toward the key, the door or the goal and read ``agent_x``, ``agent_y``, ``has_key`` and
``door_open``. On a robot the moves are the base's; what the environment decides besides the
moves (the key is taken within ``reach`` of it, the door opens when reached with the key, a
move through the wall or into the locked door is a collision, the goal ends the episode) is
this module's :class:`KeyDoorTask`. It repeats the environment's rules because ``sim_robots``
and ``cqi_learning`` do not import each other (docs/architecture.md); the layout lives in
``config/sim/key_door_room.yaml`` and a test holds it equal to the environment's.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from sim_robots.world.config import load_yaml, resolve_config

TARGETS = ("key", "door", "goal")
FEATURES = ("agent_x", "agent_y", "has_key", "door_open")


@dataclass(frozen=True)
class KeyDoorLayout:
    """The field (units) and how it lies on the floor (metres)."""

    side: float = 10.0
    goal: tuple[float, float] = (9.0, 9.0)
    goal_radius: float = 1.0
    key: tuple[float, float] = (8.0, 1.5)
    wall_y: float = 6.0
    door_x: float = 2.0
    door_half_width: float = 1.0
    reach: float = 0.5
    step: float = 1.0
    max_steps: int = 100
    metres_per_unit: float = 0.3
    start: tuple[float, float] = (1.0, 1.0)
    speed: float = 1.5
    tolerance: float = 0.01
    move_timeout: float = 10.0

    @classmethod
    def load(cls, name: str = "key_door_room") -> KeyDoorLayout:
        """The layout of ``config/sim/<name>.yaml`` (or a path)."""
        data = load_yaml(resolve_config(name))
        field, room = dict(data.get("field", {})), dict(data.get("room", {}))
        values = {**field, **room}
        unknown = set(values) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"{name}: unknown key(s) {sorted(unknown)}")
        for key in ("goal", "key", "start"):
            if key in values:
                values[key] = tuple(float(v) for v in values[key])
        layout = cls(**values)
        for key in ("metres_per_unit", "speed", "tolerance", "move_timeout", "step", "reach"):
            if not getattr(layout, key) > 0:
                raise ValueError(f"{name}: {key} must be positive")
        return layout

    def point(self, target: str) -> tuple[float, float]:
        """Where ``target`` (key, door or goal) is on the field."""
        if target == "key":
            return self.key
        if target == "door":
            return (self.door_x, self.wall_y)
        if target == "goal":
            return self.goal
        raise ValueError(f"target must be one of {TARGETS}, got {target!r}")


class KeyDoorTask:
    """One episode's state: the agent's field position, the key and the door, the outcome."""

    def __init__(self, layout: KeyDoorLayout) -> None:
        self.layout = layout
        self.reset(*layout.start)

    def reset(self, x: float, y: float) -> None:
        self.x, self.y = float(x), float(y)
        self.has_key = self.door_open = False
        self.collided = self.reached_goal = False
        self.steps = 0

    @property
    def done(self) -> bool:
        """The episode is over: goal reached, collision, or the step limit."""
        return self.reached_goal or self.collided or self.steps >= self.layout.max_steps

    def features(self) -> dict[str, float]:
        return {"agent_x": self.x, "agent_y": self.y, "has_key": float(self.has_key),
                "door_open": float(self.door_open)}

    def _crosses_wall_outside_door(self, x1: float, y1: float) -> bool:
        lay, x0, y0 = self.layout, self.x, self.y
        if not (y0 <= lay.wall_y < y1 or y1 <= lay.wall_y < y0):
            return False
        cross_x = x0 + (lay.wall_y - y0) / (y1 - y0) * (x1 - x0)
        return not (self.door_open and abs(cross_x - lay.door_x) <= lay.door_half_width)

    def plan(self, target: str) -> tuple[float, float] | None:
        """The end point of one move toward ``target`` (one step, less when it is nearer), or
        None when the move is a collision (through the wall) and the agent must not move.
        Heading for a key already held leaves the agent where it is."""
        tx, ty = self.layout.point(target)
        if target == "key" and self.has_key:
            return (self.x, self.y)
        dx, dy = tx - self.x, ty - self.y
        dist = math.hypot(dx, dy)
        if dist == 0.0:
            return (self.x, self.y)
        f = min(1.0, self.layout.step / dist)
        end = (self.x + f * dx, self.y + f * dy)
        return None if self._crosses_wall_outside_door(*end) else end

    def arrive(self, x: float, y: float, collided: bool = False) -> None:
        """The move ended at ``(x, y)`` (or was a collision): take the key, open the door, end
        the episode as the environment does."""
        lay = self.layout
        self.x, self.y = float(x), float(y)
        self.steps += 1
        if not self.has_key and math.hypot(x - lay.key[0], y - lay.key[1]) < lay.reach:
            self.has_key = True
        if not self.door_open and math.hypot(x - lay.door_x, y - lay.wall_y) < lay.reach:
            if self.has_key:
                self.door_open = True
            else:
                collided = True  # walked into the locked door
        if collided:
            self.collided = True
        elif math.hypot(x - lay.goal[0], y - lay.goal[1]) < lay.goal_radius:
            self.reached_goal = True
