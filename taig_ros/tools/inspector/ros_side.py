"""The inspector's ROS side: one node, spun by one thread, handing what it hears to the web side.

Callbacks run on the node's single spin thread (:class:`taig_ros.runtime.SpinThread`); each
decodes its message strictly (a message that does not decode becomes a ``malformed`` item with
the reason, shown as a banner) and appends an :class:`~taig_ros.tools.inspector.state.Item` to a
``deque`` — a thread-safe append, no lock, no wake-up per message. The web side drains the deque
on its event loop every :data:`~taig_ros.tools.inspector.server.FLUSH_PERIOD` s, so a burst of 10,000
events costs the loop one batch, not 10,000 hand-offs. The camera keeps only its latest image,
which the web side encodes at the camera rate, off the loop.

Controls use the executor's and the interactive manager's own endpoints only: a run request on
``executor/run`` (answered on ``executor/run_answer``), the ``executor/halt`` and
``executor/halt_subtask`` services, an utterance on ``dialogue/utterance``.

For the Dialogue panel it also reads the robot's speaker topics (``speech_topics``, the
robot's own std_msgs/String topics, e.g. Pepper's ``speech``) and counts the publishers of
``dialogue/reply``: none means no dialogue manager will answer what is typed.
"""
from __future__ import annotations

import threading
import time
from collections import deque
from typing import Any

from rclpy.serialization import deserialize_message
from std_msgs.msg import String
from std_srvs.srv import Trigger

from taig_interfaces_py import RunRequest, WireError, decode, encode, names, new_request_id, unbatch
from taig_ros.nodes.parameters import double_param, int_param, node_kwargs, string_param
from taig_ros.nodes.recorder import RunRecorder, topic_name
from taig_ros.tools.inspector.state import Item
from taig_ros.transport.endpoints import LeanNode
from taig_ros.transport.plain_text import text_problem

LOOPBACK = ("127.0.0.1", "::1", "localhost")
FED = frozenset({names.EXECUTOR_STATUS.name, names.EXECUTOR_EVENTS.name,
                 names.EXECUTOR_RUN_ANSWER.name, names.DIALOGUE_UTTERANCE.name,
                 names.DIALOGUE_REPLY.name, names.DIALOGUE_TEACHING.name,
                 names.MEMORY_SNAPSHOT.name})
"""Topics the inspector subscribes to anyway and hands to its recorder (one reader each)."""
PRESENCE_PERIOD = 0.5
"""Seconds between checks that something publishes the executor's status."""
DRAIN_MAX = 500
"""Most waiting messages one callback takes before the spin thread serves others."""
READER_DEPTH = 5000
"""Messages each of the inspector's readers holds while its spin thread catches up."""


