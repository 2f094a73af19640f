"""inspector: a live web page for one executor and interactive manager (and their recording).

::

    inspector --ros-args -p executor_ns:=/demo -p graph_dir:=graphs [-p port:=8080]
              [-p record_dir:=out] [-p robot_ns:=/demo/pepper] [-p manager_ns:=/demo]

Then open ``http://127.0.0.1:8080/``. The page shows, live over a WebSocket: the running graph
(current node highlighted, conditions' last values, the halt condition, nested graphs
expandable), the executor's status and run history, the robot's memory snapshot and camera, and
the dialogue, with controls to run a graph of ``graph_dir``, halt, halt the subtask and say
something — through the executor's and manager's own topics and services. With ``record_dir``
every run is recorded to ``<record_dir>/<run_id>.mcap`` (:mod:`taig_ros.tools.recording`).

Parameters: ``executor_ns``, ``manager_ns`` (default: executor_ns), ``robot_ns`` (default: the
robot the executor's status names), ``graph_dir``, ``host`` (127.0.0.1; another address only with
``allow_remote:=true``), ``port`` (8080; 0 picks a free one), ``record_dir``, ``camera_rate``
(images per second on the page, 2). The URL is printed on stdout once the page is served.

Threads: rclpy spins the node in one background thread; aiohttp's event loop runs in the main
thread (see :mod:`.ros_side` for the hand-off). SIGINT/SIGTERM stop both.
"""
from __future__ import annotations

import asyncio
import signal
import sys

from aiohttp import web

from taig_ros.runtime import SpinThread, configure_environment
from taig_ros.tools.inspector.server import InspectorServer


async def _serve(server, host: str, port: int) -> None:
    runner = web.AppRunner(server.app, handle_signals=False, access_log=None)
    await runner.setup()
    site = web.TCPSite(runner, host, port)
    await site.start()
    bound = site._server.sockets[0].getsockname()[1] if port == 0 else port  # noqa: SLF001
    shown = f"[{host}]" if ":" in host else host
    print(f"inspector: serving http://{shown}:{bound}/", flush=True)
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(sig, stop.set)
    try:
        await stop.wait()
    finally:
        await runner.cleanup()


def main(args: list[str] | None = None) -> int:
    """Entry point of the ``inspector`` console script (0 on a clean stop, 2 on bad setup)."""
    configure_environment()
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    # deferred: rclpy after configure_environment()
    from taig_ros.tools.inspector.ros_side import InspectorNode

    rclpy.init(args=sys.argv if args is None else args,
               signal_handler_options=SignalHandlerOptions.NO)
    node = None
    spin = None
    try:
        try:
            node = InspectorNode()
            server = InspectorServer(node)
        except Exception as exc:  # noqa: BLE001 - bad parameters end the process with a reason
            print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr, flush=True)
            return 2
        spin = SpinThread([node])
        try:
            asyncio.run(_serve(server, node.host, node.port))
        except OSError as exc:
            print(f"error: cannot serve on {node.host}:{node.port}: {exc}", file=sys.stderr,
                  flush=True)
            return 2
        return 0
    finally:
        if node is not None:
            node.close()
        if spin is not None:
            spin.stop()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
