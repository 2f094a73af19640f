"""Issue 19 item 8: after a ``kill -9`` of the primitive server and a restart, no one reports two
servers (the dead one's writer lingers in DDS's publisher count, but it is not alive); two
servers alive together are still reported."""
from __future__ import annotations

import time

import pytest

from taig_ros.transport.remote_library import TWO_SERVERS_CONFIRM
from tests.fleet import PEPPER, START_TIMEOUT, make_fleet

pytestmark = pytest.mark.ros

ALARM = "two primitive servers serve"


@pytest.fixture
def restarted(tmp_path):
    """An executor and an interactive manager on ``<ns>/robot``, whose server was killed with
    SIGKILL once both were up and started again at once."""
    f = make_fleet(tmp_path)
    f.server("robot", f"{f.ns}/robot", PEPPER)
    common = ["-r", f"__ns:={f.ns}", "-p", f"library:={f.ns}/robot",
              "-p", f"graph_dir:={f.graph_dir}"]
    f.start("executor", "executor", [*common, "-p", "call_timeout:=10.0"])
    f.start("im", "interactive_manager", common)
    f.ready_or_stopped(dialogue=True)
    try:
        f.procs["robot"].kill()  # SIGKILL: its DDS participant lingers for its lease
        f.server("robot2", f"{f.ns}/robot", PEPPER)
        f.wait_until_ready(timeout=START_TIMEOUT)
    except BaseException:
        f.stop_all()
        raise
    yield f
    f.stop_all()


def test_a_restarted_server_is_not_taken_for_a_second_one(restarted):
    f = restarted
    assert f.run_until_done("count").last_outcome == "completed"
    # the behaviour under test: time passes beyond the confirmation of any two alive writers,
    # and no alarm comes
    time.sleep(TWO_SERVERS_CONFIRM + 3.0)
    for label in ("executor", "im"):
        assert ALARM not in f.procs[label].log(), f.logs()
    # and a second live server beside the restarted one is still reported
    f.server("twin", f"{f.ns}/robot", PEPPER)
    assert f.probe.wait_for(lambda: ALARM in f.procs["executor"].log(), 60.0), f.logs()
