"""Nothing lost, nothing orphaned, nothing crashes; halts reach the primitive server.

One fleet (module fixture, see conftest.py): fake pepper and baxter servers, an executor and an
interactive manager. Every wait is an event wait with a timeout; no test measures time.
"""
from __future__ import annotations

import threading
import time

import pytest

from taig_interfaces_py import BURST, RunRequest, encode, new_request_id
from taig_ros.transport.endpoints import wait_for_reader

pytestmark = pytest.mark.ros

BURST_SIZE = 1000


def _said(fleet, robot: str = "pepper") -> list[str]:
    return fleet.probe.said[f"{fleet.ns}/{robot}"]


def _results(fleet, robot: str = "pepper") -> list:
    """Every primitive result the robot's server sends the executor from now on (on the
    executor's own reply topic)."""
    from taig_interfaces_py import names

    topic = names.reply_topic(names.LIBRARY_RESULT, f"{fleet.ns}/{robot}",
                              f"{fleet.ns.strip('/')}/executor")
    return fleet.probe.watch(topic, names.LIBRARY_RESULT)


def _start(fleet, graph: str):
    after = fleet.probe.run(graph)
    running = fleet.probe.wait_status(
        lambda s: s.seq > after[0] and s.state == "running" and s.graph == graph, 30.0)
    assert running is not None, fleet.logs()
    return running


def _sleeping(fleet, run_id: str) -> bool:
    """Wait until run ``run_id`` has started its ``sleep`` primitive."""
    return bool(fleet.probe.wait_for(lambda: any(
        e.run_id == run_id and e.kind == "node_started" and e.pid == "sleep"
        for e in fleet.probe.events), 20.0))


# --- bursts ---------------------------------------------------------------------------------


def test_a_burst_of_utterances_gets_one_reply_each_in_order(fleet):
    probe = fleet.probe
    topic = f"{fleet.ns}/dialogue/utterance"
    publisher = probe.node.create_publisher(probe._String, topic, BURST.to_profile())
    assert wait_for_reader(publisher, time.time() + 20)
    with probe._cond:
        start = len(probe.replies)
    for i in range(BURST_SIZE):
        publisher.publish(probe._String(data=f"say burst {i}"))
    got = probe.wait_for(lambda: len(probe.replies) >= start + BURST_SIZE, 240.0)
    with probe._cond:
        replies = probe.replies[start:]
    assert got, f"{len(replies)} of {BURST_SIZE} replies\n{fleet.procs['im'].log()[-2000:]}"
    assert replies == [f"Executed 'say 'burst {i}''." for i in range(BURST_SIZE)]
    probe.node.destroy_publisher(publisher)


def test_every_run_request_of_a_burst_is_answered_by_request_id(fleet):
    probe = fleet.probe
    publisher = probe.node.create_publisher(probe._String, f"{fleet.ns}/executor/run",
                                            BURST.to_profile())
    assert wait_for_reader(publisher, time.time() + 20)
    ids = [new_request_id("burst-") for _ in range(300)]
    for rid in ids:
        publisher.publish(probe._String(data=encode(RunRequest(request_id=rid, graph="count"))))

    def answered():
        seen = {a.request_id for a in probe.answers}
        return all(rid in seen for rid in ids)

    assert probe.wait_for(answered, 120.0), fleet.procs["executor"].log()[-2000:]
    with probe._cond:
        mine = [a for a in probe.answers if a.request_id in set(ids)]
    assert len(mine) == len(ids)  # exactly one answer each
    assert any(a.accepted for a in mine)
    for answer in mine:
        assert answer.accepted or "busy" in answer.reason, answer
    # the executor is idle and works again once the accepted runs are over
    assert probe.wait_for(lambda: probe.latest_status().state == "idle", 30.0)
    assert fleet.run_until_done("noop").last_outcome == "completed"
    probe.node.destroy_publisher(publisher)


