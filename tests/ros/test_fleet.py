"""Executor, interactive manager and two primitive servers as real processes, over real DDS.

One fleet (module fixture) serves these tests in order: each test leaves the executor idle and
pointed at pepper again.
"""
from __future__ import annotations

import time

import pytest

from taig_interfaces_py import RunRequest, new_request_id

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
    time.sleep(0.2)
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


def test_library_change_to_a_missing_server_is_refused_with_a_reason(fleet):
    executor = f"{fleet.ns}/executor"
    result = fleet.probe.set_parameter(executor, "library", f"{fleet.ns}/nobody")
    assert result is not None and not result.successful
    assert f"{fleet.ns}/nobody" in result.reason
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
    poll = 3.0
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

        assert fleet.probe.wait_for(polls, 10.0)
        first_poll = time.monotonic()
        # a graph runs: the library cannot change now
        refused = fleet.probe.set_parameter(executor, "library", f"{fleet.ns}/baxter")
        assert refused is not None and not refused.successful
        assert "halt it first" in refused.reason
        response = fleet.probe.halt()
        assert response is not None and response.success, response
        status = fleet.probe.wait_outcome(run_id=run_id, timeout=poll)
        elapsed = time.monotonic() - first_poll
        assert status is not None and status.last_outcome == "cancelled", status
        assert elapsed < poll, elapsed
        assert len(polls()) == 1  # halted during the wait, before the next poll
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
