"""docs/recipes.md, *A new task*, followed once: ``tidy_task/`` (its library and memory, its
graph file, its node list) runs in process on the core executor, and through ROS: its
primitive server and an executor started from the task's node list, the graph run by name."""
from __future__ import annotations

import uuid

import pytest
from tidy_task.library import FakeRoom, TidyLibrary, TidyMemory
from tidy_task.runner import GRAPH_DIR, tidy_node_specs

from taig_core import Executor, GraphStore, Outcome, validate


def test_the_task_graph_runs_on_its_library_in_process():
    graph = GraphStore(GRAPH_DIR).load("tidy")
    library = TidyLibrary()
    assert validate(graph, library) == []
    memory = TidyMemory(FakeRoom(("sock", "cup")))
    result = Executor(library, memory).run(graph)
    assert result.outcome is Outcome.COMPLETED, result.error
    assert (memory.room.box, memory.room.floor(), memory.said) == \
        (["sock", "cup"], [], ["The floor is clear."])


@pytest.mark.ros
def test_the_task_runs_through_its_nodes(supervisor, client_node):
    from rclpy.callback_groups import ReentrantCallbackGroup

    from taig_ros.testing.context import process_domain
    from taig_ros.testing.probe import Probe
    from taig_ros.transport.remote_library import LibraryClient

    ns = f"/recipes{uuid.uuid4().hex[:8]}/tidy"
    supervisor.start_all(tidy_node_specs(ns))
    probe = Probe(process_domain(), ns)
    client = LibraryClient(client_node, ns, call_timeout=10.0,
                           callback_group=ReentrantCallbackGroup())
    logs = lambda: "\n".join(p.log() for p in supervisor.processes.values())  # noqa: E731
    try:
        assert client.wait_for_description(60.0) is not None, logs()
        after = probe.run("tidy")
        status = probe.wait_outcome(graph="tidy", after=after, timeout=60.0)
        assert status is not None and status.last_outcome == "completed", (status, logs())
        assert client.call("report") == {"box": ["cup", "ball", "book"], "floor": [],
                                         "said": ["The floor is clear."]}
    finally:
        client.close()
        probe.close()
    assert supervisor.shutdown() == {"tidy_server": 0, "tidy_executor": 0}, logs()
