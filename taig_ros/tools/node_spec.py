"""What to run: :class:`NodeSpec` (one node's executable, ``--ros-args`` and readiness rule)
and the executables of the installed ``taig_ros`` (:func:`entry_points`).

Shared by the :mod:`~taig_ros.tools.supervisor`, which runs specs, and the
:mod:`~taig_ros.tools.launch_file` reader, which makes them; both re-export or use these names.
"""
from __future__ import annotations

import functools
import re
import shlex
import sys
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, distribution
from typing import Any

PACKAGE = "taig_ros"


class SupervisorError(RuntimeError):
    """A node could not be started, did not come up in time, or died."""


@functools.cache
def entry_points() -> dict[str, str]:
    """The executables of the installed ``taig_ros``: console script name → ``module:function``
    (from the distribution's metadata)."""
    try:
        dist = distribution(PACKAGE)
    except PackageNotFoundError as exc:
        raise SupervisorError(f"the {PACKAGE} distribution is not installed "
                              f"(pip install -e . or colcon build)") from exc
    return {ep.name: ep.value for ep in dist.entry_points if ep.group == "console_scripts"}


def entry_or_module(executable: str, module: str) -> str | list[str]:
    """``executable`` when it is an installed entry point, else the command running ``module``
    (``python -m module``): a tree newer than its install (an entry point added since ``pip
    install -e .``) still starts its new node, the same code under the same arguments."""
    try:
        if executable in entry_points():
            return executable
    except SupervisorError:
        pass
    return [sys.executable, "-m", module]


def _format_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_format_value(v) for v in value) + "]"
    return str(value)


@dataclass
class NodeSpec:
    """One node to run.

    ``name`` labels the node's log file and its entry in :attr:`Supervisor.processes`.
    ``executable`` is one of :func:`entry_points` or a full command list. ``ros_name``, when
    given, renames the node (``-r __node:=``, as ``ros2 launch``'s ``name`` does — it renames
    every node of the process). ``arguments`` are more ``--ros-args`` given as they are.
    Readiness, checked in this order: ``ready_topic`` (a topic, relative to the namespace or
    absolute, has a publisher), ``ready_log`` (a regular expression matched against the node's
    log), ``node_name`` (the node's ROS name appears in the graph); with none, the node is up
    once started. ``stop_timeout`` overrides the supervisor's for this node.
    """

    name: str
    executable: str | list[str]
    namespace: str | None = None
    parameters: dict[str, Any] = field(default_factory=dict)
    remappings: dict[str, str] = field(default_factory=dict)
    node_name: str | None = None
    ready_log: str | None = None
    ready_topic: str | None = None
    ready_timeout: float = 30.0
    env: dict[str, str] = field(default_factory=dict)
    arguments: list[str] = field(default_factory=list)
    ros_name: str | None = None
    stop_timeout: float | None = None

    def __post_init__(self) -> None:
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", self.name):
            raise SupervisorError(f"node label {self.name!r} must be letters, digits, _ . -")
        if self.ready_timeout <= 0:
            raise SupervisorError(f"{self.name}: ready_timeout must be positive")
        if self.stop_timeout is not None and self.stop_timeout <= 0:
            raise SupervisorError(f"{self.name}: stop_timeout must be positive")

    def ros_args(self) -> list[str]:
        """The ``--ros-args`` part of the command line."""
        args = ["--ros-args"]
        if self.ros_name:
            args += ["-r", f"__node:={self.ros_name}"]
        if self.namespace:
            args += ["-r", f"__ns:={self.namespace}"]
        for src, dst in self.remappings.items():
            args += ["-r", f"{src}:={dst}"]
        for key, value in self.parameters.items():
            args += ["-p", f"{key}:={_format_value(value)}"]
        return args + list(self.arguments)

    def command(self) -> list[str]:
        """The full command line; an executable that is not an entry point of ``taig_ros``
        raises :class:`SupervisorError`."""
        if isinstance(self.executable, list):
            return list(self.executable) + self.ros_args()
        return launcher_command(self.executable, self.name) + self.ros_args()

    def ros2_run_line(self) -> str:
        """The equivalent command on a ROS 2 install (``ros2 run taig_ros ...``)."""
        exe = self.executable if isinstance(self.executable, str) else self.executable[-1]
        return shlex.join(["ros2", "run", PACKAGE, exe, *self.ros_args()])

    def full_topic(self) -> str | None:
        """The readiness topic, resolved against the namespace."""
        if not self.ready_topic:
            return None
        if self.ready_topic.startswith("/"):
            return self.ready_topic
        return f"{(self.namespace or '').rstrip('/')}/{self.ready_topic}"

    def full_node_name(self) -> str | None:
        """``/namespace/node_name``, when a node name is known."""
        if not self.node_name:
            return None
        if self.node_name.startswith("/"):
            return self.node_name
        ns = (self.namespace or "/").rstrip("/")
        return f"{ns}/{self.node_name}"


def launcher_command(executable: str, label: str = "") -> list[str]:
    """``python -c`` running ``executable``'s entry point, with ``sys.argv[0]`` its name."""
    known = entry_points()
    target = known.get(executable)
    if target is None:
        where = f"{label}: " if label else ""
        raise SupervisorError(f"{where}unknown executable {executable!r}; {PACKAGE} provides "
                              f"{', '.join(sorted(known))}")
    module, _, function = target.partition(":")
    head = function.split(".")[0]
    code = (f"import sys; from {module} import {head}; sys.argv[0] = {executable!r}; "
            f"sys.exit({function}())")
    return [sys.executable, "-c", code]
