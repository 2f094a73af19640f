"""A throttled, summarised snapshot of a served memory on ``memory/snapshot``.

The primitive server makes one :class:`MemorySnapshotPublisher` for its memory. A timer on the
server's spin thread (period: the ``memory_snapshot_period`` parameter, 0.5 s by default, 0
turns it off) builds a :class:`~taig_interfaces_py.MemorySnapshot` only while someone listens,
and publishes it when the memory changed (or every :data:`REFRESH` s, as a heartbeat). The topic
is latched, so an inspector that opens later sees the current memory at once.

:func:`summarise` sizes values sensibly: the public attributes of the memory (not ``_private``
ones, methods or ROS handles), each as JSON; numbers and strings as they are, a string cut
only past :data:`MAX_TOP_STRING` characters when it is an attribute of its own and past
:data:`MAX_STRING` inside a container (the page opens a long value to its full text); any other
object (a game state, a person) as its class name under :data:`OBJECT_KEY` and its own public
attributes, not as ``<... object at 0x...>``; arrays (anything with ``shape`` and ``dtype``, e.g. numpy) as their type, shape and range
unless tiny; long sequences and mappings cut after their first items, saying how many were left
out; nesting cut at :data:`MAX_DEPTH`; a whole snapshot kept under :data:`MAX_CHARS`.

A timer rather than a publish after each call: the call path pays nothing, and a memory changed
by its own subscriptions is shown too.
"""
from __future__ import annotations

import json
import math
import time
from typing import Any

from taig_core import memory_name
from taig_interfaces_py import MemorySnapshot, names
from taig_ros.nodes.parameters import double_param
from taig_ros.transport.endpoints import envelope_publisher, publish

DEFAULT_PERIOD = 0.5
REFRESH = 5.0
"""Seconds after which an unchanged snapshot is sent again."""
MAX_DEPTH = 4
MAX_ITEMS = 20
MAX_STRING = 200
"""Most characters of a string inside a list, mapping or object."""
MAX_TOP_STRING = 4000
"""Most characters of a string that is an attribute of the memory itself."""
OBJECT_KEY = "__object__"
"""The key that names an object's class in its summary (the other keys: its attributes)."""
MAX_CHARS = 32_000
"""Most characters of a snapshot's values (JSON); attributes past it are left out."""
SMALL_ARRAY = 16


def _cut(text: str, limit: int = MAX_STRING) -> str:
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text)} chars)"


def _public_attributes(value: Any) -> dict[str, Any] | None:
    """The public data attributes of an object (its ``__dict__`` or ``__slots__``); None when
    it has neither, so it is shown by its repr."""
    try:
        found = dict(vars(value))
    except TypeError:
        slots = [n for cls in type(value).__mro__ for n in getattr(cls, "__slots__", ())]
        if not slots:
            return None
        found = {n: getattr(value, n) for n in slots if hasattr(value, n)}
    return {k: v for k, v in found.items() if _shown(k, v)}


def _array(value: Any) -> Any:
    shape = list(getattr(value, "shape", ()))
    size = int(getattr(value, "size", 0) or 0)
    if size <= SMALL_ARRAY:
        try:
            return summarise(value.tolist(), 1)
        except (AttributeError, TypeError, ValueError):
            pass
    summary: dict[str, Any] = {"array": str(value.dtype), "shape": shape}
    try:
        if size and value.dtype.kind in "biuf":
            summary.update(min=float(value.min()), max=float(value.max()),
                           mean=float(value.mean()))
    except (TypeError, ValueError, AttributeError):
        pass
    return {k: v for k, v in summary.items() if not (isinstance(v, float) and not math.isfinite(v))}


