"""The inspector's web side: an aiohttp app serving the page, the graphs and one WebSocket.

Design: aiohttp (maintained, one dependency for HTTP and WebSocket, already in the venv) on one
asyncio loop in the main thread; the ROS node spins in its own thread (see
:mod:`taig_ros.tools.inspector.ros_side`). A flush task drains the node's item deque every
:data:`FLUSH_PERIOD` s, applies each item to the :class:`~.state.InspectorState` and sends every
connected page one batch. A WebSocket, because the page sends too (run, halt, utterances).
Alternatives weighed: docs/decisions/design-notes.md. Every request passes the admission
middleware of :mod:`.access` first (Host, Origin, and with ``allow_remote`` a token).

Routes: ``/`` the page; ``/static/<file>`` its script and style (shipped in the package, no CDN);
``/api/graphs`` the graph names of ``graph_dir``; ``/api/graph/<name>`` one graph drawn
(:mod:`.graphs`); ``/api/teaching`` the graph the interactive manager is being taught, drawn; ``/ws`` the live feed; ``/editor`` and ``/api/editor/...`` the graph editor (:mod:`.editor`). The page sends ``{"op": ...}`` objects on the WebSocket:
``run`` (``graph``), ``halt``, ``halt_subtask``, ``say`` (``text``); anything else is answered
with an error notice naming the known ops.
"""
from __future__ import annotations

import asyncio
import base64
import io
import json
import signal
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from aiohttp import WSMsgType, web

from taig_ros.tools.inspector import editor
from taig_ros.tools.inspector.access import AccessPolicy
from taig_ros.tools.inspector.graphs import GraphCatalog, describe_teaching
from taig_ros.tools.inspector.state import InspectorState
from taig_ros.transport.plain_text import text_problem

STATIC = Path(__file__).with_name("static")
FLUSH_PERIOD = 0.05
"""Seconds between batches to the pages."""
MAX_BATCH = 500
"""Most updates per batch: a faster stream is summarised (the page learns how many it missed)."""
MAX_UTTERANCE = 2000


