"""The matching-game primitive library: robot-specific actions plus the shared task primitives.

A robot's library supplies only :meth:`MatchingGameLibrary.robot_action_primitives` (thesis:
initialise, say, say with args); everything else comes from :mod:`sim_robots.tasks.matching_game.primitives`,
the same functions for every robot.
"""
from __future__ import annotations

from sim_robots.tasks.matching_game.primitives import (
    task_action_primitives,
    task_conditional_primitives,
)
from taig_core import ActionPrimitive, BasePrimitiveLibrary, ConditionalPrimitive

ROBOT_SPECIFIC_PIDS = ("initialize", "say", "say_with_args")


class MatchingGameLibrary(BasePrimitiveLibrary):
    """Base of the per-robot matching-game libraries."""

    def robot_action_primitives(self) -> list[ActionPrimitive]:
        """The robot's own ``initialize``, ``say`` and ``say_with_args``."""
        raise NotImplementedError

    def list_action_primitives(self) -> list[ActionPrimitive]:
        own = self.robot_action_primitives()
        pids = sorted(p.pid for p in own)
        if pids != sorted(ROBOT_SPECIFIC_PIDS):
            raise TypeError(f"{type(self).__name__} must define exactly "
                            f"{', '.join(ROBOT_SPECIFIC_PIDS)}; got {', '.join(pids)}")
        return own + task_action_primitives()

    def list_conditional_primitives(self) -> list[ConditionalPrimitive]:
        return task_conditional_primitives()


def shared_primitives(*libraries: BasePrimitiveLibrary) -> tuple[list[str], list[str]]:
    """(pids whose function is the very same object in every library, pids that differ), over
    the primitives the libraries define (the built-in run_ig left out). Two libraries at least;
    libraries that define different pids are a ``ValueError``."""
    if len(libraries) < 2:
        raise ValueError(f"compare two libraries at least, got {len(libraries)}")

    def own(lib):
        return {p.pid: p for p in lib.primitives() if not p.runs_graph}

    first, *others = [own(lib) for lib in libraries]
    for lib, prims in zip(libraries[1:], others):
        if set(prims) != set(first):
            raise ValueError(f"{lib.library_name()} defines different pids than "
                             f"{libraries[0].library_name()}: {sorted(set(prims) ^ set(first))}")
    shared = [pid for pid in first if all(prims[pid].fn is first[pid].fn for prims in others)]
    return shared, [pid for pid in first if pid not in shared]
