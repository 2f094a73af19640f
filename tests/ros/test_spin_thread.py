"""Relay spinning (taig_ros.spinning, through runtime.SpinThread): it survives entity churn,
callbacks detach or wait while the node is served, nested callbacks hand work to the relay's
other threads, and a full relay refuses at once."""
from __future__ import annotations

import threading
import time

import pytest
from ros_fleet import next_domain_id

from taig_ros.runtime import SpinThread

pytestmark = pytest.mark.ros


def test_spinning_survives_subscriptions_destroyed_from_another_thread():
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    context = Context()
    rclpy.init(context=context, domain_id=next_domain_id())
    node = Node("spin_churn", context=context)
    latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
    pub = node.create_publisher(String, "churn", latched)
    pub.publish(String(data="x"))
    spin = SpinThread([node], context=context)
    try:
        # Churn hard enough that a destruction lands inside a wait-set build (it did within a
        # hundred rounds before the spin loop tolerated it).
        for _ in range(120):
            sub = node.create_subscription(String, "churn", lambda _m: None, latched)
            time.sleep(0.001)
            node.destroy_subscription(sub)
        assert spin._thread.is_alive(), "the spin thread died"
        got = threading.Event()
        node.create_subscription(String, "churn", lambda _m: got.set(), latched)
        assert got.wait(10), "callbacks stopped being served after the churn"
    finally:
        spin.stop()
        node.destroy_node()
        context.try_shutdown()


def test_a_detached_callback_blocks_while_another_thread_spins_on():
    """runtime.detach: a callback hands the spinning on and may then block; later callbacks
    are served meanwhile (on a standby thread), by a relay that reuses its threads."""
    import rclpy
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.context import Context
    from rclpy.node import Node
    from std_msgs.msg import String

    from taig_ros.runtime import detach

    context = Context()
    rclpy.init(context=context, domain_id=next_domain_id())
    node = Node("relay", context=context)
    release = threading.Event()
    served: list[tuple[str, bool, threading.Thread]] = []
    second = threading.Event()

    def on_message(msg):
        text = msg.data
        detached = detach()
        served.append((text, detached, threading.current_thread()))  # objects: idents get reused
        if text == "block":
            release.wait(10)
        else:
            second.set()

    group = ReentrantCallbackGroup()
    node.create_subscription(String, "relay", on_message, 10, callback_group=group)
    pub = node.create_publisher(String, "relay", 10)
    spin = SpinThread([node], context=context)
    try:
        deadline = time.monotonic() + 10
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.01)
        pub.publish(String(data="block"))
        pub.publish(String(data="next"))
        assert second.wait(10), served  # served while the first callback still blocks
        assert not release.is_set()
        assert [(text, detached) for text, detached, _ in served] == [("block", True),
                                                                        ("next", True)]
        assert served[0][2] != served[1][2]  # by another thread
        release.set()
        relay = spin.relay
        for i in range(20):  # the relay reuses its standbys, not a new thread per message
            # A thread whose callback has just returned is briefly not standing by yet; a
            # detach in that window starts one more thread (bounded by max_threads, and the
            # surplus ends). Publishing once a standby is back makes the count exact.
            deadline = time.monotonic() + 10
            while relay.standing_by == 0 and time.monotonic() < deadline:
                time.sleep(0.001)
            second.clear()
            pub.publish(String(data=f"m{i}"))
            assert second.wait(10)
        # at most the spinner and its SPARE_THREADS standbys ever ran a callback
        ids = {}
        trace = [(t, ids.setdefault(th, len(ids))) for t, _, th in served]
        assert len(ids) <= 3, " ".join(f"{t}:{i}" for t, i in trace)
    finally:
        release.set()
        spin.stop()
        node.destroy_node()
        context.try_shutdown()


