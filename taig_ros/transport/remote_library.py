"""The proxy that lets taig_core run graphs against a library served by another node.

:class:`LibraryClient` talks to one primitive server (by namespace): it keeps the server's
latched description, and sends calls and text-matching requests with correlation ids and
absolute deadlines, addressed to the server instance of that description. Each request names
the client (``reply_to``, its node's full name), and the server answers on the client's own
``library/result/<name>`` and ``library/match_result/<name>``, so a client wakes only for its
own answers (a second client of the same node and namespace adds ``_2``, ``_3``...). Answers
arrive on the owning node's spinning thread, whose callback only wakes the waiting caller; a
caller that is itself a callback of that node waits with :func:`taig_ros.runtime.wait_until`,
which goes on serving the node (docs/decisions/threading.md).

Preemption: a call made while a graph runs follows that graph's cancel token
(:func:`taig_core.current_token`). When it fires (halt, cancel, a halt condition), or when the
call times out, the client sends ``op: cancel`` for the call, so the primitive's own token fires
on the server, and waits briefly (``CANCEL_GRACE``) for the server's answer, so that a run
reported as ended has nothing still moving.

Liveness: the description topic carries a liveliness lease; when the server's writer stops
asserting it (a SIGKILLed server) for longer than ``LAPSE_GRACE``, or a description from a new
instance replaces it (a restart), a waiting call fails with "went away" instead of waiting out
call_timeout. Two live servers in one namespace are reported loudly; calls go to the newest
instance only. "Live" is the description writers' liveliness (``alive_count``), confirmed a
lease later: a SIGKILLed server's writer stays in DDS's publisher count for about 20 s.
Why this protocol and not ROS 2 actions: docs/decisions/json-wire-and-rpc.md.

:class:`ProxyLibrary` is a duck-typed primitive library built from that description: each
primitive is a real ``taig_core`` primitive whose function, and whose match / argparse /
parameterised-description functions when they are not regexes, are remote calls. Regexes travel
in the description and run locally with the core's own matching rules. The built-in ``run_ig``
stays local (the executor runs nested graphs itself). :class:`RemoteMemory` stands for the
server's memory: the executor only asks it for the queued graph name.

Failures raise :class:`RemoteCallError` subclasses with a sentence saying what happened: no
server, the server went away, no answer within ``call_timeout``, or the primitive raised.
"""
from __future__ import annotations

import itertools
import re
import threading
import time
import uuid
from typing import Any

from std_msgs.msg import String

from taig_core import (
    ActionPrimitive,
    CancelToken,
    ConditionalPrimitive,
    Outcome,
    PrimitiveKind,
    RunIgPrimitive,
    TaigError,
    current_token,
)
from taig_interfaces_py import (
    LibraryDescription,
    PrimitiveCall,
    PrimitiveDescription,
    PrimitiveResult,
    TextMatchRequest,
    TextMatchResult,
    encode,
    names,
)
from taig_ros.runtime import hand_over, on_spinning_thread, wait_until
from taig_ros.transport.endpoints import (
    Rejections,
    envelope_publisher,
    envelope_subscription,
    subscription_events,
)

LIVENESS_POLL = 0.1
"""While waiting for an answer, how often to check that the server is still matched (s)."""
MATCH_POLL = 0.005
LAPSE_GRACE = 2.0
"""Seconds a liveliness lapse must last before the server counts as gone (calls in flight fail
with "went away", new runs are refused). A live server may lapse for a moment and assert
itself again — seen: a 70 ms lapse right after the executor switched to a server that had run
for 35 s, which failed the demo's first call — while a dead one stays lapsed: with the 2 s
lease, a killed server is given up on about 4 s after it died, well inside ``call_timeout``."""
TWO_SERVERS_CONFIRM = 3.0
"""Seconds two description writers must stay alive together before two servers are reported:
longer than the 2 s liveliness lease, so a killed server's writer, still counted alive until
its lease lapses, is not taken for a second server beside the restarted one."""
CANCEL_GRACE = 2.0
"""After cancelling a call, how long to wait for the server's answer before giving up (s)."""


