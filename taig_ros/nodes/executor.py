"""executor: runs TAIG graphs against a selected primitive library, as a ROS 2 node.

::

    executor --ros-args -p library:=/pepper -p graph_dir:=config/graphs [-p graph:=NAME]

Parameters:

* ``library`` — where the primitives live: a primitive server's namespace (``/pepper``) or an
  in-process library ``python:module:Class``. May be changed at runtime (``ros2 param set``):
  refused with the reason while a graph runs or for a malformed value, else accepted at once
  (the callback never waits for the server). Until the new server's description arrives, the
  status names the new target with library ``<no library at …>``; a run request waits for it
  (on the dispatcher thread, up to ``call_timeout``) and is refused with the reason ("no
  library description from a primitive server at … yet") if it does not come.
* ``memory`` — memory class for an in-process library (read-only; default DefaultMemory).
* ``graph_dir`` — the directory graphs (nested ``run_ig`` graphs too) are loaded from; or
  ``python:module:function``, a function returning a graph store (``load``, ``exists``,
  ``names``; e.g. ``python:sim_robots.tasks.gpsr.store:gpsr_store``, the GPSR listings layered
  over the task's graphs).
* ``graph`` — a graph to run once the library is ready (read-only; empty for none).
* ``poll_period`` — seconds between condition checks of an empty WHILE (0.001–60).
* ``call_timeout`` — seconds a remote primitive call may take before the run fails (0.01–3600).
* ``max_depth`` — deepest ``run_ig`` nesting (1–256).
* ``startup_timeout`` — how long ``graph`` waits for the library's server (read-only).
* ``heartbeat_period`` — while a graph runs, the status is republished at least this often
  (seconds, read-only), so a watcher can tell a long primitive from a dead executor.
* ``record_dir`` — record every run to ``<record_dir>/<run_id>.mcap`` (read-only; empty: none;
  see :mod:`taig_ros.tools.recording`).

Interfaces (relative names): ``executor/run`` (std_msgs/String: a graph name, or a
``run_request`` envelope), ``executor/run_answer`` (one ``run_answer`` per request: accepted,
or refused with the reason, by request id), ``executor/halt`` (std_srvs/Trigger: stop the whole
run — the running primitive's cancel token fires, on its primitive server too),
``executor/halt_subtask`` (std_srvs/Trigger: halt only the innermost running nested graph; its
parent goes on, as when the child's halt condition holds), ``executor/status`` (latched
``executor_status``), ``executor/events`` (one ``execution_event`` per step; those that queued
up in the outbox go as one ``execution_event_batch``).

A graph is loaded and validated against the selected library before anything runs; a refusal
is answered on ``executor/run_answer`` and published as a status with ``last_outcome: rejected``
and the reason. Threads: the one spinning thread only queues run requests and fires tokens;
a dispatcher thread validates requests and answers them, one graph worker runs graphs, and an
outbox thread encodes and publishes statuses and events. The run subscription keeps all it
receives (KEEP_ALL), so a burst past 1,000 is not overwritten unread while the spinning thread
is busy; past :data:`MAX_QUEUED_REQUESTS` waiting for the dispatcher, a request is refused at
once. Anything unexpected while handling a request (a RecursionError from a hostile graph, say)
becomes a refusal with its reason and a log line; no input ends the process.
"""
from __future__ import annotations

import json
import queue
import threading
import time
from dataclasses import dataclass, field
from typing import Any

from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import ReentrantCallbackGroup
from std_msgs.msg import String
from std_srvs.srv import Trigger

