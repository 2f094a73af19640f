"""Execution events and observers.

The executor emits one :class:`ExecutionEvent` per step to every observer (any callable taking
the event). Observers watch; they never change the run. :class:`TraceRecorder` keeps them all.
"""
from __future__ import annotations

import enum
import threading
from collections.abc import Callable
from time import time as _now
from typing import Any

from .outcome import Outcome


class EventKind(str, enum.Enum):
    """What happened."""

    GRAPH_STARTED = "graph_started"
    GRAPH_FINISHED = "graph_finished"
    NODE_STARTED = "node_started"
    NODE_FINISHED = "node_finished"
    HALTED = Outcome.HALTED.value  # a graph stopped with that outcome (the outcome's own value)
    CANCELLED = Outcome.CANCELLED.value
    FAILED = Outcome.FAILED.value


class ExecutionEvent:
    """One step of a run. ``depth`` is 0 for the top graph and grows with each nested run_ig.

    ``result`` is the condition's value after negation for IF/WHILE nodes, None for actions;
    on GRAPH_FINISHED it is the outcome's value. Events are immutable; observers only read them.
    (A slotted class rather than a frozen dataclass: the executor makes one per step.)
    """

    __slots__ = ("kind", "graph", "depth", "node_index", "node_type", "pid", "args", "result",
                 "message", "time")

    def __init__(self, kind: EventKind, graph: str, depth: int, node_index: int | None = None,
                 node_type: str | None = None, pid: str | None = None,
                 args: tuple[Any, ...] = (), result: Any = None, message: str = "",
                 time: float | None = None) -> None:
        set_ = object.__setattr__
        set_(self, "kind", kind)
        set_(self, "graph", graph)
        set_(self, "depth", depth)
        set_(self, "node_index", node_index)
        set_(self, "node_type", node_type)
        set_(self, "pid", pid)
        set_(self, "args", tuple(args))
        set_(self, "result", result)
        set_(self, "message", message)
        set_(self, "time", _now() if time is None else time)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("ExecutionEvent is immutable")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ExecutionEvent):
            return NotImplemented
        return all(getattr(self, f) == getattr(other, f) for f in self.__slots__)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        fields = ", ".join(f"{f}={getattr(self, f)!r}" for f in self.__slots__)
        return f"ExecutionEvent({fields})"

    def to_dict(self) -> dict[str, Any]:
        """A plain dictionary (JSON-friendly when the arguments are)."""
        data = {f: getattr(self, f) for f in self.__slots__}
        data["kind"] = self.kind.value
        data["args"] = list(self.args)
        return data


Observer = Callable[[ExecutionEvent], None]


class TraceRecorder:
    """An observer that records every event; thread-safe; optionally bounded."""

    def __init__(self, maxlen: int | None = None) -> None:
        self._events: list[ExecutionEvent] = []
        self._maxlen = maxlen
        self._lock = threading.Lock()

    def __call__(self, event: ExecutionEvent) -> None:
        with self._lock:
            self._events.append(event)
            if self._maxlen is not None and len(self._events) > self._maxlen:
                del self._events[0]

    @property
    def events(self) -> list[ExecutionEvent]:
        """A copy of the recorded events, oldest first."""
        with self._lock:
            return list(self._events)

    def kinds(self) -> list[EventKind]:
        """The recorded event kinds, in order."""
        return [e.kind for e in self.events]

    def executed_pids(self) -> list[str]:
        """The pids of the nodes that started, in order (actions and conditions)."""
        return [e.pid for e in self.events if e.kind is EventKind.NODE_STARTED and e.pid]

    def clear(self) -> None:
        """Forget every recorded event."""
        with self._lock:
            self._events.clear()

    def format(self) -> str:
        """The trace as indented text, one line per event."""
        lines = []
        for e in self.events:
            where = f"#{e.node_index} " if e.node_index is not None else ""
            what = (e.pid or "") + (f" {list(e.args)}" if e.args else "")
            extra = f" -> {e.result!r}" if e.result is not None else ""
            msg = f" {e.message}" if e.message else ""
            lines.append(f"{'  ' * e.depth}{e.kind.value} [{e.graph}] {where}{what}{extra}{msg}")
        return "\n".join(lines)
