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
parameter still gets ``node=<this node>``.)

Interfaces (relative, so the namespace applies — see :mod:`taig_interfaces_py.names`):
``library/description`` (latched), ``library/call`` → ``library/result``, and
``library/match`` → ``library/match_result``. A primitive that raises, an unknown pid, a wrong
argument count or a request already past its deadline is answered with an error result; the
server stays up.

Answers are addressed: a request's ``reply_to`` (the caller's name) sends its answer on the
caller's own ``library/result/<reply_to>`` (``library/match_result/<reply_to>``), whose
publisher is created when the caller first asks and destroyed once its reader has been gone for
``REPLY_IDLE`` s, so a client wakes only for its own answers. At most ``MAX_REPLY_TOPICS``
callers are served at once; a request from one more is logged and not run. Requests without
``reply_to`` are answered on the shared topic. Why our own RPC and not services or actions:
docs/decisions/json-wire-and-rpc.md.

Threads: each call runs off the spinning thread, on a thread of its own, so a long primitive
never blocks the node or the other calls (a condition polled while a 60 s action runs is
answered at once); when no thread is left, a call is refused with the reason. The model and
its measurements: docs/decisions/threading.md.

Cancel: each call gets a :class:`taig_core.CancelToken`, handed to a primitive that declares a
keyword-only ``token`` and made current (:func:`taig_core.current_token`) for one that asks.
It fires when the caller sends ``op: cancel`` for the call (halt, cancel, timeout) or when the
call's deadline has passed (its caller gave up or died).

A server in the same namespace as another one logs an error naming both instances, and
publishes its description once more, so that the other one learns of it even if it missed the
latched copy; calls addressed to the other instance (``server_instance``) are not run here.
Clients follow the newest instance (:class:`~taig_ros.transport.remote_library.LibraryClient`).

