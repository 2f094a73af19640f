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
``/editor`` is the graph editor on ``graph_dir``, its palette the robot's ``library/description``
(:mod:`.editor`; without a robot: ``taig edit``, :mod:`.edit`).

Parameters: ``executor_ns``, ``manager_ns`` (default: executor_ns), ``robot_ns`` (default: the
robot the executor's status names), ``graph_dir``, ``host`` (127.0.0.1; another address only with
``allow_remote:=true``), ``port`` (8080; 0 picks a free one), ``record_dir``, ``camera_rate``
(images per second on the page, 2), ``host_names`` (with ``allow_remote``: more names the page
is reached by, comma-separated). The URL is printed on stdout once the page is served.

Closed to other sites (:mod:`.access`): every request's ``Host`` must be an address served here
(127.0.0.1, localhost, [::1] when bound there; with ``allow_remote`` also ``host``, this
machine's names and ``host_names``), and the WebSocket and every non-GET request must come from
the page's own origin. ``allow_remote:=true`` also asks a token, new at each start and printed
with the URL (``http://host:port/?token=...``, as Jupyter does); opening that URL keeps it in an
HttpOnly SameSite=Strict cookie. Anything else gets a 403 with the reason, logged once.

Threads: rclpy spins the node in one background thread; aiohttp's event loop runs in the main
thread (see :mod:`.ros_side` for the hand-off). SIGINT/SIGTERM stop both.
"""
from __future__ import annotations

import asyncio
import sys

from taig_ros.nodes.parameters import string_param
from taig_ros.runtime import SpinThread, configure_environment
from taig_ros.tools.inspector.access import new_token
from taig_ros.tools.inspector.server import InspectorServer, serve_until_stopped


def _remote_access(node) -> dict:
    """``access.configure``'s keywords from the node's parameters: a new token with
    ``allow_remote``, and the extra ``host_names``."""
    allow_remote = bool(node.get_parameter("allow_remote").value)
    names = node.declare_parameter("host_names", "", string_param(
        "with allow_remote: more names the page is reached by, comma-separated",
        read_only=True)).value
    return {"allow_remote": allow_remote, "token": new_token() if allow_remote else None,
            "host_names": [n.strip() for n in names.split(",") if n.strip()],
            "log": node.get_logger().warning}


async def _serve(server, host: str, port: int, access: dict) -> None:
    await serve_until_stopped(server.app, server.access, host, port,
                              lambda url: f"inspector: serving {url}", **access)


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
            access = _remote_access(node)
        except Exception as exc:  # noqa: BLE001 - bad parameters end the process with a reason
            print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr, flush=True)
            return 2
        spin = SpinThread([node])
        try:
            asyncio.run(_serve(server, node.host, node.port, access))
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
