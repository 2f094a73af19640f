"""Strict conversion between JSON values and the typed message dataclasses.

Every message is a frozen dataclass whose field annotations are the schema. :func:`from_json`
checks a decoded JSON object against those annotations — exact key set, exact types (``bool`` is
not an ``int``, an ``int`` is accepted where a ``float`` is expected), nested messages, bounded
sizes — and raises :class:`SchemaError` naming the offending field. :func:`to_json` is the inverse.

Supported annotations: ``str``, ``int``, ``float``, ``bool``, ``X | None``, ``tuple[X, ...]``,
``dict[str, X]``, ``Literal[...]``, nested message dataclasses and :data:`JsonValue` (any JSON
value, bounded in depth).
"""
from __future__ import annotations

import dataclasses
import math
import types
import typing
from functools import cache
from typing import Any, Literal, Union

MAX_DEPTH = 16
"""How deeply a :data:`JsonValue` may nest."""
MAX_ITEMS = 10_000
"""How many items a list or dictionary field may hold."""
MAX_STRING = 1_000_000
"""How long a string field may be (characters)."""


class JsonValueMarker:
    """Annotation marker: any JSON value (null, bool, number, string, list, object)."""


JsonValue = typing.Annotated[Any, JsonValueMarker]
"""Any JSON value: primitive arguments and results, free-form parameters."""


class SchemaError(ValueError):
    """A JSON value does not fit a message schema; ``path`` names the field."""

    def __init__(self, path: str, problem: str) -> None:
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}" if path else problem)


def _type_name(value: Any) -> str:
    if value is None:
        return "null"
    return {bool: "boolean", int: "integer", float: "number", str: "string", list: "array",
            dict: "object"}.get(type(value), type(value).__name__)


@cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls, include_extras=True)


def _is_json_value(tp: Any) -> bool:
    return typing.get_origin(tp) is typing.Annotated and JsonValueMarker in typing.get_args(tp)[1:]


def check_json_value(value: Any, path: str, depth: int = 0) -> Any:
    """Check that ``value`` is plain JSON (finite numbers, string keys, bounded); return it."""
    if depth > MAX_DEPTH:
        raise SchemaError(path, f"nested deeper than {MAX_DEPTH} levels")
    if value is None or isinstance(value, (bool, int)):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            raise SchemaError(path, "numbers must be finite")
        return value
    if isinstance(value, str):
        if len(value) > MAX_STRING:
            raise SchemaError(path, f"string longer than {MAX_STRING} characters")
        return value
    if isinstance(value, (list, tuple)):
        if len(value) > MAX_ITEMS:
            raise SchemaError(path, f"more than {MAX_ITEMS} items")
        return [check_json_value(v, f"{path}[{i}]", depth + 1) for i, v in enumerate(value)]
    if isinstance(value, dict):
        if len(value) > MAX_ITEMS:
            raise SchemaError(path, f"more than {MAX_ITEMS} items")
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise SchemaError(path, f"object keys must be strings, got {_type_name(k)}")
            out[k] = check_json_value(v, f"{path}.{k}", depth + 1)
        return out
    raise SchemaError(path, f"{type(value).__name__} is not a JSON value")


def _convert(tp: Any, value: Any, path: str) -> Any:
    """``value`` (decoded JSON) as an instance of annotation ``tp``, or SchemaError."""
    if _is_json_value(tp):
        return check_json_value(value, path)
    origin = typing.get_origin(tp)
    if origin in (Union, types.UnionType):
        options = typing.get_args(tp)
        if value is None:
            if type(None) in options:
                return None
            raise SchemaError(path, "must not be null")
        non_null = [t for t in options if t is not type(None)]
        errors = []
        for option in non_null:
            try:
                return _convert(option, value, path)
            except SchemaError as exc:
                errors.append(exc)
        if len(errors) == 1:
            raise errors[0]
        raise SchemaError(path, f"{_type_name(value)} fits none of the allowed types")
    if origin is Literal:
        allowed = typing.get_args(tp)
        if isinstance(value, bool) or value not in allowed:
            raise SchemaError(path, f"must be one of {', '.join(map(repr, allowed))}, got {value!r}")
        return value
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, list):
            raise SchemaError(path, f"must be an array, got {_type_name(value)}")
        if len(value) > MAX_ITEMS:
            raise SchemaError(path, f"more than {MAX_ITEMS} items")
        item = args[0]
        return tuple(_convert(item, v, f"{path}[{i}]") for i, v in enumerate(value))
    if origin is dict:
        _, item = typing.get_args(tp)
        if not isinstance(value, dict):
            raise SchemaError(path, f"must be an object, got {_type_name(value)}")
        if len(value) > MAX_ITEMS:
            raise SchemaError(path, f"more than {MAX_ITEMS} items")
        return {k: _convert(item, v, f"{path}.{k}") for k, v in value.items()}
    if tp is bool:
        if not isinstance(value, bool):
            raise SchemaError(path, f"must be a boolean, got {_type_name(value)}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise SchemaError(path, f"must be an integer, got {_type_name(value)}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SchemaError(path, f"must be a number, got {_type_name(value)}")
        if not math.isfinite(value):
            raise SchemaError(path, "must be a finite number")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise SchemaError(path, f"must be a string, got {_type_name(value)}")
        if len(value) > MAX_STRING:
            raise SchemaError(path, f"string longer than {MAX_STRING} characters")
        return value
    if dataclasses.is_dataclass(tp):
        return from_json(tp, value, path)
    raise TypeError(f"unsupported schema annotation {tp!r} at {path}")  # a bug in a schema


def from_json(cls: type, data: Any, path: str = "") -> Any:
    """Build message ``cls`` from decoded JSON ``data``; every key required, none extra.

    Fields with defaults may be omitted. Semantic checks in the class's ``__post_init__`` run
    too; their ``ValueError`` becomes a :class:`SchemaError`.
    """
    if not isinstance(data, dict):
        raise SchemaError(path, f"must be an object, got {_type_name(data)}")
    hints = _hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise SchemaError(path, f"unknown field(s) {', '.join(unknown)} for {cls.__name__}")
    kwargs = {}
    for name, field in fields.items():
        sub = f"{path}.{name}" if path else name
        if name not in data:
            if field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING:
                raise SchemaError(sub, "is required")
            continue
        kwargs[name] = _convert(hints[name], data[name], sub)
    try:
        return cls(**kwargs)
    except SchemaError:
        raise
    except (ValueError, TypeError) as exc:
        raise SchemaError(path, str(exc)) from exc


def to_json(message: Any) -> Any:
    """The JSON value (dicts, lists, scalars) of a message dataclass or a field value."""
    if dataclasses.is_dataclass(message) and not isinstance(message, type):
        return {f.name: to_json(getattr(message, f.name)) for f in dataclasses.fields(message)}
    if isinstance(message, (list, tuple)):
        return [to_json(v) for v in message]
    if isinstance(message, dict):
        return {str(k): to_json(v) for k, v in message.items()}
    return message