class RemoteCallError(TaigError):
    """A remote primitive call or text-matching request did not succeed."""


class ServerUnavailable(RemoteCallError):
    """No primitive server is (or is any longer) listening in that namespace."""


class RemoteTimeout(RemoteCallError):
    """The server did not answer before the deadline."""


class RemotePrimitiveError(RemoteCallError):
    """The primitive (or its match function) raised on the server."""


def normalize_namespace(namespace: str) -> str:
    """``/pepper`` for ``pepper``, ``/pepper/``, ``/pepper``; ``/`` stays ``/``."""
    stripped = namespace.strip().strip("/")
    return "/" + stripped if stripped else "/"


_NS_RE = re.compile(r"^/([A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*)?$")


def valid_namespace(namespace: str) -> bool:
    """True for absolute ROS namespaces such as ``/pepper`` or ``/lab/baxter``."""
    return bool(_NS_RE.match(namespace))


class _Waiter:
    __slots__ = ("event", "message", "stopped", "lost", "spinning")

    def __init__(self) -> None:
        self.event = threading.Event()
        self.message: Any = None
        self.stopped: CancelToken | None = None
        self.lost: str | None = None  # why the server that had the request is gone
        self.spinning = on_spinning_thread()  # the answer is delivered on the waiting thread

    def wait(self, timeout: float) -> None:
        """Wait (at most ``timeout`` s) until something happens to the request."""
        wait_until(self.event.is_set, timeout, self.event, LIVENESS_POLL)

    def stop(self, token: CancelToken) -> None:
        """The caller's token fired (runs on the firing thread: only wake the caller)."""
        self.stopped = token
        self.event.set()


