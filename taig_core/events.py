"""Execution events and observers.

The executor emits one :class:`ExecutionEvent` per step to every observer (any callable taking
the event). Observers watch; they never change the run. :class:`TraceRecorder` keeps them all.
"""
from __future__ import annotations

import enum
import threading
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any


class EventKind(str, enum.Enum):
    """What happened."""

    GRAPH_STARTED = "graph_started"
    GRAPH_FINISHED = "graph_finished"
    NODE_STARTED = "node_started"
    NODE_FINISHED = "node_finished"
    HALTED = "halted"
    CANCELLED = "cancelled"
    FAILED = "failed"


@dataclass(frozen=True)
class ExecutionEvent:
    """One step of a run. ``depth`` is 0 for the top graph and grows with each nested run_ig.

    ``result`` is the condition's value after negation for IF/WHILE nodes, None for actions;
    on GRAPH_FINISHED it is the outcome's value.
    """

    kind: EventKind
    graph: str
    depth: int
    node_index: int | None = None
    node_type: str | None = None
    pid: str | None = None
    args: tuple[Any, ...] = ()
    result: Any = None
    message: str = ""
    time: float = field(default_factory=time.time)

    def to_dict(self) -> dict[str, Any]:
        """A plain dictionary (JSON-friendly when the arguments are)."""
        data = asdict(self)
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
