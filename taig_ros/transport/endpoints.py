"""Publishers and subscriptions for the JSON-envelope topics of :mod:`taig_interfaces_py.names`.

A subscription made here decodes strictly and hands the callback a typed message; anything that
does not decode is counted, logged with the reason, and dropped — the node carries on.
An :class:`Outbox` encodes and publishes on its own thread, in order, so a graph worker or a
callback never pays for encoding or for DDS writes of events and statuses.

The project's publishers and subscriptions are made without rclpy's default QoS event handlers
(:func:`publisher_events`, :func:`subscription_events`; every node of ours is a
:class:`LeanNode`, which makes that its default): rclpy adds two per endpoint, each a waitable
the executor walks in Python at every wait-set rebuild. What is lost is a log line when a
foreign endpoint asks for an incompatible QoS; every endpoint of ours takes its QoS from
:mod:`taig_interfaces_py.names`. The wire and what we measured: docs/decisions/json-wire-and-rpc.md.
"""
from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from typing import Any

from rclpy.node import Node
from std_msgs.msg import String

from taig_interfaces_py import Endpoint, Message, WireError, decode, encode, unbatch
from taig_interfaces_py.wire import MAX_WIRE_BYTES


def short(text: Any, limit: int = 160) -> str:
    """``text`` as a one-line excerpt for a log line."""
    value = repr(text) if not isinstance(text, str) else text
    value = value.replace("\n", "\\n")
    return value if len(value) <= limit else value[:limit] + "..."


class Rejections:
    """Counts rejected inputs per topic (thread-safe), for logs and tests."""

    def __init__(self) -> None:
        self._counts: dict[str, int] = {}
        self._lock = threading.Lock()

    def add(self, topic: str) -> int:
        with self._lock:
            self._counts[topic] = self._counts.get(topic, 0) + 1
            return self._counts[topic]

    def count(self, topic: str | None = None) -> int:
        with self._lock:
            if topic is None:
                return sum(self._counts.values())
            return self._counts.get(topic, 0)


def reject(node: Any, rejections: Rejections, topic: str, reason: str, raw: Any) -> None:
    """Log and count one rejected input."""
    n = rejections.add(topic)
    node.get_logger().warning(f"rejected message #{n} on {topic}: {reason} (got {short(raw)})")


def publisher_events() -> Any:
    """Event callbacks for a publisher: none, not even rclpy's defaults (module docstring)."""
    from rclpy.event_handler import PublisherEventCallbacks

    return PublisherEventCallbacks(use_default_callbacks=False)


def subscription_events(**callbacks: Any) -> Any:
    """Event callbacks for a subscription: only ``callbacks`` (e.g. ``liveliness=``), not
    rclpy's defaults (module docstring)."""
    from rclpy.event_handler import SubscriptionEventCallbacks

    return SubscriptionEventCallbacks(use_default_callbacks=False, **callbacks)


class LeanNode(Node):
    """An rclpy node whose publishers and subscriptions get no default QoS event handlers
    (module docstring) unless the caller passes ``event_callbacks`` of its own. Every node of
    the project is one; only the plain-rclpy baselines of the benchmarks are not."""

    def create_publisher(self, *args: Any, event_callbacks: Any = None, **kwargs: Any) -> Any:
        return super().create_publisher(
            *args, event_callbacks=event_callbacks or publisher_events(), **kwargs)

    def create_subscription(self, *args: Any, event_callbacks: Any = None,
                            **kwargs: Any) -> Any:
        return super().create_subscription(
            *args, event_callbacks=event_callbacks or subscription_events(), **kwargs)


def envelope_publisher(node: Any, endpoint: Endpoint, name: str | None = None) -> Any:
    """A ``std_msgs/String`` publisher on ``endpoint`` (or the absolute ``name``), its QoS preset."""
    return node.create_publisher(String, name or endpoint.name, endpoint.qos.to_profile(),
                                 event_callbacks=publisher_events())


def publish(publisher: Any, message: Message) -> None:
    """Publish ``message`` as an envelope."""
    publisher.publish(String(data=encode(message)))


def envelope_subscription(
    node: Any,
    endpoint: Endpoint,
    callback: Callable[[Any], None],
    rejections: Rejections,
    callback_group: Any = None,
    name: str | None = None,
    event_callbacks: Any = None,
) -> Any:
    """Subscribe to ``endpoint`` (or the absolute ``name``); ``callback`` gets decoded messages.

    Garbage is rejected with a logged reason. An exception from ``callback`` is logged too,
    never propagated into the executor. ``event_callbacks``: a :func:`subscription_events`.
    """
    topic = name or endpoint.name
    expected = endpoint.payload

    def on_message(msg: String) -> None:
        try:
            message = decode(msg.data, expected)
        except WireError as exc:
            reject(node, rejections, topic, exc.reason, msg.data)
            return
        except Exception as exc:  # noqa: BLE001 - RecursionError, MemoryError...: still garbage
            reject(node, rejections, topic, f"undecodable: {type(exc).__name__}: {exc}", msg.data)
            return
        try:
            for one in unbatch(message):
                callback(one)
        except Exception as exc:  # noqa: BLE001 - one bad message must not stop the node
            node.get_logger().error(
                f"handling {message.TYPE} on {topic} failed: {type(exc).__name__}: {exc}")

    return node.create_subscription(String, topic, on_message, endpoint.qos.to_profile(),
                                    callback_group=callback_group,
                                    event_callbacks=event_callbacks or subscription_events())


