"""Executor, interactive manager and two primitive servers as real processes, over real DDS.

One fleet (module fixture) serves these tests in order: each test leaves the executor idle and
pointed at pepper again.
"""
from __future__ import annotations

import time

import pytest

from taig_interfaces_py import RunRequest, new_request_id
from taig_ros.testing.waiting import wait_for
from tests.fleet import PEPPER

pytestmark = pytest.mark.ros


def _said(fleet, robot: str) -> list[str]:
    return fleet.probe.said[f"{fleet.ns}/{robot}"]


def _events(fleet, run_id: str) -> list:
    return [e for e in fleet.probe.events if e.run_id == run_id]


def _all_events(fleet, run_id: str) -> list:
    """Every event of a finished run (waits for its top-level graph_finished)."""
    def finished():
        return any(e.kind == "graph_finished" and e.depth == 0 for e in _events(fleet, run_id))
    assert fleet.probe.wait_for(finished, 10.0), "no graph_finished event"
    return _events(fleet, run_id)


def test_graph_runs_against_a_remote_library(fleet):
    said = _said(fleet, "pepper")
    status = fleet.run_until_done("count")
    assert status.last_outcome == "completed", status
    assert status.robot == f"{fleet.ns}/pepper"
    assert status.library == "Fake_Pepper_Library"
    # set_counter, 6 condition checks, 5 increments, say
    assert status.last_steps == 13
    assert fleet.probe.wait_for(lambda: "pepper: counted" in said, 5.0)
    events = _all_events(fleet, status.last_run_id)
    checks = [e.result for e in events if e.kind == "node_finished" and e.pid == "counter_less"]
    assert checks == [True] * 5 + [False]
    assert [e.seq for e in events] == sorted(e.seq for e in events)


def test_nested_graphs_resolve_in_graph_dir_and_queued_graph_comes_from_remote_memory(fleet):
    said = _said(fleet, "pepper")
    status = fleet.run_until_done("nested")
    assert status.last_outcome == "completed", status
    assert fleet.probe.wait_for(lambda: "pepper: nested done" in said, 5.0)
    events = _all_events(fleet, status.last_run_id)
    nested = {e.graph for e in events if e.depth == 1}
    assert nested == {"count", "noop"}


def test_failing_primitive_fails_the_run_with_its_reason(fleet):
    said = _said(fleet, "pepper")
    status = fleet.run_until_done("broken")
    assert status.last_outcome == "failed"
    assert "the gripper is stuck" in status.last_error
    assert "'fail'" in status.last_error
    assert fleet.probe.wait_for(lambda: "pepper: before" in said, 5.0)
    time.sleep(0.2)  # the behaviour under test: a while passes and nothing more is said
    assert "pepper: never said" not in said


def test_graph_that_does_not_fit_the_library_is_refused_before_running(fleet):
    status = fleet.run_until_done("unknown_pid")
    assert status.last_outcome == "rejected"
    assert "unknown primitive 'teleport'" in status.last_error
    status = fleet.run_until_done("no_such_graph")
    assert status.last_outcome == "rejected"
    assert "no_such_graph" in status.last_error


def test_inline_run_request_with_correlation_id(fleet):
    said = _said(fleet, "pepper")
    rid = new_request_id("test-")
    text = "name: inline_hello\nnodes:\n  - {type: ACTION, pid: say, args: [inline]}\n"
    fleet.probe.run_request(RunRequest(request_id=rid, graph_text=text, source="test"))
    status = fleet.probe.wait_outcome(run_id=rid, timeout=20.0)
    assert status is not None and status.last_outcome == "completed", status
    assert status.last_graph == "inline_hello"
    assert fleet.probe.wait_for(lambda: "pepper: inline" in said, 5.0)


