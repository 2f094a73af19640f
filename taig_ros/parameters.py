"""Parameter descriptors shared by the TAIG nodes."""
from __future__ import annotations

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
)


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