def test_a_callback_waiting_with_wait_until_gets_its_answer_on_its_own_thread():
    """runtime.wait_until on the spinning thread: the waiting callback spins the node, so the
    answer's callback runs on the same thread (no hand-off) and other callbacks (a timer) are
    served during the wait; a nested callback cannot detach; off the spinning thread it is a
    plain wait."""
    import rclpy
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.context import Context
    from rclpy.node import Node
    from std_msgs.msg import String

    from taig_ros.runtime import detach, on_spinning_thread, wait_until

    context = Context()
    rclpy.init(context=context, domain_id=next_domain_id())
    node = Node("waiter", context=context)
    group = ReentrantCallbackGroup()
    answered = threading.Event()
    record: dict = {"ticks_during_wait": 0, "waiting": False}
    finished = threading.Event()

    def on_answer(_msg):
        record["answer_thread"] = threading.get_ident()
        record["answer_could_detach"] = detach()
        answered.set()

    def on_tick():
        if record["waiting"]:
            record["ticks_during_wait"] += 1

    def on_ask(_msg):
        record["ask_thread"] = threading.get_ident()
        record["on_spinning_thread"] = on_spinning_thread()
        record["waiting"] = True
        answer_pub.publish(String(data="answer"))
        record["got"] = wait_until(answered.is_set, 10.0, answered)
        # stay a moment more (the node is still served: the timer ticks)
        wait_until(lambda: record["ticks_during_wait"] >= 3, 10.0)
        record["waiting"] = False
        finished.set()

    node.create_subscription(String, "ask", on_ask, 10, callback_group=group)
    node.create_subscription(String, "answer", on_answer, 10, callback_group=group)
    node.create_timer(0.01, on_tick, callback_group=group)
    answer_pub = node.create_publisher(String, "answer", 10)
    ask_pub = node.create_publisher(String, "ask", 10)
    spin = SpinThread([node], context=context)
    try:
        assert wait_until(lambda: ask_pub.get_subscription_count() > 0
                          and answer_pub.get_subscription_count() > 0, 10.0)
        assert not on_spinning_thread()  # the test's thread: plain waits
        ask_pub.publish(String(data="ask"))
        assert finished.wait(20), record
        assert record["on_spinning_thread"] and record["got"], record
        assert record["answer_thread"] == record["ask_thread"], record
        assert record["answer_could_detach"] is False
        assert record["ticks_during_wait"] >= 3
    finally:
        spin.stop()
        node.destroy_node()
        context.try_shutdown()


def test_a_nested_callback_hands_its_work_to_another_relay_thread_and_a_full_relay_refuses():
    """runtime.run_detached: on the spinning thread the job runs right there, detached; from a
    nested callback (run while another waits in wait_until) it runs on another thread of the
    relay, two long jobs side by side; past max_threads a job is refused at once."""
    import rclpy
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from std_msgs.msg import String

    from taig_ros.runtime import Busy, Relay, on_spinning_thread, run_detached, wait_until

    context = Context()
    rclpy.init(context=context, domain_id=next_domain_id())
    node = Node("handoff", context=context)
    group = ReentrantCallbackGroup()
    release = threading.Event()
    record: dict = {"jobs": [], "refused": [], "nested_threads": []}

    def job(name):
        def run():
            record["jobs"].append((name, threading.get_ident(), on_spinning_thread()))
            if name != "top":
                release.wait(20)
        return run

    def on_top(_msg):
        record["top_thread"] = threading.get_ident()
        run_detached(job("top"))

    def on_outer(_msg):
        record["outer_thread"] = threading.get_ident()
        for name in ("a", "b", "c"):
            nested_pub.publish(String(data=name))
        record["outer_got"] = wait_until(lambda: len(record["jobs"]) == 3 and record["refused"],
                                         20.0)

    def on_nested(msg):
        record["nested_threads"].append(threading.get_ident())
        try:
            run_detached(job(msg.data))
        except Busy as exc:
            record["refused"].append((msg.data, str(exc)))

    node.create_subscription(String, "top", on_top, 10, callback_group=group)
    node.create_subscription(String, "outer", on_outer, 10, callback_group=group)
    node.create_subscription(String, "nested", on_nested, 10, callback_group=group)
    top_pub = node.create_publisher(String, "top", 10)
    outer_pub = node.create_publisher(String, "outer", 10)
    nested_pub = node.create_publisher(String, "nested", 10)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    relay = Relay(executor, max_threads=3)  # the waiting spinner, and "a" and "b"
    spinner = threading.Thread(target=relay.spin, daemon=True)
    spinner.start()
    try:
        assert wait_until(lambda: all(p.get_subscription_count() > 0
                                      for p in (top_pub, outer_pub, nested_pub)), 10.0)
        top_pub.publish(String(data="top"))
        assert wait_until(lambda: record["jobs"], 10.0), record
        assert record["jobs"][0] == ("top", record["top_thread"], False)  # here, detached
        outer_pub.publish(String(data="go"))
        assert wait_until(lambda: "outer_got" in record, 20.0) and record["outer_got"], record
        assert not release.is_set()  # "a" and "b" run side by side, both still blocked
        threads = {name: thread for name, thread, _ in record["jobs"]}
        assert set(record["nested_threads"]) == {record["outer_thread"]}  # nested in its wait
        assert len({threads["a"], threads["b"], record["outer_thread"]}) == 3, record
        assert record["refused"] == [("c", "all 3 threads of the spinning relay are busy")]
    finally:
        release.set()
        relay.stop()
        node.destroy_node()
        context.try_shutdown()


def test_a_callback_of_an_executor_no_relay_spins_cannot_run_detached():
    """Outside a relay's callback run_detached refuses loudly instead of starting a thread."""
    from taig_ros.runtime import NotSpinning, detach, run_detached

    ran: list[bool] = []
    with pytest.raises(NotSpinning, match="not run by taig_ros's spinning relay"):
        run_detached(lambda: ran.append(True))
    assert ran == [] and detach() is False
