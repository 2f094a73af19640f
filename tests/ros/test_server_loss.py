"""A primitive server dies mid-run: the run fails in bounded time, the executor survives."""
from __future__ import annotations

import pytest

from tests.fleet import PEPPER, START_TIMEOUT, make_fleet

pytestmark = pytest.mark.ros

CALL_TIMEOUT = 10.0
"""Generous: right after start-up, DDS discovery on a loaded machine is slow; and five times the
description's 2 s liveliness lease, so a killed server's lapse is noticed before a call times out
even when the machine is busy (at 4 s, 2 CPUs at load 7 once reported "still there"). A longer
call_timeout only widens the margin for the lapse to be seen and delivered: the tests tell a
lapse ("went away") from a timeout ("call_timeout") by the reason given, not by the time."""
EXECUTOR_TIMEOUT = 5.0
"""The watched manager's executor_timeout: ten heartbeats (0.5 s) and five watchdog ticks, so
neither process starved of CPU for a few seconds is taken for a dead executor."""


@pytest.fixture
def lonely(tmp_path):
    """An executor with call_timeout ``CALL_TIMEOUT`` and a start-up graph, then its server
    (``<ns>/robot``)."""
    f = make_fleet(tmp_path)
    f.probe.watch_said(f"{f.ns}/robot")
    f.start("executor", "executor", [
        "-r", f"__ns:={f.ns}", "-p", f"library:={f.ns}/robot", "-p", f"graph_dir:={f.graph_dir}",
        "-p", f"call_timeout:={CALL_TIMEOUT}", "-p", "graph:=count",
        "-p", "startup_timeout:=90.0"])
    f.server("robot", f"{f.ns}/robot", PEPPER)
    try:
        # the start-up graph first (a run sent meanwhile would find the executor busy)
        assert f.probe.wait_status(lambda s: (s.last_run_id or "").startswith("start-"),
                                   START_TIMEOUT), f.logs()
        f.wait_until_ready()
    except BaseException:
        f.stop_all()
        raise
    yield f
    f.stop_all()


def _start_spinning(f):
    after = f.probe.run("spin_forever")
    running = f.probe.wait_status(
        lambda s: s.seq > after[0] and s.state == "running" and s.graph == "spin_forever", 20.0)
    assert running is not None, f.logs()
    assert f.probe.wait_for(
        lambda: len([e for e in f.probe.events if e.run_id == running.run_id]) > 6, 30.0)
    return running


def test_killed_server_fails_the_run_within_call_timeout_and_the_executor_recovers(lonely):
    f = lonely
    running = _start_spinning(f)
    f.procs["robot"].kill()  # SIGKILL: DDS is not told
    status = f.probe.wait_outcome(run_id=running.run_id, timeout=CALL_TIMEOUT + 30.0)
    assert status is not None, f.logs()
    assert status.last_outcome == "failed"
    assert f"primitive server at {f.ns}/robot" in status.last_error
    # the description's liveliness lease (2 s) lapses before call_timeout: the call fails
    # because the server went away, not because it timed out (nor waits for DDS's own lease)
    assert "went away" in status.last_error, status.last_error
    assert "call_timeout" not in status.last_error, status.last_error
    refused = f.run_until_done("noop")  # and it stays honest until a server is back
    assert refused.last_outcome == "rejected" and "went away" in refused.last_error, refused
    assert f.procs["executor"].alive()

    # a new server in the same namespace: the same executor runs graphs again
    f.server("robot2", f"{f.ns}/robot", PEPPER)
    f.wait_until_ready()
    assert f.run_until_done("count").last_outcome == "completed"


def test_server_stopped_mid_run_fails_the_run_and_says_so(lonely):
    f = lonely
    running = _start_spinning(f)
    assert f.procs["robot"].stop() == 0  # a clean stop: DDS learns that the server left
    status = f.probe.wait_outcome(run_id=running.run_id, timeout=CALL_TIMEOUT + 30.0)
    assert status is not None and status.last_outcome == "failed", f.logs()
    assert f"primitive server at {f.ns}/robot" in status.last_error
    # noticed as gone (unmatched, or its liveliness), not waited out until call_timeout
    assert "went away" in status.last_error, status.last_error
    assert "call_timeout" not in status.last_error, status.last_error
    refused = f.run_until_done("noop")
    assert refused.last_outcome in ("failed", "rejected")
    assert f.procs["executor"].alive()


