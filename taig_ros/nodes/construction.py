"""Build libraries and memory objects named ``module:Class``, and the context their ``setup`` gets.

A memory or library that needs the node (to subscribe to its robot's topics, to publish robot
commands) takes it in its lifecycle hook ``setup(context)`` — ``context.node`` is the hosting
rclpy node (:func:`setup_context`). For older classes, a constructor with a parameter called
``node`` is still called with ``node=<the rclpy node>``; anything else is called without
arguments.
"""
from __future__ import annotations

import inspect
from typing import Any

from taig_core import PrimitiveLibraryLike, SetupContext, TaigError, import_object


def setup_context(node: Any) -> SetupContext:
    """The lifecycle context a node hands its memory and library: the node itself, its logger,
    its clock (simulated time when ``use_sim_time`` is set) and its full name."""
    clock = node.get_clock()
    return SetupContext(node=node, logger=node.get_logger(),
                        clock=lambda: clock.now().nanoseconds * 1e-9,
                        host=node.get_fully_qualified_name())


def wants_node(factory: Any) -> bool:
    """True when ``factory`` takes a parameter named ``node``."""
    try:
        return "node" in inspect.signature(factory).parameters
    except (TypeError, ValueError):
        return False


def build(spec: str, node: Any = None, what: str = "object") -> Any:
    """Import ``spec`` (``module:Class``, an optional ``python:`` prefix allowed) and build it."""
    factory = import_object(spec)
    if not callable(factory):
        return factory
    try:
        if node is not None and wants_node(factory):
            return factory(node=node)
        return factory()
    except TaigError:
        raise
    except Exception as exc:
        raise TaigError(f"building the {what} '{spec}' failed: {type(exc).__name__}: {exc}") from exc


def build_library(spec: str, node: Any = None) -> Any:
    """Build the primitive library ``spec`` and check it is one."""
    library = build(spec, node, "library")
    if not isinstance(library, PrimitiveLibraryLike):
        raise TaigError(f"'{spec}' is not a primitive library (it needs library_name(), "
                        "primitives(), get() and run_ig_name)")
    return library
