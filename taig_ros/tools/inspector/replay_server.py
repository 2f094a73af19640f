"""``taig replay FILE.mcap --serve``: the inspector page over a recording, played like a video.

Decision record: docs/decisions/replay.md.

The recording is read once into :class:`~.state.Item` objects in log-time order (the same items
the live ROS side hands over), its camera images and the graph files it stores (MCAP
attachments ``graphs/<name>.yaml``, written by :class:`~taig_ros.nodes.recorder.RunRecorder`).
The page is the live page; its ``hello`` carries ``replay`` (the recording's first and last
time, the shown time, the start time of every node, the run's graph and where its drawing
comes from) and the camera image of that moment, which makes the page show a time slider,
play / pause, step and speed controls, and disable the robot's controls. The page opens at the
recording's start. Moving the slider, playing or stepping sends
``{"op": "seek", "t": seconds}``; the server brings the view to that time (applying the items
after the shown time, or rebuilding it from the start when going back) and answers with a
fresh ``hello``. Playing is the page's clock asking for the next moment once the last answer
came, so a slow machine plays slower instead of queueing seeks.

The graphs are drawn from the recording's own copies (written to a temporary directory for
:class:`~.graphs.GraphCatalog`), so a replay shows the graph as it ran even after its file
changed. A recording that holds none (made before graphs were stored, or of an inline graph)
is drawn from ``--graph-dir`` when given, as the files are now, and the page says so; without
either the page warns that nothing can be drawn.

No ROS is needed: the messages are decoded by the ``mcap-ros2-support`` decoder and
:mod:`taig_interfaces_py`. The same admission checks as the live inspector (:mod:`.access`:
Host, Origin) guard the page; it is served on loopback only, so no token. Dropped: replaying
the messages onto ROS topics for the live inspector (it would need a ROS domain and would
drive a real executor's topics).
"""
from __future__ import annotations

import base64
import bisect
import tempfile
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from taig_core import GraphStore, TaigError
from taig_interfaces_py import WireError, decode, names, unbatch
from taig_ros.nodes.recorder import GRAPH_ATTACHMENT, SPEECH_TOPICS
from taig_ros.tools.inspector.server import (
    InspectorServer,
    _notice,
    image_to_jpeg,
    serve_until_stopped,
)
from taig_ros.tools.inspector.state import InspectorState, Item

_KINDS = (
    (names.EXECUTOR_STATUS, "status"), (names.EXECUTOR_EVENTS, "event"),
    (names.EXECUTOR_RUN_ANSWER, "answer"), (names.DIALOGUE_UTTERANCE, "utterance"),
    (names.DIALOGUE_REPLY, "reply"), (names.DIALOGUE_TEACHING, "teaching"),
    (names.MEMORY_SNAPSHOT, "memory"), (names.SPEECH_HEARD, "heard"),
)


_IMAGE_SUFFIX = "/camera/image_raw"
_SPEECH_SUFFIXES = tuple("/" + name for name in SPEECH_TOPICS)
_GRAPH_PREFIX, _GRAPH_SUFFIX = GRAPH_ATTACHMENT.split("{}")


@dataclass
class Recording:
    """What ``--serve`` shows of one file: its items (with their log times, UNIX s), the
    executor's namespace, the graph files it stores (name -> text) and its camera images
    ((log time, ``sensor_msgs/Image``), in time order)."""

    times: list[float] = field(default_factory=list)
    items: list[Item] = field(default_factory=list)
    executor_ns: str = ""
    graphs: dict[str, bytes] = field(default_factory=dict)
    images: list[tuple[float, Any]] = field(default_factory=list)


def read_recording(path: str | Path) -> Recording:
    """The :class:`Recording` in the file at ``path``."""
    from mcap.reader import make_reader  # deferred: optional (the inspector extra)
    from mcap_ros2.decoder import DecoderFactory  # deferred: optional (the inspector extra)

    found = Recording()
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _schema, channel, message, ros_msg in reader.iter_decoded_messages(
                log_time_order=True):
            stamp = message.log_time / 1e9
            if channel.topic.endswith(_IMAGE_SUFFIX):
                found.images.append((stamp, ros_msg))
                continue
            if channel.topic.endswith(_SPEECH_SUFFIXES):
                found.items.append(Item("speech", ros_msg.data, stamp))
                found.times.append(stamp)
                continue
            for endpoint, kind in _KINDS:
                suffix = "/" + endpoint.name
                if not channel.topic.endswith(suffix):
                    continue
                if kind == "status":
                    found.executor_ns = channel.topic[:-len(suffix)] or "/"
                if endpoint.payload is None:
                    items = [Item(kind, ros_msg.data, stamp)]
                else:
                    try:
                        items = [Item(kind, one, stamp)
                                 for one in unbatch(decode(ros_msg.data, endpoint.payload))]
                    except WireError as exc:
                        items = [Item("malformed", f"{channel.topic}: {exc.reason}", stamp)]
                found.times.extend(stamp for _ in items)
                found.items.extend(items)
                break
        for attachment in reader.iter_attachments():
            name = attachment.name
            if name.startswith(_GRAPH_PREFIX) and name.endswith(_GRAPH_SUFFIX):
                found.graphs[name[len(_GRAPH_PREFIX):-len(_GRAPH_SUFFIX)]] = attachment.data
    return found


def read_items(path: str | Path) -> tuple[list[float], list[Item], str]:
    """(log times in s, items, executor namespace) of the recording at ``path``."""
    found = read_recording(path)
    return found.times, found.items, found.executor_ns


