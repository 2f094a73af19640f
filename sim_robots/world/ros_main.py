"""The ``main`` of the simulation's nodes: init, build, spin until SIGINT/SIGTERM, clean up."""
from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

from taig_ros.runtime import Relay, configure_environment


def run(node_name: str, build: Callable[[Any], Any], argv: list[str] | None = None) -> int:
    """Create node ``node_name``, wrap it with ``build(node)`` (an object with ``close()``) and
    spin until shutdown. A failing ``build`` prints its reason and returns 2."""
    configure_environment()
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    # deferred: rclpy after configure_environment()
    from taig_ros.transport.endpoints import LeanNode

    rclpy.init(args=sys.argv if argv is None else argv)
    node = LeanNode(node_name)
    wrapper = None
    executor = SingleThreadedExecutor()
    relay = Relay(executor)  # spun as every TAIG node is (docs/decisions/threading.md)
    try:
        try:
            wrapper = build(node)
        except (KeyboardInterrupt, ExternalShutdownException):
            return 0
        except Exception as exc:  # noqa: BLE001 - start-up errors end the process with a reason
            print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr, flush=True)
            return 2
        executor.add_node(node)
        try:
            relay.spin()
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        except Exception:
            if rclpy.ok():
                raise  # a real failure; a callback cut short by shutdown is not
        return 0
    finally:
        if wrapper is not None:
            wrapper.close()
        relay.stop(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()