class InspectorNode(LeanNode):
    """Watches one executor (``executor_ns``) and interactive manager (``manager_ns``)."""

    def __init__(self, **node_options: Any) -> None:
        super().__init__("inspector", **node_kwargs(None, node_options))
        declare = self.declare_parameter
        declare("executor_ns", "", string_param("namespace of the executor to inspect",
                                                read_only=True))
        declare("manager_ns", "", string_param(
            "namespace of the interactive manager (default: executor_ns)", read_only=True))
        declare("robot_ns", "", string_param(
            "namespace of the robot (memory, camera); default: the executor's library",
            read_only=True))
        declare("graph_dir", "graphs", string_param("where the executor's graphs are",
                                                    read_only=True))
        declare("host", "127.0.0.1", string_param("address the web page is served on",
                                                  read_only=True))
        declare("allow_remote", False)
        declare("port", 8080, int_param("port of the web page (0: any free port)", 0, 65535,
                                        read_only=True))
        declare("record_dir", "", string_param(
            "record every run to <record_dir>/<run_id>.mcap ('' = no recording)",
            read_only=True))
        declare("speech_topics", "speech,tts", string_param(
            "the robot's speaker topics (std_msgs/String, relative to robot_ns, comma-separated; "
            "'' = none): what the robot says is shown in the Dialogue panel", read_only=True))
        declare("camera_rate", 2.0, double_param("camera images per second on the page (0: none)",
                                                 0.0, 30.0, read_only=True))
        value = self._value
        self.executor_ns = value("executor_ns")
        self.manager_ns = value("manager_ns") or self.executor_ns
        self.robot_ns = value("robot_ns")
        self.graph_dir = value("graph_dir")
        self.host = value("host")
        self.port = int(value("port"))
        self.camera_rate = float(value("camera_rate"))
        self.speech_topics = [t.strip() for t in value("speech_topics").split(",") if t.strip()]
        if self.host not in LOOPBACK and not value("allow_remote"):
            raise ValueError(f"parameter 'host' {self.host!r} is not a loopback address; set "
                             "allow_remote:=true to serve the inspector on another interface")
        self.items: deque[Item] = deque()
        self.recorder = None
        record_dir = value("record_dir")
        if record_dir:
            self.recorder = RunRecorder(self, record_dir, self.executor_ns, self.manager_ns,
                                        fed=FED, graph_dir=self.graph_dir)
        self.latest_image: Any = None
        self.library_description: Any = None
        """The robot's latest ``library/description`` (the graph editor's palette), or None."""
        self.library_source = "the robot's primitive server has not published library/description"
        self._robot_lock = threading.Lock()
        self._robot_subs: list[Any] = []
        self._followed = ""
        ex, im = self.executor_ns, self.manager_ns
        self._subs = [
            self._envelope(topic_name(ex, names.EXECUTOR_STATUS.name), names.EXECUTOR_STATUS,
                           "status"),
            self._envelope(topic_name(ex, names.EXECUTOR_EVENTS.name), names.EXECUTOR_EVENTS, "event"),
            self._envelope(topic_name(ex, names.EXECUTOR_RUN_ANSWER.name), names.EXECUTOR_RUN_ANSWER,
                           "answer"),
            self._text(topic_name(im, names.DIALOGUE_UTTERANCE.name), names.DIALOGUE_UTTERANCE,
                       "utterance"),
            self._text(topic_name(im, names.DIALOGUE_REPLY.name), names.DIALOGUE_REPLY, "reply"),
            self._text(topic_name(im, names.DIALOGUE_TEACHING.name), names.DIALOGUE_TEACHING,
                       "teaching"),
        ]
        self._run_pub = self.create_publisher(String, topic_name(ex, names.EXECUTOR_RUN.name),
                                              names.EXECUTOR_RUN.qos.to_profile())
        self._say_pub = self.create_publisher(String, topic_name(im, names.DIALOGUE_UTTERANCE.name),
                                              names.DIALOGUE_UTTERANCE.qos.to_profile())
        self._halt = {
            "halt": self.create_client(Trigger, topic_name(ex, names.EXECUTOR_HALT.name)),
            "halt_subtask": self.create_client(Trigger,
                                               topic_name(ex, names.EXECUTOR_HALT_SUBTASK.name)),
        }
        self._status_topic = topic_name(ex, names.EXECUTOR_STATUS.name)
        self._reply_topic = topic_name(im, names.DIALOGUE_REPLY.name)
        self._presence = self.create_timer(PRESENCE_PERIOD, self._check_presence)
        if self.robot_ns:
            self.follow_robot(self.robot_ns)

    def _value(self, name: str) -> Any:
        return self.get_parameter(name).value

    def _check_presence(self) -> None:
        now = time.time()
        self.items.append(Item("presence", self.count_publishers(self._status_topic), now))
        self.items.append(Item("dialogue_presence", self.count_publishers(self._reply_topic),
                               now))

    # --- subscriptions (spin thread) ----------------------------------------------------------
    def _raw(self, topic: str, endpoint: Any, handle: Any) -> Any:
        """A raw subscription: the CDR bytes go to the recorder (if any), the text to
        ``handle``. The reader keeps up to :data:`READER_DEPTH` messages, so a burst waits for
        the spin thread instead of being dropped."""
        recorder = self.recorder
        qos = endpoint.qos.to_profile()
        qos.depth = max(qos.depth, READER_DEPTH)
        holder: list[Any] = []

        def take(data: bytes) -> None:
            if recorder is not None:
                recorder.record(topic, names.STRING, data)
            handle(deserialize_message(data, String).data)

        def on_message(data: bytes) -> None:
            take(data)
            # drain what else is waiting in this reader: the executor takes one message per
            # wait-set rebuild, which caps a Python spin thread far below a burst's rate
            rcl_sub = holder[0].handle
            for _ in range(DRAIN_MAX):
                with rcl_sub:
                    taken = rcl_sub.take_message(String, True)
                if taken is None:
                    return
                take(taken[0])

        holder.append(self.create_subscription(String, topic, on_message, qos, raw=True))
        return holder[0]

    def _envelope(self, topic: str, endpoint: Any, kind: str) -> Any:
        expected = endpoint.payload
        append = self.items.append

        def on_message(text: str) -> None:
            try:
                message = decode(text, expected)
            except WireError as exc:
                append(Item("malformed", f"{topic}: {exc.reason}", time.time()))
                return
            except Exception as exc:  # noqa: BLE001 - any undecodable input is a banner
                append(Item("malformed", f"{topic}: {type(exc).__name__}", time.time()))
                return
            stamp = time.time()
            for one in unbatch(message):
                append(Item(kind, one, stamp))
            if kind == "status" and not self.robot_ns and message.robot.startswith("/"):
                self.follow_robot(message.robot)

        return self._raw(topic, endpoint, on_message)

    def _text(self, topic: str, endpoint: Any, kind: str) -> Any:
        append = self.items.append

        def on_message(text: str) -> None:
            append(Item(kind, text, time.time()))

        return self._raw(topic, endpoint, on_message)

    def follow_robot(self, robot_ns: str) -> None:
        """Show (and record) the memory and camera of the robot in ``robot_ns``."""
        with self._robot_lock:
            if robot_ns == self._followed:
                return
            self._followed = robot_ns
            for sub in self._robot_subs:
                self.destroy_subscription(sub)
            self._robot_subs = [self._envelope(topic_name(robot_ns, names.MEMORY_SNAPSHOT.name),
                                               names.MEMORY_SNAPSHOT, "memory"),
                                self._raw(topic_name(robot_ns, names.LIBRARY_DESCRIPTION.name),
                                          names.LIBRARY_DESCRIPTION, self._on_description)]
            self.library_source = f"from {robot_ns}/{names.LIBRARY_DESCRIPTION.name}"
            for speech in self.speech_topics:
                self._robot_subs.append(self.create_subscription(
                    String, topic_name(robot_ns, speech), self._on_speech, 10))
            if self.camera_rate > 0:
                from rclpy.qos import qos_profile_sensor_data
                from sensor_msgs.msg import Image

                def on_image(msg: Image) -> None:
                    self.latest_image = msg

                self._robot_subs.append(self.create_subscription(
                    Image, topic_name(robot_ns, "camera/image_raw"), on_image,
                    qos_profile_sensor_data))
        if self.recorder is not None:
            self.recorder.follow_robot(robot_ns)

    def _on_description(self, text: str) -> None:
        """Keep the robot's library description for the editor (a bad one is a banner)."""
        try:
            self.library_description = decode(text, names.LIBRARY_DESCRIPTION.payload)
        except WireError as exc:
            self.items.append(Item("malformed", f"library/description: {exc.reason}",
                                   time.time()))

    def _on_speech(self, msg: String) -> None:
        self.items.append(Item("speech", msg.data, time.time()))

    # --- controls (any thread; rclpy publishers and clients are thread-safe) ----------------
    def run_graph(self, graph: str) -> str:
        """Ask the executor to run ``graph``; the request id (its answer comes as an item).
        :class:`ValueError` when the name is not a valid request."""
        request = RunRequest(request_id=new_request_id("inspector-"), graph=graph,
                             source=self.get_fully_qualified_name())
        self._run_pub.publish(String(data=encode(request)))
        return request.request_id

    def say(self, text: str) -> None:
        """Publish ``text`` as an utterance to the interactive manager; :class:`ValueError`
        when ROS would not carry it whole (a NUL, a lone surrogate)."""
        problem = text_problem(text)
        if problem:
            raise ValueError(f"cannot say that: {problem}")
        self._say_pub.publish(String(data=text))

    def call_halt(self, which: str) -> None:
        """Call ``executor/halt`` or ``executor/halt_subtask``; the response arrives as a
        ``service`` item (an unavailable service too, at once)."""
        client = self._halt[which]
        if not client.service_is_ready():
            self.items.append(Item("service", {"service": which, "success": False,
                                               "message": "the executor's service is not "
                                                          "available"}, time.time()))
            return
        future = client.call_async(Trigger.Request())

        def done(f: Any) -> None:
            result = f.result()
            self.items.append(Item("service", {
                "service": which, "success": bool(result and result.success),
                "message": result.message if result else "no answer"}, time.time()))

        future.add_done_callback(done)

    def close(self) -> None:
        """Finish the recording, if any."""
        if self.recorder is not None:
            self.recorder.close()
