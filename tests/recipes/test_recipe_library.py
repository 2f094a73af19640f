"""docs/recipes.md, *A new primitive library*, followed once: ``recipe_library.CounterLibrary``
with its memory, served by a real ``primitive_server`` process through its ``library`` and
``memory`` parameters, called through the project's client (:class:`LibraryClient`), and run
by the core executor as a remote library."""
from __future__ import annotations

import uuid

import pytest

from taig_core import Executor, Graph, Outcome, PrimitiveKind

pytestmark = pytest.mark.ros

NS = f"/recipes{uuid.uuid4().hex[:8]}/counter"
LIBRARY = "recipe_library:CounterLibrary"
MEMORY = "recipe_library:CounterMemory"


@pytest.fixture(scope="module")
def client(supervisor, client_node):
    """A LibraryClient of the counter library's server (started for this module)."""
    from rclpy.callback_groups import ReentrantCallbackGroup

    from taig_ros.tools.supervisor import NodeSpec
    from taig_ros.transport.remote_library import LibraryClient

    server = supervisor.start(NodeSpec("counter_server", "primitive_server", NS,
                                       {"library": LIBRARY, "memory": MEMORY},
                                       ready_topic="library/description", ready_timeout=90.0))
    library = LibraryClient(client_node, NS, call_timeout=10.0,
                            callback_group=ReentrantCallbackGroup())
    try:
        assert library.wait_for_description(90.0) is not None, server.log()
        yield library
    finally:
        library.close()
    assert supervisor.stop("counter_server") == 0, server.log()


def test_the_server_describes_the_new_library(client):
    from taig_ros.transport.remote_library import ProxyLibrary

    library = ProxyLibrary(client)
    assert library.library_name() == "Counter_Library"
    kinds = {p.pid: p.kind for p in library.primitives()}
    assert kinds == {"add": PrimitiveKind.ACTION, "served_by": PrimitiveKind.ACTION,
                     "at_least": PrimitiveKind.CONDITION, "run_ig": PrimitiveKind.ACTION}
    assert library.get("add").param_names == ("key", "amount")


def test_the_served_primitives_results_come_back(client):
    from taig_ros.transport.remote_library import RemotePrimitiveError

    assert client.call("add", ["n", 2]) == 2
    assert client.call("add", ["n", 3]) == 5  # one memory, kept by the server
    assert client.call("at_least", ["n", 5]) is True
    assert client.call("at_least", ["n", 6]) is False
    assert client.call("served_by") == f"{NS}/primitive_server"  # set up with the server's node
    with pytest.raises(RemotePrimitiveError, match="ValueError: invalid literal for int"):
        client.call("add", ["n", "many"])
    assert client.call("add", ["n", 0]) == 5  # the error changed nothing


def test_a_graph_runs_on_the_served_library(client):
    from taig_ros.transport.remote_library import ProxyLibrary, RemoteMemory

    g = Graph("count_to_ten")
    g.add_action("add", args=["m", 1])
    g.add_loop("at_least", args=["m", 10], negation=True)
    g.add_action("add", args=["m", 1])
    g.add_end_loop()
    result = Executor(ProxyLibrary(client), RemoteMemory(client)).run(g)
    assert result.outcome is Outcome.COMPLETED, result.error
    assert client.call("add", ["m", 0]) == 10


def test_a_library_that_cannot_be_imported_stops_the_server_with_the_reason(supervisor):
    from taig_ros.tools.supervisor import NodeSpec, SupervisorError

    with pytest.raises(SupervisorError, match=r"exited with status 2(.|\n)*"
                                              r"recipe_library.*NoSuchLibrary"):
        supervisor.start(NodeSpec("bad_server", "primitive_server", NS + "_bad",
                                  {"library": "recipe_library:NoSuchLibrary"},
                                  ready_topic="library/description", ready_timeout=90.0))
