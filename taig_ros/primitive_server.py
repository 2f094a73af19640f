"""primitive_server: one robot's primitive library and memory, served over ROS 2.

::

    primitive_server --ros-args -r __ns:=/pepper -p library:=module:Class [-p memory:=module:Class]

Parameters (read-only; set at start):

* ``library`` — the library class (``module:Class``), required.
* ``memory`` — the memory class (default ``taig_core:DefaultMemory``).

Lifecycle (:mod:`taig_core.lifecycle`): once both are built, the memory's and then the
library's ``setup(context)`` run with ``context.node`` = this node (so a memory subscribes to
the robot's topics on it), before the description is published; :meth:`PrimitiveServer.close`
runs their ``shutdown()`` in reverse order when the node exits. A setup that raises stops the
server from starting, after what was set up is shut down again. (A constructor with a ``node``
parameter still gets ``node=<this node>``, for older classes.)

Interfaces (relative, so the namespace applies — see :mod:`taig_interfaces_py.names`):
``library/description`` (latched), ``library/call`` → ``library/result``, and
``library/match`` → ``library/match_result``. A primitive that raises, an unknown pid, a wrong
argument count or a request already past its deadline is answered with an error result; the
server stays up.

Answers are addressed: a request's ``reply_to`` (the caller's name) sends its answer on the
caller's own ``library/result/<reply_to>`` (``library/match_result/<reply_to>``), whose
publisher the spinning thread creates when the caller first asks and destroys once its reader
has been gone for ``REPLY_IDLE`` s; so a client wakes only for its own answers. At most
``MAX_REPLY_TOPICS`` callers are served at once; a request from one more is logged and not run.
Dropped: one shared result topic that every client in the namespace (executor, interactive
manager, tools) woke up for and decoded — under CPU load, each of those wake-ups delayed the
caller's own. Requests without ``reply_to`` are answered on the shared topic.

Threads: the thread that takes a call from DDS decodes and registers it, hands the spinning
on (:func:`~taig_ros.runtime.detach`: a standby thread spins the node from then on) and runs
the primitive and publishes its result itself, with no hand-off on the way. A long primitive
holds one thread and never the others, so a condition polled while a 60 s action runs is
answered at once. Outside a relay spinner (an executor of a test's own) calls go to a
:class:`~taig_ros.runtime.WorkerPool`; when every thread is busy, a call is refused with the
reason. Measured for issue 14 (ros_bench's proxied call, alternating runs on this shared
2-core machine): running calls on the spinning thread without detaching at all gave the same
medians, quiet (0.93–0.95 against 0.96–1.01 ms) and with two CPU-bound processes (1.09–1.20
against 1.10–1.47 ms), so handing the spinning on costs a call nothing measurable and keeps
long primitives from blocking the node.

Cancel: each call gets a :class:`taig_core.CancelToken`, handed to a primitive that declares a
keyword-only ``token`` and made current (:func:`taig_core.current_token`) for one that asks.
It fires when the caller sends ``op: cancel`` for the call (halt, cancel, timeout) or when the
call's deadline has passed (its caller gave up or died).

A server in the same namespace as another one logs an error naming both instances; calls
addressed to the other instance (``server_instance``) are not run here.
"""
from __future__ import annotations

import threading
import time
import uuid
from typing import Any

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node

from taig_core import CancelToken, LifecycleError, TaigError, queued_graph
from taig_core.cancel import CANCELLED, reset_current, set_current
from taig_core.lifecycle import Lifecycles
from taig_interfaces_py import (
    LibraryDescription,
    PrimitiveCall,
    PrimitiveResult,
    TextMatchRequest,
    TextMatchResult,
    names,
)

from .construction import build, build_library, setup_context
from .endpoints import (
    Rejections,
    envelope_publisher,
    envelope_subscription,
    publish,
    wait_for_reader,
)
from .library_description import describe_library, to_json_value
from .memory_snapshot import MemorySnapshotPublisher
from .parameters import DEFAULT_MEMORY, node_kwargs, string_param
from .runtime import PoolFull, WorkerPool, detach, hand_over

DEADLINE_CHECK = 0.25
"""How often (s) running calls are checked for a passed deadline (and idle reply topics)."""
REPLY_IDLE = 10.0
"""Seconds a caller's reply topic stays after its reader is gone and its last answer is sent."""
MAX_REPLY_TOPICS = 256
"""Most callers with their own reply topic at once."""


