"""The tidy-up task's nodes: its primitive server in ``namespace`` and an executor bound to it
(as ``sim_robots/tasks/matching_game/runner.py`` lists the game's)."""
from __future__ import annotations

from pathlib import Path

from taig_ros.tools.supervisor import NodeSpec

GRAPH_DIR = Path(__file__).resolve().parent / "graphs"
LIBRARY = "tidy_task.library:TidyLibrary"
MEMORY = "tidy_task.library:TidyMemory"


def tidy_node_specs(namespace: str) -> list[NodeSpec]:
    """Primitive server (the task's library and memory) and executor, both in ``namespace``."""
    return [
        NodeSpec("tidy_server", "primitive_server", namespace,
                 {"library": LIBRARY, "memory": MEMORY}, ready_topic="library/description",
                 ready_timeout=90.0),
        NodeSpec("tidy_executor", "executor", namespace,
                 {"library": namespace, "graph_dir": str(GRAPH_DIR), "call_timeout": 10.0},
                 ready_topic="executor/status", ready_timeout=90.0),
    ]
