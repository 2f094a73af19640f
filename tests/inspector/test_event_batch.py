"""Events that queue up in an outbox go out as one batch; every reader sees each event, in order."""
from __future__ import annotations

import threading

import pytest

from taig_interfaces_py import (
    MAX_BATCH_EVENTS,
    EventBatch,
    ExecutionEvent,
    ExecutorStatus,
    WireError,
    decode,
    encode,
    names,
    unbatch,
)
from taig_ros.transport.endpoints import Outbox


def _event(seq: int, run_id: str = "r1") -> ExecutionEvent:
    return ExecutionEvent(run_id=run_id, seq=seq, kind="node_started", graph="g", node_index=seq)


def test_a_batch_and_a_single_event_both_decode_to_their_events():
    batch = decode(encode(EventBatch([_event(1), _event(2), _event(3)])),
                   names.EXECUTOR_EVENTS.payload)
    assert [e.seq for e in unbatch(batch)] == [1, 2, 3]
    single = decode(encode(_event(7)), names.EXECUTOR_EVENTS.payload)
    assert unbatch(single) == (single,) and single.seq == 7


@pytest.mark.parametrize("events", [[], [_event(i) for i in range(MAX_BATCH_EVENTS + 1)]])
def test_a_batch_holds_one_to_the_limit_of_events(events):
    with pytest.raises(ValueError, match="a batch holds 1 to"):
        EventBatch(events)


def test_a_batch_with_a_broken_event_is_rejected_by_name():
    text = encode(EventBatch([_event(1)])).replace('"seq":1', '"seq":-1')
    with pytest.raises(WireError, match="execution_event_batch.*seq must be >= 0"):
        decode(text, names.EXECUTOR_EVENTS.payload)


class _Node:
    class _Log:
        def warning(self, text: str) -> None:
            raise AssertionError(text)

    def get_logger(self) -> _Log:
        return self._Log()


class _Publisher:
    """Records what was published, for all publishers in one shared list (the wire order)."""

    def __init__(self, name: str, wire: list, gate: threading.Event | None = None) -> None:
        self.name, self.wire, self.gate = name, wire, gate

    def publish(self, msg) -> None:
        if self.gate is not None:
            self.gate.wait(10)  # the first publish blocks until everything else is queued
            self.gate = None
        self.wire.append((self.name, msg.data))


def test_a_flood_goes_out_in_batches_in_order_with_statuses_between():
    wire: list = []
    gate = threading.Event()
    events, statuses = _Publisher("events", wire, gate), _Publisher("status", wire)
    outbox = Outbox(_Node(), "test-outbox")
    outbox.batch(events, EventBatch)
    seq = 0
    for round_ in range(5):
        for _ in range(300):
            seq += 1
            outbox.put(events, lambda seq=seq: _event(seq))
        outbox.put(statuses, ExecutorStatus(state="running", seq=round_, run_id="r1"))
    gate.set()
    outbox.close(timeout=10)
    seen: list = []
    for name, data in wire:
        if name == "status":
            seen.append(("status", decode(data, ExecutorStatus).seq))
        else:
            seen.extend(("event", e.seq) for e in unbatch(decode(data,
                                                                names.EXECUTOR_EVENTS.payload)))
    expected = []
    for round_ in range(5):
        expected += [("event", s) for s in range(round_ * 300 + 1, round_ * 300 + 301)]
        expected.append(("status", round_))
    assert seen == expected
    event_messages = sum(1 for name, _ in wire if name == "events")
    assert event_messages <= 1 + 5 + 5, f"{event_messages} messages for 1,500 queued events"


def test_a_lone_event_goes_out_alone():
    wire: list = []
    events = _Publisher("events", wire)
    outbox = Outbox(_Node(), "test-outbox")
    outbox.batch(events, EventBatch)
    outbox.put(events, _event(1))
    outbox.close(timeout=10)
    assert [decode(data, ExecutionEvent).seq for _n, data in wire] == [1]
