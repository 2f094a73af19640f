"""The five Vehicle Intersection action sets of Appendix C.2.

An action set only *names* its actions: the effect of an action on the lights is computed by the
numba kernel (:func:`cqi_learning.envs.kernels.vi_step`), selected by :attr:`ActionSet.set_id`.
:meth:`ActionSet.apply` is the same rule in plain Python, used to describe and test the sets.

Lights are always in the order (Left, Up, Right, Down) of the approaches, 1 = green, 0 = red.
Action 0 is "wait" (leave the lights as they are) in every set.
"""
from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "ACTION_SETS",
    "ActionSet",
    "SetByLight",
    "SetByRoad",
    "SetExplicitly",
    "ToggleLight",
    "ToggleRoad",
    "resolve_action_set",
]

_APPROACHES = ("left", "upper", "right", "lower")
_VERTICAL = (1, 3)
_HORIZONTAL = (0, 2)


class ActionSet:
    """Base class: a discrete set of light-changing actions."""

    set_id: int = -1
    name: str = ""

    @property
    def n(self) -> int:
        """Number of actions (the size of the discrete action space)."""
        return len(self.action_names())

    def action_names(self) -> list[str]:
        """One short description per action, indexed by action number."""
        raise NotImplementedError

    def apply(self, action: int, lights: Sequence[int]) -> tuple[int, int, int, int]:
        """The lights (L, U, R, D) after ``action`` is taken with ``lights`` showing."""
        raise NotImplementedError

    def describe(self) -> str:
        """Human-readable list of the actions and their numbers."""
        lines = [f"{self.name}: {self.n} actions (lights in order Left, Up, Right, Down)"]
        lines += [f"  {i} - {text}" for i, text in enumerate(self.action_names())]
        return "\n".join(lines)

    def _check(self, action: int, lights: Sequence[int]) -> list[int]:
        if not 0 <= int(action) < self.n:
            raise ValueError(f"{self.name} action must be in 0..{self.n - 1}, got {action}")
        if len(lights) != 4:
            raise ValueError(f"lights must have 4 entries (L, U, R, D), got {len(lights)}")
        return [1 if v else 0 for v in lights]

    def __repr__(self) -> str:
        return f"{self.name}()"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ActionSet) and other.set_id == self.set_id

    def __hash__(self) -> int:
        return hash(self.set_id)


class ToggleRoad(ActionSet):
    """Wait, toggle both lights of the vertical road, toggle both of the horizontal road."""

    set_id = 0
    name = "ToggleRoad"

    def action_names(self) -> list[str]:
        return ["wait", "toggle lights on vertical road", "toggle lights on horizontal road"]

    def apply(self, action, lights):
        out = self._check(action, lights)
        if action:
            for i in _VERTICAL if action == 1 else _HORIZONTAL:
                out[i] ^= 1
        return tuple(out)


class SetByRoad(ActionSet):
    """Wait, or make both lights of one road green or red."""

    set_id = 1
    name = "SetByRoad"

    def action_names(self) -> list[str]:
        return [
            "wait",
            "make lights on vertical road green",
            "make lights on vertical road red",
            "make lights on horizontal road green",
            "make lights on horizontal road red",
        ]

    def apply(self, action, lights):
        out = self._check(action, lights)
        if action:
            road = _VERTICAL if action in (1, 2) else _HORIZONTAL
            for i in road:
                out[i] = 1 if action in (1, 3) else 0
        return tuple(out)


class ToggleLight(ActionSet):
    """Wait, or toggle the light of one approach."""

    set_id = 2
    name = "ToggleLight"

    def action_names(self) -> list[str]:
        return ["wait"] + [f"toggle light on {a} approach" for a in _APPROACHES]

    def apply(self, action, lights):
        out = self._check(action, lights)
        if action:
            out[action - 1] ^= 1
        return tuple(out)


class SetByLight(ActionSet):
    """Wait, or make the light of one approach green or red (the thesis's experiments)."""

    set_id = 3
    name = "SetByLight"

    def action_names(self) -> list[str]:
        names = ["wait"]
        for a in _APPROACHES:
            names += [f"make light on {a} approach green", f"make light on {a} approach red"]
        return names

    def apply(self, action, lights):
        out = self._check(action, lights)
        if action:
            out[(action - 1) // 2] = 1 if (action - 1) % 2 == 0 else 0
        return tuple(out)


class SetExplicitly(ActionSet):
    """Wait, or set all four lights at once: 17 actions.

    Action ``k`` (1..16) sets the lights to the bits of ``k - 1`` with Left the most significant:
    1 = RRRR, 2 = RRRG, ..., 16 = GGGG (Appendix C.2.5 order).
    """

    set_id = 4
    name = "SetExplicitly"

    def action_names(self) -> list[str]:
        names = ["wait"]
        for k in range(16):
            bits = [(k >> (3 - i)) & 1 for i in range(4)]
            names.append("set lights to " + ", ".join("Green" if b else "Red" for b in bits))
        return names

    def apply(self, action, lights):
        out = self._check(action, lights)
        if action:
            k = action - 1
            out = [(k >> (3 - i)) & 1 for i in range(4)]
        return tuple(out)


ACTION_SETS: dict[str, type[ActionSet]] = {
    cls.name: cls for cls in (ToggleRoad, SetByRoad, ToggleLight, SetByLight, SetExplicitly)
}


def resolve_action_set(action_set: ActionSet | type[ActionSet] | str) -> ActionSet:
    """An :class:`ActionSet` instance from an instance, a class or a name such as ``"SetByLight"``."""
    if isinstance(action_set, ActionSet):
        return action_set
    if isinstance(action_set, type) and issubclass(action_set, ActionSet) and action_set.name:
        return action_set()
    if isinstance(action_set, str):
        key = action_set.strip().removesuffix("()")
        if key in ACTION_SETS:
            return ACTION_SETS[key]()
        raise ValueError(
            f"unknown action_set {action_set!r}; choose one of {', '.join(ACTION_SETS)}"
        )
    raise TypeError(
        f"action_set must be an ActionSet, an ActionSet class or a name, got {action_set!r}"
    )
