"""ROS 2 YAML launch files, read into :class:`~taig_ros.tools.node_spec.NodeSpec` lists.

The file is the ``ros2 launch`` YAML format, restricted to what the supervisor runs: one
top-level ``launch:`` list of ``arg`` and ``node`` entities::

    launch:
    - arg: {name: robot, default: pepper, description: which robot}
    - node:
        pkg: taig_ros
        exec: robot_sim
        name: robot_sim                       # optional: renames the node (-r __node:=)
        namespace: $(var robot)
        param:
        - {name: robot, value: $(var robot)}
        remap:
        - {from: camera/image_raw, to: image}
        env:
        - {name: TAIG_SUPERVISOR_READY, value: topic sim/status}

A robot process — a primitive server with the robot's interactive manager hosted beside it
(:mod:`taig_ros.nodes.primitive_server`) — is one ``node`` whose ``param`` list adds
``{name: dialogue, value: true}`` and the manager's ``dialogue.<name>`` parameters (dotted names,
as ``ros2 launch`` passes them too).

Node keys: ``pkg`` (must be ``taig_ros``), ``exec`` (one of its entry points), ``name``,
``namespace``, ``param`` (``name``/``value`` pairs), ``remap`` (``from``/``to``), ``env``
(``name``/``value``), ``ros_args`` (a string of more ``--ros-args``), ``output`` (accepted;
the supervisor always writes a log file), ``sigterm_timeout`` (seconds each stop signal
gets), and ``if`` / ``unless`` (a condition, as ``ros2 launch`` has them: ``true``/``1`` or
``false``/``0`` after substitution; a node whose condition fails is left out before anything
else of it is checked, so a node of an optional extra does not need to be installed to be
left out). Substitutions in string values: ``$(var NAME)``, ``$(env NAME)``, ``$(env NAME
DEFAULT)`` and ``$(find-pkg-share taig_ros)``.

Supervisor-only settings go where ``ros2 launch`` tolerates them, so the same file runs under
``ros2 launch taig_ros <file>`` on a ROS install: readiness is an ``env`` entry
``TAIG_SUPERVISOR_READY`` (``topic NAME`` — a topic of the node has a publisher, ``node NAME``
— the node is in the ROS graph, or ``log REGEX`` — its log matches), with
``TAIG_SUPERVISOR_READY_TIMEOUT`` in seconds (default 30); both only reach the node's
environment, where nothing reads them. A node given a ``name`` and no readiness is up when that
name appears in the graph. The log directory and ROS domain are options of the supervisor's
command line, as ``ros2 launch`` keeps its own.

Design: errors name the file and the entity (``node 3 (robot_sim in /pepper)``) and refuse
what ``ros2 launch`` would refuse too (unknown keys, a second top-level key) or what the
supervisor cannot honour (other entity types, other packages), rather than skipping it.
Dropped: the supervisor's earlier ``nodes:`` format of its own, which no ROS user could read.
"""
from __future__ import annotations

import os
import re
import shlex
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from taig_core.errors import GraphFormatError
from taig_core.safe_yaml import read_yaml_file
from taig_ros.tools.node_spec import PACKAGE, NodeSpec, SupervisorError, entry_points

READY_ENV = "TAIG_SUPERVISOR_READY"
READY_TIMEOUT_ENV = "TAIG_SUPERVISOR_READY_TIMEOUT"
NODE_KEYS = frozenset({"pkg", "exec", "name", "namespace", "param", "remap", "env", "ros_args",
                       "if", "unless",
                       "output", "sigterm_timeout"})
ARG_KEYS = frozenset({"name", "default", "description"})
_SUBSTITUTION = re.compile(r"\$\(([^()]*)\)")


class LaunchError(SupervisorError):
    """A launch file is malformed, or asks for what the supervisor cannot run."""


@dataclass(frozen=True)
class LaunchArgument:
    """A declared launch argument (``arg``); ``default`` is None when it must be given."""

    name: str
    default: str | None = None
    description: str = ""


@dataclass
class LaunchDescription:
    """What a launch file declares, with its arguments resolved."""

    path: Path
    arguments: dict[str, LaunchArgument]
    values: dict[str, str]
    nodes: list[NodeSpec]


def split_launch_arguments(items: Iterable[str]) -> dict[str, str]:
    """``["name:=value", ...]`` (as on ``ros2 launch``'s command line) as a dict."""
    values = {}
    for item in items:
        name, sep, value = item.partition(":=")
        if not sep or not name:
            raise LaunchError(f"launch argument {item!r} must be name:=value")
        values[name] = value
    return values


def package_share(package: str) -> Path:
    """The package's share directory: the ament index's, or for ``taig_ros`` installed from
    its source tree (``pip install -e``), that tree (which holds ``config/``)."""
    try:  # deferred: ament_index_python exists only on a ROS install
        from ament_index_python.packages import (
            PackageNotFoundError,
            get_package_share_directory,
        )

        try:
            return Path(get_package_share_directory(package))
        except (PackageNotFoundError, LookupError, ValueError, OSError):  # OSError: no index
            pass
    except ImportError:
        pass
    if package == PACKAGE:
        source = Path(__file__).resolve().parents[2]
        if (source / "package.xml").is_file():
            return source
    raise LookupError(f"package {package!r} has no share directory (not in the ament index)")


