"""interactive_manager: the thesis's Interactive Manager as a ROS 2 node.

::

    interactive_manager --ros-args -p library:=/pepper -p graph_dir:=config/graphs

Subscribes ``dialogue/utterance`` and publishes ``dialogue/reply`` (std_msgs/String, plain
text, relative names so a namespace applies). Utterances are matched against the selected
library — a primitive server's, remotely where its match functions are not regexes — by
``taig_core.InteractiveManager``. Learned graphs are saved in ``graph_dir`` (give the executor
the same directory). Graphs are not run here: "run X" sends a run request to the executor node
(``executor/run``), replies "Running X." at once and again when the run ends (completed,
halted, stopped, failed or refused); "stop" calls ``executor/halt``. Single primitives asked
for in the WAITING state run directly on the library (a remote call for a server's library).

Parameters: ``library`` (``/ns`` or ``python:module:Class``; changeable at runtime, taken at
once — until a new server's description arrives, an utterance waits ``call_timeout`` for it and
is then answered "I cannot reach my primitive library yet: …"), ``memory`` (for a python:
library; read-only), ``graph_dir``, ``phrases`` (a Builder Phrases YAML file, read-only; '' for
the defaults), ``executor`` (namespace of the executor node; '' = this node's namespace),
``call_timeout`` (seconds per remote call and for the executor to acknowledge a run),
``run_timeout`` (longest a run is waited for), ``executor_timeout`` (how long a running
executor may be silent — the executor republishes its status every ``heartbeat_period`` —
before the run is given up as lost).

Utterances are handled one at a time, in order, and never wait for a run: while a graph runs,
"stop" halts it and anything else is answered with "I am busy running X". Every utterance gets
exactly one reply, in order (a burst of 1,000 is held: the topic keeps 1,000, and each
utterance is queued). Replies are published, under one lock, in the order they were made. An
utterance whose handling raises (a graph nested too deeply, say) is answered with the reason
and logged; the node lives on. The executor's answer to a run request (``executor/run_answer``)
ends a refused run at once, by request id.

Threads: a turn waits for its remote answers (a match, a primitive call, a server's first
description, the executor) without blocking the node's other callbacks (status, "stop",
parameters), and utterances that come during a turn are taken, in order, once it ends. An utterance
taken by an executor no relay spins is refused loudly. How, and what it costs:
docs/decisions/threading.md.

**In the robot process** (``primitive_server --ros-args -p dialogue:=true``, see
:mod:`taig_ros.nodes.primitive_server`) this node is built beside the robot's server, with the
server's ``dialogue.<name>`` parameters as its own (:data:`HOSTED_PARAMETERS`), and a
``library`` naming that server's namespace uses the server's own library and memory (no DDS
hop; the primitive runs off the spinning thread), so an utterance costs one round trip between
processes instead of two.

A "stop" that comes while a turn runs a primitive said in dialogue ("sleep 60") fires that
call's cancel token at once (:meth:`~taig_core.InteractiveManager.stop_direct_call`): a hosted
primitive's token fires in this process, and a remote call sends its cancel to the server, as
a halted graph's call does. The reply, "Stopping ...", is said after the turn's, in order.
"""
from __future__ import annotations

import queue
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import ReentrantCallbackGroup
from std_msgs.msg import String
from std_srvs.srv import Trigger

from taig_core import (
    BuilderPhrases,
    InteractiveManager,
    Outcome,
    RunResult,
    TaigError,
    normalize_utterance,
)
from taig_interfaces_py import ExecutorStatus, RunAnswer, RunRequest, names, new_request_id
from taig_ros.nodes.backends import Backends
from taig_ros.nodes.parameters import (
    declare_library_parameters,
    double_param,
    node_kwargs,
    string_param,
)
from taig_ros.nodes.teaching import TeachingPublisher
from taig_ros.runtime import NotSpinning, on_spinning_thread, run_node, wait_until
from taig_ros.transport.endpoints import (
    LeanNode,
    Rejections,
    envelope_subscription,
    guarded,
    publish,
    refuse_parameters,
    reject,
    short,
)
from taig_ros.transport.plain_text import text_problem, text_subscription
from taig_ros.transport.remote_library import normalize_namespace, valid_namespace

