"""The rclpy behaviour taig_ros.spinning relies on, tested on rclpy alone (no TAIG code).

rclpy does not document these; if an rclpy release changes one, this file fails and
docs/decisions/threading.md says what depends on it:

1. ``SingleThreadedExecutor.spin_once`` called from inside a callback of that executor runs
   one other ready callback on the calling thread and returns; the callback it was called
   from is not run again meanwhile, and goes on normally afterwards (wait_until's nested
   spinning).
2. ``spin_once(timeout_sec=t)`` from inside a callback returns after about ``t`` s when
   nothing is ready (wait_until's bounded waits).
3. ``spin_once`` may be called by different threads one after the other (never at once): the
   callbacks are served whichever thread spins (the relay's baton).
4. ``Executor.shutdown`` wakes a ``spin_once`` blocked in another thread, which then returns
   (Relay.stop).
"""
from __future__ import annotations

import threading
import time

import pytest
from ros_fleet import next_domain_id

pytestmark = pytest.mark.ros


@pytest.fixture
def ros():
    """A context, a node on it with one reentrant group, a SingleThreadedExecutor."""
    import rclpy
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    context = Context()
    rclpy.init(context=context, domain_id=next_domain_id())
    node = Node("relied_on", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        yield node, executor, ReentrantCallbackGroup()
    finally:
        executor.shutdown(timeout_sec=5.0)
        node.destroy_node()
        context.try_shutdown()


def _matched(*publishers) -> None:
    deadline = time.monotonic() + 10
    while not all(p.get_subscription_count() for p in publishers):
        assert time.monotonic() < deadline, "publishers never matched"
        time.sleep(0.01)


def _spin_until(executor, done, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while not done():
        assert time.monotonic() < deadline, "timed out spinning"
        executor.spin_once(timeout_sec=0.1)


def test_spin_once_inside_a_callback_runs_one_other_callback_on_this_thread(ros):
    from std_msgs.msg import String

    node, executor, group = ros
    log: list[tuple[str, int]] = []

    def on_outer(_msg):
        log.append(("outer start", threading.get_ident()))
        answers = sum(name == "answer" for name, _ in log)
        answer_pub.publish(String(data="x"))
        deadline = time.monotonic() + 10
        while sum(name == "answer" for name, _ in log) == answers \
                and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)  # nested in this callback
        log.append(("outer end", threading.get_ident()))

    def on_answer(_msg):
        log.append(("answer", threading.get_ident()))

    node.create_subscription(String, "outer", on_outer, 10, callback_group=group)
    node.create_subscription(String, "answer", on_answer, 10, callback_group=group)
    outer_pub = node.create_publisher(String, "outer", 10)
    answer_pub = node.create_publisher(String, "answer", 10)
    _matched(outer_pub, answer_pub)
    outer_pub.publish(String(data="go"))
    _spin_until(executor, lambda: any(name == "outer end" for name, _ in log))
    me = threading.get_ident()
    assert log == [("outer start", me), ("answer", me), ("outer end", me)], log
    # nothing left behind: a later message is served as usual, exactly once
    outer_pub.publish(String(data="again"))
    _spin_until(executor, lambda: len(log) == 6)
    executor.spin_once(timeout_sec=0.2)
    assert [name for name, _ in log] == ["outer start", "answer", "outer end"] * 2, log


def test_spin_once_with_a_timeout_inside_a_callback_returns_when_nothing_is_ready(ros):
    from std_msgs.msg import String

    node, executor, group = ros
    took: list[float] = []

    def on_outer(_msg):
        start = time.monotonic()
        executor.spin_once(timeout_sec=0.2)  # nothing else is ready
        took.append(time.monotonic() - start)

    node.create_subscription(String, "outer", on_outer, 10, callback_group=group)
    outer_pub = node.create_publisher(String, "outer", 10)
    _matched(outer_pub)
    outer_pub.publish(String(data="go"))
    _spin_until(executor, lambda: took)
    assert len(took) == 1 and 0.15 <= took[0] < 5.0, took  # returned; the outer ran once


def test_spin_once_serves_callbacks_from_whichever_thread_spins_in_turn(ros):
    from std_msgs.msg import String

    node, executor, group = ros
    served: list[tuple[str, int]] = []
    node.create_subscription(String, "turns", lambda m: served.append((m.data,
                                                                       threading.get_ident())),
                             10, callback_group=group)
    pub = node.create_publisher(String, "turns", 10)
    _matched(pub)

    def spin_for(text: str) -> None:
        pub.publish(String(data=text))
        _spin_until(executor, lambda: any(t == text for t, _ in served))

    spin_for("main")
    other = threading.Thread(target=spin_for, args=("other",))
    other.start()
    other.join(20)
    spin_for("main again")
    assert [text for text, _ in served] == ["main", "other", "main again"]
    assert served[0][1] == served[2][1] != served[1][1]


def test_shutdown_wakes_a_spin_once_blocked_in_another_thread(ros):
    _node, executor, _group = ros
    returned = threading.Event()

    def spin() -> None:
        executor.spin_once()  # no timeout: nothing is ready, it blocks
        returned.set()

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    time.sleep(0.2)  # let it block in the wait set (no condition to wait for: it blocks)
    assert not returned.is_set()
    executor.shutdown(timeout_sec=5.0)
    assert returned.wait(5.0), "spin_once did not return after shutdown"
