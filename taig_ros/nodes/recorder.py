"""Record every run to an MCAP file in ROS 2 encoding: one file per run, named by run id.

:class:`RunRecorder` attaches to a node (the inspector's, or any other) and subscribes to the
topics of :data:`RECORDED_TOPICS` — the executor's status, events and run answers, the dialogue,
the robot's memory snapshots, speech, camera image and joint states — with ``raw=True``: the callback
gets the message's CDR bytes as they came off the wire and only queues them, so recording costs
the spin thread one queue append per message and no deserialisation. A writer thread owns the
files. It opens ``<record_dir>/<run_id>.mcap`` when the executor reports a run (a ``running``
status, or an event, carrying a run id it has not recorded), writes every message that arrives
while the run goes, and closes the file a short linger (:data:`LINGER`) after both the status
that ends the run and the run's last event (``graph_finished`` of its top graph) have come:
events travel on their own topic and may come after the status, later still on a busy
machine. A run that ends with no events of its own (refused before its first node) closes
:data:`MAX_LINGER` after its status, or when the next run begins. A file is written as ``.<name>.part``
and renamed when complete: nothing half-written carries the final name.

The graph a file's run runs is stored in it too, with every graph it runs through ``run_ig``
(named in its nodes, as far as ``graph_dir`` holds them): each graph file's text as an MCAP
attachment named ``graphs/<name>.yaml`` (:data:`GRAPH_ATTACHMENT`), so a replay draws the run
from the recording itself, even after the files changed. The dialogue between runs (the
utterances, replies and teaching of the manager's topics that came while no file was open, at
most :data:`BETWEEN_RUNS` of them) goes into the next run's file first, at the times it came:
teaching a graph and then running it replays as one story (docs/decisions/replay.md).

Times: ``log_time`` is the arrival time (UNIX ns), never earlier than the one before it in the
same file, so a file's times are monotonic. Statuses and events older than the recorder (the
latched status history a late joiner receives) do not open a file.

Design: a recorder beside the executor, not in it (the executor pays no file I/O, and the
dialogue and camera are not its topics); MCAP written with the ``mcap`` package, as there is no
``rosbag2_py`` wheel on PyPI (docs/decisions/design-notes.md).
"""
from __future__ import annotations

import json
import queue
import re
import threading
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from taig_core import GraphStore, TaigError
from taig_interfaces_py import names
from taig_ros.nodes.mcap_schemas import msgdef

IMAGE = "sensor_msgs/msg/Image"
JOINT_STATE = "sensor_msgs/msg/JointState"
LINGER = 0.5
"""Seconds a file stays open once its run has ended (status and last event), for the messages
that trail a run (replies, memory snapshots)."""
MAX_LINGER = 10.0
"""Longest a file waits, after the status that ends its run, for the run's last event."""
SPEECH_TOPICS = ("speech", "tts")
"""The robots' speaker topics (std_msgs/String: what the robot says aloud; Pepper's and
TIAGo's), recorded for the replay's Dialogue panel."""
BETWEEN_RUNS = 200
"""Most dialogue messages kept while no run is recorded, for the next run's file."""
GRAPH_ATTACHMENT = "graphs/{}.yaml"
"""Name of the attachment that holds one graph file's text (``{}``: the graph's name)."""
GRAPH_MEDIA_TYPE = "application/yaml"
MAX_GRAPHS = 50
"""Most graph files one recording stores (a run and the graphs it runs)."""
_SAFE_RUN_ID = re.compile(r"^[A-Za-z0-9_.:\-]{1,200}$")


@dataclass(frozen=True)
class RecordedTopic:
    """One recorded topic: ``name`` relative to the ``scope`` namespace (executor, manager or
    robot), its ROS type, and the QoS to subscribe with (a preset, or a depth for sensors)."""

    name: str
    scope: str
    ros_type: str
    qos: Any


