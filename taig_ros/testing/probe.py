"""A test-side node that watches and drives the TAIG nodes over their real topics and services.

It uses its own rclpy :class:`~rclpy.context.Context` (and domain id), so it neither needs nor
disturbs the default context of the process it runs in, and spins in a background thread the
way every node does (:class:`~taig_ros.runtime.SpinThread`). Its callbacks never block, so one
thread takes them one at a time, in the order they came: a watched topic's messages are
recorded in their order. Every wait has a timeout.
"""
from __future__ import annotations

import itertools
import threading
import time
from collections.abc import Callable
from typing import Any

from taig_interfaces_py import WireError, decode, encode, names, unbatch
from taig_ros.runtime import SpinThread, configure_environment
from taig_ros.testing.waiting import poll
from taig_ros.transport.endpoints import LeanNode, wait_for_reader

_NUMBERS = itertools.count(1)
"""Probes of one process get node names of their own (rosout warns of a name used twice)."""


class Probe:
    """Drive an executor (namespace ``ns``) and interactive manager, watch robots' ``said``."""

    def __init__(self, domain_id: int, ns: str = "") -> None:
        configure_environment()
        import rclpy
        from rclpy.callback_groups import ReentrantCallbackGroup
        from rclpy.context import Context
        from std_msgs.msg import String

        self.ns = ns.rstrip("/")
        self._String = String
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = LeanNode(f"probe_{next(_NUMBERS)}", context=self.context)
        self.group = ReentrantCallbackGroup()  # for entities a test adds to the probe's node
        self._cond = threading.Condition()
        self.statuses: list[Any] = []
        self.events: list[Any] = []
        self.answers: list[Any] = []
        self.replies: list[str] = []
        self.said: dict[str, list[str]] = {}
        self._subs: list[Any] = []
        self._clients: dict[str, Any] = {}
        self._pubs: dict[str, Any] = {}
        self._watch(f"{self.ns}/{names.EXECUTOR_STATUS.name}", names.EXECUTOR_STATUS,
                    self.statuses)
        self._watch(f"{self.ns}/{names.EXECUTOR_EVENTS.name}", names.EXECUTOR_EVENTS, self.events)
        self._watch(f"{self.ns}/{names.EXECUTOR_RUN_ANSWER.name}", names.EXECUTOR_RUN_ANSWER,
                    self.answers)
        self._text_watch(f"{self.ns}/{names.DIALOGUE_REPLY.name}", self.replies)
        self.spin = SpinThread([self.node], context=self.context)

    # --- watching --------------------------------------------------------------------------
    def _watch(self, topic: str, endpoint: Any, into: list[Any]) -> None:
        def on_message(msg: Any) -> None:
            try:
                message = decode(msg.data, endpoint.payload)
            except WireError:
                return
            with self._cond:
                into.extend(unbatch(message))
                self._cond.notify_all()

        self._subs.append(self.node.create_subscription(
            self._String, topic, on_message, endpoint.qos.to_profile()))

    def watch(self, topic: str, endpoint: Any) -> list[Any]:
        """Collect every envelope of ``endpoint``'s payload type arriving on ``topic`` from
        now on (the list fills as they come)."""
        into: list[Any] = []
        self._watch(topic, endpoint, into)
        return into

    def _text_watch(self, topic: str, into: list[str], qos: Any = None) -> None:
        def on_message(msg: Any) -> None:
            with self._cond:
                into.append(msg.data)
                self._cond.notify_all()

        self._subs.append(self.node.create_subscription(
            self._String, topic, on_message, qos or names.DIALOGUE_REPLY.qos.to_profile()))

    def watch_said(self, robot_ns: str) -> list[str]:
        """Collect what the fake robot in ``robot_ns`` says (its ``said`` topic)."""
        from rclpy.qos import DurabilityPolicy, QoSProfile

        said: list[str] = []
        self.said[robot_ns] = said
        self._text_watch(f"{robot_ns}/said", said,
                         QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        return said

    def wait_for(self, predicate: Callable[[], Any], timeout: float) -> Any:
        """Wait until ``predicate()`` is truthy; its value, or None after ``timeout`` s (asked
        whenever a watched message comes, through the suite's one wait helper)."""
        return poll(predicate, timeout, changed=self._cond)

    def latest_status(self) -> Any:
        with self._cond:
            return self.statuses[-1] if self.statuses else None

    def wait_status(self, predicate: Callable[[Any], bool], timeout: float) -> Any:
        """The first status (in arrival order) from now on... or already latest, matching."""
        def find() -> Any:
            for status in reversed(self.statuses):
                if predicate(status):
                    return status
            return None
        return self.wait_for(find, timeout)

    def wait_outcome(self, run_id: str | None = None, graph: str | None = None,
                     after: Any = None, timeout: float = 20.0) -> Any:
        """The status that ends run ``run_id``, or the next run of ``graph`` after ``after``
        (the token :meth:`run` returned)."""
        after_seq, before_id = after if after is not None else (0, None)

        def ended(status: Any) -> bool:
            if status.last_outcome is None or status.seq <= after_seq:
                return False
            if run_id is not None:
                return status.last_run_id == run_id
            return status.last_run_id != before_id and (graph is None
                                                        or status.last_graph == graph)
        return self.wait_status(ended, timeout)

    def mark(self) -> tuple[int, str | None]:
        """A token for "from now on": the latest status's seq and last run id."""
        status = self.latest_status()
        return (status.seq, status.last_run_id) if status is not None else (0, None)

    # --- driving ---------------------------------------------------------------------------
    def publisher(self, topic: str, qos: Any = None) -> Any:
        if topic not in self._pubs:
            self._pubs[topic] = self.node.create_publisher(
                self._String, topic, qos or names.RELIABLE.to_profile())
        return self._pubs[topic]

    def publish_text(self, topic: str, text: str, wait_match: float = 10.0, qos: Any = None) -> None:
        """Publish ``text`` on ``topic`` once a subscriber is matched."""
        pub = self.publisher(topic, qos)
        wait_for_reader(pub, time.time() + wait_match)
        pub.publish(self._String(data=text))

    def run(self, graph: str) -> tuple[int, str | None]:
        """Ask the executor to run ``graph`` (plain name); a :meth:`mark` token from before."""
        token = self.mark()
        self.publish_text(f"{self.ns}/executor/run", graph)
        return token

    def wait_running(self, graph: str, after: tuple[int, str | None], timeout: float) -> Any:
        """The first status after ``after`` (a :meth:`run` token) with ``graph`` running, or
        None after ``timeout`` s."""
        return self.wait_status(lambda s: s.seq > after[0] and s.state == "running"
                                and s.graph == graph, timeout)

    def start(self, graph: str, timeout: float, each: float = 10.0) -> Any:
        """Ask the executor to run ``graph`` until it runs, again every ``each`` s (a request
        made before the server's description has arrived is refused): its running status, or
        None after ``timeout`` s."""
        running = None

        def begun() -> bool:
            nonlocal running
            running = self.wait_running(graph, self.run(graph), each)
            return running is not None

        poll(begun, timeout, interval=0.01)
        return running

    def run_request(self, request: Any) -> None:
        self.publish_text(f"{self.ns}/executor/run", encode(request))

    def _client(self, srv_type: Any, name: str) -> Any:
        if name not in self._clients:
            self._clients[name] = self.node.create_client(srv_type, name)
        return self._clients[name]

    def call_service(self, srv_type: Any, name: str, request: Any, timeout: float = 10.0) -> Any:
        """Call a service and wait (with timeout) for the response; None on timeout."""
        client = self._client(srv_type, name)
        if not client.wait_for_service(timeout_sec=timeout):
            return None
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(timeout):
            return None
        return future.result()

    def halt(self, timeout: float = 10.0, subtask: bool = False) -> Any:
        """Call ``executor/halt`` (``executor/halt_subtask`` with ``subtask``); the Trigger
        response."""
        from std_srvs.srv import Trigger

        endpoint = names.EXECUTOR_HALT_SUBTASK if subtask else names.EXECUTOR_HALT
        return self.call_service(Trigger, f"{self.ns}/{endpoint.name}", Trigger.Request(),
                                 timeout)

    def set_parameter(self, node: str, name: str, value: Any, timeout: float = 15.0) -> Any:
        """Set one parameter through the node's SetParameters service (as ``ros2 param set``)."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter

        request = SetParameters.Request()
        request.parameters = [Parameter(name, value=value).to_parameter_msg()]
        response = self.call_service(SetParameters, f"{node}/set_parameters", request, timeout)
        return None if response is None else response.results[0]

    def say(self, text: str, timeout: float = 15.0, replies: int = 1) -> list[str] | None:
        """Publish an utterance; the next ``replies`` replies (None on timeout)."""
        with self._cond:
            start = len(self.replies)
        self.publish_text(f"{self.ns}/dialogue/utterance", text)
        got = self.wait_for(lambda: len(self.replies) >= start + replies, timeout)
        if not got:
            return None
        with self._cond:
            return self.replies[start:start + replies]

    def close(self) -> None:
        self.spin.stop()
        self.node.destroy_node()
        self.context.try_shutdown()
