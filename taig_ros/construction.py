"""Build libraries and memory objects named ``module:Class``, handing them the node if they want it.

A class (or factory) whose signature has a parameter called ``node`` is called with
``node=<the rclpy node>`` — that is how a memory object subscribes to its robot's topics, or a
library publishes robot commands. Anything else is called without arguments.
"""
from __future__ import annotations

import inspect
from typing import Any

from taig_core import PrimitiveLibraryLike, TaigError, import_object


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
