"""Find a class or object named ``module:Name`` (or ``module.Name``) and build it.

Used by the ``taig`` command and the ROS nodes to pick a library or a memory by name. Only
importing and attribute lookup happen here — no text is ever evaluated.
"""
from __future__ import annotations

import importlib
from typing import Any

from .errors import TaigError
from .library import PrimitiveLibraryLike


def import_object(spec: str) -> Any:
    """The object named by ``package.module:Attribute`` (or ``package.module.Attribute``)."""
    if not isinstance(spec, str) or not spec.strip():
        raise TaigError("expected 'module:Class', got an empty name")
    spec = spec.strip()
    if spec.startswith("python:"):
        spec = spec[len("python:"):]
    if ":" in spec:
        module_name, _, attr = spec.partition(":")
    else:
        module_name, _, attr = spec.rpartition(".")
    if not module_name or not attr:
        raise TaigError(f"'{spec}' is not of the form 'module:Class'")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise TaigError(f"cannot import module '{module_name}' for '{spec}': {exc}") from exc
    obj: Any = module
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError as exc:
            raise TaigError(f"module '{module_name}' has no attribute '{attr}'") from exc
    return obj


def instantiate(spec: str, *args: Any, **kwargs: Any) -> Any:
    """Import ``spec`` and call it (a class or a factory) with the given arguments."""
    factory = import_object(spec)
    if not callable(factory):
        return factory
    try:
        return factory(*args, **kwargs)
    except TaigError:
        raise
    except Exception as exc:
        raise TaigError(f"building '{spec}' failed: {type(exc).__name__}: {exc}") from exc


def load_library(spec: str) -> Any:
    """Build the primitive library named ``spec`` and check that it is one."""
    library = instantiate(spec)
    if not isinstance(library, PrimitiveLibraryLike):
        raise TaigError(f"'{spec}' is not a primitive library (it needs library_name(), "
                        "primitives(), get() and run_ig_name)")
    return library