def summarise(value: Any, depth: int = 0) -> Any:
    """``value`` as a JSON value sized for a person to read (see the module docstring)."""
    if value is None or isinstance(value, (bool, int)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, str):
        return _cut(value, MAX_TOP_STRING if depth == 0 else MAX_STRING)
    if isinstance(value, (bytes, bytearray, memoryview)):
        return f"<{len(value)} bytes>"
    if hasattr(value, "shape") and hasattr(value, "dtype"):
        if getattr(value, "shape", None) == ():
            item = getattr(value, "item", None)
            return summarise(item(), depth) if callable(item) else _cut(repr(value))
        return _array(value)
    if depth >= MAX_DEPTH:
        return _cut(f"<{type(value).__name__}>")
    if isinstance(value, dict):
        keys = list(value)[:MAX_ITEMS]
        out = {str(k): summarise(value[k], depth + 1) for k in keys}
        if len(value) > MAX_ITEMS:
            out["..."] = f"{len(value) - MAX_ITEMS} more keys"
        return out
    if isinstance(value, (list, tuple, set, frozenset)):
        items = list(value)
        out_list = [summarise(v, depth + 1) for v in items[:MAX_ITEMS]]
        if len(items) > MAX_ITEMS:
            out_list.append(f"... {len(items) - MAX_ITEMS} more items")
        return out_list
    attributes = _public_attributes(value)
    if attributes is None or type(value).__repr__ is not object.__repr__ and not attributes:
        return _cut(repr(value))
    out_object: dict[str, Any] = {OBJECT_KEY: type(value).__name__}
    for name in list(attributes)[:MAX_ITEMS]:
        out_object[name] = summarise(attributes[name], depth + 1)
    if len(attributes) > MAX_ITEMS:
        out_object["..."] = f"{len(attributes) - MAX_ITEMS} more attributes"
    return out_object


def _shown(name: str, value: Any) -> bool:
    if name.startswith("_") or callable(value):
        return False
    return not any((cls.__module__ or "").startswith(("rclpy", "threading"))
                   for cls in type(value).__mro__)


def snapshot_values(memory: Any) -> tuple[dict[str, Any], bool]:
    """The summarised public attributes of ``memory`` and whether some were left out."""
    try:
        attributes = dict(vars(memory))
    except TypeError:  # a memory without __dict__ (slots): nothing public to show
        return {}, False
    values: dict[str, Any] = {}
    used = 0
    truncated = False
    for name in sorted(attributes):
        value = attributes[name]
        if not _shown(name, value):
            continue
        try:
            shown = summarise(value)
        except RuntimeError:  # changed size while being read by a primitive: skip this time
            shown = "<changing>"
        size = len(json.dumps(shown, default=str)) + len(name)
        if used + size > MAX_CHARS:
            truncated = True
            continue
        used += size
        values[name] = shown
    return values, truncated


class MemorySnapshotPublisher:
    """Publishes ``memory``'s snapshot on ``node``'s ``memory/snapshot`` (see module docstring).

    Declares the node parameter ``memory_snapshot_period`` (seconds; 0 = off).
    """

    def __init__(self, node: Any, memory: Any) -> None:
        self.node = node
        self.memory = memory
        node.declare_parameter("memory_snapshot_period", DEFAULT_PERIOD, double_param(
            "seconds between memory snapshots on memory/snapshot (0: none)", 0.0, 3600.0,
            read_only=True))
        period = float(node.get_parameter("memory_snapshot_period").value)
        self._pub = envelope_publisher(node, names.MEMORY_SNAPSHOT)
        self._seq = 0
        self._last: dict[str, Any] | None = None
        self._last_sent = 0.0
        self._name = memory_name(memory)
        self._timer = node.create_timer(period, self.tick) if period > 0 else None

    def tick(self) -> None:
        """Publish a snapshot when someone listens and it changed (or is due again)."""
        if self._pub.get_subscription_count() == 0:
            return
        values, truncated = snapshot_values(self.memory)
        now = time.monotonic()
        if values == self._last and now - self._last_sent < REFRESH:
            return
        self._seq += 1
        self._last, self._last_sent = values, now
        publish(self._pub, MemorySnapshot(server=self.node.get_fully_qualified_name(),
                                          memory=self._name, seq=self._seq, values=values,
                                          truncated=truncated))