def test_an_invalid_run_request_is_refused_under_its_own_request_id(fleet):
    rid = new_request_id("broken-")
    fleet.probe.publish_text(f"{fleet.ns}/executor/run",
                             '{"taig": 1, "type": "run_request", "body": {"request_id": "'
                             + rid + '", "graph": 7}}')
    refused = fleet.probe.wait_for(
        lambda: [a for a in fleet.probe.answers if a.request_id == rid], 20.0)
    assert refused and not refused[0].accepted and "invalid run request" in refused[0].reason


# --- preemption over ROS, orphans -------------------------------------------------------------


def test_halt_cancels_the_running_primitive_on_its_server(fleet):
    results = _results(fleet)
    running = _start(fleet, "long_nap")
    assert _sleeping(fleet, running.run_id)
    assert fleet.probe.halt().success
    status = fleet.probe.wait_outcome(run_id=running.run_id, timeout=20.0)
    assert status is not None and status.last_outcome == "cancelled", status
    # the server's sleep ended on its token, long before its 60 s: nothing is left sleeping
    cancelled = fleet.probe.wait_for(
        lambda: [r for r in results if r.pid == "sleep" and not r.ok], 30.0)
    assert cancelled and "cancelled" in cancelled[0].error, results
    assert "pepper: woke up" not in _said(fleet)


def test_a_halt_condition_becoming_true_cancels_the_remote_primitive(fleet):
    from taig_ros.transport.remote_library import LibraryClient

    results = _results(fleet)
    running = _start(fleet, "nap_until_counted")
    assert _sleeping(fleet, running.run_id)
    client = LibraryClient(fleet.probe.node, f"{fleet.ns}/pepper", call_timeout=10.0,
                           callback_group=fleet.probe.group)
    try:
        assert client.wait_for_description(20.0) is not None
        client.call("set_counter", [1000])  # answered while the 60 s sleep runs
    finally:
        client.close()
    status = fleet.probe.wait_outcome(run_id=running.run_id, timeout=20.0)
    assert status is not None and status.last_outcome == "halted", status
    assert fleet.probe.wait_for(lambda: [r for r in results if r.pid == "sleep" and not r.ok],
                                30.0), results
    assert "pepper: nap not halted" not in _said(fleet)


def test_after_stop_in_dialogue_nothing_the_run_started_still_sleeps(fleet):
    results = _results(fleet)
    before = fleet.probe.mark()
    assert fleet.probe.say("run long nap") == ["Running long_nap."]
    running = fleet.probe.wait_status(
        lambda s: s.seq > before[0] and s.state == "running" and s.graph == "long_nap", 20.0)
    assert running is not None and _sleeping(fleet, running.run_id)
    replies = fleet.probe.say("stop", replies=2, timeout=30.0)
    assert replies is not None and "I stopped running long_nap." in replies, replies
    # by the time the run is reported stopped, the server's sleep has answered (cancelled)
    assert fleet.probe.wait_for(lambda: [r for r in results if r.pid == "sleep"], 30.0), results
    assert fleet.probe.say("stop") == ["Nothing is running."]


# --- subtask halt -----------------------------------------------------------------------------


def test_halt_subtask_stops_only_the_nested_graph_and_the_parent_goes_on(fleet):
    said = _said(fleet)
    running = _start(fleet, "subtask_parent")
    assert fleet.probe.wait_for(lambda: any(
        e.run_id == running.run_id and e.depth == 1 and e.pid == "sleep"
        and e.kind == "node_started" for e in fleet.probe.events), 20.0)
    response = fleet.probe.halt(subtask=True)
    assert response is not None and response.success, response
    assert "long_nap" in response.message
    status = fleet.probe.wait_outcome(run_id=running.run_id, timeout=20.0)
    assert status is not None and status.last_outcome == "completed", status
    assert fleet.probe.wait_for(lambda: "pepper: parent continued" in said, 30.0)
    assert "pepper: woke up" not in said
    events = [e for e in fleet.probe.events if e.run_id == running.run_id]
    assert any(e.kind == "halted" and e.graph == "long_nap" for e in events)
    # nothing nested runs now: halt_subtask says so and points to executor/halt
    response = fleet.probe.halt(subtask=True)
    assert not response.success and "nothing is running" in response.message


