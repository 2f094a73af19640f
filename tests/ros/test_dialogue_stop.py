""""stop" during a primitive said in dialogue, with the interactive manager in a process of its
own: the remote call is cancelled on its server at once, not when it ends or times out."""
from __future__ import annotations

import pytest

from taig_ros.testing.waiting import poll

pytestmark = pytest.mark.ros

SLEEP = 120.0
"""Seconds the said primitive would sleep: far longer than any wait below."""


def test_stop_cancels_a_remote_primitive_said_in_dialogue(fleet):
    probe = fleet.probe
    im = f"{fleet.ns}/interactive_manager"
    # the call may run for its whole length: only the stop can end it early
    assert probe.set_parameter(im, "call_timeout", SLEEP + 30.0).successful
    try:
        with probe._cond:
            start = len(probe.replies)
        probe.publish_text(f"{fleet.ns}/dialogue/utterance", f"sleep {SLEEP:g}")

        def replies() -> list[str]:
            with probe._cond:
                return list(probe.replies[start:])

        # A "stop" heard before the call is under way is queued behind the turn (and answered
        # "Nothing is running." after it), so stop until the sleep's reply comes.
        stops = 0

        def stopped() -> bool:
            nonlocal stops
            if replies():
                return True
            probe.publish_text(f"{fleet.ns}/dialogue/utterance", "stop")
            stops += 1
            return bool(probe.wait_for(lambda: bool(replies()), 1.0))

        poll(stopped, 60.0, interval=0.01)
        got = replies()
        assert got, f"the sleep was not stopped\n{fleet.logs()}"
        assert got[0].startswith(f"I tried to sleep {SLEEP:g} seconds, but it failed"), got
        assert "cancelled by its caller" in got[0] and "stopped early" in got[0], got
        # every utterance gets one reply: the sleep's, then one per stop, in order
        assert probe.wait_for(lambda: len(replies()) >= 1 + stops, 30.0), replies()
        stopping = f"Stopping sleep {SLEEP:g} seconds."
        assert replies()[1:].count(stopping) == 1, replies()
        assert set(replies()[1:]) == {stopping} | ({"Nothing is running."} if stops > 1 else
                                                   set()), replies()
    finally:
        assert probe.set_parameter(im, "call_timeout", 5.0).successful
    assert probe.say("greet Max") == ["Executed 'greet Max'."]