def test_same_graph_on_two_robots_after_a_library_parameter_change(fleet):
    pepper_said, baxter_said = _said(fleet, "pepper"), _said(fleet, "baxter")
    on_pepper = fleet.run_until_done("greet_ann")
    assert on_pepper.last_outcome == "completed", on_pepper
    assert fleet.probe.wait_for(lambda: "pepper: Hello Ann, nice to meet you!" in pepper_said, 5.0)

    executor = f"{fleet.ns}/executor"
    result = fleet.probe.set_parameter(executor, "library", f"{fleet.ns}/baxter")
    assert result is not None and result.successful, result
    try:
        on_baxter = fleet.run_until_done("greet_ann")
        assert on_baxter.last_outcome == "completed", on_baxter
        assert on_baxter.robot == f"{fleet.ns}/baxter"
        assert on_baxter.library == "Fake_Baxter_Library"
        assert fleet.probe.wait_for(lambda: "baxter: Greetings, Ann." in baxter_said, 5.0)
        assert "baxter: Greetings, Ann." not in pepper_said
        # baxter counts in twos: 2 loop iterations instead of 4
        assert on_pepper.last_steps == 12 and on_baxter.last_steps == 8
    finally:
        result = fleet.probe.set_parameter(executor, "library", f"{fleet.ns}/pepper")
        assert result is not None and result.successful, result


def test_in_process_library_selected_at_runtime(fleet):
    """library:=python:module:Class runs the graph in the executor's own process."""
    executor = f"{fleet.ns}/executor"
    said_here = fleet.probe.watch_said(fleet.ns)  # the in-process memory speaks in <ns>/said
    spec = "python:taig_ros.testing.fake_robots:FakeBaxterLibrary"
    result = fleet.probe.set_parameter(executor, "library", spec)
    assert result is not None and result.successful, result
    try:
        status = fleet.run_until_done("greet_ann")
        assert status.last_outcome == "completed", status
        assert status.robot == spec and status.library == "Fake_Baxter_Library"
        assert fleet.probe.wait_for(lambda: "baxter: Greetings, Ann." in said_here, 5.0)
    finally:
        assert fleet.probe.set_parameter(executor, "library", f"{fleet.ns}/pepper").successful
    refused = fleet.probe.set_parameter(executor, "library", "python:no_such_module:Thing")
    assert refused is not None and not refused.successful
    assert "no_such_module" in refused.reason


def test_interactive_manager_library_can_be_switched(fleet):
    im = f"{fleet.ns}/interactive_manager"
    baxter_said = _said(fleet, "baxter")
    assert fleet.probe.set_parameter(im, "library", f"{fleet.ns}/baxter").successful
    try:
        assert fleet.probe.say("greet Max") == ["Executed 'greet Max'."]
        assert fleet.probe.wait_for(lambda: "baxter: Greetings, Max." in baxter_said, 5.0)
    finally:
        assert fleet.probe.set_parameter(im, "library", f"{fleet.ns}/pepper").successful


def test_interactive_manager_switched_to_a_missing_server_says_why_it_cannot_act(fleet):
    """The switch is taken at once (no callback waits for a server); an utterance is then
    answered with the reason, and switching back works."""
    im = f"{fleet.ns}/interactive_manager"
    assert fleet.probe.set_parameter(im, "call_timeout", 0.5).successful
    try:
        assert fleet.probe.set_parameter(im, "library", f"{fleet.ns}/nobody").successful
        replies = fleet.probe.say("say hello")
        assert replies and replies[0].startswith("I cannot reach my primitive library yet"), \
            replies
        assert f"{fleet.ns}/nobody" in replies[0]
    finally:
        assert fleet.probe.set_parameter(im, "library", f"{fleet.ns}/pepper").successful
        assert fleet.probe.set_parameter(im, "call_timeout", 5.0).successful
    assert fleet.probe.say("greet Max") == ["Executed 'greet Max'."]


