"""Memory objects: whatever state the primitives read and write while a graph runs.

Any object works as a memory. :class:`BaseMemory` adds the thesis's queued-graph slot used by
``run_ig`` without arguments, and the lifecycle hooks ``setup(context)`` / ``shutdown()`` as
no-ops (see :mod:`taig_core.lifecycle` for when a host calls them); :class:`DefaultMemory` is a
dictionary-backed memory.
"""
from __future__ import annotations

import threading
from typing import Any, Protocol, runtime_checkable

from .lifecycle import SetupContext


@runtime_checkable
class QueuesGraphs(Protocol):
    """A memory with the queued-graph slot (:class:`BaseMemory` and taig_ros's remote memory)."""

    def get_queued_ig(self) -> str | None: ...


@runtime_checkable
class NamedMemory(Protocol):
    """A memory that names itself (the thesis's ``memory_name()``)."""

    def memory_name(self) -> str: ...


def memory_name(memory: Any) -> str:
    """``memory.memory_name()`` when the memory names itself, else its class name."""
    return str(memory.memory_name()) if isinstance(memory, NamedMemory) else type(memory).__name__


def queued_graph(memory: Any) -> str | None:
    """The graph an argument-less ``run_ig`` runs: the one queued in ``memory``, or None when
    nothing is queued or the memory has no queue (any object can be a memory)."""
    return memory.get_queued_ig() if isinstance(memory, QueuesGraphs) else None


class BaseMemory:
    """Base class of memory objects (thesis Appendix B.4.1)."""

    _queued_ig: str | None = None  # also for subclasses that skip ``__init__``

    def __init__(self) -> None:
        self._queued_ig = None

    def memory_name(self) -> str:
        """A string naming this memory, used in logging."""
        return type(self).__name__

    def queue_ig_as_primitive(self, name: str) -> None:
        """Queue graph ``name`` for the next argument-less ``run_ig``."""
        self._queued_ig = name

    def get_queued_ig(self) -> str | None:
        """The queued graph name, or None."""
        return self._queued_ig

    def clear_queued_ig(self) -> None:
        """Forget the queued graph."""
        self._queued_ig = None

    def setup(self, context: SetupContext) -> None:
        """Acquire what this memory needs (subscriptions on ``context.node``, threads, ...).

        Called once by the host, before the first primitive runs and before the library's
        ``setup``. The base does nothing.
        """

    def shutdown(self) -> None:
        """Release what :meth:`setup` acquired. Called once by the host when it is done, after
        the library's ``shutdown``, also when setup or a run failed. The base does nothing."""


class DefaultMemory(BaseMemory):
    """A memory holding a dictionary ``info``; ``get``/``set`` are thread-safe."""

    def __init__(self) -> None:
        super().__init__()
        self.info: dict[str, Any] = {}
        self._lock = threading.Lock()

    def memory_name(self) -> str:
        return "Default_Memory"

    def get(self, key: str, default: Any = None) -> Any:
        """The value stored at ``key`` (``default`` when absent)."""
        with self._lock:
            return self.info.get(key, default)

    def set(self, key: str, value: Any) -> None:
        """Store ``value`` at ``key``."""
        with self._lock:
            self.info[key] = value

    def has(self, key: str) -> bool:
        """True when ``key`` is stored."""
        with self._lock:
            return key in self.info
