"""Memory objects: whatever state the primitives read and write while a graph runs.

Any object works as a memory. :class:`BaseMemory` adds the thesis's queued-graph slot used by
``run_ig`` without arguments; :class:`DefaultMemory` is a dictionary-backed memory.
"""
from __future__ import annotations

import threading
from typing import Any


class BaseMemory:
    """Base class of memory objects (thesis Appendix B.4.1)."""

    def __init__(self) -> None:
        self._queued_ig: str | None = None

    def memory_name(self) -> str:
        """A string naming this memory, used in logging."""
        return type(self).__name__

    def queue_ig_as_primitive(self, name: str) -> None:
        """Queue graph ``name`` for the next argument-less ``run_ig``."""
        self._queued_ig = name

    def get_queued_ig(self) -> str | None:
        """The queued graph name, or None."""
        return getattr(self, "_queued_ig", None)

    def clear_queued_ig(self) -> None:
        """Forget the queued graph."""
        self._queued_ig = None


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