def test_library_change_to_a_server_not_yet_up_is_taken_and_runs_wait_for_it(fleet):
    """Regression (issue 14): a switch to a namespace with no server used to hold the
    executor's spinning thread for up to 3 s and then be refused. Now it is taken at once;
    runs are refused with the reason until the server's description arrives, the status
    reports the library once it has, and then runs go there."""
    executor = f"{fleet.ns}/executor"
    late = f"{fleet.ns}/late"
    mark = fleet.probe.mark()
    result = fleet.probe.set_parameter(executor, "library", late)
    assert result is not None and result.successful, result
    try:
        waiting = fleet.probe.wait_status(
            lambda s: s.seq > mark[0] and s.robot == late, 10.0)
        assert waiting is not None and waiting.library.startswith("<no library"), waiting
        # the executor's other callbacks are served meanwhile: a halt is answered
        assert fleet.probe.halt().message == "nothing is running"
        refused = fleet.run_until_done("noop")
        assert refused.last_outcome == "rejected", refused
        assert f"no library description from a primitive server at {late} yet" in \
            refused.last_error
        fleet.server("late", late, PEPPER)
        ready = fleet.probe.wait_status(lambda s: s.robot == late
                                        and s.library == "Fake_Pepper_Library", 60.0)
        assert ready is not None, fleet.logs()
        late_said = fleet.probe.watch_said(late)
        status = fleet.run_until_done("noop")
        assert status.last_outcome == "completed" and status.robot == late, status
        assert fleet.probe.wait_for(lambda: "pepper: ready" in late_said, 10.0)
    finally:
        assert fleet.probe.set_parameter(executor, "library", f"{fleet.ns}/pepper").successful
        if "late" in fleet.procs:
            fleet.supervisor.stop("late", forget=True)


def test_malformed_library_changes_are_refused_with_a_reason(fleet):
    executor = f"{fleet.ns}/executor"
    result = fleet.probe.set_parameter(executor, "library", "pepper")
    assert result is not None and not result.successful
    assert "must start with '/'" in result.reason
    result = fleet.probe.set_parameter(executor, "poll_period", -1.0)
    assert result is not None and not result.successful
    result = fleet.probe.set_parameter(executor, "call_timeout", "soon")
    assert result is not None and not result.successful
    assert fleet.run_until_done("noop").robot == f"{fleet.ns}/pepper"


def test_halt_stops_a_waiting_loop_within_one_poll_period(fleet):
    executor = f"{fleet.ns}/executor"
    poll = 60.0  # the longest allowed: far longer than the steps up to the halt, even under load
    assert fleet.probe.set_parameter(executor, "poll_period", poll).successful
    try:
        after = fleet.probe.run("wait_forever")
        running = fleet.probe.wait_status(
            lambda s: s.seq > after[0] and s.state == "running" and s.graph == "wait_forever", 20.0)
        assert running is not None, fleet.logs()
        run_id = running.run_id

        def polls() -> list:
            return [e for e in _events(fleet, run_id)
                    if e.kind == "node_finished" and e.pid == "always"]

        assert fleet.probe.wait_for(polls, 30.0)
        # a graph runs: the library cannot change now
        refused = fleet.probe.set_parameter(executor, "library", f"{fleet.ns}/baxter")
        assert refused is not None and not refused.successful
        assert "halt it first" in refused.reason
        response = fleet.probe.halt()
        assert response is not None and response.success, response
        status = fleet.probe.wait_outcome(run_id=run_id, timeout=30.0)
        assert status is not None and status.last_outcome == "cancelled", status
        # halted during the (60 s) poll wait: the condition was never checked a second time,
        # so the halt, not the poll period, ended the wait
        assert len(polls()) == 1, polls()
        assert not fleet.probe.halt().success  # nothing left to halt
    finally:
        assert fleet.probe.set_parameter(executor, "poll_period", 0.05).successful


def test_halt_stops_a_busy_loop(fleet):
    after = fleet.probe.run("spin_forever")
    running = fleet.probe.wait_status(
        lambda s: s.seq > after[0] and s.state == "running" and s.graph == "spin_forever", 20.0)
    assert running is not None
    assert fleet.probe.wait_for(lambda: len(_events(fleet, running.run_id)) > 10, 10.0)
    assert fleet.probe.halt().success
    status = fleet.probe.wait_outcome(run_id=running.run_id, timeout=10.0)
    assert status.last_outcome == "cancelled"
    busy = fleet.run_until_done("noop")  # idle again
    assert busy.last_outcome == "completed"