HOSTED_PARAMETERS: dict[str, type] = {
    "library": str, "memory": str, "graph_dir": str, "phrases": str, "executor": str,
    "call_timeout": float, "run_timeout": float, "executor_timeout": float}
"""This node's parameters and their types: a robot process hosting it takes them as
``dialogue.<name>`` (:func:`hosted_parameters`)."""
MAX_UTTERANCE = 2000
"""Longest utterance accepted (characters)."""
REPLY_READER_WAIT = 1.0
"""Seconds a reply waits for a first subscriber of dialogue/reply."""


def _unreadable(text: Any) -> str | None:
    """Why ``text`` cannot be an utterance, or None."""
    if not isinstance(text, str):
        return "not text"
    if len(text) > MAX_UTTERANCE:
        return f"{len(text)} characters is longer than the {MAX_UTTERANCE} accepted"
    problem = text_problem(text)  # a NUL: the sentence would otherwise be heard cut short
    if problem:
        return problem
    if any((ord(c) < 32 and c not in "\t\n\r") or ord(c) == 127 for c in text):
        return "it contains control characters"
    return None


def hosted_parameters(values: dict[str, Any]) -> list[Any]:
    """``values`` (name -> value, given as ``dialogue.<name>``) as this node's parameter
    overrides, each of its declared type (``3`` for a float is 3.0); TaigError naming the
    parameter otherwise."""
    from rclpy.parameter import Parameter

    overrides = []
    for name, value in values.items():
        kind = HOSTED_PARAMETERS[name]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise TaigError(f"parameter 'dialogue.{name}' must be a {kind.__name__}, got "
                            f"{value!r}")
        overrides.append(Parameter(name, value=value))
    return overrides


@dataclass(frozen=True)
class _Answered:
    """An utterance already answered when it came (a "stop" that stopped the turn's primitive):
    its reply waits for its turn, so replies stay in order."""

    reply: str


@dataclass
class _ActiveRun:
    request: RunRequest
    name: str
    accepted: bool = False
    seen_seq: int = -1
    heard: float = field(default_factory=time.monotonic)
    timers: list[threading.Timer] = field(default_factory=list)