def test_halt_stops_the_whole_run_and_halt_subtask_needs_a_nested_graph(fleet):
    said = _said(fleet)
    running = _start(fleet, "long_nap")
    assert _sleeping(fleet, running.run_id)
    refused = fleet.probe.halt(subtask=True)
    assert not refused.success and "executor/halt" in refused.message
    assert fleet.probe.halt().success
    assert fleet.probe.wait_outcome(run_id=running.run_id, timeout=20.0).last_outcome == \
        "cancelled"
    running_parent = _start(fleet, "subtask_parent")
    assert fleet.probe.wait_for(lambda: any(
        e.run_id == running_parent.run_id and e.depth == 1 and e.pid == "sleep"
        for e in fleet.probe.events), 20.0)
    assert fleet.probe.halt().success
    status = fleet.probe.wait_outcome(run_id=running_parent.run_id, timeout=20.0)
    assert status.last_outcome == "cancelled", status
    assert fleet.probe.wait_for(lambda: "pepper: parent started" in said, 30.0)
    assert said.count("pepper: parent continued") == 1  # only the earlier subtask test's


# --- crashes ----------------------------------------------------------------------------------

DEEP = "[" * 600 + "]" * 600


def test_deeply_nested_arguments_never_end_the_executor(fleet):
    (fleet.graph_dir / "deep.yaml").write_text(
        f"name: deep\nnodes:\n  - {{type: ACTION, pid: say, args: {DEEP}}}\n")
    by_file = fleet.run_until_done("deep")
    assert by_file.last_outcome == "rejected" and by_file.last_error, by_file
    rid = new_request_id("deep-")
    fleet.probe.run_request(RunRequest(
        request_id=rid, graph_text=f"name: deep_inline\nnodes:\n  - {{type: ACTION, pid: say, "
                                   f"args: {DEEP}}}\n"))
    inline = fleet.probe.wait_outcome(run_id=rid, timeout=20.0)
    assert inline is not None and inline.last_outcome == "rejected" and inline.last_error
    assert fleet.probe.wait_for(lambda: [a for a in fleet.probe.answers
                                         if a.request_id == rid and not a.accepted], 30.0)
    reply = fleet.probe.say("run deep")
    assert reply and reply[0], reply
    if reply[0].startswith("Running"):
        more = fleet.probe.wait_for(lambda: fleet.probe.replies[-1] != reply[0], 20.0)
        assert more and "Could not" in fleet.probe.replies[-1], fleet.probe.replies[-3:]
    assert all(p.alive() for p in fleet.procs.values()), fleet.logs()
    assert fleet.run_until_done("noop").last_outcome == "completed"
    assert fleet.probe.say("say still alive") == ["Executed 'say 'still alive''."]


# --- threads ----------------------------------------------------------------------------------


def test_timed_out_calls_are_cancelled_on_the_server_which_answers_new_calls(fleet):
    from taig_interfaces_py import names
    from taig_ros.transport.remote_library import LibraryClient, RemoteTimeout

    client = LibraryClient(fleet.probe.node, f"{fleet.ns}/pepper", call_timeout=1.0,
                           callback_group=fleet.probe.group)
    results = fleet.probe.watch(client.result_topic, names.LIBRARY_RESULT)  # its own answers
    try:
        assert client.wait_for_description(20.0) is not None
        errors: list = []

        def abandoned() -> None:
            try:
                client.call("sleep", [30.0])
            except RemoteTimeout as exc:
                errors.append(exc)

        threads = [threading.Thread(target=abandoned) for _ in range(10)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(30.0)
        assert len(errors) == 10, errors
        assert "cancelled on it" in str(errors[0])
        # each abandoned sleep was cancelled on the server (answered long before its 30 s)
        assert fleet.probe.wait_for(
            lambda: len([r for r in results if r.pid == "sleep" and not r.ok]) >= 10, 15.0), \
            results
        # and the server still answers, also while a long call runs
        long_call = threading.Thread(target=lambda: client.call("sleep", [3.0], timeout=10.0))
        long_call.start()
        assert client.call("echo", [42]) == 42
        assert client.call("counter_less", [10 ** 9]) is True
        long_call.join(15.0)
    finally:
        client.close()
