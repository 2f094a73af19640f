"""Parameter descriptors and the parameters every TAIG node that uses a library declares."""
from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
)

from taig_core import TaigError
from taig_ros.nodes.backends import check_library_spec

DEFAULT_MEMORY = "taig_core:DefaultMemory"
"""The memory class a ``python:`` library is hosted with unless ``memory`` says otherwise."""


def string_param(description: str, read_only: bool = False) -> ParameterDescriptor:
    """A string parameter."""
    return ParameterDescriptor(type=ParameterType.PARAMETER_STRING, description=description,
                               read_only=read_only)


def double_param(description: str, low: float, high: float,
                 read_only: bool = False) -> ParameterDescriptor:
    """A double parameter limited to ``[low, high]`` (rclpy rejects values outside)."""
    return ParameterDescriptor(
        type=ParameterType.PARAMETER_DOUBLE, description=description, read_only=read_only,
        floating_point_range=[FloatingPointRange(from_value=low, to_value=high, step=0.0)])


def int_param(description: str, low: int, high: int, read_only: bool = False) -> ParameterDescriptor:
    """An integer parameter limited to ``[low, high]``."""
    return ParameterDescriptor(
        type=ParameterType.PARAMETER_INTEGER, description=description, read_only=read_only,
        integer_range=[IntegerRange(from_value=low, to_value=high, step=1)])


def node_kwargs(namespace: str | None, options: dict[str, Any]) -> dict[str, Any]:
    """``rclpy.node.Node`` keyword arguments: ``options`` plus ``namespace`` when given."""
    kwargs = dict(options)
    if namespace is not None:
        kwargs["namespace"] = namespace
    return kwargs


def declare_library_parameters(node: Any, graph_dir_description: str) -> str:
    """Declare ``library``, ``memory`` and ``graph_dir`` on ``node``; the checked library spec.

    Raises :class:`TaigError` naming the parameter when ``library`` is unusable (each node
    checks ``graph_dir`` where it uses it).
    """
    node.declare_parameter("library", "", string_param(
        "primitive server namespace (/pepper) or python:module:Class"))
    node.declare_parameter("memory", DEFAULT_MEMORY, string_param(
        "memory class for a python: library", read_only=True))
    node.declare_parameter("graph_dir", "graphs", string_param(graph_dir_description))
    spec = node.get_parameter("library").value
    problem = check_library_spec(spec)
    if problem:
        raise TaigError(f"parameter 'library': {problem}")
    return spec