**The robot process** (ROS 2 composition, as a component container holds a robot's nodes)::

    primitive_server --ros-args -r __ns:=/pepper -p library:=module:Class -p memory:=module:Class \
        -p dialogue:=true -p dialogue.graph_dir:=config/graphs [-p dialogue.executor:=/]

``dialogue:=true`` hosts the robot's interactive manager (:mod:`taig_ros.nodes.interactive_manager`)
in this process, in the server's namespace, on the process's one executor. Its parameters are
the server's ``dialogue.<name>`` (``dialogue.library`` defaults to the server's own namespace;
the rest to the manager's defaults, e.g. ``dialogue.executor`` '' = this namespace); the
command line's other parameters and remappings are the server's only (the manager is built
without the process's global arguments: ``library`` means a class to the server and a
namespace to the manager). When the manager's ``library`` names this server's namespace it uses
this server's library and memory objects directly (:class:`HostedLibrary`: the very objects
remote calls run on, so still one memory per robot, and no DDS hop); any other namespace is a
remote library, as for a manager of its own process. A hosted call is registered as a remote
one is (:meth:`PrimitiveServer.call_here`): its token fires at its deadline (the manager's
``call_timeout``), on "stop" and at shutdown, and it runs off the spinning thread, as a remote
call is served. Remote calls (the executor's) are served meanwhile, so a memory called at once
by the dialogue and the executor sees what two remote callers cause: concurrent calls, no lock.
"""
from __future__ import annotations

import copy
import itertools
import threading
import time
import uuid
from typing import Any

from rcl_interfaces.msg import ParameterDescriptor, ParameterType
from rclpy.callback_groups import ReentrantCallbackGroup

from taig_core import CancelToken, LifecycleError, TaigError, current_token, queued_graph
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
from taig_ros.nodes.construction import build, build_library, setup_context
from taig_ros.nodes.interactive_manager import (
    HOSTED_PARAMETERS,
    InteractiveManagerNode,
    hosted_parameters,
)
from taig_ros.nodes.memory_snapshot import MemorySnapshotPublisher
from taig_ros.nodes.parameters import DEFAULT_MEMORY, node_kwargs, string_param
from taig_ros.runtime import (
    Busy,
    NotSpinning,
    detach,
    on_spinning_thread,
    run_detached,
    run_node,
    wait_until,
)
from taig_ros.transport.endpoints import (
    LeanNode,
    Rejections,
    envelope_publisher,
    envelope_subscription,
    publish,
    wait_for_reader,
)
from taig_ros.transport.library_description import describe_library, to_json_value

DEADLINE_CHECK = 0.25
"""How often (s) running calls are checked for a passed deadline (and idle reply topics)."""
REPLY_IDLE = 10.0
"""Seconds a caller's reply topic stays after its reader is gone and its last answer is sent."""
DIALOGUE = "dialogue"
"""The parameter that hosts the robot's interactive manager in this process, and the prefix of
that manager's parameters (``dialogue.graph_dir``...)."""
MAX_REPLY_TOPICS = 256
"""Most callers with their own reply topic at once."""
CANCEL_GRACE = 2.0
"""After a hosted call's deadline fired its token, how long it may take to stop (s)."""


class HostedCallError(TaigError):
    """A primitive called by a node of the server's own process did not succeed."""


def _dialogue_parameter_names() -> tuple[str, ...]:
    return HOSTED_PARAMETERS


class _Reply:
    """A caller's reply publisher, the requests it still has to answer, and when it was used."""

    __slots__ = ("publisher", "pending", "used")

    def __init__(self, publisher: Any) -> None:
        self.publisher = publisher
        self.pending = 0
        self.used = time.monotonic()


def _refusal(exc: Exception) -> str:
    """Why a call or match was not run: every thread busy, or a node spun the wrong way."""
    return f"the primitive server is busy: {exc}" if isinstance(exc, Busy) else str(exc)


class PrimitiveServer(LeanNode):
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
        self.declare_parameter(DIALOGUE, False, ParameterDescriptor(
            type=ParameterType.PARAMETER_BOOL, read_only=True,
            description="host the robot's interactive manager in this process "
                        "(its parameters: dialogue.<name>)"))
        for name in _dialogue_parameter_names():
            self.declare_parameter(f"{DIALOGUE}.{name}", None, ParameterDescriptor(
                dynamic_typing=True, read_only=True,
                description=f"the hosted interactive manager's '{name}' (with dialogue:=true)"))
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
        self._hosted_ids = itertools.count(1)
        self._wake = self.create_guard_condition(lambda: None)  # a hosted call's thread is done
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
        try:
            self._lifecycles.shutdown()
        except LifecycleError as exc:  # shutting down: report and go on
            self.get_logger().warning(str(exc))

    # --- other servers in this namespace ---------------------------------------------------
    def _on_description(self, description: LibraryDescription) -> None:
        if description.instance_id == self.instance_id or description.instance_id in self._others:
            return
        self._others.add(description.instance_id)
        # Announce ourselves again, live: a server that started after us may have missed our
        # latched description (a late joiner does not always get it), and must learn of us too.
        # Its clients keep following the newer one (LibraryClient ignores an older instance).
        publish(self._description_pub, self.description)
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
        try:
            run_detached(lambda: self._serve(call, token, started, reply))
        except (Busy, NotSpinning) as exc:
            with self._running_lock:
                self._running.pop(call.request_id, None)
            self.get_logger().error(f"refused primitive '{call.pid}': {exc}")
            self._answer(reply, PrimitiveResult(
                request_id=call.request_id, ok=False, pid=call.pid,
                error=f"{_refusal(exc)}; not run", server_instance=self.instance_id),
                call.deadline)
            if isinstance(exc, NotSpinning):
                raise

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
        ok, value, error = self._invoke(prim, tuple(call.args), token)
        return ok, to_json_value(value) if ok else None, error

    def _invoke(self, prim: Any, args: tuple, token: CancelToken) -> tuple[bool, Any, str | None]:
        """Run ``prim`` on this server's memory with ``token`` (passed and made current): its
        value, or why it failed — the same for a remote call and a hosted node's call."""
        previous = set_current(token)
        try:
            if prim.takes_token:
                value = prim.fn(self.memory, *args, token=token)
            else:
                value = prim.fn(self.memory, *args)
        except Exception as exc:  # noqa: BLE001 - reported to the caller, the server stays up
            if token.cancelled:
                return False, None, f"{token.reason}: {token.message}"
            self.get_logger().warning(
                f"primitive '{prim.pid}' {list(args)!r} raised {type(exc).__name__}: {exc}")
            return False, None, f"{type(exc).__name__}: {exc}"
        finally:
            reset_current(previous)
        if token.cancelled:  # it stopped early: its value is not a result
            return False, None, f"{token.reason}: {token.message}; the primitive stopped early"
        return True, value, None

    # --- calls from a node hosted in this process (no DDS) ---------------------------------
    def hosted_library(self) -> HostedLibrary:
        """This server's library for a node of this process (the robot's interactive manager):
        the same primitives and memory, called through :meth:`call_here`."""
        return HostedLibrary(self)

    def call_here(self, prim: Any, args: tuple, token: CancelToken | None,
                  timeout: float) -> Any:
        """Run ``prim`` of this server's library for a node of this process; its value, or
        :class:`HostedCallError` with the reason (as a remote call would fail).

        As a remote call: registered with ``token`` (a fresh one when None) and a deadline
        ``timeout`` s away, so the deadline, a cancel and :meth:`close` fire its token. Never
        on the spinning thread: a caller holding it hands the spinning on
        (:func:`~taig_ros.runtime.detach`) and runs the primitive itself, or, when it cannot
        (a nested callback), gives it to another thread of the relay and waits with
        :func:`~taig_ros.runtime.wait_until`, which serves callbacks meanwhile.
        """
        token = token if token is not None else CancelToken()
        key = f"hosted-{next(self._hosted_ids)}"
        deadline = time.time() + timeout
        with self._running_lock:
            self._running[key] = (token, deadline)
        try:
            if not on_spinning_thread() or detach():
                ok, value, error = self._invoke(prim, args, token)
            else:
                ok, value, error = self._elsewhere(prim, args, token, deadline)
        finally:
            with self._running_lock:
                self._running.pop(key, None)
        if not ok:
            raise HostedCallError(f"{error} (on the primitive server "
                                  f"{self.get_fully_qualified_name()}, in this process)")
        return value

    def _elsewhere(self, prim: Any, args: tuple, token: CancelToken,
                   deadline: float) -> tuple[bool, Any, str | None]:
        done = threading.Event()
        outcome: list[tuple[bool, Any, str | None]] = []

        def job() -> None:
            try:
                outcome.append(self._invoke(prim, args, token))
            finally:
                done.set()
                self._wake.trigger()  # ends the caller's wait_until at once

        try:
            run_detached(job)
        except Busy as exc:
            return False, None, f"the primitive server is busy: {exc}; not run"
        # the deadline fires the token (_expire); then the primitive has CANCEL_GRACE to stop
        grace = max(0.0, deadline - time.time()) + CANCEL_GRACE
        if not wait_until(done.is_set, grace, done):
            token.cancel(CANCELLED, "its caller stopped waiting")
            return False, None, (f"'{prim.pid}' did not stop within {CANCEL_GRACE:.1f} s of its "
                                 "deadline")
        return outcome[0]

    # --- text matching ---------------------------------------------------------------------
    def _on_match(self, request: TextMatchRequest) -> None:
        reply = self._reply_for(names.LIBRARY_MATCH_RESULT, request.reply_to)
        if reply is None:
            return
        try:
            run_detached(lambda: self._match(request, reply))
        except (Busy, NotSpinning) as exc:
            self._answer(reply, TextMatchResult(
                request_id=request.request_id, ok=False, error=_refusal(exc)), request.deadline)
            if isinstance(exc, NotSpinning):
                raise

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


class _HostedFn:
    """A primitive's function as a node of the server's process calls it: through
    :meth:`PrimitiveServer.call_here` (the memory argument is the server's own)."""

    def __init__(self, library: HostedLibrary, prim: Any) -> None:
        self.library, self.prim = library, prim
        self.__name__ = prim.pid

    def __call__(self, memory: Any, *args: Any) -> Any:
        return self.library.call(self.prim, args)


class HostedLibrary:
    """A :class:`PrimitiveServer`'s library for a node of the same process (duck-typed
    :class:`~taig_core.PrimitiveLibraryLike`).

    Its primitives are copies of the server's own — the same match, argument parsing and
    description functions, run in the caller's thread (they are text functions) — whose function
    runs the server's primitive on the server's memory through :meth:`PrimitiveServer.call_here`,
    with the caller's current cancel token (:func:`taig_core.current_token`; a "stop" said while
    the dialogue runs a primitive fires it). The built-in ``run_ig`` stays as it is.
    ``call_timeout`` is each call's deadline, as a remote call's.
    """

    def __init__(self, server: PrimitiveServer, call_timeout: float = 5.0) -> None:
        self.server = server
        self.call_timeout = float(call_timeout)
        self.run_ig_name = server.library.run_ig_name
        self._ordered = [self._hosted(prim) for prim in server.library.primitives()]
        self._by_pid = {prim.pid: prim for prim in self._ordered}

    def _hosted(self, prim: Any) -> Any:
        if prim.runs_graph:
            return prim
        hosted = copy.copy(prim)
        hosted.fn = _HostedFn(self, prim)
        hosted.takes_token = False  # the token is the current one (call reads it)
        return hosted

    @property
    def target(self) -> str:
        """The server's namespace."""
        return self.server.get_namespace()

    def library_name(self) -> str:
        """The served library's name."""
        return self.server.library.library_name()

    def primitives(self) -> list[Any]:
        """Every primitive, in the served library's order."""
        return list(self._ordered)

    def get(self, pid: str) -> Any:
        """The primitive with id ``pid``, or None."""
        return self._by_pid.get(pid)

    def call(self, prim: Any, args: tuple) -> Any:
        """Run the server's ``prim`` (see :meth:`PrimitiveServer.call_here`)."""
        token = current_token() or CancelToken()
        return self.server.call_here(prim, tuple(args), token, self.call_timeout)


def _hosted_dialogue(server: PrimitiveServer) -> Any:
    """The interactive manager hosted beside ``server`` (``dialogue:=true``): in the server's
    namespace, with the server's ``dialogue.*`` parameters as its own, and this process's
    servers as in-process libraries."""
    values = {name: server.get_parameter(f"{DIALOGUE}.{name}").value
              for name in HOSTED_PARAMETERS}
    values = {name: value for name, value in values.items() if value is not None}
    values.setdefault("library", server.get_namespace())
    return InteractiveManagerNode(
        namespace=server.get_namespace(), hosted=[server], use_global_arguments=False,
        parameter_overrides=hosted_parameters(values))


def robot_nodes() -> list[Any]:
    """The nodes of a ``primitive_server`` process: the server, and with ``dialogue:=true`` the
    robot's interactive manager (hosted, see the module docstring)."""
    server = PrimitiveServer()
    if not server.get_parameter(DIALOGUE).value:
        return [server]
    try:
        return [server, _hosted_dialogue(server)]
    except BaseException:
        server.close()
        server.destroy_node()
        raise


def main(args: list[str] | None = None) -> int:
    """Entry point ``primitive_server``."""
    return run_node(robot_nodes, args)


if __name__ == "__main__":
    raise SystemExit(main())