RECORDED_TOPICS: tuple[RecordedTopic, ...] = (
    RecordedTopic(names.EXECUTOR_STATUS.name, "executor", names.STRING, names.EXECUTOR_STATUS.qos),
    RecordedTopic(names.EXECUTOR_EVENTS.name, "executor", names.STRING, names.EXECUTOR_EVENTS.qos),
    RecordedTopic(names.EXECUTOR_RUN_ANSWER.name, "executor", names.STRING,
                  names.EXECUTOR_RUN_ANSWER.qos),
    RecordedTopic(names.DIALOGUE_UTTERANCE.name, "manager", names.STRING,
                  names.DIALOGUE_UTTERANCE.qos),
    RecordedTopic(names.DIALOGUE_REPLY.name, "manager", names.STRING, names.DIALOGUE_REPLY.qos),
    RecordedTopic(names.DIALOGUE_TEACHING.name, "manager", names.STRING,
                  names.DIALOGUE_TEACHING.qos),
    RecordedTopic(names.MEMORY_SNAPSHOT.name, "robot", names.STRING, names.MEMORY_SNAPSHOT.qos),
    RecordedTopic("camera/image_raw", "robot", IMAGE, 2),
    *(RecordedTopic(name, "robot", names.STRING, 10) for name in SPEECH_TOPICS),
    RecordedTopic("joint_states", "robot", JOINT_STATE, 10),
)
"""What a recording holds, by namespace scope."""