class ExecutorRunner:
    """The Interactive Manager's :class:`taig_core.GraphRunner`: runs graphs on the executor node.

    :meth:`run` does not wait for the run: it sends the request, returns "Running X." and the
    outcome is said when the executor's status reports the run's end (or a timer says the
    executor never acknowledged it, or the run outlasted ``run_timeout``). Meanwhile the
    dialogue stays responsive, so "stop" can halt the run.
    """

    def __init__(self, node: InteractiveManagerNode) -> None:
        self.node = node
        self._active: _ActiveRun | None = None
        self._lock = threading.Lock()

    @property
    def active_name(self) -> str | None:
        """The graph this manager is running, or None."""
        with self._lock:
            return self._active.name if self._active is not None else None

    def run(self, name: str) -> str:
        node = self.node
        im = node.im
        timeout = node.get_parameter("call_timeout").value
        if not wait_until(lambda: node.run_publisher.get_subscription_count() > 0
                          or node.closing.is_set(), timeout) or node.closing.is_set():
            return (im.p.reply("exec_graph_fail", prim_id=name)
                    + f" (no executor listens on {node.run_publisher.topic_name})")
        request = RunRequest(request_id=new_request_id("im-"), graph=name,
                             source=node.get_fully_qualified_name())
        run = _ActiveRun(request, name)
        with self._lock:
            if self._active is not None:
                return im.p.reply("busy_running", name=self._active.name)
            self._active = run
        ack = threading.Timer(timeout, self._not_acknowledged, args=(run, timeout))
        limit = threading.Timer(node.get_parameter("run_timeout").value, self._too_long, args=(run,))
        for timer in (ack, limit):
            timer.daemon = True
            run.timers.append(timer)
            timer.start()
        publish(node.run_publisher, request)
        return f"Running {name}."

    def _end(self, run: _ActiveRun, reply: str) -> None:
        with self._lock:
            if self._active is not run:
                return
            self._active = None
        for timer in run.timers:
            timer.cancel()
        self.node.say(reply)

    def _not_acknowledged(self, run: _ActiveRun, timeout: float) -> None:
        if not run.accepted:
            self._end(run, self.node.im.p.reply("exec_graph_fail", prim_id=run.name)
                      + f" (the executor did not acknowledge the run within {timeout:.1f} s)")

    def _too_long(self, run: _ActiveRun) -> None:
        self._end(run, f"I stopped waiting for {run.name}; it may still be running.")

    def on_answer(self, answer: RunAnswer) -> None:
        """The executor's answer to a run request: a refusal ends the active run at once."""
        with self._lock:
            run = self._active
        if run is None or answer.request_id != run.request.request_id:
            return
        run.accepted = True
        run.heard = time.monotonic()
        if not answer.accepted:
            self._end(run, self.node.im.p.reply("exec_graph_fail", prim_id=run.name)
                      + f" ({answer.reason})")

    def on_status(self, status: ExecutorStatus) -> None:
        """Follow the executor's status: acknowledgement and end of the active run."""
        with self._lock:
            run = self._active
        if run is None:
            return
        run_id = run.request.request_id
        run.heard = time.monotonic()
        if run.accepted and status.seq < run.seen_seq:
            self._end(run, self.node.im.p.reply("exec_graph_fail", prim_id=run.name)
                      + " (the executor restarted while it ran)")
            return
        run.seen_seq = max(run.seen_seq, status.seq)
        if status.run_id == run_id:
            run.accepted = True
        if status.last_run_id == run_id and status.run_id != run_id:
            run.accepted = True
            im = self.node.im
            if status.last_outcome == Outcome.REJECTED:
                reply = im.p.reply("exec_graph_fail", prim_id=run.name) + f" ({status.last_error})"
            else:
                reply = im.describe_result(run.name, RunResult(
                    Outcome(status.last_outcome), run.name, status.last_steps, status.last_error))
            self._end(run, reply)

    def stop(self) -> bool:
        status = self.node.latest_status
        if self.active_name is None and (status is None or status.state == "idle"):
            return False
        if not self.node.halt_client.service_is_ready():
            self.abandon("the executor's halt service does not answer")
            return True
        self.node.halt_client.call_async(Trigger.Request())
        return True

    def abandon(self, reason: str) -> None:
        """Stop following the active run (the executor is gone) and say why."""
        with self._lock:
            run = self._active
        if run is not None:
            self._end(run, self.node.im.p.reply("exec_graph_fail", prim_id=run.name)
                      + f" ({reason})")

    def check_executor(self) -> None:
        """Give up on the active run when no executor listens any more, or when a running
        executor has been silent (no status, not even its heartbeat) for ``executor_timeout``."""
        with self._lock:
            run = self._active
        if run is None:
            return
        if self.node.run_publisher.get_subscription_count() == 0:
            self.abandon("the executor went away")
            return
        silent = time.monotonic() - run.heard
        limit = self.node.get_parameter("executor_timeout").value
        if run.accepted and silent > limit:
            self.abandon(f"the executor has not been heard from for {silent:.0f} s")