class _Recording:
    """Stands in for the ROS node: what the server reads of it, and controls that refuse."""

    camera_rate = 0.0

    def __init__(self, executor_ns: str, graph_dir: str) -> None:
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
    """The inspector app over a recording (see the module docstring).

    ``graph_dir`` is used only when the recording stores no graph file."""

    def __init__(self, path: str | Path, graph_dir: str | Path | None = None) -> None:
        recording = read_recording(path)
        self.times, self.recorded = recording.times, recording.items
        self.images = recording.images
        self._image_times = [t for t, _ in self.images]
        self._jpegs: dict[int, str | None] = {}
        self._graph_tmp: tempfile.TemporaryDirectory | None = None
        self.graph_source, graphs = self._graphs_from(recording, graph_dir)
        super().__init__(_Recording(recording.executor_ns, graphs))
        self._ops["seek"] = self._op_seek
        self._ops["say"] = self._op_refuse
        stamps = self.times + self._image_times
        self.start = min(stamps) if stamps else 0.0
        self.end = max(stamps) if stamps else 0.0
        self.steps = [t for t, item in zip(self.times, self.recorded)
                      if item.kind == "event" and item.payload.kind == "node_started"]
        self.graph = next((item.payload.graph for item in self.recorded
                           if item.kind == "event" and item.payload.kind == "graph_started"
                           and item.payload.depth == 0), None) or next(
            (item.payload.graph for item in self.recorded
             if item.kind == "status" and item.payload.graph), None)
        self._applied = 0
        self.shown = self.start
        self.seek(self.start)

    def _graphs_from(self, recording: Recording, graph_dir: str | Path | None) -> tuple[str, str]:
        """(where the drawings come from: ``recording``, ``graph_dir`` or ``none``, the
        directory the catalog reads)."""
        if recording.graphs:
            self._graph_tmp = tempfile.TemporaryDirectory(prefix="taig-replay-graphs-")
            store = GraphStore(self._graph_tmp.name)
            for name, data in recording.graphs.items():
                try:
                    store.path_for(name).write_bytes(data)
                except (TaigError, OSError, ValueError):
                    continue  # a name the store refuses is not drawn
            return "recording", self._graph_tmp.name
        if graph_dir is not None and Path(graph_dir).is_dir():
            return "graph_dir", str(graph_dir)
        self._graph_tmp = tempfile.TemporaryDirectory(prefix="taig-replay-graphs-")
        return "none", self._graph_tmp.name

    def graph_warning(self) -> dict[str, Any] | None:
        """The banner saying where the drawing comes from when it is not the recording."""
        if self.graph_source == "graph_dir":
            return {"level": "info", "text": "this recording holds no graph file: the graph is "
                    f"drawn from {self.node.graph_dir} as the file is now, which may differ "
                    "from the graph that ran"}
        if self.graph_source == "none":
            return {"level": "warning", "text": "this recording holds no graph file (it was "
                    "made before recordings stored them, or the graph was sent inline): no "
                    "graph can be drawn; give --graph-dir DIR to draw it from its file"}
        return None

    def seek(self, t: float) -> dict[str, Any]:
        """Bring the view to the items logged up to ``t`` (UNIX s); its ``hello``."""
        t = min(max(t, self.start), self.end)
        if t < self.shown or self._applied == 0:  # back (or the first time): from the start
            self.state = InspectorState(self.node.executor_ns, self.node.manager_ns, live=False)
            self.state.apply(Item("presence", 1))
            self._applied = 0
        upto = bisect.bisect_right(self.times, t)
        for item in self.recorded[self._applied:upto]:
            self.state.apply(item)
        self._applied = max(self._applied, upto)
        self.shown = t
        return self.hello()

    def camera_at(self, t: float) -> str | None:
        """The camera image (JPEG, base64) last recorded at or before ``t``; None if none."""
        index = bisect.bisect_right(self._image_times, t) - 1
        if index < 0:
            return None
        if index not in self._jpegs:
            jpeg = image_to_jpeg(self.images[index][1])
            self._jpegs[index] = None if jpeg is None else base64.b64encode(jpeg).decode("ascii")
        return self._jpegs[index]

    def hello(self) -> dict[str, Any]:
        hello = self.state.snapshot()
        hello["banner"] = hello["banner"] or self.graph_warning()
        hello["replay"] = {"start": self.start, "end": self.end, "t": self.shown,
                           "steps": [round(s - self.start, 6) for s in self.steps],
                           "graph": self.graph, "graphs_from": self.graph_source,
                           "images": len(self.images)}
        hello["camera"] = self.camera_at(self.shown)
        return hello

    def _op_seek(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        t = command.get("t")
        if isinstance(t, bool) or not isinstance(t, (int, float)):
            return _notice(False, op, "give the time to show, in seconds (t)")
        return self.seek(float(t))

    def _op_refuse(self, op: str, command: dict[str, Any]) -> dict[str, Any]:
        return _notice(False, op, "this is a recording: nothing can be said to it")

async def serve(path: Path, graph_dir: Path | None, host: str, port: int) -> None:
    """Serve the recording at ``path`` until Ctrl-C."""
    server = ReplayServer(path, graph_dir)
    warning = server.graph_warning()
    if warning is not None:
        print(f"taig replay: {warning['text']}", flush=True)
    await serve_until_stopped(
        server.app, server.access, host, port,
        lambda url: f"inspector: serving {url} (recording {path.name}, "
                    f"{len(server.recorded)} messages)")
