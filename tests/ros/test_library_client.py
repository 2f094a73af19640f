"""The proxy against a real primitive server process: correlation, deadlines, errors."""
from __future__ import annotations

import threading
import time
import uuid

import pytest
from ros_fleet import MEMORY, PEPPER, START_TIMEOUT, next_domain_id

from taig_core import Executor, Graph, PrimitiveKind
from taig_interfaces_py import PrimitiveCall, PrimitiveResult, decode, encode, names
from taig_ros.runtime import SpinThread
from taig_ros.tools.supervisor import NodeSpec, Supervisor
from taig_ros.transport.remote_library import (
    LibraryClient,
    ProxyLibrary,
    RemoteMemory,
    RemotePrimitiveError,
    RemoteTimeout,
    ServerUnavailable,
)

pytestmark = pytest.mark.ros

NS = f"/lib{uuid.uuid4().hex[:8]}"


@pytest.fixture(scope="module")
def remote(tmp_path_factory):
    """A fake pepper server in its own process and a client node in this one."""
    import rclpy
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.context import Context
    from rclpy.node import Node

    domain = next_domain_id()
    log_dir = tmp_path_factory.mktemp("client_logs")
    supervisor = Supervisor(log_dir, domain_id=domain, stop_timeout=10.0, handle_signals=False)
    server = supervisor.start(NodeSpec("server", "primitive_server", f"{NS}/pepper",
                                       {"library": PEPPER, "memory": MEMORY}), wait=False)
    context = Context()
    rclpy.init(context=context, domain_id=domain)
    node = Node("client_test", context=context)
    client = LibraryClient(node, f"{NS}/pepper", call_timeout=5.0,
                           callback_group=ReentrantCallbackGroup())
    spin = SpinThread([node], context=context)
    try:
        assert client.wait_for_description(START_TIMEOUT) is not None, server.log()
        yield client, node, server
    finally:
        spin.stop()
        client.close()
        node.destroy_node()
        context.try_shutdown()
        assert supervisor.shutdown() == {"server": 0}, server.log()


def test_description_becomes_a_library_of_core_primitives(remote):
    client, _, _ = remote
    library = ProxyLibrary(client)
    assert library.library_name() == "Fake_Pepper_Library"
    pids = [p.pid for p in library.primitives()]
    assert pids[:2] == ["say", "greet"] and pids[-1] == library.run_ig_name == "run_ig"
    assert library.get("always").kind is PrimitiveKind.CONDITION
    assert library.get("run_ig").runs_graph
    say = library.get("say")
    assert say.match_pattern == "^say (.+)" and say.accepts(1) and not say.accepts(2)
    assert say.param_names == ("text",)
    # regex matching runs here; function matching runs on the server
    assert say.matches("Say hello") and say.parse_args("say hello you") == ["hello you"]
    greet = library.get("greet")
    assert greet.match_pattern is None
    assert greet.matches("greet Ann") and not greet.matches("say hi")
    assert greet.parse_args("greet Ann") == ["Ann"]
    assert greet.describe(["Ann"]) == "greet Ann"
    assert library.get("nope") is None


def test_calls_return_values_and_errors(remote):
    client, _, _ = remote
    assert client.call("echo", [{"a": [1, 2.5, None]}]) == {"a": [1, 2.5, None]}
    assert client.call("always") is True
    with pytest.raises(RemotePrimitiveError, match="RuntimeError: nope"):
        client.call("fail", ["nope"])
    with pytest.raises(RemotePrimitiveError, match="unknown primitive 'zap'"):
        client.call("zap")
    with pytest.raises(RemotePrimitiveError, match="takes 1 argument"):
        client.call("echo", [1, 2])
    with pytest.raises(RemotePrimitiveError, match="only an executor can run it"):
        client.call("run_ig", ["x"])