class LibraryClient:
    """A connection from ``node`` to the primitive server in ``namespace``."""

    _ids = itertools.count()
    _names: dict[tuple[int, str], int] = {}  # (id(node), namespace) -> clients made
    _names_lock = threading.Lock()

    def __init__(self, node: Any, namespace: str, *, call_timeout: float = 5.0,
                 callback_group: Any = None, rejections: Rejections | None = None) -> None:
        self.node = node
        self.namespace = normalize_namespace(namespace)
        if not valid_namespace(self.namespace):
            raise TaigError(f"'{namespace}' is not a valid ROS namespace (e.g. /pepper)")
        self.call_timeout = float(call_timeout)
        self.rejections = rejections or Rejections()
        # ids unique across processes (a random part drawn once), then a counter: a uuid4 per
        # request read os.urandom, a tenth of the manager's CPU per dialogue turn under load
        self._prefix = f"c{next(self._ids)}-{uuid.uuid4().hex[:16]}-"
        self._seq = itertools.count(1)
        ns = "" if self.namespace == "/" else self.namespace
        self.call_topic = names.LIBRARY_CALL.resolve(ns)
        self.reply_to = self._caller_name(node, self.namespace)
        """This client's name in requests; its answers come on ``library/result/<reply_to>``."""
        self.result_topic = names.reply_topic(names.LIBRARY_RESULT, ns, self.reply_to)
        self._pending: dict[str, _Waiter] = {}
        self._lock = threading.Lock()
        self._description: LibraryDescription | None = None
        self._instances: set[str] = set()  # every server instance described so far
        self.description_listeners: list[Any] = []
        """Callables given each new description (on an executor thread of ``node``)."""
        self._described = threading.Event()
        self._call_pub = envelope_publisher(node, names.LIBRARY_CALL, self.call_topic)
        self._match_pub = envelope_publisher(node, names.LIBRARY_MATCH,
                                             names.LIBRARY_MATCH.resolve(ns))
        self._alive: bool | None = None  # the description writer's liveliness (None: unknown)
        self._lapsed_since: float | None = None  # monotonic time its liveliness lapsed
        self._alive_count = 0  # description writers alive (the last liveliness event)
        self._two_check: threading.Timer | None = None  # confirms two alive writers
        self._result_sub = envelope_subscription(
            node, names.LIBRARY_RESULT, self._on_answer, self.rejections, callback_group,
            self.result_topic)
        self._match_result_sub = envelope_subscription(
            node, names.LIBRARY_MATCH_RESULT, self._on_answer, self.rejections, callback_group,
            names.reply_topic(names.LIBRARY_MATCH_RESULT, ns, self.reply_to))
        self._description_sub = envelope_subscription(
            node, names.LIBRARY_DESCRIPTION, self._on_description, self.rejections,
            callback_group, names.LIBRARY_DESCRIPTION.resolve(ns),
            event_callbacks=subscription_events(liveliness=self._on_liveliness))

    def _new_id(self) -> str:
        return f"{self._prefix}{next(self._seq)}"

    @classmethod
    def _caller_name(cls, node: Any, namespace: str) -> str:
        """The node's full name without the leading ``/``; ``_2``... for a further client."""
        with cls._names_lock:
            key = (id(node), namespace)
            count = cls._names[key] = cls._names.get(key, 0) + 1
        base = node.get_fully_qualified_name().lstrip("/")
        return base if count == 1 else f"{base}_{count}"

    # --- description -----------------------------------------------------------------------
    def _on_description(self, description: LibraryDescription) -> None:
        with self._lock:
            previous = self._description
            if previous is not None and description.instance_id != previous.instance_id and \
                    description.instance_id in self._instances:
                return  # an older server of two re-announcing itself: keep the newest
            self._instances.add(description.instance_id)
            self._description = description
            self._lapsed_since = None
            if previous is not None and previous.instance_id != description.instance_id:
                # a restart, or a second server: calls waiting on the old instance are lost
                lost = (f"the primitive server at {self.namespace} went away (instance "
                        f"{previous.instance_id[:8]} replaced by {description.instance_id[:8]})")
                for waiter in self._pending.values():
                    waiter.lost = lost
                    waiter.event.set()
            listeners = list(self.description_listeners)
        self._described.set()
        for listener in listeners:
            listener(description)

    def _on_liveliness(self, info: Any) -> None:
        alive = info.alive_count > 0
        with self._lock:
            was_alive, self._alive = self._alive, alive
            self._alive_count = info.alive_count
            if info.alive_count > 1 and self._two_check is None:
                self._two_check = threading.Timer(TWO_SERVERS_CONFIRM, self._two_servers)
                self._two_check.daemon = True
                self._two_check.start()
            if not alive:
                # gone only once the lapse has lasted LAPSE_GRACE (gone_reason); waiting calls
                # look again every LIVENESS_POLL
                if self._lapsed_since is None:
                    self._lapsed_since = time.monotonic()
            else:
                # A lapse that ends (the writer asserted itself again, e.g. after its host was
                # starved of CPU for a lease) is not a server gone for good.
                self._lapsed_since = None
        if was_alive is not None and was_alive != alive:
            self.node.get_logger().warning(
                f"primitive server at {self.namespace}: liveliness "
                f"{'regained' if alive else 'lapsed'} ({info.alive_count} alive, "
                f"{info.not_alive_count} not alive)")

    def _two_servers(self) -> None:
        """A lease after two description writers were first alive together: report two
        servers when two (or more) are still alive."""
        with self._lock:
            self._two_check = None
            alive = self._alive_count
            current = self._description
        if alive > 1:
            followed = current.instance_id[:8] if current is not None else "the newest"
            self.node.get_logger().error(
                f"two primitive servers serve {self.namespace} ({alive} alive): every primitive "
                f"would run twice; calls go to instance {followed} only — stop one of them")

    @property
    def description(self) -> LibraryDescription | None:
        """The latest description the server published (None before the first)."""
        with self._lock:
            return self._description

    def wait_for_description(self, timeout: float) -> LibraryDescription | None:
        """The description, waiting up to ``timeout`` s for the first one (on the node's
        spinning thread, spinning it meanwhile: :func:`~taig_ros.runtime.wait_until`)."""
        wait_until(self._described.is_set, timeout, self._described)
        return self.description

    def server_present(self) -> bool:
        """True while a server subscribes to our calls, publishes its description, and (once
        known) asserts its liveliness. (Its publisher of our reply topic appears with our first
        request; the server waits for our reader before answering.)"""
        return self.gone_reason() is None and self._matched(self._call_pub)

    def gone_reason(self) -> str | None:
        """Why the followed server is known to be gone (its liveliness has lapsed for
        ``LAPSE_GRACE``), or None. (A replaced server fails its waiting calls directly.)"""
        with self._lock:
            if self._lapsed_since is None or \
                    time.monotonic() - self._lapsed_since < LAPSE_GRACE:
                return None  # alive, or a moment's lapse: it may come back
        return f"the primitive server at {self.namespace} went away (its liveliness lapsed)"

    # --- requests --------------------------------------------------------------------------
    def _on_answer(self, message: PrimitiveResult | TextMatchResult) -> None:
        with self._lock:
            waiter = self._pending.get(message.request_id)
        if waiter is not None:  # answers to others, or to requests given up on, are ignored
            waiter.message = message
            waiter.event.set()
            if not waiter.spinning:
                hand_over()

    def _matched(self, publisher: Any) -> bool:
        return (publisher.get_subscription_count() > 0
                and self._description_sub.get_publisher_count() > 0)

    def _cancel(self, call: PrimitiveCall, why: str) -> None:
        """Ask the server to fire the token of ``call`` (it answers the call itself)."""
        try:
            self._call_pub.publish(String(data=encode(PrimitiveCall(
                request_id=call.request_id, pid=call.pid, op="cancel",
                deadline=time.time() + CANCEL_GRACE, server_instance=call.server_instance,
                reply_to=call.reply_to))))
        except Exception as exc:  # noqa: BLE001 - shutting down; the server's deadline cancels it
            self.node.get_logger().warning(f"could not cancel {call.request_id} ({why}): {exc}")

    def _request(self, publisher: Any, message: Any, what: str, timeout: float) -> Any:
        waiter = _Waiter()
        token = current_token()
        cancellable = isinstance(message, PrimitiveCall)
        with self._lock:
            self._pending[message.request_id] = waiter
        remove = token.add_callback(waiter.stop) if token is not None and cancellable else None
        try:
            while not self._matched(publisher) or self._alive is False:
                if time.time() >= message.deadline:
                    raise ServerUnavailable(self.gone_reason() or (
                        f"no primitive server at {self.namespace}: nothing answers on "
                        f"{self.call_topic} (waited {timeout:.2f} s for {what})"))
                if waiter.stopped is not None:
                    raise RemoteCallError(f"{what} was not sent: {waiter.stopped.reason}")
                wait_until(lambda: False, MATCH_POLL)  # spins the node on its spinning thread
            publisher.publish(String(data=encode(message)))
            while True:
                remaining = message.deadline - time.time()
                if remaining <= 0:
                    gone = waiter.lost or self.gone_reason()
                    if cancellable:
                        self._cancel(message, "timed out")
                    if gone:
                        raise ServerUnavailable(f"{gone} during {what}")
                    raise RemoteTimeout(
                        f"no answer from the primitive server at {self.namespace} for {what} "
                        f"within {timeout:.2f} s (call_timeout); the server is still there, so "
                        "the call was cancelled on it")
                waiter.wait(min(remaining, LIVENESS_POLL))
                if waiter.message is not None:
                    return waiter.message
                if waiter.stopped is not None:
                    return self._stop_call(message, waiter, what)
                gone = waiter.lost or self.gone_reason()
                if gone:
                    raise ServerUnavailable(f"{gone} during {what}")
                if not self._matched(publisher):
                    raise ServerUnavailable(
                        f"the primitive server at {self.namespace} went away during {what}")
                waiter.event.clear()
                if waiter.message is not None:  # came between the wait and the clear
                    return waiter.message
        finally:
            if remove is not None:
                remove()
            with self._lock:
                self._pending.pop(message.request_id, None)

    def _stop_call(self, call: PrimitiveCall, waiter: _Waiter, what: str) -> Any:
        """The caller's token fired: cancel on the server, wait for its answer (bounded)."""
        token = waiter.stopped
        self._cancel(call, token.reason or Outcome.CANCELLED)
        end = time.monotonic() + min(CANCEL_GRACE, max(0.0, call.deadline - time.time()))
        while waiter.message is None and time.monotonic() < end:
            waiter.event.clear()
            if waiter.message is None:
                waiter.wait(min(LIVENESS_POLL, max(0.0, end - time.monotonic())))
            if waiter.lost or self.gone_reason():
                break
        if waiter.message is not None:
            return waiter.message
        raise RemoteCallError(f"{what} was {token.reason} ({token.message}); the primitive "
                              f"server at {self.namespace} did not confirm within "
                              f"{CANCEL_GRACE:.1f} s that it stopped")

    def _instance(self) -> str:
        description = self.description
        return description.instance_id if description is not None else ""

    def call(self, pid: str, args: tuple | list = (), timeout: float | None = None) -> Any:
        """Call primitive ``pid`` on the server; its JSON value, or :class:`RemoteCallError`."""
        timeout = self.call_timeout if timeout is None else float(timeout)
        call = PrimitiveCall(request_id=self._new_id(), pid=pid, args=tuple(args),
                             deadline=time.time() + timeout, server_instance=self._instance(),
                             reply_to=self.reply_to)
        result: PrimitiveResult = self._request(self._call_pub, call, f"primitive '{pid}'",
                                                timeout)
        if not result.ok:
            raise RemotePrimitiveError(f"{result.error} (on the primitive server at "
                                       f"{self.namespace})")
        return result.value

    def get_queued_ig(self, timeout: float | None = None) -> Any:
        """The graph name queued in the server's memory (None when none)."""
        timeout = self.call_timeout if timeout is None else float(timeout)
        call = PrimitiveCall(request_id=self._new_id(), pid="",
                             op="get_queued_ig", deadline=time.time() + timeout,
                             server_instance=self._instance(), reply_to=self.reply_to)
        result: PrimitiveResult = self._request(self._call_pub, call, "the queued graph", timeout)
        if not result.ok:
            raise RemotePrimitiveError(f"{result.error} (on the primitive server at "
                                       f"{self.namespace})")
        return result.value

    def text(self, op: str, pid: str, text: str = "", args: tuple | list = (),
             timeout: float | None = None) -> TextMatchResult:
        """Run primitive ``pid``'s match / parse_args / describe function on the server."""
        timeout = self.call_timeout if timeout is None else float(timeout)
        request = TextMatchRequest(request_id=self._new_id(), op=op, pid=pid,
                                   text=text, args=tuple(args), deadline=time.time() + timeout,
                                   reply_to=self.reply_to)
        result: TextMatchResult = self._request(self._match_pub, request, f"{op} of '{pid}'",
                                                timeout)
        if not result.ok:
            raise RemotePrimitiveError(f"{result.error} (on the primitive server at "
                                       f"{self.namespace})")
        return result

    def close(self) -> None:
        """Destroy this client's publishers and subscriptions."""
        with self._lock:
            check, self._two_check = self._two_check, None
        if check is not None:
            check.cancel()
        for entity in (self._call_pub, self._match_pub):
            self.node.destroy_publisher(entity)
        for sub in (self._description_sub, self._result_sub, self._match_result_sub):
            self.node.destroy_subscription(sub)




