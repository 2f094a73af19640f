"""Size and nesting limits of graph arguments: one table, shared by loading, validation and the wire.

A graph's arguments travel in messages (a primitive call carries a node's arguments, an event
repeats them), so a graph that does not fit a message would pass validation and fail only when
its node is reached. These limits are defined here, once: the loaders refuse files beyond them,
:func:`taig_core.validate` reports arguments beyond them before any node runs, and
``taig_interfaces_py`` imports them for the wire (the core imports nothing of the wire).

Design note: every check here walks values with an explicit stack, never by recursion, so a
hostile value nested a million levels deep is refused with a message instead of raising
:class:`RecursionError` (raising the recursion limit would only move the crash, and risk the C
stack).

* :data:`MAX_DEPTH` — a JSON value may nest this many levels of lists/objects below the message
  field holding it (a node's argument list is level 0, its arguments level 1).
* :data:`MAX_ITEMS` — items in one list or object.
* :data:`MAX_STRING` — characters in one string.
* :data:`MAX_ARGS_CHARS` — characters of one node's argument list written as JSON.
* :data:`MAX_MESSAGE_CHARS` — characters of one wire envelope.
* :data:`MAX_GRAPH_FILE_BYTES` — bytes of one graph file the loaders read.
* :data:`MAX_BLOCK_DEPTH` — how deeply IF/WHILE (and plug-in) blocks may nest in one graph.
"""
from __future__ import annotations

import json
from typing import Any

MAX_DEPTH = 16
"""How deeply a JSON value may nest below the field that holds it."""
MAX_ITEMS = 10_000
"""How many items one list or object may hold."""
MAX_STRING = 1_000_000
"""How many characters one string may hold."""
MAX_ARGS_CHARS = 1_000_000
"""How many characters one node's arguments may take, written as JSON."""
MAX_MESSAGE_CHARS = 4 * 1024 * 1024
"""How many characters one wire envelope may take."""
MAX_GRAPH_FILE_BYTES = 64 * 1024 * 1024
"""How many bytes one graph file may hold (a 10 000-node graph takes about 1 MB)."""
MAX_BLOCK_DEPTH = 256
"""How deeply blocks may nest in one graph. Running, binding and drawing a graph recurse once
or twice per level, so a run in a worker thread overflowed Python's stack at about 490 levels;
this leaves room for the host's own frames and a nested graph or two. Hand-made graphs nest a
handful of levels."""


def value_problem(value: Any, max_depth: int = MAX_DEPTH,
                  max_values: int = MAX_ARGS_CHARS) -> str | None:
    """Why ``value`` (lists, dicts and scalars) exceeds the limits, or None when it fits.

    ``value`` itself is at depth 0 (a node's argument list, say); anything nested deeper than
    ``max_depth`` levels, a list or object of more than :data:`MAX_ITEMS` items, or a string of
    more than :data:`MAX_STRING` characters is a problem, and so are more than ``max_values``
    values in all (each takes at least one character as JSON, so the default is reached only by
    values too long to send). Other types are left to the caller. Shared sub-lists count every
    time they appear, as they would when sent.
    """
    return _walk(value, max_depth, max_values)[0]


_INT_BOUND = 10**18
"""Integers of fewer digits take at most 20 characters as JSON."""
_SCALAR_CHARS = {bool: 5, type(None): 4, float: 24}
"""The most characters a value of these types takes as JSON (``false``, ``null``,
``-1.2345678901234567e-308``; ``Infinity`` and ``NaN`` are shorter)."""


def _walk(value: Any, max_depth: int, max_values: int) -> tuple[str | None, int | None]:
    """(the problem, or None; an upper bound on ``value``'s length as compact JSON, or None
    when some value's type has no known bound) — one pass, with an explicit stack."""
    stack: list[tuple[Any, int]] = [(value, 0)]
    visited = 0
    bound: int | None = 0
    while stack:
        item, depth = stack.pop()
        visited += 1
        if visited > max_values:
            return f"more than {max_values} values in all", None
        if depth > max_depth:
            return f"nested deeper than {max_depth} levels", None
        kind = type(item)
        if kind is str or isinstance(item, str):
            if len(item) > MAX_STRING:
                return f"a string of {len(item)} characters, more than {MAX_STRING}", None
            if bound is not None:
                bound += 6 * len(item) + 2  # every character escaped as \uXXXX at worst
        elif isinstance(item, (list, tuple, dict)):
            if len(item) > MAX_ITEMS:
                return f"a {kind.__name__} of {len(item)} items, more than {MAX_ITEMS}", None
            if isinstance(item, dict):
                if bound is not None:  # braces, commas, colons, and the keys as strings
                    bound += 2 + 2 * len(item)
                    for key in item:
                        if type(key) is str:
                            bound += 6 * len(key) + 2
                        else:
                            bound = None
                            break
                stack.extend((child, depth + 1) for child in item.values())
            else:
                if bound is not None:
                    bound += 2 + len(item)  # brackets and commas
                stack.extend((child, depth + 1) for child in item)
        elif bound is not None:
            chars = _SCALAR_CHARS.get(kind)
            if chars is not None:
                bound += chars
            elif kind is int and -_INT_BOUND < item < _INT_BOUND:
                bound += 20
            else:
                bound = None  # a huge int, a subclass, a foreign type: measured exactly
    return None, bound


def _flat_bound(args: Any) -> int:
    """An upper bound on the JSON length of a flat list of small scalars; past the limit
    (:data:`MAX_ARGS_CHARS` + 1) as soon as one value is not such a scalar."""
    bound = 2 + len(args)
    for item in args:
        kind = type(item)
        if kind is str:
            if len(item) > MAX_STRING:
                return MAX_ARGS_CHARS + 1
            bound += 6 * len(item) + 2
        else:
            chars = _SCALAR_CHARS.get(kind)
            if chars is None:
                if kind is not int or not -_INT_BOUND < item < _INT_BOUND:
                    return MAX_ARGS_CHARS + 1
                chars = 20
            bound += chars
    return bound


def args_problem(args: Any) -> str | None:
    """Why a node's argument list does not fit a message, or None when it does.

    One pass over the values checks nesting, counts and string sizes and bounds the JSON size
    from above; the arguments are encoded as JSON to measure them exactly only when that bound
    exceeds :data:`MAX_ARGS_CHARS` (or some value's size is unknown), so the usual small
    arguments cost no encoding.
    """
    if not args:
        return None
    if len(args) <= MAX_ITEMS and _flat_bound(args) <= MAX_ARGS_CHARS:
        return None  # the usual case: a few small scalars
    args = list(args)
    problem, bound = _walk(args, MAX_DEPTH, MAX_ARGS_CHARS)
    if problem is not None:
        return problem
    if bound is not None and bound <= MAX_ARGS_CHARS:
        return None
    try:
        size = len(json.dumps(args, ensure_ascii=False, separators=(",", ":")))
    except (TypeError, ValueError):
        return None  # not JSON: the argument-type rules report it
    if size > MAX_ARGS_CHARS:
        return f"{size} characters as JSON, more than the {MAX_ARGS_CHARS} a message may carry"
    return None