class InteractiveManagerNode(LeanNode):
    """The interactive manager node (see the module docstring)."""

    def __init__(self, *, node_name: str = "interactive_manager", namespace: str | None = None,
                 hosted: Iterable[Any] = (), **node_options: Any) -> None:
        super().__init__(node_name, **node_kwargs(namespace, node_options))
        self.rejections = Rejections()
        self.closing = threading.Event()
        self._group = ReentrantCallbackGroup()
        spec = declare_library_parameters(
            self, "directory learned graphs are saved to (the executor's graph_dir)")
        self.declare_parameter("phrases", "", string_param(
            "Builder Phrases YAML file ('' for the defaults)", read_only=True))
        self.declare_parameter("executor", "", string_param(
            "namespace of the executor node ('' = this node's namespace)", read_only=True))
        self.declare_parameter("call_timeout", 5.0, double_param(
            "seconds per remote call, and for the executor to acknowledge a run", 0.01, 3600.0))
        self.declare_parameter("run_timeout", 3600.0, double_param(
            "longest a run is waited for (seconds)", 0.1, 86400.0))
        self.declare_parameter("executor_timeout", 5.0, double_param(
            "seconds a running executor may be silent before the run is given up", 0.5, 3600.0))

        graph_dir = self.get_parameter("graph_dir").value
        if not graph_dir.strip():
            raise TaigError("parameter 'graph_dir' must be a directory path")
        phrases_file = self.get_parameter("phrases").value
        phrases = BuilderPhrases.from_yaml(phrases_file) if phrases_file else BuilderPhrases()
        executor_ns = self.get_parameter("executor").value.strip()
        if executor_ns and not valid_namespace(normalize_namespace(executor_ns)):
            raise TaigError(f"parameter 'executor': '{executor_ns}' is not a namespace")

        def topic(endpoint: Any) -> str:
            if not executor_ns:
                return endpoint.name
            return endpoint.resolve(normalize_namespace(executor_ns).rstrip("/"))

        self._backends = Backends(self, self.get_parameter("memory").value,
                                  self.get_parameter("call_timeout").value, self._group,
                                  self.rejections, hosted)
        backend = self._backends.get(spec)
        self.runner = ExecutorRunner(self)
        self.im = InteractiveManager(backend.library, backend.memory, phrases,
                                     ig_dir=graph_dir.strip(), runner=self.runner)
        self.backend = backend
        self.latest_status: ExecutorStatus | None = None

        self._reply_pub = self.create_publisher(String, names.DIALOGUE_REPLY.name,
                                                names.DIALOGUE_REPLY.qos.to_profile())
        self._teaching = TeachingPublisher(self)  # dialogue/teaching: the graph being taught
        self.run_publisher = self.create_publisher(String, topic(names.EXECUTOR_RUN),
                                                   names.EXECUTOR_RUN.qos.to_profile())
        self.halt_client = self.create_client(Trigger, topic(names.EXECUTOR_HALT),
                                              callback_group=self._group)
        self._status_sub = envelope_subscription(self, names.EXECUTOR_STATUS, self._on_status,
                                                 self.rejections, self._group,
                                                 topic(names.EXECUTOR_STATUS))
        self._answer_sub = envelope_subscription(self, names.EXECUTOR_RUN_ANSWER,
                                                 self.runner.on_answer, self.rejections,
                                                 self._group, topic(names.EXECUTOR_RUN_ANSWER))
        self._reply_lock = threading.Lock()
        # The spinning thread queues utterances; turns are taken in order under _turn.
        self._utterances: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._turn = threading.Lock()
        # whole texts: rclpy's own conversion would cut an utterance at a NUL, unseen
        self._utterance_sub = text_subscription(
            self, names.DIALOGUE_UTTERANCE.name, self._queue_utterance,
            names.DIALOGUE_UTTERANCE.qos.to_profile(), callback_group=self._group)
        self.add_on_set_parameters_callback(
            guarded(self, "parameter change", self._on_set_parameters, refuse_parameters))
        self._watchdog = self.create_timer(1.0, self.runner.check_executor,
                                           callback_group=self._group)
        self.get_logger().info(f"interactive manager ready: library {backend.target}, graphs in "
                               f"{graph_dir}")

    # --- dialogue --------------------------------------------------------------------------
    def say(self, text: str) -> None:
        """Publish one reply, in order with the others (waiting up to ``REPLY_READER_WAIT`` for
        a listener only when nobody is subscribed yet, as a just-started speech front end may
        not have matched)."""
        publisher = self._reply_pub
        if publisher.get_subscription_count() == 0:  # outside the lock: this wait may spin
            wait_until(lambda: publisher.get_subscription_count() > 0, REPLY_READER_WAIT)
        with self._reply_lock:
            publisher.publish(String(data=text))

    def _queue_utterance(self, text: str) -> None:
        # on the spinning thread: queue; a turn already being taken will take this one too
        if not on_spinning_thread():
            raise NotSpinning("the interactive manager's utterance was not taken by taig_ros's "
                              "spinning relay (spin it with taig_ros.runtime)")
        answered = self._stop_turn_call(text) if self._turn.locked() else None
        self._utterances.put(answered or text)
        if self._turn.locked():  # after the put: a taker that just ended sees the item
            return
        self._take_turns()  # here: its waits spin the node (runtime.wait_until)

    def _stop_turn_call(self, text: Any) -> _Answered | None:
        """During a turn: a "stop" fires the token of the primitive the turn runs, hosted or
        remote (the turn cannot take the utterance before its primitive ends; a remote call
        then cancels on its server); its reply, or None."""
        if not isinstance(text, str) or not self.im.p.match("stop", normalize_utterance(text)):
            return None
        stopping = self.im.stop_direct_call()
        return None if stopping is None else _Answered(stopping)

    def _take_turns(self) -> None:
        """Handle queued utterances in order until none is left (one taker at a time)."""
        while not self._utterances.empty() and self._turn.acquire(blocking=False):
            try:
                while not self.closing.is_set():
                    try:
                        text = self._utterances.get_nowait()
                    except queue.Empty:
                        break
                    self._on_utterance(text)
            finally:
                self._turn.release()
            # an utterance queued after our last look, by a thread that saw us taking turns,
            # is taken by the next round

    def _on_utterance(self, text: Any) -> None:
        # on the turn's thread: one at a time, in order; never blocks for a run
        if isinstance(text, _Answered):
            self.say(text.reply)
            return
        try:
            self._hear(text)
        except Exception as exc:  # noqa: BLE001 - no utterance may end the node
            self.get_logger().error(f"handling utterance {short(text)!r} failed: "
                                    f"{type(exc).__name__}: {short(str(exc))}")
            self.say(f"Sorry, I could not handle that: {type(exc).__name__}: "
                     f"{short(str(exc), 200)}")

    def _hear(self, text: Any) -> None:
        problem = _unreadable(text)
        if problem:
            reject(self, self.rejections, names.DIALOGUE_UTTERANCE.name, problem, text)
            self.say(f"Sorry, I cannot read that: {problem}.")
            return
        running = self.runner.active_name
        if running is not None:
            if self.im.p.match("stop", normalize_utterance(text)):
                self.runner.stop()
                self.say(self.im.p.reply("stopping", name=running))
            else:
                self.say(self.im.p.reply("busy_running", name=running))
            return
        backend = self.backend
        if backend.remote and backend.client.description is None:
            # Before the server's description arrives no primitive can match: wait for it
            # (bounded) rather than answer "I don't understand".
            problem = backend.wait_ready(self.get_parameter("call_timeout").value)
            if problem:
                self.say(f"I cannot reach my primitive library yet: {problem}.")
                return
        reply = self.im.parse_input_text(text)
        self.get_logger().debug(f"heard {short(text)!r}, replied {short(reply)!r}")
        self.say(reply)
        self._teaching.update(self.im)

    def _on_status(self, status: ExecutorStatus) -> None:
        self.latest_status = status
        self.runner.on_status(status)

    def close(self) -> None:
        """End the turn being taken; shut down in-process libraries and memories."""
        self.closing.set()
        self._backends.close()

    # --- parameters ------------------------------------------------------------------------
    def _on_set_parameters(self, params: list[Any]) -> SetParametersResult:
        for param in params:
            if param.name == "library":
                try:
                    backend = self._backends.get(param.value)  # never waits for its server
                except TaigError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
                self.backend = backend
                self.im.set_library(backend.library)
                self.im.set_memory(backend.memory)
            elif param.name == "graph_dir":
                if not isinstance(param.value, str) or not param.value.strip():
                    return SetParametersResult(successful=False,
                                               reason="graph_dir must be a directory path")
                self.im.ig_dir = param.value.strip()
            elif param.name == "call_timeout":
                self._backends.set_call_timeout(param.value)
        return SetParametersResult(successful=True)


def main(args: list[str] | None = None) -> int:
    """Entry point ``interactive_manager``."""
    return run_node(InteractiveManagerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