def test_second_run_while_busy_is_refused(fleet):
    after = fleet.probe.run("spin_forever")
    running = fleet.probe.wait_status(
        lambda s: s.seq > after[0] and s.state == "running" and s.graph == "spin_forever", 20.0)
    assert running is not None
    try:
        refused = fleet.run_until_done("noop")
        assert refused.last_outcome == "rejected"
        assert "busy" in refused.last_error and "spin_forever" in refused.last_error
    finally:
        assert fleet.probe.halt().success
        assert fleet.probe.wait_outcome(run_id=running.run_id, timeout=10.0)


def test_dialogue_runs_a_primitive_remotely(fleet):
    said = _said(fleet, "pepper")
    assert fleet.probe.say("say hello there") == ["Executed 'say 'hello there''."]
    assert fleet.probe.wait_for(lambda: "pepper: hello there" in said, 5.0)
    # greet is matched, parsed and described by functions that live in the server
    assert fleet.probe.say("greet Zoe") == ["Executed 'greet Zoe'."]
    assert fleet.probe.wait_for(lambda: "pepper: Hello Zoe, nice to meet you!" in said, 5.0)
    reply = fleet.probe.say("fail badly")
    assert reply and "failed" in reply[0] and "badly" in reply[0]


def test_graph_built_by_dialogue_is_saved_and_run_by_the_executor(fleet):
    said = _said(fleet, "pepper")
    fleet.teach_and_run("greet twice", "greet_twice", [
        ("greet Bob", "I should greet Bob?"),
        ("set the counter to 0", "I should set the counter to 0?"),
        ("while counter is less than 2",
         "I should start a while loop with condition 'the counter is less than 2'?"),
        ("increment the counter", "I should increment the counter?"),
        ("end loop", "I should end the loop?"),
        ("say bye", "I should say 'bye'?"),
    ])
    assert fleet.probe.wait_for(lambda: "pepper: bye" in said, 5.0)
    assert "pepper: Hello Bob, nice to meet you!" in said
    # the manager replied from the executor's status; the probe hears that status on its own
    status = fleet.probe.wait_status(lambda s: s.last_graph == "greet_twice", 10.0)
    assert status is not None and status.last_steps == 8, fleet.probe.latest_status()

    assert fleet.probe.say("run no such graph") == ["Could not find or run graph no_such_graph."]


def test_dialogue_stop_halts_a_running_graph(fleet):
    before = fleet.probe.mark()
    assert fleet.probe.say("run spin forever") == ["Running spin_forever."]
    # the status topic is latched with a history: match this run's messages, not older ones
    assert fleet.probe.wait_status(
        lambda s: s.seq > before[0] and s.state == "running" and s.graph == "spin_forever", 20.0)
    assert fleet.probe.say("say hi") == ["I am busy running spin_forever. Say 'stop' to stop it."]
    replies = fleet.probe.say("stop", replies=2, timeout=20.0)
    assert replies is not None
    assert set(replies) == {"Stopping spin_forever.", "I stopped running spin_forever."}
    done = fleet.probe.wait_status(
        lambda s: s.seq > before[0] and s.state == "idle" and s.last_graph == "spin_forever", 10.0)
    assert done is not None and done.last_outcome == "cancelled"
    assert fleet.probe.say("stop") == ["Nothing is running."]


