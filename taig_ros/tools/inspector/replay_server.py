"""``taig replay FILE.mcap --serve``: the inspector page over a recording, with a time slider.

The recording is read once into :class:`~.state.Item` objects in log-time order (the same items
the live ROS side hands over). The page is the live page; its ``hello`` carries ``replay`` (the
recording's first and last time and the shown time), which makes it show a slider and disable
the controls. Moving the slider sends ``{"op": "seek", "t": seconds}``; the server rebuilds the
view from the items up to that time and answers with a fresh ``hello``. No ROS is needed: the
messages are decoded by the ``mcap-ros2-support`` decoder and :mod:`taig_interfaces_py`.
The same admission checks as the live inspector (:mod:`.access`: Host, Origin) guard the page;
it is served on loopback only, so no token. Dropped: replaying the messages onto ROS topics for
the live inspector (it would need a ROS domain and would drive a real executor's topics).
"""
from __future__ import annotations

import asyncio
import bisect
from collections import deque
from pathlib import Path
from typing import Any

from aiohttp import web

from taig_interfaces_py import WireError, decode, names, unbatch
from taig_ros.tools.inspector.server import InspectorServer, _notice
from taig_ros.tools.inspector.state import InspectorState, Item

_KINDS = (
    (names.EXECUTOR_STATUS, "status"), (names.EXECUTOR_EVENTS, "event"),
    (names.EXECUTOR_RUN_ANSWER, "answer"), (names.DIALOGUE_UTTERANCE, "utterance"),
    (names.DIALOGUE_REPLY, "reply"), (names.DIALOGUE_TEACHING, "teaching"),
    (names.MEMORY_SNAPSHOT, "memory"), (names.SPEECH_HEARD, "heard"),
)


def read_items(path: str | Path) -> tuple[list[float], list[Item], str]:
    """(log times in s, items, executor namespace) of the recording at ``path``."""
    from mcap.reader import make_reader  # deferred: optional (the inspector extra)
    from mcap_ros2.decoder import DecoderFactory  # deferred: optional (the inspector extra)

    times: list[float] = []
    items: list[Item] = []
    executor_ns = ""
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _schema, channel, message, ros_msg in reader.iter_decoded_messages(
                log_time_order=True):
            for endpoint, kind in _KINDS:
                suffix = "/" + endpoint.name
                if not channel.topic.endswith(suffix):
                    continue
                stamp = message.log_time / 1e9
                if kind == "status":
                    executor_ns = channel.topic[:-len(suffix)] or "/"
                if endpoint.payload is None:
                    found = [Item(kind, ros_msg.data, stamp)]
                else:
                    try:
                        found = [Item(kind, one, stamp)
                                 for one in unbatch(decode(ros_msg.data, endpoint.payload))]
                    except WireError as exc:
                        found = [Item("malformed", f"{channel.topic}: {exc.reason}", stamp)]
                times.extend(stamp for _ in found)
                items.extend(found)
                break
    return times, items, executor_ns


class _Recording:
    """Stands in for the ROS node: what the server reads of it, and controls that refuse."""

    camera_rate = 0.0

    def __init__(self, executor_ns: str, graph_dir: str | Path) -> None:
        self.executor_ns = self.manager_ns = executor_ns
        self.graph_dir = str(graph_dir)
        self.items: deque[Item] = deque()

    def run_graph(self, graph: str) -> str:
        raise ValueError("this is a recording: it cannot run graphs")

    def call_halt(self, which: str) -> None:
        self.items.append(Item("service", {"service": which, "success": False,
                                           "message": "this is a recording"}))

    def say(self, text: str) -> None:
        raise ValueError("this is a recording")


class ReplayServer(InspectorServer):
    """The inspector app over a recording (see the module docstring)."""

    def __init__(self, path: str | Path, graph_dir: str | Path) -> None:
        self.times, self.recorded, executor_ns = read_items(path)
        super().__init__(_Recording(executor_ns, graph_dir))
        self.start = self.times[0] if self.times else 0.0
        self.end = self.times[-1] if self.times else 0.0
        self._ops["seek"] = self._op_seek
        self._ops["say"] = self._op_refuse
        self.seek(self.end)

    def seek(self, t: float) -> dict[str, Any]:
        """Rebuild the view from the items logged up to ``t`` (UNIX s); its ``hello``."""
        t = min(max(t, self.start), self.end)
        self.state = InspectorState(self.node.executor_ns, self.node.manager_ns, live=False)
        self.state.apply(Item("presence", 1))
        for item in self.recorded[:bisect.bisect_right(self.times, t)]:
            self.state.apply(item)
        self.shown = t
        return self.hello()

    def hello(self) -> dict[str, Any]:
        hello = self.state.snapshot()
        hello["replay"] = {"start": self.start, "end": self.end, "t": self.shown}
        return hello

    def _op_seek(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        t = command.get("t")
        if isinstance(t, bool) or not isinstance(t, (int, float)):
            return _notice(False, op, "give the time to show, in seconds (t)")
        return self.seek(float(t))

    def _op_refuse(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        return _notice(False, op, "this is a recording: nothing can be said to it")


async def serve(path: Path, graph_dir: Path, host: str, port: int) -> None:
    """Serve the recording at ``path`` until Ctrl-C."""
    server = ReplayServer(path, graph_dir)
    runner = web.AppRunner(server.app, access_log=None)
    await runner.setup()
    site = web.TCPSite(runner, host, port)
    await site.start()
    bound = site._server.sockets[0].getsockname()[1] if port == 0 else port  # noqa: SLF001
    server.access.configure(host, bound)
    print(f"inspector: serving {server.access.url()} (recording {path.name}, "
          f"{len(server.recorded)} messages)", flush=True)
    try:
        await asyncio.Event().wait()
    finally:
        await runner.cleanup()
