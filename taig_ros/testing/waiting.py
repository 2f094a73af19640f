"""The one way a test waits for something to happen: :func:`wait_for` a condition, with a timeout.

The condition is asked again until it gives a truthy value, which is returned at once, so a wait
lasts as long as the thing it waits for and no longer. When the timeout passes first,
:class:`WaitTimeout` (an ``AssertionError``, so pytest shows it as the test's failure) says
what did not happen. A condition guarded by a :class:`threading.Condition` is asked while
holding it, and asked again as soon as it is notified.
"""
from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable
from typing import Any, TypeVar

T = TypeVar("T")

FIRST_PAUSE = 0.005
"""Seconds before a condition is asked a second time, when no interval is given; the pause
then doubles up to :data:`LONGEST_PAUSE`."""
LONGEST_PAUSE = 0.05


class WaitTimeout(AssertionError):
    """A condition that did not hold within its timeout."""


def poll(condition: Callable[[], T], timeout: float, *, interval: float | None = None,
         changed: threading.Condition | None = None) -> T | None:
    """``condition()``'s first truthy value within ``timeout`` seconds; None when none came.

    It is asked at once, then again after each pause: ``interval`` s when given (for a
    condition that acts, e.g. asks a node again), else pauses growing from :data:`FIRST_PAUSE`
    to :data:`LONGEST_PAUSE`. With ``changed`` it is asked holding that condition variable,
    whenever it is notified and at least every pause."""
    _check("timeout", timeout, zero=True)
    if interval is not None:
        _check("interval", interval)
    deadline = time.monotonic() + timeout
    pause = FIRST_PAUSE if interval is None else interval
    with changed if changed is not None else contextlib.nullcontext():
        while True:
            value = condition()
            remaining = deadline - time.monotonic()
            if value or remaining <= 0:
                return value or None
            if changed is not None:
                changed.wait(min(pause, remaining))
            else:
                time.sleep(min(pause, remaining))
            if interval is None:
                pause = min(2 * pause, LONGEST_PAUSE)


def wait_for(condition: Callable[[], T], timeout: float,
             what: str | Callable[[], str] | None = None, *, interval: float | None = None,
             changed: threading.Condition | None = None) -> T:
    """``condition()``'s first truthy value (see :func:`poll`); raises :class:`WaitTimeout`
    naming ``what`` (a text, or a function giving one when the wait fails, e.g. with logs)
    when none came within ``timeout`` seconds."""
    value = poll(condition, timeout, interval=interval, changed=changed)
    if value:
        return value
    described = what() if callable(what) else what
    if not described:
        described = getattr(condition, "__qualname__", repr(condition))
    raise WaitTimeout(f"timed out after {timeout:g} s waiting for {described}")


def _check(name: str, value: Any, zero: bool = False) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{name} must be a number of seconds, not {value!r}")
    if not (value >= 0 if zero else value > 0):  # NaN fails both
        bound = "0 s or more" if zero else "more than 0 s"
        raise ValueError(f"{name} must be {bound}, not {value!r}")


def unchanged_for(value: Callable[[], Any], seconds: float) -> Callable[[], bool]:
    """A condition that holds once ``value()`` has given the same result for ``seconds`` (e.g.
    a count of arrivals: nothing more is coming), to ``or`` with what a wait hopes for."""
    _check("seconds", seconds)
    last: list[Any] = []
    since = time.monotonic()

    def still() -> bool:
        nonlocal since
        now, current = time.monotonic(), value()
        if not last or current != last[0]:
            last[:] = [current]
            since = now
        return now - since >= seconds

    return still