def message_class(ros_type: str) -> Any:
    """The rclpy message class of ``pkg/msg/Type``."""
    import importlib

    pkg, _, name = ros_type.partition("/msg/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def topic_name(namespace: str, name: str) -> str:
    """The absolute name of relative topic ``name`` in ``namespace`` ('' or '/' for the root)."""
    ns = namespace.strip("/")
    return f"/{ns}/{name}" if ns else f"/{name}"


class _RunFile:
    """One open MCAP file (writer thread only)."""

    def __init__(self, directory: Path, run_id: str) -> None:
        from mcap.writer import CompressionType, Writer  # deferred: mcap only when recording

        self.run_id = run_id
        self.graph = ""
        """The run's top graph (for its graph files), '' when not known."""
        self.path = directory / f"{run_id}.mcap"
        self.part = directory / f".{run_id}.mcap.part"
        self._stream = open(self.part, "wb")  # noqa: SIM115 - closed in finish()
        self._writer = Writer(self._stream, compression=CompressionType.ZSTD)
        self._writer.start(profile="ros2", library="taig_ros recorder")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._sequence: dict[int, int] = {}
        self.last_time = 0
        self.count = 0
        self.ending_at: float | None = None
        self.status_ended = False  # the status that ends the run came
        self.events_ended = False  # the top graph's graph_finished came

    def write(self, topic: str, ros_type: str, data: bytes, log_time: int) -> None:
        channel = self._channels.get(topic)
        if channel is None:
            schema = self._schemas.get(ros_type)
            if schema is None:
                schema = self._writer.register_schema(ros_type, "ros2msg",
                                                      msgdef(ros_type).encode())
                self._schemas[ros_type] = schema
            channel = self._writer.register_channel(topic, "cdr", schema)
            self._channels[topic] = channel
        self.last_time = max(self.last_time, log_time)
        seq = self._sequence.get(channel, 0)
        self._sequence[channel] = seq + 1
        self._writer.add_message(channel, self.last_time, data, self.last_time, sequence=seq)
        self.count += 1

    def attach(self, name: str, media_type: str, data: bytes, log_time: int) -> None:
        self._writer.add_attachment(log_time, log_time, name, media_type, data)

    def finish(self) -> Path:
        self._writer.finish()
        self._stream.close()
        self.part.replace(self.path)
        return self.path

    def abandon(self) -> None:
        try:
            self._stream.close()
        finally:
            self.part.unlink(missing_ok=True)


class RunRecorder:
    """Records each run seen on ``executor_ns`` into ``record_dir`` (see the module docstring).

    ``robot_ns`` may be set later (:meth:`follow_robot`) when it is learned from the executor's
    status. :attr:`files` lists the finished files, oldest first. A host that subscribes to
    some of the topics anyway names them (relative names of :data:`RECORDED_TOPICS`) in
    ``fed`` and hands their bytes to :meth:`record` itself: one subscription serves both, so
    the writers have one reader fewer to send to.
    """

    def __init__(self, node: Any, record_dir: str | Path, executor_ns: str = "",
                 manager_ns: str | None = None, robot_ns: str = "", callback_group: Any = None,
                 linger: float = LINGER, fed: frozenset[str] = frozenset(),
                 graph_dir: str | Path | None = None) -> None:
        self.node = node
        self.graph_dir = None if graph_dir is None else Path(graph_dir)
        """Where the runs' graph files are read from, to be stored in their recordings."""
        self.directory = Path(record_dir)
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise TaigError(f"record_dir {str(self.directory)!r} is not usable: {exc}") from exc
        self.linger = linger
        self.started = time.time()
        self.files: list[Path] = []
        self._scopes = {"executor": executor_ns,
                        "manager": executor_ns if manager_ns is None else manager_ns}
        self._group = callback_group
        self._fed = fed
        self._queue: queue.SimpleQueue[tuple[str, str, bytes, int] | None] = queue.SimpleQueue()
        self._subs: list[Any] = []
        self._robot = ""
        self._lock = threading.Lock()
        self._done = threading.Condition(self._lock)
        self._finished_runs: set[str] = set()
        self._dialogue = {topic_name(self._scopes["manager"], t.name) for t in RECORDED_TOPICS
                          if t.scope == "manager"}
        self._between: deque[tuple[str, str, bytes, int]] = deque(maxlen=BETWEEN_RUNS)
        for topic in RECORDED_TOPICS:
            if topic.scope != "robot" and topic.name not in fed:
                self._subscribe(topic, self._scopes[topic.scope])
        self._thread = threading.Thread(target=self._loop, name="recorder", daemon=True)
        self._thread.start()
        if robot_ns:
            self.follow_robot(robot_ns)

    # --- subscriptions (spin thread) --------------------------------------------------------
    def _subscribe(self, topic: RecordedTopic, namespace: str) -> None:
        from rclpy.qos import QoSProfile  # deferred: rclpy only on a node

        full = topic_name(namespace, topic.name)
        qos = QoSProfile(depth=topic.qos) if isinstance(topic.qos, int) else topic.qos.to_profile()
        put = self._queue.put

        def on_message(data: bytes, _topic: str = full, _type: str = topic.ros_type) -> None:
            put((_topic, _type, data, time.time_ns()))

        self._subs.append(self.node.create_subscription(
            message_class(topic.ros_type), full, on_message, qos, raw=True,
            callback_group=self._group))

    def follow_robot(self, robot_ns: str) -> None:
        """Record the robot topics of ``robot_ns`` (once; a later call with another namespace
        adds that robot's topics too)."""
        with self._lock:
            if not robot_ns.startswith("/") or robot_ns == self._robot:
                return
            self._robot = robot_ns
        for topic in RECORDED_TOPICS:
            if topic.scope == "robot" and topic.name not in self._fed:
                self._subscribe(topic, robot_ns)

    def record(self, topic: str, ros_type: str, data: bytes) -> None:
        """Record one message (CDR ``data``) of absolute ``topic`` now (any thread; a queue
        append)."""
        self._queue.put((topic, ros_type, data, time.time_ns()))

    # --- writer thread ----------------------------------------------------------------------
    def _loop(self) -> None:
        from rclpy.serialization import deserialize_message  # deferred: rclpy only on a node
        from std_msgs.msg import String  # deferred: rclpy only on a node

        status_topic = topic_name(self._scopes["executor"], names.EXECUTOR_STATUS.name)
        events_topic = topic_name(self._scopes["executor"], names.EXECUTOR_EVENTS.name)
        current: _RunFile | None = None
        while True:
            timeout = None
            if current is not None and current.ending_at is not None:
                timeout = max(0.0, current.ending_at - time.monotonic())
            try:
                item = self._queue.get(timeout=timeout)
            except queue.Empty:
                item = ()
            if item is None:
                if current is not None:
                    self._close(current)
                return
            if current is not None and current.ending_at is not None and \
                    time.monotonic() >= current.ending_at:
                current = self._close(current)
            if not item:
                continue
            topic, ros_type, data, stamp = item
            if topic in (status_topic, events_topic):
                try:
                    body = json.loads(deserialize_message(data, String).data)["body"]
                except (ValueError, KeyError, TypeError):
                    body = {}
                # a batch (events that queued up in the executor's outbox) tracks as its events;
                # an event that came alone, as itself
                batch = body.get("events", (body,)) if topic == events_topic else (body,)
                for one in batch:
                    current = self._track(current, topic == status_topic, one)
            if current is None:
                if topic in self._dialogue:
                    self._between.append(item)
                continue
            if current.count == 0:  # just opened: the dialogue before it, then its graphs
                current = self._begin(current, stamp)
            if current is not None:
                try:
                    current.write(topic, ros_type, data, stamp)
                except Exception as exc:  # noqa: BLE001 - a broken file ends its run, not us
                    self.node.get_logger().error(f"recording {current.run_id} failed: {exc}")
                    current.abandon()
                    current = None

    def _begin(self, run: _RunFile, stamp: int) -> _RunFile | None:
        """Write the dialogue kept since the last file and the run's graph files into ``run``
        (just opened); None when the file broke."""
        try:
            while self._between:
                run.write(*self._between.popleft())
            for name, data in self._graph_files(run.graph):
                run.attach(GRAPH_ATTACHMENT.format(name), GRAPH_MEDIA_TYPE, data, stamp)
        except Exception as exc:  # noqa: BLE001 - a broken file ends its run, not us
            self.node.get_logger().error(f"recording {run.run_id} failed: {exc}")
            run.abandon()
            return None
        return run

    def _graph_files(self, graph: str) -> list[tuple[str, bytes]]:
        """(name, file bytes) of ``graph`` and of the graphs it runs with ``run_ig``, as far
        as :attr:`graph_dir` holds them (none without it, or for an inline graph)."""
        if self.graph_dir is None or not graph:
            return []
        try:
            store = GraphStore(self.graph_dir)
        except (TaigError, OSError, ValueError):
            return []
        found: list[tuple[str, bytes]] = []
        pending, seen = [graph], set()
        while pending and len(found) < MAX_GRAPHS:
            name = pending.pop(0)
            if name in seen:
                continue
            seen.add(name)
            try:
                path = store.path_for(name)
                data = path.read_bytes()
                loaded = store.load(name)
            except (TaigError, OSError, ValueError, RecursionError):
                continue
            found.append((name, data))
            pending.extend(n.args[0] for n in loaded.nodes
                           if n.pid == "run_ig" and n.args and isinstance(n.args[0], str))
        return found

    def _track(self, current: _RunFile | None, is_status: bool, body: dict) -> _RunFile | None:
        """Open, keep or schedule the end of the run file after one status or event."""
        if not isinstance(body, dict) or float(body.get("stamp") or 0) < self.started:
            return current
        run_id = body.get("run_id") if (not is_status or body.get("state") != "idle") else None
        if current is not None:
            if is_status and body.get("last_run_id") == current.run_id and \
                    run_id != current.run_id:
                current.status_ended = True
            elif not is_status and run_id == current.run_id and body.get("depth") == 0 and \
                    body.get("kind") == "graph_finished":
                current.events_ended = True
            if current.status_ended:
                wait = self.linger if current.events_ended else max(self.linger, MAX_LINGER)
                ending = time.monotonic() + wait
                current.ending_at = ending if current.ending_at is None else \
                    min(current.ending_at, ending)
        if not isinstance(run_id, str) or not _SAFE_RUN_ID.match(run_id) or \
                (current is not None and run_id == current.run_id) or \
                run_id in self._finished_runs:
            return current
        if current is not None:
            self._close(current)
        try:
            run = _RunFile(self.directory, run_id)
        except OSError as exc:
            self.node.get_logger().error(f"cannot record run {run_id}: {exc}")
            return None
        graph = body.get("graph")
        run.graph = graph if isinstance(graph, str) and graph != "inline" else ""
        return run

    def _close(self, run: _RunFile) -> None:
        try:
            path = run.finish()
        except Exception as exc:  # noqa: BLE001 - report, drop the partial file, go on
            self.node.get_logger().error(f"could not finish recording {run.run_id}: {exc}")
            run.abandon()
            return None
        with self._done:
            self._finished_runs.add(run.run_id)
            self.files.append(path)
            self._done.notify_all()
        self.node.get_logger().info(f"recorded run {run.run_id}: {run.count} messages -> {path}")
        return None

    def wait_for_file(self, run_id: str, timeout: float) -> Path | None:
        """The finished file of ``run_id``, waiting at most ``timeout`` s; None if not yet."""
        deadline = time.monotonic() + timeout
        with self._done:
            while run_id not in self._finished_runs:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None
                self._done.wait(remaining)
        return self.directory / f"{run_id}.mcap"

    def close(self, timeout: float = 5.0) -> None:
        """Finish the open file (if any) and stop the writer thread."""
        for sub in self._subs:
            self.node.destroy_subscription(sub)
        self._subs.clear()
        self._queue.put(None)
        self._thread.join(timeout)


def attach_recorder(node: Any, record_dir: str, callback_group: Any = None) -> RunRecorder | None:
    """A :class:`RunRecorder` on an executor ``node`` when ``record_dir`` is set (its
    ``record_dir`` parameter), else None: the executor's own topics, the dialogue in its
    namespace, and the robot its ``library`` parameter names (when that is a namespace)."""
    if not record_dir:
        return None
    library = str(node.get_parameter("library").value)
    graph_dir = str(node.get_parameter("graph_dir").value).strip()
    return RunRecorder(node, record_dir, executor_ns=node.get_namespace(),
                       robot_ns=library if library.startswith("/") else "",
                       callback_group=callback_group,
                       graph_dir=None if graph_dir.startswith("python:") else graph_dir)