def guarded(node: Any, what: str, callback: Callable[..., Any],
            refuse: Callable[..., Any]) -> Callable[..., Any]:
    """``callback`` whose unexpected errors become ``refuse(reason, *args)`` plus a log line
    (for service and parameter callbacks, which must answer)."""
    def wrapper(*args: Any) -> Any:
        try:
            return callback(*args)
        except Exception as exc:  # noqa: BLE001 - a callback boundary: refuse, never crash
            reason = f"{what} failed: {type(exc).__name__}: {short(str(exc))}"
            node.get_logger().error(reason)
            return refuse(reason, *args)
    return wrapper


def refuse_trigger(reason: str, _request: Any, response: Any) -> Any:
    """A ``std_srvs/Trigger`` refusal (for :func:`guarded`)."""
    response.success = False
    response.message = reason
    return response


def refuse_parameters(reason: str, _params: Any) -> Any:
    """A refused parameter change (for :func:`guarded`)."""
    from rcl_interfaces.msg import SetParametersResult

    return SetParametersResult(successful=False, reason=reason)


def wait_for_reader(publisher: Any, deadline: float, poll: float = 0.002) -> bool:
    """Wait until ``publisher`` has a matched subscriber or ``time.time()`` passes ``deadline``.

    A message sent before the requester's reader has matched a volatile topic is lost; replies
    wait (briefly) for it. True when a subscriber is matched.
    """
    while publisher.get_subscription_count() == 0:
        if time.time() >= deadline:
            return False
        time.sleep(poll)
    return True


class Outbox:
    """Publishes messages on a background thread, in the order they were put.

    :meth:`put` costs a queue append; the thread builds each message (``make()`` may be a
    closure, so even the message object is made off the caller's thread), encodes it and
    publishes it. A message that cannot be built or encoded is logged and skipped.

    A publisher registered with :meth:`batch` gets the messages that queued up for it packed
    into one: when its last publish was less than ``interval`` ago, the thread collects what
    comes for it until then (or until a message for another publisher, or ``limit`` messages),
    and publishes ``pack(messages)``. A lone message goes out as it is, at once; a flood becomes
    at most ``1/interval`` messages a second, each taken by a subscriber at the cost of one.
    (Dropped design: a fixed batching delay — it would hold every lone event back too.)
    """

    def __init__(self, node: Any, name: str = "outbox") -> None:
        self.node = node
        self._items: queue.SimpleQueue[tuple[Any, Any] | None] = queue.SimpleQueue()
        self._packers: dict[int, tuple[Callable[[list[Any]], Any], float, int]] = {}
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self._thread.start()

    def put(self, publisher: Any, message: Any) -> None:
        """Publish ``message`` (a :class:`Message`, plain text, or a callable returning one)
        on ``publisher`` soon, after everything put before it."""
        self._items.put((publisher, message))

    def batch(self, publisher: Any, pack: Callable[[list[Any]], Any], interval: float = 0.002,
              limit: int = 500) -> None:
        """Pack ``publisher``'s queued-up messages with ``pack`` (a list of built messages ->
        one message), publishing it at most once per ``interval`` s (call before :meth:`put`)."""
        self._packers[id(publisher)] = (pack, interval, limit)

    def _loop(self) -> None:
        waiting: list[Any] = []  # the item read past a batch, published next
        last: dict[int, float] = {}
        while True:
            item = waiting.pop() if waiting else self._items.get()
            if item is None:
                return
            publisher, message = item
            packer = self._packers.get(id(publisher))
            if packer is None:
                self._publish(publisher, message)
                continue
            pack, interval, limit = packer
            group = [message]
            until = last.get(id(publisher), 0.0) + interval
            while len(group) < limit:
                try:
                    wait = until - time.monotonic()
                    following = self._items.get(timeout=wait) if wait > 0 else \
                        self._items.get_nowait()
                except queue.Empty:
                    break
                if following is None or following[0] is not publisher:
                    waiting.append(following)
                    break
                group.append(following[1])
            self._publish_group(publisher, pack, group)
            last[id(publisher)] = time.monotonic()

    def _publish_group(self, publisher: Any, pack: Callable[[list[Any]], Any],
                       group: list[Any]) -> None:
        """Publish ``group`` packed; one at a time if packing fails or is too large to decode."""
        built = []
        for message in group:
            try:
                built.append(message() if callable(message) else message)
            except Exception as exc:  # noqa: BLE001 - one bad message must not stop the others
                self._warn(exc)
        data = None
        if len(built) > 1:
            try:
                data = encode(pack(built))
            except Exception as exc:  # noqa: BLE001 - sent unpacked instead
                self._warn(exc)
        if data is None or len(data) > MAX_WIRE_BYTES:
            for message in built:
                self._publish(publisher, message)
        else:
            self._publish(publisher, data)

    def _warn(self, exc: Exception) -> None:
        try:
            self.node.get_logger().warning(
                f"could not publish a message: {type(exc).__name__}: {short(str(exc))}")
        except Exception:  # noqa: BLE001 - the node is gone (shutting down)
            pass

    def _publish(self, publisher: Any, message: Any) -> None:
        try:
            if callable(message):
                message = message()
            data = message if isinstance(message, str) else encode(message)
            publisher.publish(String(data=data))
        except Exception as exc:  # noqa: BLE001 - one bad message must not stop the others
            self._warn(exc)

    def close(self, timeout: float = 2.0) -> None:
        """Publish what is queued (waiting at most ``timeout`` s), then stop the thread."""
        self._items.put(None)
        self._thread.join(timeout)
