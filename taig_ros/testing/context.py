"""The tests' one ROS domain rule and their one way to make an rclpy context.

A test process has one ROS domain: ``ROS_DOMAIN_ID`` when it is given, else one
:func:`~taig_ros.runtime.choose_domain` derives from the process id (``tests/conftest.py``
chooses it before any test runs). Every context, probe and node process of the tests uses it,
and fleets keep apart by namespace. The ``ros_context`` fixture of ``tests/conftest.py`` wraps
:func:`ros_context` for one test; helpers that live longer use it directly.
"""
from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from taig_ros.runtime import choose_domain, configure_environment


def process_domain() -> int:
    """This test process's ROS domain id."""
    return choose_domain()


@contextmanager
def ros_context() -> Iterator[Any]:
    """An rclpy context of its own in :func:`process_domain`, shut down on leaving."""
    configure_environment()
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=process_domain())
    try:
        yield context
    finally:
        context.try_shutdown()