def image_to_jpeg(msg: Any, max_width: int = 480) -> bytes | None:
    """A ``sensor_msgs/Image`` (rgb8, bgr8, mono8, rgba8, bgra8) as JPEG; None for others."""
    import numpy as np
    from PIL import Image

    channels = {"rgb8": 3, "bgr8": 3, "mono8": 1, "rgba8": 4, "bgra8": 4}.get(msg.encoding)
    if channels is None or msg.height == 0 or msg.width == 0:
        return None
    raw = np.frombuffer(bytes(msg.data), dtype=np.uint8)
    rows = raw.reshape(msg.height, msg.step)[:, :msg.width * channels]
    pixels = rows.reshape(msg.height, msg.width, channels) if channels > 1 else rows
    if msg.encoding.startswith("bgr"):
        pixels = pixels[..., [2, 1, 0] + ([3] if channels == 4 else [])]
    picture = Image.fromarray(np.ascontiguousarray(pixels)).convert("RGB")
    if picture.width > max_width:
        picture = picture.resize((max_width, picture.height * max_width // picture.width))
    out = io.BytesIO()
    picture.save(out, "JPEG", quality=70)
    return out.getvalue()


class InspectorServer:
    """The web app over one :class:`~.ros_side.InspectorNode`."""

    def __init__(self, node: Any) -> None:
        self.node = node
        self.state = InspectorState(node.executor_ns, node.manager_ns)
        self.catalog = GraphCatalog(node.graph_dir)
        self.sockets: set[web.WebSocketResponse] = set()
        self.access = AccessPolicy()
        """Admission (Host, Origin, token) of every request; :mod:`.access`. Whoever serves the
        app calls ``access.configure`` with the bound address, else every request is refused."""
        self.app = web.Application(middlewares=[self.access.middleware])
        self.app.add_routes([
            web.get("/", self._page),
            web.get("/static/{name}", self._static),
            web.get("/api/graphs", self._graphs),
            web.get("/api/graph/{name}", self._graph),
            web.get("/api/state", self._state),
            web.get("/api/teaching", self._teaching),
            web.get("/ws", self._socket),
        ])
        self.editor = editor.GraphEditor(
            node.graph_dir, lambda: getattr(node, "library_description", None),
            getattr(node, "library_source", "the robot's primitive server"))
        editor.mount(self.app, self.editor, STATIC / "editor.html", _SECURITY_HEADERS)
        self.app.on_startup.append(self._start_tasks)
        self.app.on_shutdown.append(self._close_sockets)
        self._tasks: list[asyncio.Task] = []
        self._last_banner: Any = None
        self._ops = {"run": self._op_run, "halt": self._op_halt,
                     "halt_subtask": self._op_halt, "say": self._op_say}

    # --- HTTP --------------------------------------------------------------------------------
    async def _page(self, request: web.Request) -> web.Response:
        return web.FileResponse(STATIC / "index.html", headers=_SECURITY_HEADERS)

    async def _static(self, request: web.Request) -> web.StreamResponse:
        name = request.match_info["name"]
        path = STATIC / name
        if "/" in name or name.startswith(".") or not path.is_file():
            raise web.HTTPNotFound(text=f"no static file {name!r}")
        return web.FileResponse(path, headers=_SECURITY_HEADERS)

    async def _graphs(self, request: web.Request) -> web.Response:
        names = await asyncio.get_running_loop().run_in_executor(None, self.catalog.names)
        return web.json_response({"graph_dir": str(self.node.graph_dir), "graphs": names})

    async def _graph(self, request: web.Request) -> web.Response:
        name = request.match_info["name"]
        try:
            status, body = await asyncio.get_running_loop().run_in_executor(
                None, self.catalog.describe_or_error, name)
        except RecursionError:  # a graph nested too deeply for the drawing code
            status, body = 422, {"name": name, "error": "the graph is nested too deeply to draw"}
        return web.json_response(body, status=status)

    async def _teaching(self, request: web.Request) -> web.Response:
        text = self.state.teaching
        if not text:
            return web.json_response({"active": False})
        try:
            body = await asyncio.get_running_loop().run_in_executor(None, describe_teaching, text)
        except RecursionError:
            body = {"name": None, "error": "the graph is nested too deeply to draw", "nodes": [],
                    "nested": []}
        return web.json_response({"active": True, **body})

    async def _state(self, request: web.Request) -> web.Response:
        return web.json_response(self.state.snapshot())

    # --- WebSocket ---------------------------------------------------------------------------
    async def _socket(self, request: web.Request) -> web.WebSocketResponse:
        ws = web.WebSocketResponse(heartbeat=10.0, max_msg_size=64 * 1024)
        await ws.prepare(request)
        self.sockets.add(ws)
        try:
            await ws.send_json(self.hello())
            async for message in ws:
                if message.type != WSMsgType.TEXT:
                    continue
                await ws.send_json(self._command(message.data))
        finally:
            self.sockets.discard(ws)
        return ws

    def hello(self) -> dict[str, Any]:
        """The first message a page gets: everything the view holds now."""
        return self.state.snapshot()

    def _command(self, text: str) -> dict[str, Any]:
        """The answer to one request; any request, however hostile, gets a notice."""
        try:
            command = json.loads(text)
        except ValueError:
            return _notice(False, "bad request", "not JSON")
        except RecursionError:
            return _notice(False, "bad request", "JSON nested too deeply")
        op = command.get("op") if isinstance(command, dict) else None
        handler = self._ops.get(op) if isinstance(op, str) else None
        if handler is None:
            return _notice(False, str(op), f"unknown op {op!r}; known: {', '.join(self._ops)}")
        try:
            return handler(op, command)
        except Exception as exc:  # noqa: BLE001 - a request must not end the connection
            return _notice(False, op, f"failed: {type(exc).__name__}: {exc}"[:500])

    def _op_run(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        graph = command.get("graph")
        if not isinstance(graph, str) or not graph.strip():
            return _notice(False, op, "give the name of a graph to run")
        problem = text_problem(graph)
        if problem:
            return _notice(False, op, f"cannot ask for that graph: {problem}")
        try:
            request_id = self.node.run_graph(graph)
        except ValueError as exc:
            return _notice(False, op, str(exc))
        return _notice(True, op, f"asked the executor to run '{graph}'", request_id=request_id)

    def _op_halt(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        self.node.call_halt(op)
        return _notice(True, op, "asked the executor to " + op.replace("_", " the "))

    def _op_say(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        text = command.get("text")
        if not isinstance(text, str) or not text.strip():
            return _notice(False, op, "type something to say")
        if len(text) > MAX_UTTERANCE:
            return _notice(False, op, f"an utterance is at most {MAX_UTTERANCE} characters")
        problem = text_problem(text)
        if problem:
            return _notice(False, op, f"cannot say that: {problem}")
        self.node.say(text)
        return _notice(True, op, "said")

    # --- the feed ----------------------------------------------------------------------------
    async def _start_tasks(self, app: web.Application) -> None:
        self._tasks = [asyncio.create_task(self._flush_loop())]
        if self.node.camera_rate > 0:
            self._tasks.append(asyncio.create_task(self._camera_loop()))

    async def _close_sockets(self, app: web.Application) -> None:
        for task in self._tasks:
            task.cancel()
        for ws in list(self.sockets):
            await ws.close()

    def drain(self) -> list[dict[str, Any]]:
        """Apply every waiting item; the updates for the pages (at most :data:`MAX_BATCH`,
        newest kept, with a ``skipped`` note when more came)."""
        items = self.node.items
        updates = []
        for _ in range(len(items)):
            update = self.state.apply(items.popleft())
            if update is not None:
                updates.append(update)
        if len(updates) > MAX_BATCH:
            skipped = len(updates) - MAX_BATCH
            updates = [{"type": "skipped", "count": skipped}, *updates[-MAX_BATCH:]]
        banner = self.state.banner()
        if banner != self._last_banner:
            self._last_banner = banner
            updates.append({"type": "banner", "banner": banner})
        return updates

    async def _flush_loop(self) -> None:
        while True:
            await asyncio.sleep(FLUSH_PERIOD)
            updates = self.drain()
            if updates and self.sockets:
                await self._broadcast({"type": "batch", "updates": updates})

    async def _broadcast(self, message: dict[str, Any]) -> None:
        text = json.dumps(message, default=str)
        for ws in list(self.sockets):
            try:
                await ws.send_str(text)
            except (ConnectionError, RuntimeError):
                self.sockets.discard(ws)

    async def _camera_loop(self) -> None:
        loop = asyncio.get_running_loop()
        period = 1.0 / self.node.camera_rate
        sent = None
        while True:
            await asyncio.sleep(period)
            image = self.node.latest_image
            if image is None or image is sent or not self.sockets:
                continue
            sent = image
            jpeg = await loop.run_in_executor(None, image_to_jpeg, image)
            if jpeg is not None:
                await self._broadcast({"type": "camera", "stamp": time.time(),
                                       "jpeg": base64.b64encode(jpeg).decode("ascii")})


SHUTDOWN_TIMEOUT = 2.0
"""Seconds a stopping server waits for open connections (a page left open) to finish."""


async def serve_until_stopped(app: web.Application, access: AccessPolicy, host: str, port: int,
                              banner: Callable[[str], str], **configure: Any) -> None:
    """Serve ``app`` on ``host``:``port`` (0: any free port) until SIGINT or SIGTERM.

    ``access`` is configured for the bound address (``configure`` passed on), then
    ``banner(url)`` is printed — the line tests and users read the URL from. The one way the
    inspector, ``taig edit`` and ``taig replay --serve`` serve and stop."""
    runner = web.AppRunner(app, handle_signals=False, access_log=None,
                           shutdown_timeout=SHUTDOWN_TIMEOUT)
    await runner.setup()
    site = web.TCPSite(runner, host, port)
    await site.start()
    bound = site._server.sockets[0].getsockname()[1] if port == 0 else port  # noqa: SLF001
    access.configure(host, bound, **configure)
    print(banner(access.url()), flush=True)
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(sig, stop.set)
    try:
        await stop.wait()
    finally:
        await runner.cleanup()


def _notice(ok: bool, op: str, text: str, **extra: Any) -> dict[str, Any]:
    return {"type": "notice", "notice": {"service": op, "success": ok, "message": text, **extra}}


_SECURITY_HEADERS = {
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:; style-src 'self'; "
                               "script-src 'self'; connect-src 'self'",
    "X-Content-Type-Options": "nosniff",
    "Cache-Control": "no-cache",
}
