"""The proxy that lets taig_core run graphs against a library served by another node.

:class:`LibraryClient` talks to one primitive server (by namespace): it keeps the server's
latched description, and sends calls and text-matching requests with correlation ids and
absolute deadlines. Answers are not routed through the owning node's executor: they arrive on a
private, hidden node whose SingleThreadedExecutor the *calling* thread spins (``spin_once``, with
a timeout) until its answer is in — one thread at a time takes messages and hands other callers
theirs. That saves two thread hand-offs per call over an executor-dispatched callback, and it
never uses ``spin_until_future_complete``. The owning node (which receives the latched
description) must be spun by an executor in another thread.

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
import os
import re
import threading
import time
from typing import Any

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import String

from taig_core import ActionPrimitive, ConditionalPrimitive, RunIgPrimitive, TaigError
from taig_interfaces_py import (
    LibraryDescription,
    PrimitiveCall,
    PrimitiveDescription,
    PrimitiveResult,
    TextMatchRequest,
    TextMatchResult,
    encode,
    names,
    new_request_id,
)

from .endpoints import Rejections, envelope_publisher, envelope_subscription

LIVENESS_POLL = 0.1
"""While waiting for an answer, how often to check that the server is still matched (s)."""
MATCH_POLL = 0.005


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
    __slots__ = ("event", "message")

    def __init__(self) -> None:
        self.event = threading.Event()
        self.message: Any = None


class LibraryClient:
    """A connection from ``node`` to the primitive server in ``namespace``."""

    _ids = itertools.count()

    def __init__(self, node: Any, namespace: str, *, call_timeout: float = 5.0,
                 callback_group: Any = None, rejections: Rejections | None = None) -> None:
        self.node = node
        self.namespace = normalize_namespace(namespace)
        if not valid_namespace(self.namespace):
            raise TaigError(f"'{namespace}' is not a valid ROS namespace (e.g. /pepper)")
        self.call_timeout = float(call_timeout)
        self.rejections = rejections or Rejections()
        self._prefix = f"c{next(self._ids)}-"
        ns = "" if self.namespace == "/" else self.namespace
        self.call_topic = names.LIBRARY_CALL.resolve(ns)
        self._pending: dict[str, _Waiter] = {}
        self._lock = threading.Lock()
        self._description: LibraryDescription | None = None
        self.description_listeners: list[Any] = []
        """Callables given each new description (on an executor thread of ``node``)."""
        self._described = threading.Event()
        self._call_pub = envelope_publisher(node, names.LIBRARY_CALL, self.call_topic)
        self._match_pub = envelope_publisher(node, names.LIBRARY_MATCH,
                                             names.LIBRARY_MATCH.resolve(ns))
        # answers go to a private node that the waiting caller spins itself
        self._inbox = Node(f"_taig_library_client_{os.getpid()}_{self._prefix[1:-1]}",
                           context=node.context, start_parameter_services=False,
                           enable_rosout=False)
        self._inbox_executor = SingleThreadedExecutor(context=node.context)
        self._inbox_executor.add_node(self._inbox)
        self._turn = threading.Condition()
        self._taking = False
        self._result_sub = envelope_subscription(
            self._inbox, names.LIBRARY_RESULT, self._on_answer, self.rejections, None,
            names.LIBRARY_RESULT.resolve(ns))
        self._match_result_sub = envelope_subscription(
            self._inbox, names.LIBRARY_MATCH_RESULT, self._on_answer, self.rejections, None,
            names.LIBRARY_MATCH_RESULT.resolve(ns))
        self._description_sub = envelope_subscription(
            node, names.LIBRARY_DESCRIPTION, self._on_description, self.rejections,
            callback_group, names.LIBRARY_DESCRIPTION.resolve(ns))

    # --- description -----------------------------------------------------------------------
    def _on_description(self, description: LibraryDescription) -> None:
        with self._lock:
            self._description = description
            listeners = list(self.description_listeners)
        self._described.set()
        for listener in listeners:
            listener(description)

    @property
    def description(self) -> LibraryDescription | None:
        """The latest description the server published (None before the first)."""
        with self._lock:
            return self._description

    def wait_for_description(self, timeout: float) -> LibraryDescription | None:
        """The description, waiting up to ``timeout`` s for the first one."""
        self._described.wait(max(0.0, timeout))
        return self.description

    def server_present(self) -> bool:
        """True while a server subscribes to our calls and publishes results to us."""
        return (self._call_pub.get_subscription_count() > 0
                and self._result_sub.get_publisher_count() > 0)

    # --- requests --------------------------------------------------------------------------
    def _on_answer(self, message: PrimitiveResult | TextMatchResult) -> None:
        with self._lock:
            waiter = self._pending.get(message.request_id)
        if waiter is not None:  # answers to others, or to requests given up on, are ignored
            waiter.message = message
            waiter.event.set()
            with self._turn:
                self._turn.notify_all()

    def _matched(self, publisher: Any, subscription: Any) -> bool:
        return publisher.get_subscription_count() > 0 and subscription.get_publisher_count() > 0

    def _await(self, waiter: _Waiter, timeout: float) -> bool:
        """Take answers until ``waiter``'s has come (True) or ``timeout`` s passed (False).

        One caller at a time spins the inbox; the others wait to be handed their answer or
        for their turn to spin.
        """
        if waiter.event.is_set():
            return True
        with self._turn:
            if self._taking:
                self._turn.wait(timeout)
                return waiter.event.is_set()
            self._taking = True
        try:
            self._inbox_executor.spin_once(timeout_sec=timeout)
        except Exception as exc:  # noqa: BLE001 - the context is going down
            if self.node.context.ok():
                raise
            raise RemoteCallError("ROS is shutting down") from exc
        finally:
            with self._turn:
                self._taking = False
                self._turn.notify_all()
        return waiter.event.is_set()

    def _request(self, publisher: Any, subscription: Any, message: Any, what: str,
                 timeout: float) -> Any:
        waiter = _Waiter()
        with self._lock:
            self._pending[message.request_id] = waiter
        try:
            while not self._matched(publisher, subscription):
                if time.time() >= message.deadline:
                    raise ServerUnavailable(
                        f"no primitive server at {self.namespace}: nothing answers on "
                        f"{self.call_topic} (waited {timeout:.2f} s for {what})")
                time.sleep(MATCH_POLL)
            publisher.publish(String(data=encode(message)))
            while True:
                remaining = message.deadline - time.time()
                if remaining <= 0:
                    raise RemoteTimeout(
                        f"no answer from the primitive server at {self.namespace} for {what} "
                        f"within {timeout:.2f} s (call_timeout): the server may be down or busy")
                if self._await(waiter, min(remaining, LIVENESS_POLL)):
                    return waiter.message
                if not self._matched(publisher, subscription):
                    raise ServerUnavailable(
                        f"the primitive server at {self.namespace} went away during {what}")
        finally:
            with self._lock:
                self._pending.pop(message.request_id, None)

    def call(self, pid: str, args: tuple | list = (), timeout: float | None = None) -> Any:
        """Call primitive ``pid`` on the server; its JSON value, or :class:`RemoteCallError`."""
        timeout = self.call_timeout if timeout is None else float(timeout)
        call = PrimitiveCall(request_id=new_request_id(self._prefix), pid=pid, args=tuple(args),
                             deadline=time.time() + timeout)
        result: PrimitiveResult = self._request(self._call_pub, self._result_sub, call,
                                                f"primitive '{pid}'", timeout)
        if not result.ok:
            raise RemotePrimitiveError(f"{result.error} (on the primitive server at "
                                       f"{self.namespace})")
        return result.value

    def get_queued_ig(self, timeout: float | None = None) -> Any:
        """The graph name queued in the server's memory (None when none)."""
        timeout = self.call_timeout if timeout is None else float(timeout)
        call = PrimitiveCall(request_id=new_request_id(self._prefix), pid="",
                             op="get_queued_ig", deadline=time.time() + timeout)
        result: PrimitiveResult = self._request(self._call_pub, self._result_sub, call,
                                                "the queued graph", timeout)
        if not result.ok:
            raise RemotePrimitiveError(f"{result.error} (on the primitive server at "
                                       f"{self.namespace})")
        return result.value

    def text(self, op: str, pid: str, text: str = "", args: tuple | list = (),
             timeout: float | None = None) -> TextMatchResult:
        """Run primitive ``pid``'s match / parse_args / describe function on the server."""
        timeout = self.call_timeout if timeout is None else float(timeout)
        request = TextMatchRequest(request_id=new_request_id(self._prefix), op=op, pid=pid,
                                   text=text, args=tuple(args), deadline=time.time() + timeout)
        result: TextMatchResult = self._request(self._match_pub, self._match_result_sub, request,
                                                f"{op} of '{pid}'", timeout)
        if not result.ok:
            raise RemotePrimitiveError(f"{result.error} (on the primitive server at "
                                       f"{self.namespace})")
        return result

    def close(self) -> None:
        """Destroy this client's publishers, subscriptions and private node."""
        for entity in (self._call_pub, self._match_pub):
            self.node.destroy_publisher(entity)
        self.node.destroy_subscription(self._description_sub)
        self._inbox_executor.shutdown(timeout_sec=1.0)
        self._inbox.destroy_node()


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
    cls = ConditionalPrimitive if d.kind == "condition" else ActionPrimitive
    prim = cls(d.pid, _RemoteFn(client, d.pid), d.name, d.description, match, argparse, describe,
               min_args=d.parameters.min_args, max_args=d.parameters.max_args)
    prim.param_names = tuple(d.parameters.names)
    prim.remote = True
    return prim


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