def test_a_late_answer_times_out_and_is_then_ignored(remote):
    """At its deadline the call gives up and cancels the 5 s primitive on the server (whose
    answer then says it was cancelled, instead of a result 5 s later); that late answer is
    ignored."""
    from taig_ros.transport.endpoints import Rejections, envelope_subscription

    client, node, _ = remote
    answers: list = []
    cancelled = threading.Event()

    def on_result(result: PrimitiveResult) -> None:
        answers.append(result)
        if result.pid == "sleep" and not result.ok and "cancelled" in (result.error or ""):
            cancelled.set()

    watcher = envelope_subscription(node, names.LIBRARY_RESULT, on_result, Rejections(),
                                    name=client.result_topic)
    try:
        with pytest.raises(RemoteTimeout, match="within 0.30 s.*cancelled on it"):
            client.call("sleep", [5.0], timeout=0.3)
        assert cancelled.wait(10.0), answers  # the server's sleep was cut short
        assert not any(a.pid == "sleep" and a.ok for a in answers)
        assert client.call("echo", ["after"]) == "after"  # the late answer did not interfere
    finally:
        node.destroy_subscription(watcher)


def test_concurrent_callers_each_get_their_own_answer(remote):
    client, _, _ = remote
    wrong: list = []

    def caller(tid: int) -> None:
        for i in range(15):
            value = f"{tid}-{i}"
            got = client.call("echo", [value])
            if got != value:
                wrong.append((value, got))

    threads = [threading.Thread(target=caller, args=(t,)) for t in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert not any(t.is_alive() for t in threads)
    assert wrong == []


def test_server_refuses_requests_past_their_deadline(remote):
    client, node, _ = remote
    from std_msgs.msg import String

    prefix = f"late-{uuid.uuid4().hex[:8]}-"
    got: list = []
    done = threading.Event()

    def on_result(msg):
        result = decode(msg.data, PrimitiveResult)
        if result.request_id.startswith(prefix):
            got.append(result)
            done.set()

    sub = node.create_subscription(String, f"{NS}/pepper/library/result", on_result,
                                   names.RELIABLE.to_profile())
    pub = node.create_publisher(String, f"{NS}/pepper/library/call",
                                names.RELIABLE.to_profile())
    deadline = time.monotonic() + 30
    while (pub.get_subscription_count() == 0 or sub.get_publisher_count() == 0) and \
            time.monotonic() < deadline:
        time.sleep(0.02)
    assert pub.get_subscription_count() > 0 and sub.get_publisher_count() > 0
    # The refusal goes out at once on the shared result topic, whose writer on the server may
    # not have matched this new reader yet (then it is lost): send late calls, each under a new
    # request id, until one is answered.
    sent: list[str] = []
    deadline = time.monotonic() + 30
    while not done.is_set() and time.monotonic() < deadline:
        sent.append(f"{prefix}{len(sent)}")
        pub.publish(String(data=encode(PrimitiveCall(request_id=sent[-1], pid="say",
                                                     args=("x",), deadline=time.time() - 1.0))))
        done.wait(2.0)
    assert got, f"none of {len(sent)} late calls was answered"
    for result in list(got):
        assert result.request_id in sent
        assert not result.ok and "after its deadline" in result.error, result


def test_executor_runs_over_the_proxy_with_the_remote_memory(remote, tmp_path):
    client, _, _ = remote
    from taig_core import GraphStore, save_graph

    child = Graph("child")
    child.add_action("echo", args=["in child"])
    save_graph(tmp_path / "child.yaml", child)
    g = Graph("parent")
    g.add_action("queue_graph", args=["child"])
    g.add_action("run_ig")
    g.add_if("is_robot", args=["pepper"])
    g.add_action("set_counter", args=[7])
    g.add_end_if()
    library, memory = ProxyLibrary(client), RemoteMemory(client)
    assert memory.memory_name() == "Fake_Robot_Memory"
    result = Executor(library, memory, GraphStore(tmp_path)).run(g)
    assert result.outcome.value == "completed", result
    assert memory.get_queued_ig() == "child"
    assert client.call("inc_counter") == 8


def test_no_server_in_a_namespace_is_a_clear_error(remote):
    _, node, _ = remote
    lonely = LibraryClient(node, f"{NS}/nobody", call_timeout=0.5)
    try:
        with pytest.raises(ServerUnavailable, match=f"no primitive server at {NS}/nobody"):
            lonely.call("say", ["hi"])
        assert lonely.description is None
        assert ProxyLibrary(lonely).library_name() == f"<no library at {NS}/nobody>"
    finally:
        lonely.close()


def test_a_regex_matched_utterance_needs_no_matching_round_trip(remote):
    """The interactive manager matches regexes itself: only function matchers go to the server
    (here ``greet``, matched by a function), so "say hello" sends no ``library/match`` request."""
    client, node, _ = remote
    from std_msgs.msg import String

    from taig_core import InteractiveManager

    seen: list = []
    arrived = threading.Event()

    def on_request(msg):
        request = decode(msg.data)
        seen.append((request.op, request.pid, request.text))
        arrived.set()

    sub = node.create_subscription(String, f"{NS}/pepper/{names.LIBRARY_MATCH.name}",
                                   on_request, names.RELIABLE.to_profile())
    try:
        deadline = time.monotonic() + 20
        while sub.get_publisher_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.02)
        manager = InteractiveManager(ProxyLibrary(client), RemoteMemory(client))
        assert manager.parse_input_text("say hello") == "Executed 'say 'hello''."
        # a function-matched utterance does go to the server, after the first (same writer,
        # reliable: in order), so the observer would have seen the first's requests by then
        assert manager.parse_input_text("greet Ada") == "Executed 'greet Ada'."
        assert arrived.wait(10.0)
        deadline = time.monotonic() + 5
        while len(seen) < 3 and time.monotonic() < deadline:
            time.sleep(0.01)
        # greet's match, parse_args and parameterised description are functions: remote
        assert seen == [("match", "greet", "greet Ada"), ("parse_args", "greet", "greet Ada"),
                        ("describe", "greet", "")], seen
    finally:
        node.destroy_subscription(sub)


