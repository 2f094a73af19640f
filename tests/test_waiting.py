"""The tests' one wait helper: it ends as soon as its condition holds and says what did not."""
from __future__ import annotations

import threading
import time

import pytest

from taig_ros.testing.waiting import WaitTimeout, poll, unchanged_for, wait_for


def later(seconds: float, action) -> threading.Timer:
    timer = threading.Timer(seconds, action)
    timer.start()
    return timer


def test_a_condition_that_holds_gives_its_value_at_once():
    start = time.monotonic()
    assert wait_for(lambda: [1, 2], timeout=10.0) == [1, 2]
    assert time.monotonic() - start < 0.5


def test_the_wait_ends_soon_after_the_condition_comes_to_hold():
    done = threading.Event()
    later(0.2, done.set)
    start = time.monotonic()
    assert wait_for(done.is_set, timeout=30.0, what="the event") is True
    assert 0.15 < time.monotonic() - start < 2.0


def test_a_condition_variable_wakes_the_wait():
    changed = threading.Condition()
    items: list[int] = []

    def add() -> None:
        with changed:
            items.append(7)
            changed.notify_all()

    later(0.2, add)
    start = time.monotonic()
    assert wait_for(lambda: items, 30.0, changed=changed, interval=20.0) == [7]
    assert time.monotonic() - start < 5.0  # woken by the notification, not the 20 s interval


def test_a_timeout_names_what_did_not_happen_after_the_whole_timeout():
    start = time.monotonic()
    with pytest.raises(WaitTimeout, match=r"timed out after 0.3 s waiting for the robot to wave"):
        wait_for(lambda: False, 0.3, "the robot to wave")
    assert time.monotonic() - start >= 0.3


def test_the_description_may_be_made_when_the_wait_fails():
    asked = []
    with pytest.raises(AssertionError, match="waiting for a reply; log: nothing"):
        wait_for(lambda: None, 0.05, lambda: asked.append(1) or "a reply; log: nothing")
    assert asked == [1]


def test_without_a_description_the_condition_is_named():
    def server_is_up() -> bool:
        return False
    with pytest.raises(WaitTimeout, match="server_is_up"):
        wait_for(server_is_up, 0.01)


def test_poll_gives_none_on_timeout_and_asks_at_least_once():
    asked = []
    assert poll(lambda: asked.append(1), 0) is None
    assert asked == [1]
    assert poll(lambda: 0, 0.05) is None


def test_an_error_in_the_condition_is_not_swallowed():
    with pytest.raises(ZeroDivisionError):
        wait_for(lambda: 1 / 0, 1.0)


@pytest.mark.parametrize("timeout, error", [(-1, ValueError), (float("nan"), ValueError),
                                            ("5", TypeError), (None, TypeError)])
def test_a_bad_timeout_is_refused_clearly(timeout, error):
    with pytest.raises(error, match="timeout must be"):
        wait_for(lambda: True, timeout)


def test_a_bad_interval_is_refused_clearly():
    with pytest.raises(ValueError, match="interval must be more than 0 s"):
        wait_for(lambda: True, 1.0, interval=0)


def test_a_given_interval_is_the_pause_between_askings():
    times: list[float] = []
    wait_for(lambda: times.append(time.monotonic()) or len(times) == 3, 10.0, interval=0.1)
    assert len(times) == 3 and times[2] - times[0] >= 0.2


def test_unchanged_for_holds_once_a_value_stops_changing():
    count = [0]
    quiet = unchanged_for(lambda: count[0], 0.2)
    assert not quiet()
    count[0] = 1
    assert not quiet()  # it changed: the quiet time starts again
    start = time.monotonic()
    assert wait_for(quiet, 10.0, "the count to settle")
    assert time.monotonic() - start >= 0.2
    with pytest.raises(ValueError, match="seconds must be more than 0 s"):
        unchanged_for(lambda: 0, 0)
