"""The versioned wire encoding: one message as a JSON envelope in a ``std_msgs/String``.

An envelope is the JSON object ``{"taig": <version>, "type": <message TYPE>, "body": {...}}``.
:func:`encode` writes one; :func:`decode` reads one strictly and raises :class:`WireError` with
a reason for anything it cannot accept — not JSON, too large, a different version, an unknown or
unexpected type, a missing, extra or mistyped field, or a broken invariant. Decoding never
raises anything else, so a node can reject garbage and carry on.
"""
from __future__ import annotations

import json
from typing import Any, TypeVar

from taig_core.limits import MAX_MESSAGE_CHARS

from .messages import MESSAGE_TYPES, EventBatch, Message
from .schema import SchemaError, from_json, to_json

WIRE_VERSION = 1
"""The envelope version this code writes and accepts."""
MAX_WIRE_BYTES = MAX_MESSAGE_CHARS
"""Largest envelope accepted (characters; the limit is :data:`taig_core.limits.MAX_MESSAGE_CHARS`)."""

_BY_TYPE: dict[str, type[Message]] = {cls.TYPE: cls for cls in MESSAGE_TYPES}

M = TypeVar("M", bound=Message)


class WireError(ValueError):
    """A wire message was rejected; ``reason`` says why in words."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


def encode(message: Message) -> str:
    """The envelope text of ``message`` (compact JSON, non-ASCII kept as is)."""
    if type(message).TYPE not in _BY_TYPE:
        raise TypeError(f"{type(message).__name__} is not a top-level wire message")
    envelope = {"taig": WIRE_VERSION, "type": message.TYPE, "body": to_json(message)}
    return json.dumps(envelope, ensure_ascii=False, separators=(",", ":"), allow_nan=False)


def peek_type(text: Any) -> str | None:
    """The envelope's type name if ``text`` looks like an envelope, else None (never raises)."""
    try:
        data = json.loads(text) if isinstance(text, str) and len(text) <= MAX_WIRE_BYTES else None
    except ValueError:
        return None
    value = data.get("type") if isinstance(data, dict) else None
    return value if isinstance(value, str) else None


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not valid JSON")


def decode(text: Any, expected: type[M] | tuple[type[M], ...] | None = None) -> M:
    """The message in envelope ``text``; :class:`WireError` with a reason when it is not valid.

    ``expected`` restricts the accepted message type(s) (a topic carries one kind of message).
    """
    if isinstance(text, (bytes, bytearray)):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise WireError(f"not UTF-8 text: {exc}") from exc
    if not isinstance(text, str):
        raise WireError(f"expected text, got {type(text).__name__}")
    if len(text) > MAX_WIRE_BYTES:
        raise WireError(f"message of {len(text)} characters exceeds the {MAX_WIRE_BYTES} limit")
    if not text.strip():
        raise WireError("empty message")
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except RecursionError:
        raise WireError("not JSON: nested too deeply") from None
    except ValueError as exc:
        raise WireError(f"not JSON: {exc}") from exc
    if not isinstance(data, dict):
        raise WireError("not an envelope: expected a JSON object with taig, type and body")
    keys = set(data)
    if keys != {"taig", "type", "body"}:
        missing = sorted({"taig", "type", "body"} - keys)
        extra = sorted(keys - {"taig", "type", "body"})
        parts = []
        if missing:
            parts.append("missing " + ", ".join(missing))
        if extra:
            parts.append("unknown " + ", ".join(extra))
        raise WireError("not an envelope: " + "; ".join(parts))
    version = data["taig"]
    if isinstance(version, bool) or not isinstance(version, int):
        raise WireError(f"envelope version must be an integer, got {version!r}")
    if version != WIRE_VERSION:
        raise WireError(f"unsupported wire version {version} (this node speaks {WIRE_VERSION})")
    type_name = data["type"]
    cls = _BY_TYPE.get(type_name) if isinstance(type_name, str) else None
    if cls is None:
        raise WireError(f"unknown message type {type_name!r}")
    if expected is not None:
        allowed = expected if isinstance(expected, tuple) else (expected,)
        if cls not in allowed:
            names = ", ".join(c.TYPE for c in allowed)
            raise WireError(f"unexpected message type {type_name!r} (expected {names})")
    try:
        return from_json(cls, data["body"], "")
    except SchemaError as exc:
        where = f" field {exc.path}" if exc.path else ""
        raise WireError(f"invalid {type_name}{where}: {exc.problem}") from exc
    except RecursionError:
        raise WireError(f"invalid {type_name}: nested too deeply") from None


def unbatch(message: Message) -> tuple[Message, ...]:
    """The messages a decoded envelope carries, in order: a batch's events, else the message."""
    return message.events if isinstance(message, EventBatch) else (message,)