def test_garbage_on_every_input_topic_is_rejected_and_the_nodes_stay_up(fleet):
    from taig_interfaces_py import DESCRIBED, LATCHED, PrimitiveCall, encode

    probe, ns = fleet.probe, fleet.ns
    pepper = f"{ns}/pepper"
    wrong_type = encode(PrimitiveCall(request_id="x1", pid="say", deadline=time.time() + 5))
    bad_version = '{"taig": 99, "type": "primitive_call", "body": {}}'
    missing = '{"taig": 1, "type": "run_request", "body": {"request_id": "r1"}}'
    mistyped = ('{"taig": 1, "type": "primitive_call", "body": {"request_id": "r2", '
                '"pid": 7, "deadline": "later"}}')
    garbage = ["", "{not json", "[1, 2, 3]", "\x00\x01\x02", bad_version, "x" * 100_000]
    before = probe.mark()
    inputs = {
        f"{ns}/executor/run": [*garbage, "../../etc/passwd", wrong_type, missing],
        f"{pepper}/library/call": [*garbage, mistyped],
        f"{pepper}/library/match": [*garbage, wrong_type],
        # the executor's own reply topics (library/result/<its node name>)
        f"{pepper}/library/result{ns}/executor": [*garbage, wrong_type],
        f"{pepper}/library/match_result{ns}/executor": [*garbage, wrong_type],
        f"{ns}/dialogue/utterance": ["\x07 beep \x1b[2J", "y" * 5000],
    }
    latched_inputs = {
        f"{pepper}/library/description": ([*garbage, wrong_type], DESCRIBED),
        f"{ns}/executor/status": ([*garbage, wrong_type], LATCHED),
    }
    for topic, messages in inputs.items():
        for text in messages:
            probe.publish_text(topic, text)
    for topic, (messages, preset) in latched_inputs.items():
        for text in messages:
            probe.publish_text(topic, text, qos=preset.to_profile())

    # refusals of bad run requests are published with their reason
    def refused_with(reason: str) -> bool:
        return any(s.last_outcome == "rejected" and reason in s.last_error
                   for s in probe.statuses if s.seq > before[0])

    for reason in ("invalid run request: not JSON", "invalid graph name",
                   "unexpected message type 'primitive_call'", "give exactly one of graph"):
        assert probe.wait_for(lambda r=reason: refused_with(r), 10.0), reason

    # everyone is still up and working (answers are taken while a call waits, so the garbage
    # sent to the clients' answer topics is read, and rejected, during these calls)
    assert all(p.alive() for p in fleet.procs.values())
    assert fleet.run_until_done("count").last_outcome == "completed"
    assert fleet.probe.say("say still here") == ["Executed 'say 'still here''."]

    def logged(label: str, *texts: str) -> bool:
        log = fleet.procs[label].log()
        return all(t in log for t in texts)

    assert probe.wait_for(lambda: logged("executor", "rejected message", "on executor/run",
                                         "unsupported wire version 99", "not JSON",
                                         f"on {pepper}/library/result{ns}/executor",
                                         f"on {pepper}/library/match_result{ns}/executor",
                                         f"on {pepper}/library/description"), 10.0), \
        fleet.procs["executor"].log()[-3000:]
    assert probe.wait_for(lambda: logged("pepper", "on library/call", "on library/match",
                                         "pid: must be a string"), 10.0), \
        fleet.procs["pepper"].log()[-3000:]
    assert probe.wait_for(lambda: logged("im", "on dialogue/utterance", "control characters",
                                         "longer than", "on executor/status"), 10.0), \
        fleet.procs["im"].log()[-3000:]
    assert all(p.alive() for p in fleet.procs.values())


def test_a_just_started_listener_gets_a_reply(fleet, ros_context):
    """A new speech front end publishes as soon as its utterance reaches the manager and its
    reply reader has seen the manager's reply publisher; it gets a reply.

    (The manager's own wait for a reader, REPLY_READER_WAIT, applies only while nobody listens;
    here the probe does. Whether the manager's writer has matched the new reader cannot be seen
    from here: discovery runs separately in each direction, so under load the very first reply
    can go out before the manager has discovered the reader, and volatile DDS drops it. A front
    end that gets no answer within a few seconds says it again, as this one does; the manager
    answers every utterance, so the second reply is the proof.)"""
    import threading

    from rclpy.node import Node
    from std_msgs.msg import String

    from taig_ros.runtime import SpinThread
    from taig_ros.transport.endpoints import wait_for_reader

    node = Node("fresh_front_end", context=ros_context)
    got = threading.Event()
    sub = node.create_subscription(String, f"{fleet.ns}/dialogue/reply",
                                   lambda _m: got.set(), 10)
    pub = node.create_publisher(String, f"{fleet.ns}/dialogue/utterance", 10)
    spin = SpinThread([node], context=ros_context)
    try:
        assert wait_for_reader(pub, time.time() + 30)
        wait_for(lambda: sub.get_publisher_count() > 0, 30,
                 "the manager's reply publisher to be seen")
        for _attempt in range(3):
            pub.publish(String(data="what can you do"))
            if got.wait(10):
                break
        assert got.is_set(), "no reply reached a new listener in three tries"
    finally:
        spin.stop()
        node.destroy_node()