def test_a_liveliness_lapse_that_ends_is_not_a_server_gone_for_good(remote, monkeypatch):
    """A writer starved of CPU for a lease lapses, then asserts itself again: a moment's lapse
    is not "gone" at all, and the client says "went away" only once it has lasted LAPSE_GRACE
    and while it lasts (a lasting lapse is test_server_loss's SIGKILL)."""
    from types import SimpleNamespace

    from taig_ros.transport import remote_library
    monkeypatch.setattr(remote_library, "LAPSE_GRACE", 0.3)
    client, _, _ = remote
    assert client.gone_reason() is None
    client._on_liveliness(SimpleNamespace(alive_count=0, not_alive_count=1))
    assert client.gone_reason() is None and client.server_present()  # it may come back
    time.sleep(0.4)  # past the grace, still lapsed
    assert "went away" in (client.gone_reason() or "")
    assert not client.server_present()
    client._on_liveliness(SimpleNamespace(alive_count=1, not_alive_count=0))
    assert client.gone_reason() is None
    assert client.server_present()
    client.call("say", ["still here"])  # raises ServerUnavailable while "gone"


def test_a_call_in_flight_outlives_a_moments_lapse(remote):
    """A lapse that ends within LAPSE_GRACE (seen: 70 ms, just after a client matched a
    server) does not fail the call that is waiting for its answer."""
    from types import SimpleNamespace

    client, _, _ = remote
    outcome: dict = {}

    def call() -> None:
        try:
            outcome["value"] = client.call("sleep", [1.0], timeout=30.0)
        except Exception as exc:  # noqa: BLE001 - recorded for the test
            outcome["error"] = f"{type(exc).__name__}: {exc}"

    caller = threading.Thread(target=call, daemon=True)
    caller.start()
    time.sleep(0.2)  # the call is under way (it sleeps 1 s on the server)
    client._on_liveliness(SimpleNamespace(alive_count=0, not_alive_count=1))
    time.sleep(0.2)
    client._on_liveliness(SimpleNamespace(alive_count=1, not_alive_count=0))
    caller.join(40)
    assert "error" not in outcome and "value" in outcome, outcome
