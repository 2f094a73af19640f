"""Issue 19 item 6: a burst of run requests far past the run topic's keep-last 1,000 is answered
in full — each request accepted or refused with its reason on ``executor/run_answer`` — and none
is dropped unread."""
from __future__ import annotations

import time

import pytest

from taig_interfaces_py import RunRequest, encode, names
from taig_ros.testing.probe import wait_for_reader
from taig_ros.testing.waiting import poll, unchanged_for
from tests.fleet import PEPPER, make_fleet

pytestmark = pytest.mark.ros

BURST = 3000
"""Three times the run topic's depth, sent back to back as the inspector sends them."""


@pytest.fixture
def executor(tmp_path):
    f = make_fleet(tmp_path)
    f.server("robot", f"{f.ns}/robot", PEPPER)
    f.start("executor", "executor", ["-r", f"__ns:={f.ns}", "-p", f"library:={f.ns}/robot",
                                     "-p", f"graph_dir:={f.graph_dir}"])
    f.ready_or_stopped()
    yield f
    f.stop_all()


def test_every_request_of_a_burst_is_answered_once(executor):
    f = executor
    pub = f.probe.node.create_publisher(f.probe._String, f"{f.ns}/{names.EXECUTOR_RUN.name}",
                                        names.EXECUTOR_RUN.qos.to_profile())
    assert wait_for_reader(pub, time.time() + 10.0)
    ids = [f"burst-{i}" for i in range(BURST)]
    for request_id in ids:
        pub.publish(f.probe._String(data=encode(RunRequest(request_id=request_id,
                                                           graph="noop"))))

    def answered() -> list:
        return [a for a in f.probe.answers if a.request_id.startswith("burst-")]

    nothing_more = unchanged_for(lambda: len(answered()), 15.0)  # nothing more is coming
    poll(lambda: len(answered()) >= BURST or nothing_more(), 240.0, interval=1.0)
    answers = answered()
    by_id: dict[str, int] = {}
    for answer in answers:
        by_id[answer.request_id] = by_id.get(answer.request_id, 0) + 1
    missing = [i for i in ids if i not in by_id]
    assert not missing, f"{len(missing)} of {BURST} requests got no answer, e.g. {missing[:3]}"
    assert all(n == 1 for n in by_id.values())
    assert any(a.accepted for a in answers)
    refused = [a for a in answers if not a.accepted]
    assert all(a.reason for a in refused)
    assert f.procs["executor"].alive()
