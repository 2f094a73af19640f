"""Strict conversion between JSON values and the typed message dataclasses.

Every message is a frozen dataclass whose field annotations are the schema. :func:`from_json`
checks a decoded JSON object against those annotations — exact key set, exact types (``bool`` is
not an ``int``, an ``int`` is accepted where a ``float`` is expected), nested messages, bounded
sizes — and raises :class:`SchemaError` naming the offending field. :func:`to_json` is the inverse.

Supported annotations: ``str``, ``int``, ``float``, ``bool``, ``X | None``, ``tuple[X, ...]``,
``dict[str, X]``, ``Literal[...]``, nested message dataclasses and :data:`JsonValue` (any JSON
value, bounded in depth). The bounds are :mod:`taig_core.limits`', which graph validation checks
too, so a graph that validates fits these messages.
"""
from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Callable
from functools import cache
from typing import Any, Literal, Union

from taig_core.limits import MAX_DEPTH, MAX_ITEMS, MAX_STRING  # one table for core and wire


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


Converter = Callable[[Any, str], Any]


def _sub(path: str, name: str) -> str:
    return f"{path}.{name}" if path else name


def _json_value(value: Any, path: str) -> Any:
    if value is None or type(value) in (bool, int, str):  # the common, cheap cases
        if type(value) is str and len(value) > MAX_STRING:
            raise SchemaError(path, f"string longer than {MAX_STRING} characters")
        return value
    return check_json_value(value, path)


def _conv_bool(value: Any, path: str) -> Any:
    if type(value) is not bool:
        raise SchemaError(path, f"must be a boolean, got {_type_name(value)}")
    return value


def _conv_int(value: Any, path: str) -> Any:
    if type(value) is not int:
        raise SchemaError(path, f"must be an integer, got {_type_name(value)}")
    return value


def _conv_float(value: Any, path: str) -> Any:
    kind = type(value)
    if kind is not float and kind is not int:
        raise SchemaError(path, f"must be a number, got {_type_name(value)}")
    if not math.isfinite(value):
        raise SchemaError(path, "must be a finite number")
    return float(value)


def _conv_str(value: Any, path: str) -> Any:
    if type(value) is not str:
        raise SchemaError(path, f"must be a string, got {_type_name(value)}")
    if len(value) > MAX_STRING:
        raise SchemaError(path, f"string longer than {MAX_STRING} characters")
    return value


@cache
def _converter(tp: Any) -> Converter:
    """A function checking and converting a JSON value for annotation ``tp`` (built once)."""
    if _is_json_value(tp):
        return _json_value
    simple = {bool: _conv_bool, int: _conv_int, float: _conv_float, str: _conv_str}.get(tp)
    if simple is not None:
        return simple
    origin = typing.get_origin(tp)
    if origin in (Union, types.UnionType):
        options = typing.get_args(tp)
        nullable = type(None) in options
        inner = [_converter(t) for t in options if t is not type(None)]

        def conv_union(value: Any, path: str) -> Any:
            if value is None:
                if nullable:
                    return None
                raise SchemaError(path, "must not be null")
            errors = []
            for conv in inner:
                try:
                    return conv(value, path)
                except SchemaError as exc:
                    errors.append(exc)
            if len(errors) == 1:
                raise errors[0]
            raise SchemaError(path, f"{_type_name(value)} fits none of the allowed types")
        return conv_union
    if origin is Literal:
        allowed = typing.get_args(tp)
        shown = ", ".join(map(repr, allowed))

        def conv_literal(value: Any, path: str) -> Any:
            if type(value) is bool or value not in allowed:
                raise SchemaError(path, f"must be one of {shown}, got {value!r}")
            return value
        return conv_literal
    if origin is tuple:
        item = _converter(typing.get_args(tp)[0])

        def conv_tuple(value: Any, path: str) -> Any:
            if type(value) is not list:
                raise SchemaError(path, f"must be an array, got {_type_name(value)}")
            if len(value) > MAX_ITEMS:
                raise SchemaError(path, f"more than {MAX_ITEMS} items")
            return tuple(item(v, f"{path}[{i}]") for i, v in enumerate(value))
        return conv_tuple
    if origin is dict:
        item = _converter(typing.get_args(tp)[1])

        def conv_dict(value: Any, path: str) -> Any:
            if type(value) is not dict:
                raise SchemaError(path, f"must be an object, got {_type_name(value)}")
            if len(value) > MAX_ITEMS:
                raise SchemaError(path, f"more than {MAX_ITEMS} items")
            return {k: item(v, _sub(path, k)) for k, v in value.items()}
        return conv_dict
    if dataclasses.is_dataclass(tp):
        return lambda value, path: from_json(tp, value, path)
    raise TypeError(f"unsupported schema annotation {tp!r}")  # a bug in a schema


@cache
def _plan(cls: type) -> tuple[frozenset[str], tuple[tuple[str, Converter, bool], ...]]:
    """(field names, (name, converter, required) per field) of message class ``cls``."""
    hints = _hints(cls)
    fields = []
    for f in dataclasses.fields(cls):
        required = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        fields.append((f.name, _converter(hints[f.name]), required))
    return frozenset(name for name, _, _ in fields), tuple(fields)


def from_json(cls: type, data: Any, path: str = "") -> Any:
    """Build message ``cls`` from decoded JSON ``data``; every key required, none extra.

    Fields with defaults may be omitted. Semantic checks in the class's ``__post_init__`` run
    too; their ``ValueError`` becomes a :class:`SchemaError`.
    """
    if type(data) is not dict:
        raise SchemaError(path, f"must be an object, got {_type_name(data)}")
    names, fields = _plan(cls)
    if not names.issuperset(data):
        unknown = sorted(set(data) - names)
        raise SchemaError(path, f"unknown field(s) {', '.join(unknown)} for {cls.__name__}")
    kwargs = {}
    for name, conv, required in fields:
        if name in data:
            kwargs[name] = conv(data[name], _sub(path, name))
        elif required:
            raise SchemaError(_sub(path, name), "is required")
    try:
        return cls(**kwargs)
    except SchemaError:
        raise
    except (ValueError, TypeError) as exc:
        raise SchemaError(path, str(exc)) from exc


@cache
def _field_names(cls: type) -> tuple[str, ...] | None:
    if dataclasses.is_dataclass(cls):
        return tuple(f.name for f in dataclasses.fields(cls))
    return None


_SCALARS = (str, int, float, bool, type(None))


def to_json(message: Any) -> Any:
    """The JSON value (dicts, lists, scalars) of a message dataclass or a field value."""
    cls = type(message)
    if cls in _SCALARS:
        return message
    if cls is tuple or cls is list:
        return [to_json(v) for v in message]
    if cls is dict:
        return {str(k): to_json(v) for k, v in message.items()}
    names = _field_names(cls)
    if names is not None:
        return {name: to_json(getattr(message, name)) for name in names}
    return message