class _Reader:
    """Reads one file; every error it raises names the file and the entity being read."""

    def __init__(self, path: Path, given: Mapping[str, str]) -> None:
        self.path = path
        self.given = dict(given)
        self.arguments: dict[str, LaunchArgument] = {}
        self.values: dict[str, str] = {}
        self.where = ""

    def fail(self, message: str) -> LaunchError:
        return LaunchError(f"{self.path}: {self.where}: {message}" if self.where
                           else f"{self.path}: {message}")

    # ---- substitutions ---------------------------------------------------------------------
    def substitute(self, value: Any, what: str) -> Any:
        if isinstance(value, list):
            return [self.substitute(v, what) for v in value]
        if not isinstance(value, str):
            return value
        return _SUBSTITUTION.sub(lambda match: self._one(match.group(1), what), value)

    def _one(self, body: str, what: str) -> str:
        parts = body.split()
        kind, rest = (parts[0], parts[1:]) if parts else ("", [])
        if kind == "var" and len(rest) == 1:
            if rest[0] not in self.values:
                raise self.fail(f"{what}: $(var {rest[0]}) names no launch argument declared "
                                f"before it (declared: {', '.join(self.values) or 'none'})")
            return self.values[rest[0]]
        if kind == "env" and len(rest) in (1, 2):
            value = os.environ.get(rest[0], rest[1] if len(rest) == 2 else None)
            if value is None:
                raise self.fail(f"{what}: $(env {rest[0]}) is not set and has no default")
            return value
        if kind == "find-pkg-share" and len(rest) == 1:
            try:
                return str(package_share(rest[0]))
            except LookupError as exc:
                raise self.fail(f"{what}: {exc}") from None
        raise self.fail(f"{what}: unknown substitution $({body}); the supervisor knows "
                        f"$(var NAME), $(env NAME [DEFAULT]) and $(find-pkg-share PKG)")

    # ---- entities --------------------------------------------------------------------------
    def read(self) -> LaunchDescription:

        try:
            data = read_yaml_file(self.path)  # the graph files' safe loader: no aliases, limits
        except GraphFormatError as exc:
            raise LaunchError(str(exc)) from exc
        if not isinstance(data, dict) or list(data) != ["launch"] \
                or not isinstance(data["launch"], list):
            raise self.fail("expected exactly one top-level key, 'launch', holding a list of "
                            "entities (as ros2 launch reads a YAML launch file)")
        nodes: list[NodeSpec] = []
        counts = {"arg": 0, "node": 0}
        for index, entity in enumerate(data["launch"], start=1):
            self.where = f"entity {index}"
            if not isinstance(entity, dict) or len(entity) != 1:
                raise self.fail("each entity is a mapping with one key, its type "
                                "(arg or node)")
            (kind, body), = entity.items()
            if kind not in counts:
                raise self.fail(f"entity type {kind!r} is not supported by the supervisor "
                                f"(it reads arg and node)")
            counts[kind] += 1
            self.where = f"{kind} {counts[kind]}"
            if not isinstance(body, dict):
                raise self.fail(f"expected a mapping of attributes, got {type(body).__name__}")
            if kind == "arg":
                self._arg(body)
            elif self._wanted(body):
                nodes.append(self._node(body))
        self.where = ""
        unknown = sorted(set(self.given) - set(self.arguments))
        if unknown:
            raise self.fail(f"no launch argument {', '.join(unknown)}; declared: "
                            f"{', '.join(self.arguments) or 'none'}")
        labels = [spec.name for spec in nodes]
        twice = sorted({label for label in labels if labels.count(label) > 1})
        if twice:
            raise self.fail(f"two nodes are labelled {', '.join(twice)} (same namespace and "
                            f"name or exec); give one a different name")
        return LaunchDescription(self.path, self.arguments, self.values, nodes)

    def _keys(self, body: dict, allowed: frozenset[str], required: tuple[str, ...]) -> None:
        extra = sorted(set(body) - allowed)
        if extra:
            raise self.fail(f"unexpected key(s) {', '.join(map(repr, extra))}; allowed: "
                            f"{', '.join(sorted(allowed))}")
        missing = [key for key in required if key not in body]
        if missing:
            raise self.fail(f"missing {', '.join(map(repr, missing))}")

    def _text(self, body: dict, key: str) -> str | None:
        value = body.get(key)
        if value is None:
            return None
        if not isinstance(value, (str, int, float)) or isinstance(value, bool):
            raise self.fail(f"{key!r} must be a string, got {type(value).__name__}")
        return str(self.substitute(str(value), key))

    def _arg(self, body: dict) -> None:
        self._keys(body, ARG_KEYS, ("name",))
        name = body["name"]
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            raise self.fail(f"argument name {name!r} must be letters, digits and _")
        self.where = f"arg {name!r}"
        if name in self.arguments:
            raise self.fail("declared twice")
        raw = body.get("default")
        if raw is not None and not isinstance(raw, (str, int, float)):
            raise self.fail(f"'default' must be a string, got {type(raw).__name__}")
        self.arguments[name] = LaunchArgument(name, None if raw is None else str(raw),
                                              str(body.get("description", "")))
        if name in self.given:
            self.values[name] = self.given[name]
        elif raw is None:
            raise self.fail(f"has no default; give it as {name}:=VALUE")
        else:
            self.values[name] = self.substitute(str(raw), "default")

    def _pairs(self, body: dict, key: str, first: str, second: str) -> list[tuple[str, Any]]:
        entries = body.get(key) or []
        if not isinstance(entries, list):
            raise self.fail(f"{key!r} must be a list of {{{first}: ..., {second}: ...}}")
        pairs = []
        for i, entry in enumerate(entries, start=1):
            if not isinstance(entry, dict) or set(entry) != {first, second}:
                raise self.fail(f"{key} entry {i} must be {{{first}: ..., {second}: ...}}, "
                                f"got {entry!r}")
            name = entry[first]
            if not isinstance(name, str) or not name:
                raise self.fail(f"{key} entry {i}: {first!r} must be a non-empty string")
            pairs.append((name, self.substitute(entry[second], f"{key} {name}")))
        return pairs

    def _wanted(self, body: dict) -> bool:
        """False when the node's ``if`` is false or its ``unless`` true."""
        self._keys(body, NODE_KEYS, ("pkg", "exec"))
        wanted = True
        for key, want in (("if", True), ("unless", False)):
            if key not in body:
                continue
            value = body[key]
            text = str(self.substitute(str(value).lower() if isinstance(value, bool)
                                       else str(value), key)).strip().lower()
            if text not in ("true", "false", "1", "0"):
                raise self.fail(f"{key!r} must be true or false (1 or 0), got {text!r}")
            wanted = wanted and (text in ("true", "1")) == want
        return wanted

    def _node(self, body: dict) -> NodeSpec:
        pkg, exe = self._text(body, "pkg"), self._text(body, "exec")
        namespace = self._text(body, "namespace")
        if namespace and not namespace.startswith("/"):
            namespace = "/" + namespace
        name = self._text(body, "name")
        self.where += f" ({name or exe}{' in ' + namespace if namespace else ''})"
        if pkg != PACKAGE:
            raise self.fail(f"pkg {pkg!r}: the supervisor runs {PACKAGE}'s executables only")
        if exe not in entry_points():
            raise self.fail(f"unknown exec {exe!r}; {PACKAGE} provides "
                            f"{', '.join(sorted(entry_points()))}")
        params = dict(self._pairs(body, "param", "name", "value"))
        remaps = {src: str(dst) for src, dst in self._pairs(body, "remap", "from", "to")}
        env = {key: str(value) for key, value in self._pairs(body, "env", "name", "value")}
        extra = shlex.split(self._text(body, "ros_args") or "")
        ready: dict[str, Any] = {}
        if READY_ENV in env:
            kind, _, target = env[READY_ENV].strip().partition(" ")
            field_name = {"topic": "ready_topic", "node": "node_name", "log": "ready_log"}.get(kind)
            if field_name is None or not target.strip():
                raise self.fail(f"{READY_ENV} must be 'topic NAME', 'node NAME' or "
                                f"'log REGEX', got {env[READY_ENV]!r}")
            ready[field_name] = target.strip()
        elif name:
            ready["node_name"] = name
        if READY_TIMEOUT_ENV in env:
            ready["ready_timeout"] = self._seconds(env[READY_TIMEOUT_ENV], READY_TIMEOUT_ENV)
        stop = body.get("sigterm_timeout")
        label = ".".join(part for part in [*(namespace or "").split("/"), name or exe] if part)
        try:
            return NodeSpec(label, exe, namespace, params, remaps, env=env, arguments=extra,
                            ros_name=name,
                            stop_timeout=None if stop is None else self._seconds(
                                self.substitute(stop, "sigterm_timeout"), "sigterm_timeout"),
                            **ready)
        except SupervisorError as exc:
            raise self.fail(str(exc)) from None

    def _seconds(self, value: Any, what: str) -> float:
        try:
            seconds = float(value)
        except (TypeError, ValueError):
            seconds = -1.0
        if not seconds > 0:
            raise self.fail(f"{what} must be a positive number of seconds, got {value!r}")
        return seconds


def load_launch(path: str | Path, arguments: Mapping[str, str] | None = None) -> LaunchDescription:
    """Read a ROS 2 YAML launch file (see the module docstring) with ``arguments`` given as on
    ``ros2 launch``'s command line; raises :class:`LaunchError` naming the file and entity."""
    return _Reader(Path(path), arguments or {}).read()
