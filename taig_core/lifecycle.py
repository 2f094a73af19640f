"""The lifecycle of memories and libraries: ``setup(context)`` once before use, ``shutdown()`` once after.

A memory or a library that needs resources — a ROS node's subscriptions, a connection, a
thread — acquires them in :meth:`Lifecycle.setup` and releases them in
:meth:`Lifecycle.shutdown`, not in ``__init__``. Construction stays cheap and side-effect free,
so an object can be built, inspected and described without a robot, and the host that runs it
(the :class:`~taig_core.manager.Manager`, a primitive server, an executor node) decides when the
resources exist. The hooks are optional: :class:`~taig_core.memory.BaseMemory` and
:class:`~taig_core.library.PrimitiveLibrary` define both as no-ops, and an object with neither
(a thesis-style memory that is any object) is used as it is.

When each hook runs (every host follows these rules):

``__init__``
    Plain construction: no I/O, no ROS, no threads.

``setup(context)``
    Once, after construction and before the first primitive call; the memory first, then the
    library (a library's setup may use a memory that is ready). ``context`` is a
    :class:`SetupContext`: the hosting ROS node when there is one, a logger and a clock. What
    ``setup`` raises stops the host from running anything; the host then shuts down the
    objects it was setting up, the failing one included, and reports the error.
    The Manager calls it on the first :meth:`~taig_core.manager.Manager.run` whose graph
    validated (or at :meth:`~taig_core.manager.Manager.setup`); ``taig run`` after validating;
    a primitive server at start; an executor node when it builds an in-process library.

``shutdown()``
    Once, when the host is done (the Manager's :meth:`~taig_core.manager.Manager.shutdown` or
    the end of its ``with`` block, a node's exit), in the reverse order of setup: the library,
    then the memory. It runs whether or not runs failed, and for an object whose ``setup``
    raised, so it must cope with a setup that stopped halfway. A ``shutdown`` that raises does
    not keep the others from running; the failures are reported after all have run.

Design note: a small typed context rather than keyword arguments (py_trees' ``setup(**kwargs)``)
— a memory written for ROS names what it reads (``context.node``), and the core stays free of
ROS: ``node`` is typed ``Any`` and only hosts that have a node set it. A memory never builds a
node of its own, so it is usable without ROS and its host can stop everything it uses.
"""
from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

from .errors import TaigError


class Logger(Protocol):
    """What a lifecycle hook may log with: :class:`logging.Logger` and rclpy's node logger both
    fit (pass one finished message; do not rely on ``%`` arguments)."""

    def debug(self, msg: str) -> Any: ...

    def info(self, msg: str) -> Any: ...

    def warning(self, msg: str) -> Any: ...

    def error(self, msg: str) -> Any: ...


@dataclass(frozen=True)
class SetupContext:
    """What a host hands to :meth:`Lifecycle.setup`.

    ``node`` is the hosting rclpy node (None outside ROS): create subscriptions, publishers and
    timers on it; the host spins it. ``logger`` logs in the host's name. ``clock`` returns the
    host's time in seconds (a ROS node's clock, simulated time included; ``time.time``
    outside ROS). ``host`` names the host in messages.
    """

    node: Any = None
    logger: Logger = field(default_factory=lambda: logging.getLogger("taig"))
    clock: Callable[[], float] = time.time
    host: str = ""


@runtime_checkable
class Lifecycle(Protocol):
    """The optional hooks of a memory or a library (see the module docstring for when they run)."""

    def setup(self, context: SetupContext) -> None:
        """Acquire what the object needs to run (subscriptions, connections, threads)."""

    def shutdown(self) -> None:
        """Release what :meth:`setup` acquired; must cope with a setup that failed halfway."""


class LifecycleError(TaigError):
    """A ``setup`` or ``shutdown`` hook raised; ``failures`` lists (object, exception) pairs."""

    def __init__(self, what: str, failures: list[tuple[Any, BaseException]]) -> None:
        self.failures = list(failures)
        detail = "; ".join(f"{_name(obj)}: {type(exc).__name__}: {exc}" for obj, exc in failures)
        super().__init__(f"{what} failed: {detail}")


def _name(obj: Any) -> str:
    return type(obj).__name__


class Lifecycles:
    """Runs the hooks of a host's objects in order and remembers what to shut down.

    ``setup`` calls each object's hook once (objects without hooks are skipped, an object set up
    already is not set up again); ``shutdown`` runs the hooks of every object whose setup was
    called, newest first, each once.
    """

    def __init__(self) -> None:
        self._started: list[Any] = []
        self._without_hooks: list[Any] = []  # checked already (the Manager calls setup per run)

    @property
    def started(self) -> list[Any]:
        """The objects whose ``setup`` was called and that are not shut down yet, oldest first."""
        return list(self._started)

    def setup(self, objects: Iterable[Any], context: SetupContext) -> None:
        """Set up ``objects`` in order. When one raises, the objects this call started (the
        failing one included) are shut down again, newest first, and :class:`LifecycleError`
        is raised; objects set up by earlier calls stay up."""
        mark = len(self._started)
        known, self._without_hooks = self._without_hooks, []
        for obj in objects:
            if obj is None or any(o is obj for o in self._started):
                continue
            if any(o is obj for o in known) or not isinstance(obj, Lifecycle):
                self._without_hooks.append(obj)  # only the last call's: nothing accumulates
                continue
            self._started.append(obj)
            try:
                obj.setup(context)
            except Exception as exc:  # noqa: BLE001 - reported as a LifecycleError
                try:
                    self._shutdown_from(mark)
                except LifecycleError as later:
                    context.logger.error(f"after a failed setup, {later}")
                raise LifecycleError("setup", [(obj, exc)]) from exc

    def shutdown(self) -> None:
        """Shut down every started object, newest first; :class:`LifecycleError` after all ran
        when some raised."""
        self._shutdown_from(0)

    def _shutdown_from(self, mark: int) -> None:
        failures = []
        while len(self._started) > mark:
            obj = self._started.pop()
            try:
                obj.shutdown()
            except Exception as exc:  # noqa: BLE001 - the others must still shut down
                failures.append((obj, exc))
        if failures:
            raise LifecycleError("shutdown", failures)