from taig_core import (
    EventKind,
    Executor,
    GraphStore,
    Outcome,
    TaigError,
    ValidationError,
    graph_from_yaml,
    normalize_graph_name,
    validate,
)
from taig_core import ExecutionEvent as CoreEvent
from taig_interfaces_py import (
    EventBatch,
    ExecutionEvent,
    ExecutorStatus,
    RunAnswer,
    RunRequest,
    WireError,
    decode,
    names,
    new_request_id,
)
from taig_ros.nodes.backends import Backend, Backends
from taig_ros.nodes.construction import build
from taig_ros.nodes.parameters import (
    declare_library_parameters,
    double_param,
    int_param,
    node_kwargs,
    string_param,
)
from taig_ros.nodes.recorder import attach_recorder
from taig_ros.runtime import run_node
from taig_ros.transport.endpoints import (
    LeanNode,
    Outbox,
    Rejections,
    envelope_publisher,
    guarded,
    refuse_parameters,
    refuse_trigger,
    reject,
)
from taig_ros.transport.library_description import to_json_value

MAX_QUEUED_REQUESTS = 1000
"""Run requests waiting for the dispatcher; one more is refused at once, with the reason on
``executor/run_answer``, so a flood is answered, never dropped, and holds bounded memory."""
STATUS_NODE_PERIOD = 0.05
"""Node-progress status updates are published at most this often (state changes always)."""


@dataclass
class _Job:
    request: RunRequest
    name: str
    graph: Any
    backend: Backend
    cancelled: threading.Event = field(default_factory=threading.Event)
    executor: Executor | None = None