class _Reply:
    """A caller's reply publisher, the requests it still has to answer, and when it was used."""

    __slots__ = ("publisher", "pending", "used")

    def __init__(self, publisher: Any) -> None:
        self.publisher = publisher
        self.pending = 0
        self.used = time.monotonic()


class PrimitiveServer(Node):
    """A node serving one library and one memory (both built with this node when they ask)."""

    def __init__(self, library: Any = None, memory: Any = None, *, node_name: str = "primitive_server",
                 namespace: str | None = None, **node_options: Any) -> None:
        super().__init__(node_name, **node_kwargs(namespace, node_options))
        self.rejections = Rejections()
        self.declare_parameter("library", "", string_param(
            "primitive library class, module:Class", read_only=True))
        self.declare_parameter("memory", DEFAULT_MEMORY, string_param(
            "memory class, module:Class (its setup(context) gets this node)",
            read_only=True))
        if library is None:
            spec = self.get_parameter("library").value
            if not spec:
                raise TaigError("parameter 'library' is required (module:Class of a primitive "
                                "library), e.g. -p library:=taig_core:ExamplePrimitiveLibrary")
            library = build_library(spec, self)
        if memory is None:
            memory = build(self.get_parameter("memory").value, self, "memory")
        self.library = library
        self.memory = memory
        self._lifecycles = Lifecycles()
        self._lifecycles.setup((memory, library), setup_context(self))
        self.instance_id = uuid.uuid4().hex
        self.description = describe_library(library, memory, self.get_fully_qualified_name(),
                                            self.instance_id)
        self.workers = WorkerPool("primitive")
        self._running: dict[str, tuple[CancelToken, float]] = {}
        self._running_lock = threading.Lock()
        self._others: set[str] = set()
        self._misaddressed = 0
        self._description_pub = envelope_publisher(self, names.LIBRARY_DESCRIPTION)
        self._result_pub = envelope_publisher(self, names.LIBRARY_RESULT)
        self._match_result_pub = envelope_publisher(self, names.LIBRARY_MATCH_RESULT)
        self._replies: dict[tuple[str, str], _Reply] = {}  # (endpoint name, reply_to)
        self._replies_lock = threading.RLock()  # _reply_for drops idle replies when full
        self._reply_refusals = 0
        calls = ReentrantCallbackGroup()  # detached calls run on while new ones arrive
        self._subs = [
            envelope_subscription(self, names.LIBRARY_CALL, self._on_call, self.rejections,
                                  calls),
            envelope_subscription(self, names.LIBRARY_MATCH, self._on_match, self.rejections,
                                  calls),
            envelope_subscription(self, names.LIBRARY_DESCRIPTION, self._on_description,
                                  self.rejections),
        ]
        self._deadline_timer = self.create_timer(DEADLINE_CHECK, self._expire)
        self._snapshots = MemorySnapshotPublisher(self, memory)  # memory/snapshot, throttled
        publish(self._description_pub, self.description)
        self.get_logger().info(
            f"serving {self.description.library} ({len(self.description.primitives)} primitives) "
            f"with memory {self.description.memory}")

    def close(self) -> None:
        """Cancel running calls, then shut down the library and the memory (their
        ``shutdown()``) before the node goes; a failing shutdown is logged, the other still
        runs."""
        with self._running_lock:
            tokens = [token for token, _ in self._running.values()]
        for token in tokens:
            token.cancel(CANCELLED, "the primitive server is shutting down")
        self.workers.close()
        try:
            self._lifecycles.shutdown()
        except LifecycleError as exc:  # shutting down: report and go on
            self.get_logger().warning(str(exc))

    # --- other servers in this namespace ---------------------------------------------------
    def _on_description(self, description: LibraryDescription) -> None:
        if description.instance_id == self.instance_id or description.instance_id in self._others:
            return
        self._others.add(description.instance_id)
        self.get_logger().error(
            f"another primitive server serves this namespace: {description.server} (instance "
            f"{description.instance_id[:8]}, library {description.library}); this is instance "
            f"{self.instance_id[:8]}. Clients call only the instance they follow, but stop one "
            "of the two")

    # --- calls (on the spinning thread until detached: never blocks before) ----------------
    def _on_call(self, call: PrimitiveCall) -> None:
        if call.server_instance and call.server_instance != self.instance_id:
            self._misaddressed += 1
            if self._misaddressed in (1, 10, 100) or self._misaddressed % 1000 == 0:
                self.get_logger().warning(
                    f"ignored {self._misaddressed} call(s) addressed to another server instance "
                    f"({call.server_instance[:8]}) in this namespace")
            return
        if call.op == "cancel":
            with self._running_lock:
                entry = self._running.get(call.request_id)
            if entry is not None:
                entry[0].cancel(CANCELLED, "cancelled by its caller")
            return
        reply = self._reply_for(names.LIBRARY_RESULT, call.reply_to)
        if reply is None:
            return
        started = time.time()
        if started > call.deadline:
            self._answer(reply, PrimitiveResult(
                request_id=call.request_id, ok=False, pid=call.pid,
                error=f"request arrived {started - call.deadline:.3f} s after its deadline; "
                      "not run", server_instance=self.instance_id), call.deadline)
            return
        token = CancelToken()
        with self._running_lock:
            self._running[call.request_id] = (token, call.deadline)
        if detach():
            self._serve(call, token, started, reply)
            return
        try:
            self.workers.submit(lambda: self._serve(call, token, started, reply))
            hand_over()
        except PoolFull as exc:
            with self._running_lock:
                self._running.pop(call.request_id, None)
            self.get_logger().error(f"refused primitive '{call.pid}': {exc}")
            self._answer(reply, PrimitiveResult(
                request_id=call.request_id, ok=False, pid=call.pid,
                error=f"the primitive server is busy: {exc}; not run",
                server_instance=self.instance_id), call.deadline)

    def _expire(self) -> None:
        """Fire the tokens of calls whose deadline has passed (their callers gave up); drop
        reply topics whose caller has gone."""
        now = time.time()
        with self._running_lock:
            late = [token for token, deadline in self._running.values() if deadline < now]
        for token in late:
            token.cancel(CANCELLED, "its deadline passed")
        self._drop_idle_replies(time.monotonic() - REPLY_IDLE)

    # --- reply topics (created and destroyed on the spinning thread) -----------------------
    def _reply_for(self, endpoint: Any, reply_to: str) -> _Reply | None:
        """The reply publisher for one more answer to ``reply_to``; None when refused."""
        if not reply_to:
            publisher = (self._result_pub if endpoint is names.LIBRARY_RESULT
                         else self._match_result_pub)
            shared = _Reply(publisher)
            shared.pending = 1
            return shared
        key = (endpoint.name, reply_to)
        with self._replies_lock:
            reply = self._replies.get(key)
            if reply is None and len(self._replies) >= MAX_REPLY_TOPICS:
                self._drop_idle_replies(time.monotonic() - 1.0)
            if reply is None and len(self._replies) >= MAX_REPLY_TOPICS:
                self._reply_refusals += 1
                if self._reply_refusals in (1, 10, 100) or self._reply_refusals % 1000 == 0:
                    self.get_logger().error(
                        f"refused {self._reply_refusals} request(s): {MAX_REPLY_TOPICS} callers "
                        f"already have a reply topic (this one is {reply_to!r})")
                return None
            if reply is None:
                topic = names.reply_topic(endpoint, self.get_namespace(), reply_to)
                reply = self._replies[key] = _Reply(envelope_publisher(self, endpoint, topic))
            reply.pending += 1
            reply.used = time.monotonic()
            return reply

    def _drop_idle_replies(self, idle_since: float) -> None:
        with self._replies_lock:
            idle = [key for key, reply in self._replies.items()
                    if reply.pending == 0 and reply.used < idle_since
                    and reply.publisher.get_subscription_count() == 0]
            dropped = [self._replies.pop(key).publisher for key in idle]
        for publisher in dropped:
            self.destroy_publisher(publisher)

    # --- calls (detached, or on a worker) --------------------------------------------------
    def _serve(self, call: PrimitiveCall, token: CancelToken, started: float,
               reply: _Reply) -> None:
        try:
            ok, value, error = self._execute(call, token)
        except Exception as exc:  # noqa: BLE001 - every call gets an answer
            ok, value, error = False, None, f"internal error: {type(exc).__name__}: {exc}"
        finally:
            with self._running_lock:
                self._running.pop(call.request_id, None)
        try:
            result = PrimitiveResult(
                request_id=call.request_id, ok=ok, value=value, error=error, pid=call.pid,
                server_instance=self.instance_id, duration=time.time() - started)
        except (TaigError, ValueError) as exc:
            result = PrimitiveResult(
                request_id=call.request_id, ok=False, pid=call.pid,
                error=f"the result cannot be sent: {exc}", server_instance=self.instance_id)
        self._answer(reply, result, call.deadline)

    def _execute(self, call: PrimitiveCall, token: CancelToken) -> tuple[bool, Any, str | None]:
        if call.op == "get_queued_ig":
            return True, to_json_value(queued_graph(self.memory)), None
        prim = self.library.get(call.pid)
        lib = self.description.library
        if prim is None:
            return False, None, f"unknown primitive '{call.pid}' in library {lib}"
        if prim.runs_graph:
            return False, None, f"'{call.pid}' runs a nested graph; only an executor can run it"
        if not prim.accepts(len(call.args)):
            arity = prim.arity_text()
            return False, None, (f"primitive '{call.pid}' takes {arity} argument(s), given "
                                 f"{len(call.args)} {list(call.args)!r}")
        previous = set_current(token)
        try:
            if prim.takes_token:
                value = prim.fn(self.memory, *call.args, token=token)
            else:
                value = prim.fn(self.memory, *call.args)
        except Exception as exc:  # noqa: BLE001 - reported to the caller, the server stays up
            if token.cancelled:
                return False, None, f"{token.reason}: {token.message}"
            self.get_logger().warning(
                f"primitive '{call.pid}' {list(call.args)!r} raised {type(exc).__name__}: {exc}")
            return False, None, f"{type(exc).__name__}: {exc}"
        finally:
            reset_current(previous)
        if token.cancelled:  # it stopped early: its value is not a result
            return False, None, f"{token.reason}: {token.message}; the primitive stopped early"
        return True, to_json_value(value), None

    # --- text matching ---------------------------------------------------------------------
    def _on_match(self, request: TextMatchRequest) -> None:
        reply = self._reply_for(names.LIBRARY_MATCH_RESULT, request.reply_to)
        if reply is None:
            return
        if detach():
            self._match(request, reply)
            return
        try:
            self.workers.submit(lambda: self._match(request, reply))
            hand_over()
        except PoolFull as exc:
            self._answer(reply, TextMatchResult(
                request_id=request.request_id, ok=False,
                error=f"the primitive server is busy: {exc}"), request.deadline)

    def _match(self, request: TextMatchRequest, reply: _Reply) -> None:
        now = time.time()
        if now > request.deadline:
            self._answer(reply, TextMatchResult(
                request_id=request.request_id, ok=False,
                error=f"request arrived {now - request.deadline:.3f} s after its deadline"),
                request.deadline)
            return
        prim = self.library.get(request.pid)
        if prim is None:
            result = TextMatchResult(request_id=request.request_id, ok=False,
                                     error=f"unknown primitive '{request.pid}'")
        else:
            try:
                if request.op == "match":
                    result = TextMatchResult(request_id=request.request_id, ok=True,
                                             matched=bool(prim.matches(request.text)))
                elif request.op == "parse_args":
                    args = tuple(str(a) for a in prim.parse_args(request.text))
                    result = TextMatchResult(request_id=request.request_id, ok=True, args=args)
                else:
                    result = TextMatchResult(request_id=request.request_id, ok=True,
                                             text=str(prim.describe(list(request.args))))
            except Exception as exc:  # noqa: BLE001 - reported to the caller
                result = TextMatchResult(request_id=request.request_id, ok=False,
                                         error=f"{request.op} of '{request.pid}' raised "
                                               f"{type(exc).__name__}: {exc}")
        self._answer(reply, result, request.deadline)

    # --- replies ---------------------------------------------------------------------------
    def _answer(self, reply: _Reply, result: PrimitiveResult | TextMatchResult,
                deadline: float) -> None:
        """Publish ``result`` on the caller's reply topic (waiting, until the request's deadline,
        for the caller's reader of a just-created topic)."""
        try:
            wait_for_reader(reply.publisher, deadline)
            publish(reply.publisher, result)
        finally:
            with self._replies_lock:
                reply.pending -= 1
                reply.used = time.monotonic()


def main(args: list[str] | None = None) -> int:
    """Entry point ``primitive_server``."""
    from .runtime import run_node

    return run_node(PrimitiveServer, args)


if __name__ == "__main__":
    raise SystemExit(main())
