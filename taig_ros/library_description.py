"""Turn a primitive library into the :class:`LibraryDescription` a primitive server publishes."""
from __future__ import annotations

import re
from typing import Any

from taig_interfaces_py import LibraryDescription, ParameterSpec, PrimitiveDescription
from taig_interfaces_py.schema import SchemaError, check_json_value


def _regex(spec: Any) -> tuple[str | None, int]:
    """(source, flags) of a regex given as a pattern or a string; (None, 0) for anything else.

    Strings are compiled case-insensitively by taig_core, so their flags say so.
    """
    if isinstance(spec, re.Pattern):
        return spec.pattern, spec.flags & ~re.UNICODE
    if isinstance(spec, str):
        return spec, re.IGNORECASE
    return None, 0


def describe_primitive(prim: Any) -> PrimitiveDescription:
    """The wire description of one primitive (core primitives and look-alikes)."""
    match = getattr(prim, "match_re_or_fn", None)
    argparse = getattr(prim, "argparse_re_or_fn", None)
    parsed = getattr(prim, "parsed_description", None)
    match_pattern, match_flags = _regex(match)
    argparse_pattern, argparse_flags = _regex(argparse)
    kind = getattr(prim.kind, "value", prim.kind)
    return PrimitiveDescription(
        pid=prim.pid,
        kind=kind,
        name=str(getattr(prim, "human_name", None) or prim.pid),
        description=str(getattr(prim, "human_description", None) or ""),
        parameters=ParameterSpec(
            min_args=int(getattr(prim, "min_args", 0)),
            max_args=getattr(prim, "max_args", None),
            names=tuple(str(n) for n in getattr(prim, "param_names", ())),
        ),
        match_pattern=match_pattern,
        match_flags=match_flags,
        argparse_pattern=argparse_pattern,
        argparse_flags=argparse_flags,
        parsed_description=parsed if isinstance(parsed, str) else None,
        has_match=match is not None,
        has_argparse=argparse is not None,
        has_parsed_description=parsed is not None,
        runs_graph=bool(getattr(prim, "runs_graph", False)),
    )


def describe_library(library: Any, memory: Any, server: str, instance_id: str) -> LibraryDescription:
    """The wire description of ``library`` as served by ``server``."""
    memory_name = getattr(memory, "memory_name", None)
    return LibraryDescription(
        library=str(library.library_name()),
        server=server,
        instance_id=instance_id,
        run_ig_name=str(getattr(library, "run_ig_name", "run_ig")),
        memory=str(memory_name() if callable(memory_name) else type(memory).__name__),
        primitives=tuple(describe_primitive(p) for p in library.primitives()),
    )


def to_json_value(value: Any) -> Any:
    """``value`` as JSON when it is (numpy scalars unwrapped), else its ``repr``."""
    item = getattr(value, "item", None)
    if item is not None and callable(item) and type(value).__module__ == "numpy":
        try:
            value = item()
        except (TypeError, ValueError):
            pass
    try:
        return check_json_value(value, "value")
    except SchemaError:
        return repr(value)
