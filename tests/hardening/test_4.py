"""Issue 19 item 4: hostile inspector requests each get a clear error, and the connection lives.

A WebSocket text frame of ``"[" * 60000`` (RecursionError in the JSON parser), a ``say`` of a
lone surrogate (UnicodeEncodeError when ROS encodes it), and ``GET /api/graph/<name>`` of a graph
of 3,000 nested IFs (RecursionError while drawing) used to drop the socket with 1006 or answer
500 with a traceback in the log.
"""
from __future__ import annotations

import asyncio
import json
from collections import deque

import pytest

pytest.importorskip("aiohttp")

from aiohttp.test_utils import TestClient, TestServer  # noqa: E402

from taig_ros.tools.inspector.server import InspectorServer  # noqa: E402

DEPTH = 3000


class FakeNode:
    """What the web side reads of the inspector's ROS node; ``say`` encodes as rclpy does."""

    executor_ns = manager_ns = "/fake"
    camera_rate = 0.0

    def __init__(self, graph_dir: str) -> None:
        self.graph_dir = graph_dir
        self.items: deque = deque()
        self.said: list[str] = []

    def say(self, text: str) -> None:
        text.encode("utf-8")  # what the ROS message conversion does first
        self.said.append(text)

    def run_graph(self, graph: str) -> str:
        return "inspector-1"

    def call_halt(self, which: str) -> None:
        pass


def _deep_graph(path) -> None:
    nodes = ["  - {type: IF, pid: is_true, args: [], negate: false}"] * DEPTH
    nodes += ["  - {type: ACTION, pid: say, args: [deep]}"]
    nodes += ["  - {type: END_IF}"] * DEPTH
    path.write_text("taig_graph: 1\nname: deep\nnodes:\n" + "\n".join(nodes) + "\n",
                    encoding="utf-8")


async def _exchange(graph_dir, frame: str | None) -> dict:
    """Send ``frame`` (if any) on one WebSocket, then GET the deep graph, then say "still here"
    on the same socket; what came back."""
    server = InspectorServer(FakeNode(str(graph_dir)))
    found: dict = {}
    async with TestClient(TestServer(server.app)) as client:
        server.access.configure("127.0.0.1", client.port)  # as the node does once it is bound
        own = {"Host": f"127.0.0.1:{client.port}", "Origin": f"http://127.0.0.1:{client.port}"}
        ws = await client.ws_connect("/ws", headers=own)
        await ws.receive_json(timeout=10)  # hello
        if frame is not None:
            await ws.send_str(frame)
            found["notice"] = await _notice(ws)
        else:
            response = await client.get("/api/graph/deep", headers=own)
            found["graph"] = (response.status, await response.json())
        await ws.send_str(json.dumps({"op": "say", "text": "still here"}))
        found["after"] = await _notice(ws)
        found["said"] = server.node.said
        await ws.close()
    return found


async def _notice(ws) -> dict:
    while True:
        message = await ws.receive(timeout=20)
        assert message.type.name == "TEXT", f"socket ended: {message}"
        data = json.loads(message.data)
        if data.get("type") == "notice":
            return data["notice"]


@pytest.mark.parametrize(("frame", "reason"), [
    ("[" * 60000, "nested too deeply"),
    (json.dumps({"op": "say", "text": "\ud800x"}), "surrogate"),
    (json.dumps({"op": "say", "text": "bring me\0 an apple"}), "NUL"),  # item 9 too
    (json.dumps({"op": "run", "graph": "\udfffg"}), "surrogate"),
], ids=["deep-json", "say-surrogate", "say-nul", "run-surrogate"])
def test_a_hostile_frame_gets_an_error_notice_and_the_socket_stays_open(tmp_path, frame, reason):
    found = asyncio.run(_exchange(tmp_path, frame))
    assert not found["notice"]["success"] and reason in found["notice"]["message"], found
    assert found["after"]["success"] and found["said"] == ["still here"]


def test_a_graph_too_deep_to_draw_is_a_clear_error(tmp_path):
    _deep_graph(tmp_path / "deep.yaml")
    found = asyncio.run(_exchange(tmp_path, None))
    status, body = found["graph"]
    assert 400 <= status < 500 and body.get("name") == "deep" and body.get("error"), found
    assert found["after"]["success"]
