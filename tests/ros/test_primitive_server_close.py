"""A primitive server sets up its memory and library with its node, and shuts them down on close."""
from __future__ import annotations

import pytest

from taig_core import DefaultMemory, ExamplePrimitiveLibrary, LifecycleError

pytestmark = pytest.mark.ros


class Journal(list):
    pass


class NodeMemory(DefaultMemory):
    def __init__(self, journal: Journal) -> None:
        super().__init__()
        self.journal = journal
        self.node = None

    def setup(self, context) -> None:
        from std_msgs.msg import String

        self.journal.append("memory.setup")
        self.node = context.node
        self.publisher = context.node.create_publisher(String, "said", 10)  # as robot memories do

    def shutdown(self) -> None:
        self.journal.append("memory.shutdown")


class HookedLibrary(ExamplePrimitiveLibrary):
    def __init__(self, journal: Journal, fail: str = "") -> None:
        self.journal = journal
        self.fail = fail
        super().__init__()

    def setup(self, context) -> None:
        self.journal.append("library.setup")
        if self.fail == "setup":
            raise ConnectionError("arm controller unreachable")

    def shutdown(self) -> None:
        self.journal.append("library.shutdown")
        if self.fail == "shutdown":
            raise OSError("device busy")


def test_setup_gets_the_node_and_close_shuts_down_even_when_the_library_fails(ros_context):
    from taig_ros.nodes.primitive_server import PrimitiveServer

    journal = Journal()
    memory = NodeMemory(journal)
    server = PrimitiveServer(HookedLibrary(journal, fail="shutdown"), memory,
                             namespace="/closing", context=ros_context)
    try:
        assert memory.node is server
        assert journal == ["memory.setup", "library.setup"]
        server.close()  # the library's OSError is logged, not raised
        assert journal[2:] == ["library.shutdown", "memory.shutdown"]
        server.close()  # once only
        assert len(journal) == 4
    finally:
        server.destroy_node()


def test_a_failing_setup_stops_the_server_and_shuts_down_what_was_set_up(ros_context):
    from taig_ros.nodes.primitive_server import PrimitiveServer

    journal = Journal()
    with pytest.raises(LifecycleError, match="arm controller unreachable"):
        PrimitiveServer(HookedLibrary(journal, fail="setup"), NodeMemory(journal),
                        namespace="/failing", context=ros_context)
    assert journal == ["memory.setup", "library.setup", "library.shutdown", "memory.shutdown"]


JOURNAL = Journal()


class InProcessMemory(NodeMemory):
    def __init__(self) -> None:
        super().__init__(JOURNAL)


class InProcessLibrary(HookedLibrary):
    def __init__(self) -> None:
        super().__init__(JOURNAL)


def test_in_process_backends_are_set_up_with_the_node_and_shut_down_on_close(ros_context):
    from rclpy.node import Node

    from taig_ros.nodes.backends import Backends
    from taig_ros.transport.endpoints import Rejections

    JOURNAL.clear()
    node = Node("backends_host", context=ros_context)
    try:
        backends = Backends(node, f"{__name__}:InProcessMemory", 1.0, None, Rejections())
        backend = backends.get(f"python:{__name__}:InProcessLibrary")
        assert backends.get(f"python:{__name__}:InProcessLibrary") is backend  # built once
        assert backend.memory.node is node
        assert JOURNAL == ["memory.setup", "library.setup"]
        backends.close()
        assert JOURNAL[2:] == ["library.shutdown", "memory.shutdown"]
    finally:
        node.destroy_node()


class FailingInProcessLibrary(HookedLibrary):
    def __init__(self) -> None:
        super().__init__(JOURNAL, fail="setup")


def test_an_in_process_backend_whose_setup_fails_is_refused_and_shut_down(ros_context):
    from rclpy.node import Node

    from taig_ros.nodes.backends import Backends
    from taig_ros.transport.endpoints import Rejections

    JOURNAL.clear()
    node = Node("backends_host_failing", context=ros_context)
    try:
        backends = Backends(node, f"{__name__}:InProcessMemory", 1.0, None, Rejections())
        with pytest.raises(LifecycleError, match="arm controller unreachable"):
            backends.get(f"python:{__name__}:FailingInProcessLibrary")
        assert JOURNAL == ["memory.setup", "library.setup", "library.shutdown", "memory.shutdown"]
        backends.close()  # nothing left to shut down
        assert len(JOURNAL) == 4
    finally:
        node.destroy_node()
