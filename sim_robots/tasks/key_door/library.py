"""The key-door task's primitives: a learned TAIG's moves and conditions on a robot's base.

The primitive ids are the ones ``taig-learn export-taig`` writes for a policy of
``RobotNavigationKeyDoor-v0`` in its default ("named") condition style: the actions
``move_toward_key``, ``move_toward_door``, ``move_toward_goal``, the conditions
``agent_x_less_than [u]``, ``agent_y_less_than [u]``, ``has_key_less_than [u]``,
``door_open_less_than [u]`` and ``task_is_done``; so an exported graph runs here unchanged.
``new_episode`` (not in a learned graph) starts a fresh episode where the robot stands.

The primitives talk to :class:`KeyDoorMemory`, which keeps the episode (:class:`KeyDoorTask`)
and moves a *base*: any object with ``pose() -> (x, y)`` in metres and ``drive_to(x, y)``.
:class:`PointBase` is an in-process stand-in that is where it is told; the Pepper-like robot's
base over ROS is :class:`sim_robots.tasks.key_door.pepper.PepperKeyDoorMemory`'s. The field
lies on the floor with the episode's start (``room.start`` of the layout) at the base's pose
when the episode began, field x along the floor's x.
"""
from __future__ import annotations

from typing import Any, Protocol

from sim_robots.tasks.key_door.field import FEATURES, TARGETS, KeyDoorLayout, KeyDoorTask
from taig_core import ActionPrimitive, BaseMemory, BasePrimitiveLibrary, ConditionalPrimitive


class Base(Protocol):
    def pose(self) -> tuple[float, float]: ...

    def drive_to(self, x: float, y: float) -> None: ...


class PointBase:
    """A base that is where it is told to be (tests, and a dry run without a simulator)."""

    def __init__(self, x: float = 0.0, y: float = 0.0) -> None:
        self.x, self.y = float(x), float(y)
        self.moves = 0

    def pose(self) -> tuple[float, float]:
        return (self.x, self.y)

    def drive_to(self, x: float, y: float) -> None:
        self.x, self.y = float(x), float(y)
        self.moves += 1


class KeyDoorMemory(BaseMemory):
    """The episode and the base that plays it (``base``: a :class:`Base`; None until a
    subclass's setup provides one). ``layout`` names the layout file (default
    ``config/sim/key_door_room.yaml``)."""

    def __init__(self, base: Base | None = None, layout: str = "key_door_room") -> None:
        super().__init__()
        self.layout = KeyDoorLayout.load(layout)
        self.base = base
        self.task = KeyDoorTask(self.layout)
        self.origin: tuple[float, float] | None = None
        self.path: list[tuple[float, float]] = []

    def memory_name(self) -> str:
        return "key_door_memory"

    # field units <-> floor metres
    def to_room(self, x: float, y: float) -> tuple[float, float]:
        ox, oy = self._origin()
        m = self.layout.metres_per_unit
        return (ox + m * x, oy + m * y)

    def to_field(self, x: float, y: float) -> tuple[float, float]:
        ox, oy = self._origin()
        m = self.layout.metres_per_unit
        return ((x - ox) / m, (y - oy) / m)

    def _base(self) -> Base:
        if self.base is None:
            raise RuntimeError("the key-door memory has no base (host it where one is set up)")
        return self.base

    def _origin(self) -> tuple[float, float]:
        if self.origin is None:
            self.new_episode()
        return self.origin

    def new_episode(self) -> None:
        """Start an episode with the field's start where the base stands now."""
        x, y = self._base().pose()
        sx, sy = self.layout.start
        m = self.layout.metres_per_unit
        self.origin = (x - m * sx, y - m * sy)
        self.task.reset(sx, sy)
        self.path = [(x, y)]
        self.report()

    def move_toward(self, target: str) -> None:
        """One move of the episode toward ``target``: planned on the field, driven by the base,
        judged where the base really stopped. A no-op once the episode is over."""
        self._origin()
        if self.task.done:
            return
        base = self._base()
        self.task.x, self.task.y = self.to_field(*base.pose())
        end = self.task.plan(target)
        if end is not None and end != (self.task.x, self.task.y):
            base.drive_to(*self.to_room(*end))
        x, y = base.pose()
        self.path.append((x, y))
        self.task.arrive(*self.to_field(x, y), collided=end is None)
        self.report()

    def report(self) -> None:
        """Called after every move and at a new episode (a subclass publishes
        :meth:`summary`)."""

    def feature(self, name: str) -> float:
        self._origin()
        return self.task.features()[name]

    def summary(self) -> dict[str, Any]:
        t = self.task
        return {"done": t.done, "reached_goal": t.reached_goal, "collided": t.collided, "steps": t.steps,
                "has_key": t.has_key, "door_open": t.door_open,
                "field_position": [t.x, t.y], "path": [list(p) for p in self.path]}


def _move(target: str):
    def move(memory: KeyDoorMemory) -> None:
        memory.move_toward(target)

    move.__name__ = f"move_toward_{target}"
    return move


def _less_than(name: str):
    def less_than(memory: KeyDoorMemory, value: Any) -> bool:
        return memory.feature(name) < float(value)

    less_than.__name__ = f"{name}_less_than"
    return less_than


def new_episode(memory: KeyDoorMemory) -> None:
    """Start an episode where the robot stands."""
    memory.new_episode()


def task_is_done(memory: KeyDoorMemory) -> bool:
    return memory._origin() is not None and memory.task.done


class KeyDoorLibrary(BasePrimitiveLibrary):
    """The moves and conditions of a learned key-door TAIG (see the module docstring)."""

    def library_name(self) -> str:
        return "Key_Door_Navigation_Library"

    def list_action_primitives(self) -> list[ActionPrimitive]:
        out = [ActionPrimitive(f"move_toward_{t}", _move(t), f"Move toward the {t}",
                               f"Drive the base one field unit toward the {t}.")
               for t in TARGETS]
        out.append(ActionPrimitive("new_episode", new_episode, "New episode",
                                   "Start the task again where the robot stands."))
        return out

    def list_conditional_primitives(self) -> list[ConditionalPrimitive]:
        out = [ConditionalPrimitive(f"{name}_less_than", _less_than(name),
                                    f"{name} is less than",
                                    f"True if {name} (field units or 0/1) is less than the value.")
               for name in FEATURES]
        out.append(ConditionalPrimitive("task_is_done", task_is_done, "Task is done",
                                        "True once the goal is reached, after a collision, or "
                                        "at the step limit."))
        return out