def test_startup_graph_runs_once_its_server_is_up(lonely):
    f = lonely
    started = f.probe.wait_status(
        lambda s: (s.last_run_id or "").startswith("start-") and s.last_graph == "count", 30.0)
    assert started is not None and started.last_outcome == "completed", started
    assert f.probe.wait_for(lambda: "pepper: counted" in f.probe.said[f"{f.ns}/robot"], 5.0)


@pytest.fixture
def watched(tmp_path):
    """An executor with a fast heartbeat (0.5 s) and an interactive manager that gives a silent
    executor ``EXECUTOR_TIMEOUT``; their server is ``<ns>/robot``. (The executor's call_timeout
    is long: the nap's primitive is a call that outlasts executor_timeout.)"""
    f = make_fleet(tmp_path)
    f.server("robot", f"{f.ns}/robot", PEPPER)
    common = ["-r", f"__ns:={f.ns}", "-p", f"library:={f.ns}/robot",
              "-p", f"graph_dir:={f.graph_dir}"]
    f.start("executor", "executor", [*common, "-p", "heartbeat_period:=0.5",
                                     "-p", "call_timeout:=60.0"])
    f.start("im", "interactive_manager", [*common, "-p", f"executor_timeout:={EXECUTOR_TIMEOUT}",
                                          "-p", "call_timeout:=30.0"])  # to acknowledge a run
    f.ready_or_stopped(dialogue=True)
    yield f
    f.stop_all()


def test_a_long_primitive_is_not_mistaken_for_a_dead_executor(watched):
    f = watched
    count = len(f.probe.replies)
    assert f.probe.say("run nap") == ["Running nap."]
    # the nap's one primitive takes 15 s, three times executor_timeout: the heartbeat covers it
    assert f.probe.wait_for(lambda: len(f.probe.replies) > count + 1, 60.0), f.logs()
    assert f.probe.replies[count + 1] == "Finished running nap (completed).", f.probe.replies


def test_a_killed_executor_is_noticed_long_before_dds_forgets_it(watched):
    f = watched
    before = f.probe.mark()
    assert f.probe.say("run spin forever") == ["Running spin_forever."]
    assert f.probe.wait_status(
        lambda s: s.seq > before[0] and s.state == "running" and s.graph == "spin_forever", 20.0)
    count = len(f.probe.replies)
    f.procs["executor"].kill()  # SIGKILL: its DDS participant lingers for the 20 s lease
    # noticed by the heartbeat's silence (EXECUTOR_TIMEOUT), not by DDS forgetting the
    # executor: then the reason would be "the executor went away"
    assert f.probe.wait_for(lambda: len(f.probe.replies) > count, 30.0), f.logs()
    reply = f.probe.replies[count]
    assert reply.startswith("Could not find or run graph spin_forever"), reply
    assert "has not been heard from" in reply, reply
    assert f.probe.say("say hi") is not None  # the manager is free for the next request


def test_a_second_server_in_the_namespace_is_reported_and_primitives_run_once(lonely):
    f = lonely
    said = f.probe.said[f"{f.ns}/robot"]
    f.server("twin", f"{f.ns}/robot", PEPPER)

    def logged(label: str, text: str, timeout: float) -> bool:
        return bool(f.probe.wait_for(lambda: text in f.procs[label].log(), timeout))

    assert logged("twin", "another primitive server serves this namespace", START_TIMEOUT), \
        f.logs()
    assert logged("robot", "another primitive server serves this namespace", 30.0), f.logs()
    assert logged("executor", "two primitive servers serve", 30.0), f.logs()
    count = said.count("pepper: ready")
    assert f.run_until_done("noop").last_outcome == "completed"
    assert f.probe.wait_for(lambda: said.count("pepper: ready") > count, 10.0)
    assert f.probe.wait_for(lambda: "addressed to another server instance" in
                            f.procs["robot"].log(), 10.0), f.logs()
    assert said.count("pepper: ready") == count + 1, said  # one robot said it, not two
