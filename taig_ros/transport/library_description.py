"""Turn a primitive library into the :class:`LibraryDescription` a primitive server publishes."""
from __future__ import annotations

import re
from typing import Any

from taig_core import PrimitiveLibraryLike, PrimitiveLike, memory_name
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


def describe_primitive(prim: PrimitiveLike) -> PrimitiveDescription:
    """The wire description of one primitive (anything of the declared primitive shape)."""
    match = prim.match_re_or_fn
    argparse = prim.argparse_re_or_fn
    parsed = prim.parsed_description
    match_pattern, match_flags = _regex(match)
    argparse_pattern, argparse_flags = _regex(argparse)
    return PrimitiveDescription(
        pid=prim.pid,
        kind=prim.kind.value,
        name=str(prim.human_name or prim.pid),
        description=str(prim.human_description or ""),
        parameters=ParameterSpec(
            min_args=int(prim.min_args),
            max_args=prim.max_args,
            names=tuple(str(n) for n in prim.param_names),
        ),
        match_pattern=match_pattern,
        match_flags=match_flags,
        argparse_pattern=argparse_pattern,
        argparse_flags=argparse_flags,
        parsed_description=parsed if isinstance(parsed, str) else None,
        has_match=match is not None,
        has_argparse=argparse is not None,
        has_parsed_description=parsed is not None,
        runs_graph=bool(prim.runs_graph),
    )


def describe_library(library: PrimitiveLibraryLike, memory: Any, server: str,
                     instance_id: str) -> LibraryDescription:
    """The wire description of ``library`` as served by ``server``."""
    return LibraryDescription(
        library=str(library.library_name()),
        server=server,
        instance_id=instance_id,
        run_ig_name=str(library.run_ig_name),
        memory=memory_name(memory),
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