# ----------------------------------------------------------------------------- proxy objects


class _RemoteFn:
    """A primitive function that runs on the server (the memory argument stays there)."""

    def __init__(self, client: LibraryClient, pid: str) -> None:
        self.client = client
        self.pid = pid
        self.__name__ = pid

    def __call__(self, memory: Any, *args: Any) -> Any:
        return self.client.call(self.pid, args)


class _RemoteMatch:
    def __init__(self, client: LibraryClient, pid: str) -> None:
        self.client, self.pid = client, pid

    def __call__(self, text: str) -> bool:
        return self.client.text("match", self.pid, text=text).matched


class _RemoteArgparse:
    def __init__(self, client: LibraryClient, pid: str) -> None:
        self.client, self.pid = client, pid

    def __call__(self, text: str) -> list[str]:
        return list(self.client.text("parse_args", self.pid, text=text).args)


class _RemoteDescribe:
    def __init__(self, client: LibraryClient, pid: str) -> None:
        self.client, self.pid = client, pid

    def __call__(self, args: list[Any]) -> str:
        return self.client.text("describe", self.pid, args=list(args)).text


def _proxy_primitive(client: LibraryClient, d: PrimitiveDescription) -> Any:
    if d.runs_graph:
        return RunIgPrimitive(d.pid)
    if d.match_pattern is not None:
        match: Any = re.compile(d.match_pattern, d.match_flags)
    else:
        match = _RemoteMatch(client, d.pid) if d.has_match else None
    if d.argparse_pattern is not None:
        argparse: Any = re.compile(d.argparse_pattern, d.argparse_flags)
    else:
        argparse = _RemoteArgparse(client, d.pid) if d.has_argparse else None
    if d.parsed_description is not None:
        describe: Any = d.parsed_description
    else:
        describe = _RemoteDescribe(client, d.pid) if d.has_parsed_description else None
    prim = _PRIMITIVE_CLASSES[PrimitiveKind(d.kind)](d.pid, _RemoteFn(client, d.pid), d.name, d.description, match, argparse, describe,
               min_args=d.parameters.min_args, max_args=d.parameters.max_args)
    prim.param_names = tuple(d.parameters.names)
    return prim


