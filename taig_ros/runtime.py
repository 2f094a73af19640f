"""Process plumbing shared by the TAIG nodes: environment, spinning, and ``main``.

Measured pitfalls this module avoids:

* ``rclpy.spin_until_future_complete`` slows down with every call, so nothing here uses it: an
  executor spins in its own thread (:class:`SpinThread`) and callers wait on ``threading`` events
  with timeouts.
* A SingleThreadedExecutor deadlocks when a callback waits on a service or topic answer, so the
  nodes spin a :class:`rclpy.executors.MultiThreadedExecutor` and put their callbacks in a
  reentrant callback group.
* The PyPI ROS wheels do not set ``AMENT_PREFIX_PATH``; :func:`configure_environment` points it at
  the running Python's prefix when it is unset and that prefix holds an ament index.
"""
from __future__ import annotations

import os
import sys
import threading
from collections.abc import Callable, Iterable
from typing import Any

DEFAULT_THREADS = 8
"""Callback threads per node process (blocking primitive calls each hold one)."""


def configure_environment(environ: dict[str, str] | None = None) -> None:
    """Set what rclpy needs before ``rclpy.init``, keeping anything already set.

    DDS discovery stays on this machine (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, and the
    deprecated ``ROS_LOCALHOST_ONLY`` is dropped so it cannot conflict) and
    ``AMENT_PREFIX_PATH`` gets the venv's prefix when the wheels left it unset.
    """
    env = os.environ if environ is None else environ
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.pop("ROS_LOCALHOST_ONLY", None)
    if not env.get("AMENT_PREFIX_PATH"):
        index = os.path.join(sys.prefix, "share", "ament_index")
        if os.path.isdir(index):
            env["AMENT_PREFIX_PATH"] = sys.prefix


def spin_until_shutdown(executor: Any) -> None:
    """Spin ``executor`` until it or its context shuts down, surviving concurrent destruction.

    Returns on shutdown (``ExternalShutdownException``, ``KeyboardInterrupt``, or an error raised
    while the context is going down); any other error propagates.
    """
    from rclpy.executors import ExternalShutdownException
    from rclpy.impl.implementation_singleton import rclpy_implementation

    invalid_handle = rclpy_implementation.InvalidHandle
    context = executor.context
    while context.ok() and not executor._is_shutdown:  # noqa: SLF001 - what spin() itself tests
        try:
            executor.spin_once()  # as spin() waits; shutdown and new work wake it
        except invalid_handle:
            if not context.ok():
                return
        except (ExternalShutdownException, KeyboardInterrupt):
            return
        except Exception:  # noqa: BLE001 - shutting the context down mid-wait raises RCLError
            if context.ok():
                raise
            return


class SpinThread:
    """A MultiThreadedExecutor spinning ``nodes`` in a background thread until :meth:`stop`."""

    def __init__(self, nodes: Iterable[Any], num_threads: int = DEFAULT_THREADS,
                 context: Any = None) -> None:
        from rclpy.executors import MultiThreadedExecutor

        self.executor = MultiThreadedExecutor(num_threads=num_threads, context=context)
        for node in nodes:
            self.executor.add_node(node)
        self._thread = threading.Thread(target=self._spin, name="ros-spin", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        spin_until_shutdown(self.executor)

    def stop(self, timeout: float = 5.0) -> None:
        """Stop spinning and wait (at most ``timeout`` s) for the spin thread."""
        self.executor.shutdown(timeout_sec=timeout)
        self._thread.join(timeout)


def run_node(make_node: Callable[[], Any], args: list[str] | None = None,
             num_threads: int = DEFAULT_THREADS) -> int:
    """The body of a node's ``main``: init, build, spin until SIGINT/SIGTERM, clean up.

    ``make_node`` builds the node after ``rclpy.init``; when it raises (a bad parameter, a
    library that cannot be imported) the reason is printed and the exit status is 2.
    """
    configure_environment()
    import rclpy
    from rclpy.executors import MultiThreadedExecutor

    rclpy.init(args=sys.argv if args is None else args)
    node = None
    executor = None
    try:
        try:
            node = make_node()
        except Exception as exc:  # noqa: BLE001 - startup errors end the process with a reason
            print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr, flush=True)
            return 2
        executor = MultiThreadedExecutor(num_threads=num_threads)
        executor.add_node(node)
        spin_until_shutdown(executor)
        return 0
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
        if executor is not None:
            executor.shutdown(timeout_sec=5.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
