"""A primitive server releases its memory and library when it shuts down."""
from __future__ import annotations

import pytest
from ros_fleet import next_domain_id

from taig_core import DefaultMemory, ExamplePrimitiveLibrary
from taig_ros.primitive_server import PrimitiveServer

pytestmark = pytest.mark.ros


class ClosingMemory(DefaultMemory):
    closed = 0

    def close(self) -> None:
        ClosingMemory.closed += 1


class BrokenClosingLibrary(ExamplePrimitiveLibrary):
    def close(self) -> None:
        raise OSError("device busy")


def test_close_releases_memory_even_when_the_library_fails_to_close():
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=next_domain_id())
    try:
        server = PrimitiveServer(BrokenClosingLibrary(), ClosingMemory(), namespace="/closing",
                                 context=context)
        server.close()  # the library's OSError is logged, not raised
        assert ClosingMemory.closed == 1
        server.destroy_node()
    finally:
        context.try_shutdown()
