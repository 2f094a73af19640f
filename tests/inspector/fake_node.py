"""A stand-in for the inspector's ROS node, for tests of InspectorServer without ROS."""
from __future__ import annotations

from collections import deque

from aiohttp import web

from taig_ros.tools.inspector.server import InspectorServer


class FakeNode:
    """What InspectorServer reads of the ROS node; records the controls it is asked for."""

    executor_ns = manager_ns = "/demo"
    camera_rate = 0.0

    def __init__(self, graph_dir="graphs") -> None:
        self.graph_dir = str(graph_dir)
        self.items: deque = deque()
        self.calls: list[tuple] = []

    def run_graph(self, graph):
        self.calls.append(("run", graph))
        return "inspector-1"

    def call_halt(self, which):
        self.calls.append((which,))

    def say(self, text):
        self.calls.append(("say", text))


def inspector_app(graph_dir) -> tuple[InspectorServer, list[str]]:
    """An InspectorServer over a FakeNode, with a POST route that counts its calls."""
    server = InspectorServer(FakeNode(graph_dir))
    posted: list[str] = []

    async def probe(request: web.Request) -> web.Response:
        posted.append(await request.text())
        return web.json_response({"ok": True})

    server.app.router.add_post("/api/_probe", probe)
    return server, posted