_PRIMITIVE_CLASSES = {PrimitiveKind.ACTION: ActionPrimitive,
                      PrimitiveKind.CONDITION: ConditionalPrimitive}
"""The core class that stands for a described primitive of each kind (the wire admits only
these kinds; an unknown one is a ValueError, never a silent action)."""


class ProxyLibrary:
    """A primitive library living in the server at ``client.namespace`` (duck-typed)."""

    def __init__(self, client: LibraryClient) -> None:
        self.client = client
        self._built_for: LibraryDescription | None = None
        self._ordered: list[Any] = []
        self._by_pid: dict[str, Any] = {}
        self._lock = threading.Lock()

    @property
    def target(self) -> str:
        """The server's namespace."""
        return self.client.namespace

    @property
    def call_timeout(self) -> float:
        """Seconds each remote call may take."""
        return self.client.call_timeout

    @call_timeout.setter
    def call_timeout(self, value: float) -> None:
        self.client.call_timeout = float(value)

    def _current(self) -> tuple[list[Any], dict[str, Any]]:
        description = self.client.description
        with self._lock:
            if description is not self._built_for:
                prims = [] if description is None else \
                    [_proxy_primitive(self.client, d) for d in description.primitives]
                self._ordered = prims
                self._by_pid = {p.pid: p for p in prims}
                self._built_for = description
            return self._ordered, self._by_pid

    @property
    def available(self) -> bool:
        """True once the server's description has arrived."""
        return self.client.description is not None

    def library_name(self) -> str:
        """The served library's name."""
        description = self.client.description
        if description is None:
            return f"<no library at {self.client.namespace}>"
        return description.library

    @property
    def run_ig_name(self) -> str:
        """The served library's name for the built-in ``run_ig``."""
        description = self.client.description
        return description.run_ig_name if description is not None else "run_ig"

    def primitives(self) -> list[Any]:
        """Every primitive, in the served library's order."""
        return list(self._current()[0])

    def get(self, pid: str) -> Any:
        """The primitive with id ``pid``, or None."""
        return self._current()[1].get(pid)


class RemoteMemory:
    """Stands for the memory object living in the primitive server."""

    def __init__(self, client: LibraryClient) -> None:
        self.client = client

    def memory_name(self) -> str:
        """The remote memory's name."""
        description = self.client.description
        return description.memory if description is not None else "<remote memory>"

    def get_queued_ig(self) -> Any:
        """The graph name queued in the remote memory (for an argument-less ``run_ig``)."""
        return self.client.get_queued_ig()
