"""Process plumbing shared by the TAIG nodes: environment, domain ids, spinning and ``main``.

Every node process, tool and test probe spins the same way: one ``SingleThreadedExecutor``
spun by a relay of threads (:mod:`taig_ros.spinning`; :class:`SpinThread` in a background
thread, :func:`run_node` in a node's ``main``). Callbacks never block the spinning: they
:func:`detach` or :func:`run_detached` first, and waits inside them go through
:func:`wait_until`. Why this design, and what was measured: docs/decisions/threading.md.
"""
from __future__ import annotations

import os
import sys
import threading
from collections.abc import Callable, Iterable
from typing import Any

from taig_ros.spinning import (  # noqa: F401 - the regime's API, used by the nodes
    Busy,
    NotSpinning,
    Relay,
    detach,
    hand_over,
    on_spinning_thread,
    run_detached,
    wait_until,
)

GIL_SWITCH_INTERVAL = 0.0005
"""Seconds a thread waiting for the GIL waits before asking for it, in node processes (Python's
default, 5 ms, is what a thread woken by the spinning one waited behind its wait-set rebuild
under CPU load)."""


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


SAFE_DOMAINS = range(10, 102)
"""The ROS domain ids the project picks by itself. ROS 2 advises 0–101 on Linux: above that,
DDS's ports (7400 + 250 per domain) reach the kernel's ephemeral range (from 32768), and a
port taken by some connection makes discovery fail now and then. 0–9 are left to people."""


def domain_for(seed: int) -> int:
    """A domain id of :data:`SAFE_DOMAINS` for ``seed`` (e.g. a process id and a counter)."""
    return SAFE_DOMAINS[seed % len(SAFE_DOMAINS)]


def choose_domain(environ: dict[str, str] | None = None) -> int:
    """The ROS domain for a demo or benchmark fleet: ``ROS_DOMAIN_ID`` when it is set (the
    user's choice, e.g. to watch the fleet with their own tools), otherwise one derived from
    this process's id (:func:`domain_for`), so that two fleets started on one machine do not
    meet. The choice is written back to ``environ`` (default: this process's environment)."""
    env = os.environ if environ is None else environ
    env.setdefault("ROS_DOMAIN_ID", str(domain_for(os.getpid())))
    return int(env["ROS_DOMAIN_ID"])


class SpinThread:
    """``nodes`` on a SingleThreadedExecutor spun by a :class:`~taig_ros.spinning.Relay` in a
    background thread until :meth:`stop` (more nodes may be added to ``executor``)."""

    def __init__(self, nodes: Iterable[Any], context: Any = None) -> None:
        from rclpy.executors import SingleThreadedExecutor

        self.executor = SingleThreadedExecutor(context=context)
        for node in nodes:
            self.executor.add_node(node)
        self.relay = Relay(self.executor)
        self._thread = threading.Thread(target=self.relay.spin, name="ros-spin", daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 5.0) -> None:
        """Stop spinning and wait (at most ``timeout`` s) for the relay's threads."""
        self.relay.stop(timeout)
        self._thread.join(timeout)


def run_node(make_node: Callable[[], Any], args: list[str] | None = None) -> int:
    """The body of a node's ``main``: init, build, spin until SIGINT/SIGTERM, clean up.

    ``make_node`` builds the node after ``rclpy.init`` — or a list of nodes, all spun by the
    process's one executor and spinning thread (as a component container holds its
    components); they are closed and destroyed in reverse order. When it raises (a bad
    parameter, a library that cannot be imported) the reason is printed and the exit status is 2.
    """
    configure_environment()
    import rclpy

    sys.setswitchinterval(GIL_SWITCH_INTERVAL)
    rclpy.init(args=sys.argv if args is None else args)
    from rclpy.executors import SingleThreadedExecutor

    nodes: list[Any] = []
    relay = None
    try:
        try:
            made = make_node()
        except Exception as exc:  # noqa: BLE001 - startup errors end the process with a reason
            print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr, flush=True)
            return 2
        nodes = list(made) if isinstance(made, (list, tuple)) else [made]
        executor = SingleThreadedExecutor()
        for node in nodes:
            executor.add_node(node)
        logger = nodes[0].get_logger()
        relay = Relay(executor, lambda exc: logger.error(
            f"a callback raised {type(exc).__name__}: {exc} (the node goes on)"))
        relay.spin()
        return 0
    finally:
        for node in reversed(nodes):
            close = getattr(node, "close", None)
            if close is not None:
                close()
        if relay is not None:
            relay.stop(5.0)
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown()
