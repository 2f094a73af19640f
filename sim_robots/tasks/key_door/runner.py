"""The nodes that run a learned key-door TAIG on the simulated Pepper-like robot, for the
supervisor: the robot in the empty room (``robot_sim``, scene ``room``), a primitive server
with :class:`~sim_robots.tasks.key_door.library.KeyDoorLibrary` over
:class:`~sim_robots.tasks.key_door.pepper.PepperKeyDoorMemory`, and an executor reading the
exported graphs from ``graph_dir`` (all in ``/pepper``).
"""
from __future__ import annotations

from taig_ros.tools.supervisor import NodeSpec

NAMESPACE = "/pepper"
LIBRARY = "sim_robots.tasks.key_door.library:KeyDoorLibrary"
MEMORY = "sim_robots.tasks.key_door.pepper:PepperKeyDoorMemory"


def key_door_node_specs(graph_dir: str, out_dir: str, layout: str = "key_door_room",
                        call_timeout: float = 30.0) -> list[NodeSpec]:
    """The robot, its primitive server and the executor."""
    return [
        NodeSpec("key_door_sim", "robot_sim", NAMESPACE,
                 {"robot": "pepper", "scene": "room", "snapshot_dir": out_dir,
                  "speech_dir": out_dir, "renderer": "tiny"},
                 ready_topic="sim/status", ready_timeout=90.0),
        NodeSpec("key_door_server", "primitive_server", NAMESPACE,
                 {"library": LIBRARY, "memory": MEMORY, "key_door_layout": layout},
                 node_name="primitive_server", ready_timeout=90.0),
        NodeSpec("key_door_executor", "executor", NAMESPACE,
                 {"library": NAMESPACE, "graph_dir": graph_dir, "poll_period": 0.05,
                  "call_timeout": call_timeout}, ready_log="executor ready", ready_timeout=60.0),
    ]