class ExecutorNode(LeanNode):
    """The executor node (see the module docstring)."""

    def __init__(self, *, node_name: str = "executor", namespace: str | None = None,
                 **node_options: Any) -> None:
        super().__init__(node_name, **node_kwargs(namespace, node_options))
        self.rejections = Rejections()
        self._group = ReentrantCallbackGroup()
        spec = declare_library_parameters(
            self, "directory of graph files (nested run_ig graphs resolve here too)")
        self.declare_parameter("graph", "", string_param(
            "graph to run once the library is ready ('' for none)", read_only=True))
        self.declare_parameter("poll_period", 0.05, double_param(
            "seconds between condition checks of an empty WHILE", 0.001, 60.0))
        self.declare_parameter("call_timeout", 5.0, double_param(
            "seconds a remote primitive call may take", 0.01, 3600.0))
        self.declare_parameter("max_depth", 16, int_param("deepest run_ig nesting", 1, 256))
        self.declare_parameter("startup_timeout", 10.0, double_param(
            "seconds the start-up graph waits for the library server", 0.0, 3600.0,
            read_only=True))
        self.declare_parameter("heartbeat_period", 1.0, double_param(
            "seconds between status republications while a graph runs", 0.05, 60.0,
            read_only=True))
        self.declare_parameter("record_dir", "", string_param(
            "record every run to <record_dir>/<run_id>.mcap (empty: none)", read_only=True))

        self._lock = threading.RLock()
        self._seq = 0
        self._job: _Job | None = None
        self._last: dict[str, Any] = {}
        self._last_node_status = 0.0
        self._current: dict[str, Any] = {}
        self._closing = threading.Event()
        self._jobs: queue.Queue[_Job] = queue.Queue()
        self._requests: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._outbox = Outbox(self, "executor-outbox")
        # A server's description may come while the backend below is chosen, before the status
        # publisher exists: the first status then carries it.
        self._status_ready = False

        self._backends = Backends(self, self.get_parameter("memory").value,
                                  self.get_parameter("call_timeout").value, self._group,
                                  self.rejections)
        self._backend = self._use(self._backends.get(spec))
        self._store = self._make_store(self.get_parameter("graph_dir").value)

        self._status_pub = envelope_publisher(self, names.EXECUTOR_STATUS)
        self._status_ready = True
        self._events_pub = envelope_publisher(self, names.EXECUTOR_EVENTS)
        self._outbox.batch(self._events_pub, EventBatch)  # a flood of steps: a few batches
        self._answer_pub = envelope_publisher(self, names.EXECUTOR_RUN_ANSWER)
        self._run_sub = self.create_subscription(
            String, names.EXECUTOR_RUN.name, self._on_run, _keep_all(names.EXECUTOR_RUN.qos),
            callback_group=self._group)
        self._halt_srv = self.create_service(
            Trigger, names.EXECUTOR_HALT.name,
            guarded(self, "halt", self._on_halt, refuse_trigger), callback_group=self._group)
        self._halt_subtask_srv = self.create_service(
            Trigger, names.EXECUTOR_HALT_SUBTASK.name,
            guarded(self, "halt_subtask", self._on_halt_subtask, refuse_trigger),
            callback_group=self._group)
        self.add_on_set_parameters_callback(
            guarded(self, "parameter change", self._on_set_parameters, refuse_parameters))
        self._publish_status()
        self._heartbeat = self.create_timer(self.get_parameter("heartbeat_period").value,
                                            self._beat, callback_group=self._group)
        self._recorder = attach_recorder(self, self.get_parameter("record_dir").value, self._group)

        self._worker = threading.Thread(target=self._work, name="graph-runner", daemon=True)
        self._worker.start()
        self._dispatcher = threading.Thread(target=self._dispatch, name="run-requests",
                                            daemon=True)
        self._dispatcher.start()
        start_graph = self.get_parameter("graph").value
        if start_graph:
            threading.Thread(target=self._run_at_start, args=(start_graph,), daemon=True,
                             name="start-graph").start()
        self.get_logger().info(f"executor ready: library {self._backend.target}, graphs in "
                               f"{self._store.directory}")

    # --- helpers ---------------------------------------------------------------------------
    @staticmethod
    def _make_store(graph_dir: Any) -> Any:
        if not isinstance(graph_dir, str) or not graph_dir.strip():
            raise TaigError("parameter 'graph_dir' must be a directory path")
        if graph_dir.strip().startswith("python:"):
            store = build(graph_dir.strip(), None, "graph store")
            if not all(callable(getattr(store, op, None)) for op in ("load", "exists", "names")):
                raise TaigError(f"'{graph_dir}' is not a graph store (it needs load(), exists() "
                                "and names())")
            return store
        return GraphStore(graph_dir.strip())

    def _use(self, backend: Backend) -> Backend:
        """Follow ``backend``'s server descriptions (the status names the library served)."""
        client = backend.client
        if client is not None and self._on_description not in client.description_listeners:
            client.description_listeners.append(self._on_description)
        return backend

    def _on_description(self, description: Any) -> None:
        with self._lock:
            if not self._status_ready:
                return
            client = self._backend.client
            if client is not None and client.description is description:
                self._publish_status()

    @property
    def backend(self) -> Backend:
        """The selected library backend."""
        with self._lock:
            return self._backend

    def _beat(self) -> None:
        with self._lock:
            running = self._job is not None
            current = dict(self._current)
        if running:
            self._publish_status(**current)

    def _publish_status(self, **current: Any) -> None:
        with self._lock:
            self._seq += 1
            job = self._job
            self._current = current if job is not None else {}
            backend = self._backend
            state = "idle"
            if job is not None:
                state = "halting" if job.cancelled.is_set() else "running"
            status = ExecutorStatus(
                state=state,
                seq=self._seq,
                robot=backend.target,
                library=backend.library.library_name(),
                graph=job.name if job else None,
                run_id=job.request.request_id if job else None,
                node_index=current.get("node_index") if job else None,
                pid=current.get("pid") if job else None,
                last_run_id=self._last.get("run_id"),
                last_graph=self._last.get("graph"),
                last_outcome=self._last.get("outcome"),
                last_error=self._last.get("error"),
                last_steps=self._last.get("steps", 0),
            )
            self._outbox.put(self._status_pub, status)

    def close(self) -> None:
        """Stop the worker (cancelling a running graph), then shut down in-process libraries
        and memories (their lifecycle ``shutdown()``)."""
        self._closing.set()
        with self._lock:
            job = self._job
        if job is not None:
            job.cancelled.set()
            if job.executor is not None:
                job.executor.cancel()
        self._worker.join(timeout=5.0)
        self._requests.put(None)
        self._dispatcher.join(timeout=2.0)
        self._backends.close()
        self._outbox.close()
        if self._recorder is not None:
            self._recorder.close()

    # --- run requests ----------------------------------------------------------------------
    def _on_run(self, msg: String) -> None:
        # on the spinning thread: queue and return (the dispatcher answers, in order)
        if self._requests.qsize() < MAX_QUEUED_REQUESTS:
            self._requests.put(msg.data)
            return
        text = msg.data
        envelope = text.lstrip().startswith("{")
        request = RunRequest(request_id=_sender_id(text) if envelope else new_request_id("run-"),
                             graph="?" if envelope else (text.strip()[:100] or "?"))
        self._refuse(request, f"too many run requests: {MAX_QUEUED_REQUESTS} are waiting to "
                              "be answered; ask again later")

    def _dispatch(self) -> None:
        while True:
            text = self._requests.get()
            if text is None or self._closing.is_set():
                return
            try:
                request = self._parse_run(text)
                if request is not None:
                    self.submit(request)
            except Exception as exc:  # noqa: BLE001 - no input may end the node
                self.get_logger().error(f"run request failed: {type(exc).__name__}: {exc}")
                self._refuse(RunRequest(request_id=new_request_id("bad-"), graph="?"),
                             f"internal error handling the request: {type(exc).__name__}")

    def _parse_run(self, text: Any) -> RunRequest | None:
        """The request in ``text`` (a name or an envelope); None once refused."""
        stripped = text.strip() if isinstance(text, str) else ""
        if stripped.startswith("{"):
            try:
                return decode(text, RunRequest)
            except WireError as exc:
                reject(self, self.rejections, names.EXECUTOR_RUN.name, exc.reason, text)
                self._refuse(RunRequest(request_id=_sender_id(text), graph="?"),
                             f"invalid run request: {exc.reason}")
                return None
        try:
            name = normalize_graph_name(stripped)
        except TaigError as exc:
            reject(self, self.rejections, names.EXECUTOR_RUN.name, str(exc), text)
            self._refuse(RunRequest(request_id=new_request_id("bad-"), graph="?"),
                         f"invalid graph name: {exc}")
            return None
        return RunRequest(request_id=new_request_id("run-"), graph=name)

    def submit(self, request: RunRequest) -> str | None:
        """Validate and queue ``request``; the refusal reason, or None when it will run.

        Either way the request is answered on ``executor/run_answer``; an unexpected error
        (a hostile graph) is a refusal with its reason, never an exception."""
        try:
            return self._submit(request)
        except Exception as exc:  # noqa: BLE001 - RecursionError, MemoryError...: refuse, live on
            self.get_logger().error(f"checking run request {request.request_id} failed: "
                                    f"{type(exc).__name__}: {exc}")
            with self._lock:
                if self._job is not None and self._job.request is request:
                    self._job = None
            return self._refuse(request, f"the graph could not be checked: "
                                         f"{type(exc).__name__}: {exc}")

    def _submit(self, request: RunRequest) -> str | None:
        backend = self.backend
        if backend.client is not None and backend.client.description is None:
            # just switched to this server, or starting: its latched description may be on
            # its way. Wait for it here (the dispatcher), never in a callback.
            backend.wait_ready(self.get_parameter("call_timeout").value)
        with self._lock:
            if self._job is not None:
                return self._refuse(request, f"busy: graph '{self._job.name}' is running "
                                             "(halt it first)")
            backend = self._backend
            store = self._store
            reason = backend.unavailable_reason()
            if reason:
                return self._refuse(request, reason)
            try:
                if request.graph is not None:
                    name = normalize_graph_name(request.graph)
                    graph = store.load(name)
                else:
                    graph = graph_from_yaml(request.graph_text, source="<run request>")
                    name = graph.name or "inline"
            except TaigError as exc:
                return self._refuse(request, str(exc))
            problems = validate(graph, backend.library, store)
            if problems:
                return self._refuse(request, f"graph '{name}' does not fit library "
                                             f"{backend.library.library_name()} at "
                                             f"{backend.target}: "
                                    + "; ".join(p.message for p in problems))
            job = _Job(request, name, graph, backend)
            self._job = job
            self._publish_status()
        self._outbox.put(self._answer_pub, RunAnswer(
            request_id=request.request_id, accepted=True, graph=name, source=request.source))
        self._jobs.put(job)
        return None

    def _refuse(self, request: RunRequest, reason: str) -> str:
        self.get_logger().warning(f"refused to run {request.graph or 'inline graph'}: {reason}")
        self._outbox.put(self._answer_pub, RunAnswer(
            request_id=request.request_id, accepted=False, graph=request.graph or "inline",
            reason=reason, source=request.source))
        with self._lock:
            self._last = {"run_id": request.request_id, "graph": request.graph,
                          "outcome": Outcome.REJECTED.value, "error": reason, "steps": 0}
            self._publish_status()
        return reason

    def _run_at_start(self, name: str) -> None:
        timeout = self.get_parameter("startup_timeout").value
        reason = self.backend.wait_ready(timeout)
        request = RunRequest(request_id=new_request_id("start-"), graph=name)
        if reason:
            self._refuse(request, reason)
            return
        self.submit(request)

    # --- the worker ------------------------------------------------------------------------
    def _work(self) -> None:
        while not self._closing.is_set():
            try:
                job = self._jobs.get(timeout=0.2)
            except queue.Empty:
                continue
            try:
                self._execute(job)
            except Exception as exc:  # noqa: BLE001 - the worker must survive any run
                self.get_logger().error(f"run of '{job.name}' crashed: {type(exc).__name__}: {exc}")
                self._finish(job, Outcome.FAILED, f"internal error: {type(exc).__name__}: {exc}", 0)

    def _execute(self, job: _Job) -> None:
        backend = job.backend
        if backend.client is not None:
            backend.client.call_timeout = self.get_parameter("call_timeout").value
        seq = [0]

        def observe(event: CoreEvent) -> None:
            if event.kind is EventKind.GRAPH_STARTED and event.depth == 0 and \
                    job.cancelled.is_set():
                executor.cancel()  # a halt that came before the run started
            seq[0] += 1
            self._outbox.put(self._events_pub, _event_maker(job, seq[0], event, backend.target))
            if event.kind is EventKind.NODE_STARTED:
                now = time.monotonic()
                if now - self._last_node_status >= STATUS_NODE_PERIOD:
                    self._last_node_status = now
                    self._publish_status(node_index=event.node_index, pid=event.pid)

        executor = Executor(backend.library, backend.memory, self._store,
                            poll_period=self.get_parameter("poll_period").value,
                            max_depth=self.get_parameter("max_depth").value,
                            observers=[observe])
        job.executor = executor
        if job.cancelled.is_set():
            self._finish(job, Outcome.CANCELLED, "halted before it started", 0)
            return
        self.get_logger().info(f"running '{job.name}' on {backend.target}")
        try:
            result = executor.run(job.graph, job.name)
        except ValidationError as exc:
            self._finish(job, Outcome.REJECTED, str(exc), 0)
            return
        except TaigError as exc:
            self._finish(job, Outcome.FAILED, str(exc), 0)
            return
        error = result.error
        if result.outcome is Outcome.FAILED and not error:
            error = "failed"
        self._finish(job, result.outcome, error, result.steps)

    def _finish(self, job: _Job, outcome: Outcome, error: str | None, steps: int) -> None:
        text = f"'{job.name}' {outcome.value}" + (f": {error}" if error else "") + \
            f" ({steps} steps)"
        if outcome.ok:
            self.get_logger().info(text)
        else:
            self.get_logger().warning(text)
        with self._lock:
            self._last = {"run_id": job.request.request_id, "graph": job.name,
                          "outcome": outcome.value, "error": error, "steps": steps}
            if self._job is job:
                self._job = None
            self._publish_status()

    def _on_halt_subtask(self, request: Trigger.Request,
                         response: Trigger.Response) -> Trigger.Response:
        with self._lock:
            job = self._job
        executor = job.executor if job is not None else None
        halted = executor.halt_subtask("halted by executor/halt_subtask") \
            if executor is not None else None
        response.success = halted is not None
        if job is None:
            response.message = "nothing is running"
        elif halted is None:
            response.message = (f"'{job.name}' runs no nested graph now; executor/halt stops "
                                "the whole run")
        else:
            response.message = f"halting subtask '{halted}' of '{job.name}'"
            self.get_logger().info(response.message)
        return response

    # --- halt ------------------------------------------------------------------------------
    def _on_halt(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        with self._lock:
            job = self._job
            if job is None:
                response.success = False
                response.message = "nothing is running"
                return response
            job.cancelled.set()
            if job.executor is not None:
                job.executor.cancel()
            self._publish_status()
        response.success = True
        response.message = f"halting '{job.name}'"
        self.get_logger().info(response.message)
        return response

    # --- parameters ------------------------------------------------------------------------
    def _on_set_parameters(self, params: list[Any]) -> SetParametersResult:
        changes: dict[str, Any] = {}
        for param in params:
            if param.name in ("library", "graph_dir"):
                with self._lock:
                    running = self._job
                if running is not None:
                    return SetParametersResult(
                        successful=False,
                        reason=f"cannot change {param.name} while graph '{running.name}' runs; "
                               "halt it first (executor/halt)")
            if param.name == "library":
                try:
                    backend = self._backends.get(param.value)  # never waits for its server
                except TaigError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
                changes["library"] = backend
            elif param.name == "graph_dir":
                try:
                    changes["graph_dir"] = self._make_store(param.value)
                except TaigError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
            elif param.name == "call_timeout":
                changes["call_timeout"] = float(param.value)
        with self._lock:
            if self._job is not None and ("library" in changes or "graph_dir" in changes):
                return SetParametersResult(successful=False,
                                           reason="a graph started meanwhile; halt it first")
            if "library" in changes:
                self._backend = self._use(changes["library"])
                waiting = self._backend.unavailable_reason()
                self.get_logger().info(
                    f"library is now {self._backend.target} "
                    f"({self._backend.library.library_name()})"
                    + (f"; runs are refused until it is ready: {waiting}" if waiting else ""))
            if "graph_dir" in changes:
                self._store = changes["graph_dir"]
            if "call_timeout" in changes:
                self._backends.set_call_timeout(changes["call_timeout"])
            if "library" in changes:
                self._publish_status()
        return SetParametersResult(successful=True)


def _keep_all(preset: Any) -> Any:
    """``preset``'s profile keeping every received sample until it is taken (KEEP_ALL). Only
    the reader: publishers keep their keep-last preset, which a KEEP_ALL reader matches."""
    from rclpy.qos import HistoryPolicy

    profile = preset.to_profile()
    profile.history = HistoryPolicy.KEEP_ALL
    return profile


def _sender_id(text: str) -> str:
    """The request id of an envelope that did not decode, when it has a usable one (so the
    sender can match the refusal), else a fresh one."""
    try:
        candidate = json.loads(text)["body"]["request_id"]
        RunRequest(request_id=candidate, graph="?")  # checks the id's form
        return candidate
    except Exception:  # noqa: BLE001 - anything unusable: a fresh id
        return new_request_id("bad-")


def _event_maker(job: _Job, seq: int, event: CoreEvent, robot: str) -> Any:
    """A function that builds the wire event (run on the outbox thread, off the graph's)."""
    def make() -> ExecutionEvent:
        return ExecutionEvent(
            run_id=job.request.request_id, seq=seq, kind=event.kind.value,
            graph=str(event.graph), depth=event.depth, node_index=event.node_index,
            node_type=event.node_type, pid=event.pid,
            args=tuple(to_json_value(a) for a in event.args),
            result=to_json_value(event.result), message=event.message, robot=robot)
    return make


def main(args: list[str] | None = None) -> int:
    """Entry point ``executor``."""
    return run_node(ExecutorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
