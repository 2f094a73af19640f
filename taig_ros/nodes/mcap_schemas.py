"""ROS 2 message definitions (``ros2msg`` schema text) for the types a recording holds.

An MCAP file in ROS 2 encoding stores, per type, the ``.msg`` text of the type followed by the
text of every type it uses, each under a ``MSG: pkg/Type`` header after a line of 80 ``=``
(the layout ``ros2 bag`` writes and Foxglove reads). The texts come from the ``.msg`` files the
installed message packages ship (``<prefix>/share/<pkg>/msg/<Type>.msg``, found through
``AMENT_PREFIX_PATH`` and the running Python's prefix), so they match the classes that
serialised the data.
"""
from __future__ import annotations

import os
import re
import sys
from functools import cache
from pathlib import Path

from taig_core import TaigError

_PRIMITIVES = frozenset({
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring"})
_SEPARATOR = "=" * 80


def _prefixes() -> list[Path]:
    found = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return [*found, Path(sys.prefix)]


def _msg_file(datatype: str) -> Path:
    pkg, _, name = datatype.partition("/msg/")
    for prefix in _prefixes():
        path = prefix / "share" / pkg / "msg" / f"{name}.msg"
        if path.is_file():
            return path
    raise TaigError(f"no message definition for {datatype} under {[str(p) for p in _prefixes()]}")


def _dependencies(text: str, package: str) -> list[str]:
    """The non-primitive field types of one ``.msg`` text, as ``pkg/msg/Type``."""
    deps = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        field_type = re.split(r"[\s\[<]", line, maxsplit=1)[0]
        if field_type in _PRIMITIVES:  # constants are always of a primitive type
            continue
        if field_type == "Header":
            deps.append("std_msgs/msg/Header")
        elif "/" in field_type:
            pkg, name = field_type.split("/")[0], field_type.split("/")[-1]
            deps.append(f"{pkg}/msg/{name}")
        else:
            deps.append(f"{package}/msg/{field_type}")
    return deps


@cache
def msgdef(datatype: str) -> str:
    """The full ``ros2msg`` schema text of ``datatype`` (``sensor_msgs/msg/Image``)."""
    text = _msg_file(datatype).read_text(encoding="utf-8")
    parts = [text.rstrip("\n")]
    seen = {datatype}
    pending = _dependencies(text, datatype.split("/")[0])
    while pending:
        dep = pending.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        dep_text = _msg_file(dep).read_text(encoding="utf-8")
        short = dep.replace("/msg/", "/")
        parts.append(f"{_SEPARATOR}\nMSG: {short}\n{dep_text.rstrip()}")
        pending.extend(_dependencies(dep_text, dep.split("/")[0]))
    return "\n".join(parts) + "\n"
