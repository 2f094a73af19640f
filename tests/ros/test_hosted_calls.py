"""Hosted calls (PrimitiveServer.call_here): a node of the server's process runs the server's
primitives on the server's memory, never on the spinning thread, while callbacks are served.

Each primitive here waits for its cancel token — the caller's current token, as a dialogue
turn's — which a timer callback of the same executor fires: a call that held the spinning
thread would never end (the wait would time out), so the tests need no clock.
"""
from __future__ import annotations

import threading

import pytest

from taig_core import ActionPrimitive, BasePrimitiveLibrary, CancelToken, DefaultMemory
from taig_core.cancel import CANCELLED, reset_current, set_current

pytestmark = pytest.mark.ros


class BlockingLibrary(BasePrimitiveLibrary):
    """``block``: records its thread, then waits (at most 30 s) for its cancel token."""

    def __init__(self) -> None:
        self.threads: list[int] = []
        self.running = threading.Event()
        super().__init__()

    def library_name(self) -> str:
        return "Blocking_Library"

    def list_action_primitives(self) -> list:
        return [ActionPrimitive("block", self.block, "Block", "Wait for the cancel token.")]

    def list_conditional_primitives(self) -> list:
        return []

    def block(self, memory, *, token) -> None:
        self.threads.append(threading.get_ident())
        memory.set("blocked", True)
        self.running.set()
        token.wait(30.0)


@pytest.fixture
def hosted(ros_context):
    """A primitive server and a caller node on one relay-spun executor (as in the robot
    process), and the caller's token, which the timer fires once the primitive runs."""
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.node import Node

    from taig_ros.nodes.primitive_server import PrimitiveServer
    from taig_ros.runtime import SpinThread

    context = ros_context
    library, memory = BlockingLibrary(), DefaultMemory()
    server = PrimitiveServer(library, memory, namespace="/hosted", context=context)
    caller = Node("caller", namespace="/hosted", context=context)
    hosted = server.hosted_library()
    stopped: list[bool] = []
    token = CancelToken()

    def fire() -> None:
        if library.running.is_set() and not stopped:
            stopped.append(token.cancel(CANCELLED, "stopped by a callback"))

    caller.group = ReentrantCallbackGroup()  # as the manager's: its callbacks overlap
    caller.create_timer(0.01, fire, callback_group=caller.group)
    spin = SpinThread([server, caller], context=context)
    try:
        yield server, caller, hosted, library, memory, stopped, token
    finally:
        spin.stop()
        server.close()
        for node in (caller, server):
            node.destroy_node()


def _call(hosted, record: dict, token: CancelToken) -> None:
    from taig_ros.runtime import on_spinning_thread

    record["thread"] = threading.get_ident()
    record["on_spinning_thread"] = on_spinning_thread()
    previous = set_current(token)
    try:
        hosted.get("block").fn(None)
    except Exception as exc:  # noqa: BLE001 - recorded for the test
        record["error"] = f"{type(exc).__name__}: {exc}"
    finally:
        reset_current(previous)
    record["still_spinning"] = on_spinning_thread()


def test_a_callback_hands_the_spinning_on_and_runs_the_primitive_itself(hosted):
    from std_msgs.msg import String

    from taig_ros.runtime import wait_until

    server, caller, hosted_library, library, memory, stopped, token = hosted
    record: dict = {}
    done = threading.Event()

    def on_ask(_msg) -> None:
        _call(hosted_library, record, token)
        done.set()

    caller.create_subscription(String, "ask", on_ask, 10, callback_group=caller.group)
    ask = caller.create_publisher(String, "ask", 10)
    assert wait_until(lambda: ask.get_subscription_count() > 0, 10.0)
    ask.publish(String(data="go"))
    assert done.wait(40), record
    assert record["on_spinning_thread"] and not record["still_spinning"], record  # detached
    assert library.threads == [record["thread"]]  # no hand-off: the callback's own thread
    assert stopped == [True], stopped  # the timer ran while the primitive did
    assert "stopped by a callback" in record["error"] and "stopped early" in record["error"]
    assert "in this process" in record["error"], record
    assert memory.get("blocked") is True  # the server's own memory object


def test_a_nested_callback_gives_the_primitive_to_a_worker_and_waits_serving_callbacks(hosted):
    from std_msgs.msg import String

    from taig_ros.runtime import wait_until

    server, caller, hosted_library, library, memory, stopped, token = hosted
    record: dict = {}
    done = threading.Event()

    def on_outer(_msg) -> None:  # waits on the spinning thread: callbacks run nested in it
        inner.publish(String(data="go"))
        record["outer_done"] = wait_until(done.is_set, 40.0, done)

    def on_inner(_msg) -> None:
        _call(hosted_library, record, token)
        done.set()

    caller.create_subscription(String, "outer", on_outer, 10, callback_group=caller.group)
    caller.create_subscription(String, "inner", on_inner, 10, callback_group=caller.group)
    outer = caller.create_publisher(String, "outer", 10)
    inner = caller.create_publisher(String, "inner", 10)
    assert wait_until(lambda: outer.get_subscription_count() > 0
                      and inner.get_subscription_count() > 0, 10.0)
    outer.publish(String(data="go"))
    assert done.wait(40), record
    assert record["on_spinning_thread"] and record["still_spinning"], record  # nested: no detach
    assert library.threads and library.threads != [record["thread"]]  # a worker ran it
    assert stopped == [True], stopped
    assert "stopped early" in record["error"], record
    assert wait_until(lambda: "outer_done" in record, 10.0) and record["outer_done"]


def test_the_server_closing_fires_a_running_hosted_call(hosted):
    from taig_ros.runtime import wait_until

    server, caller, hosted_library, library, memory, stopped, token = hosted
    stopped.append(False)  # the timer is off for this test
    record: dict = {}
    thread = threading.Thread(target=_call, args=(hosted_library, record, token), daemon=True)
    thread.start()  # not a callback: the primitive runs right in this thread
    assert wait_until(library.running.is_set, 20.0, library.running)
    server.close()
    thread.join(40)
    assert not thread.is_alive()
    assert "the primitive server is shutting down" in record["error"], record
    assert library.threads == [record["thread"]]


def test_the_hosted_parameters_are_the_managers_own(tmp_path, ros_context):
    """The robot process passes ``dialogue.<name>`` for each of HOSTED_PARAMETERS: the table
    must name every parameter the manager declares, with its type."""
    from rclpy.parameter import Parameter

    from taig_ros.nodes.interactive_manager import HOSTED_PARAMETERS, InteractiveManagerNode

    node = InteractiveManagerNode(namespace="/table", context=ros_context, parameter_overrides=[
        Parameter("library", value="/table"), Parameter("graph_dir", value=str(tmp_path))])
    try:
        rclpys_own = {"use_sim_time", "start_type_description_service"}
        names = set(node.list_parameters([], 0).names) - rclpys_own
        declared = {name: type(node.get_parameter(name).value) for name in names}
        assert declared == HOSTED_PARAMETERS
    finally:
        node.close()
        node.destroy_node()
