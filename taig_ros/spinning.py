"""Relay spinning: the one way every TAIG node, tool and test probe spins its executor.

One rclpy ``SingleThreadedExecutor`` per process, spun by whichever thread of a :class:`Relay`
holds its baton. A callback that must block first hands the baton on (:func:`detach`) and goes
on in its own thread; a callback that must wait for an answer spins the executor meanwhile
(:func:`wait_until`, nested ``spin_once``: the one rclpy use outside its documented surface,
pinned by tests/ros/test_rclpy_relied_on.py); blocking work of a nested callback goes to another
thread of the relay (:func:`run_detached`). Why, and what was measured:
docs/decisions/threading.md.
"""
from __future__ import annotations

import threading
import time
import traceback
from collections.abc import Callable
from typing import Any

MAX_THREADS = 64
"""Most threads a relay runs at once (spinning, standing by, or running detached work); past
it :func:`run_detached` raises :class:`Busy` and callers refuse the work with that reason."""
STANDBY_PERIOD = 1.0
"""How often (s) a standby thread checks for shutdown while it waits for the baton."""
WAIT_PERIOD = 0.1
"""Longest gap (s) between two checks of a :func:`wait_until` condition."""
POLL_PERIOD = 0.005
"""How often (s) :func:`wait_until` polls a condition that has no event."""
MAX_NESTING = 16
"""Deepest nesting of :func:`wait_until` spinning on one thread; deeper waits are plain."""
SPARE_THREADS = 2
"""Standby threads a relay keeps (one to take the baton, one more because a thread that has
just finished its detached work is often not back yet when the next callback detaches)."""


class Busy(RuntimeError):
    """Every one of a relay's ``max_threads`` threads is busy: the work is refused."""


class NotSpinning(RuntimeError):
    """A callback that needs the relay ran on an executor no :class:`Relay` spins."""


_spinning = threading.local()
"""``relay``: the :class:`Relay` whose baton this thread holds while it spins."""


class Relay:
    """Leader/follower spinning of one executor, and the threads that serve its callbacks.

    The baton is ``holder`` under one condition variable that also guards the counts and the
    queue of work handed over by nested callbacks, so taking the baton and leaving the standby
    count happen together (``_standby`` is exact). Standby threads take the baton first, then
    queued work. All state is this object's: nothing is read from or added to rclpy's objects.
    """

    def __init__(self, executor: Any, on_error: Callable[[Exception], None] | None = None,
                 max_threads: int = MAX_THREADS) -> None:
        self.executor = executor
        self.on_error = on_error
        self.max_threads = max_threads
        self.holder: threading.Thread | None = None
        self._cond = threading.Condition()
        self._stopped = False
        self._threads = 1
        self._standby = 0
        self._jobs: list[Callable[[], None]] = []
        self._started: list[threading.Thread] = []
        self.nesting = 0
        """Callbacks of the holder now waiting in :func:`wait_until` (nested spinning)."""

    @property
    def standing_by(self) -> int:
        """Threads now waiting for the baton or for work."""
        with self._cond:
            return self._standby

    def ended(self) -> bool:
        return self._stopped or not self.executor.context.ok()

    def spin(self) -> None:
        """Spin in this thread (and the relay's others) until :meth:`stop` or the context's
        shutdown (or ``KeyboardInterrupt``, which only the main thread gets)."""
        self._loop(first=True)

    def stop(self, timeout: float = 5.0) -> None:
        """Shut the executor down and wait (at most ``timeout`` s in all) for the threads this
        relay started to end: none may be inside rclpy when the context is destroyed."""
        end = time.monotonic() + timeout
        with self._cond:
            self._stopped = True
            self._cond.notify_all()
        self.executor.shutdown(timeout_sec=timeout)  # wakes a spin_once waiting in rclpy
        with self._cond:
            threads = list(self._started)
        for thread in threads:
            if thread is not threading.current_thread():
                thread.join(max(0.0, end - time.monotonic()))

    def _loop(self, first: bool) -> None:
        """Stand by for the baton or for work; spin while holding the baton, until a callback
        detaches; after detached work, stand by again (or end when enough do; ``first`` stays,
        so :meth:`spin` returns only at shutdown)."""
        me = threading.current_thread()
        try:
            while True:
                job = self._next(me)
                if job is None:
                    if self.holder is not me:
                        return  # ended
                    self._hold(me)
                else:
                    self._run(job)
                if self.ended():
                    return
                if not first:  # the detached work is done
                    with self._cond:
                        if self._standby >= SPARE_THREADS:
                            return
        except KeyboardInterrupt:
            return
        finally:
            if not first:
                with self._cond:
                    self._threads -= 1

    def _next(self, me: threading.Thread) -> Callable[[], None] | None:
        """Wait until this thread holds the baton (None) or has work (the job); None without
        the baton once the relay has ended."""
        with self._cond:
            self._standby += 1
            try:
                while True:
                    if self.ended() and not self._jobs:
                        return None
                    if self.holder is None and not self.ended():
                        self.holder = me
                        return None
                    if self._jobs:
                        return self._jobs.pop(0)
                    self._cond.wait(STANDBY_PERIOD)
            finally:
                self._standby -= 1

    def _hold(self, me: threading.Thread) -> None:
        """Spin while this thread holds the baton."""
        _spinning.relay = self
        try:
            while self.holder is me:
                if self.ended() or self._spin_once():
                    return
        finally:
            _spinning.relay = None
            with self._cond:
                if self.holder is me:
                    self.holder = None
                    self._cond.notify()

    def _run(self, job: Callable[[], None]) -> None:
        try:
            job()
        except Exception as exc:  # noqa: BLE001 - a job reports its own errors; a last net
            if self.on_error is None:
                traceback.print_exc()
            else:
                self.on_error(exc)

    def _spin_once(self, timeout: float | None = None) -> bool:
        """One ``spin_once``; True when spinning must end."""
        from rclpy.executors import ExternalShutdownException
        from rclpy.impl.implementation_singleton import rclpy_implementation

        try:
            self.executor.spin_once(timeout_sec=timeout)  # shutdown and new work wake it
        except rclpy_implementation.InvalidHandle:
            return self.ended()
        except (ExternalShutdownException, KeyboardInterrupt):
            return True
        except Exception as exc:  # noqa: BLE001 - shutting down mid-wait raises RCLError
            if self.ended():
                return True
            if self.on_error is None:
                raise
            self.on_error(exc)
        return False

    def spin_nested(self, timeout: float) -> bool:
        """From a callback of the holder: run at most one more callback (or wait ``timeout``
        s); False when spinning must end (shutdown)."""
        if self.ended():
            return False
        self.nesting += 1
        try:
            return not self._spin_once(max(0.0, timeout)) and not self.ended()
        finally:
            self.nesting -= 1

    def detach(self) -> bool:
        """Give the baton to a standby thread (started when none stands by); False at
        ``max_threads``."""
        with self._cond:
            if self._standby <= len(self._jobs) and not self._start():
                return False
            self.holder = None
            _spinning.relay = None
            self._cond.notify()
        return True

    def submit(self, job: Callable[[], None]) -> None:
        """Run ``job`` on another thread of this relay (a standby, or a new one); :class:`Busy`
        at ``max_threads``."""
        with self._cond:
            if self._standby <= len(self._jobs) + (self.holder is None) and not self._start():
                raise Busy(f"all {self.max_threads} threads of the spinning relay are busy")
            self._jobs.append(job)
            self._cond.notify_all()

    def _start(self) -> bool:
        if self._threads >= self.max_threads:
            return False
        self._threads += 1
        thread = threading.Thread(target=self._loop, args=(False,), name="ros-spin",
                                  daemon=True)
        self._started = [t for t in self._started if t.is_alive()] + [thread]
        thread.start()
        return True


def _holding() -> Relay | None:
    relay = getattr(_spinning, "relay", None)
    if relay is None or relay.holder is not threading.current_thread():
        return None
    return relay


def on_spinning_thread() -> bool:
    """True in a callback run by a relay's spinning thread (not detached): there
    :func:`wait_until` spins the executor while it waits."""
    return _holding() is not None


def detach() -> bool:
    """From a callback: hand the spinning to a standby thread and go on in this one.

    True when this callback now runs outside the executor (it may block; another thread spins
    meanwhile). False when it cannot: not on a relay's spinning thread, a nested callback (the
    callback waiting below it holds the spinning), or ``max_threads`` threads are busy.
    """
    relay = _holding()
    if relay is None or relay.nesting:
        return False
    return relay.detach()


def run_detached(job: Callable[[], None]) -> None:
    """From a callback: run ``job()`` off the spinning — right here after :func:`detach` (no
    hand-off), or, from a nested callback, on another thread of the relay (the callback returns
    at once). :class:`Busy` when every thread is busy; :class:`NotSpinning` outside a relay's
    callback (a node spun by an executor of its own: spin it with taig_ros.runtime)."""
    relay = _holding()
    if relay is None:
        raise NotSpinning("this callback was not run by taig_ros's spinning relay (spin TAIG "
                          "nodes with taig_ros.runtime.SpinThread or run_node)")
    if relay.nesting == 0:
        if not relay.detach():
            raise Busy(f"all {relay.max_threads} threads of the spinning relay are busy")
        job()
        return
    relay.submit(job)
    hand_over()


def wait_until(ready: Callable[[], bool], timeout: float,
               event: threading.Event | None = None, period: float = WAIT_PERIOD) -> bool:
    """Wait up to ``timeout`` s for ``ready()``; True once it holds.

    On a relay's spinning thread the executor is spun meanwhile, one callback at a time, on
    this very thread (nested in the waiting callback): the awaited answer is delivered here, and
    the node goes on being served. Nesting deeper than ``MAX_NESTING`` waits plainly. Elsewhere
    ``event`` (set when ``ready()`` may have become true) is waited on, or ``ready()`` polled,
    at least every ``period`` s.
    """
    end = time.monotonic() + max(0.0, timeout)
    relay = _holding()
    nested = relay is not None and relay.nesting < MAX_NESTING
    while not ready():
        remaining = end - time.monotonic()
        if remaining <= 0:
            return False
        if nested:
            if relay.spin_nested(min(remaining, period)):
                continue
            nested = False  # shutting down: wait plainly (spinning would return at once)
        if event is not None:
            event.wait(min(remaining, period))
        else:
            time.sleep(min(remaining, period, POLL_PERIOD))
    return True


def hand_over() -> None:
    """Yield the GIL right after handing work to another thread (from a callback), so the
    woken thread runs before this one goes on rebuilding the wait set. It never blocks."""
    time.sleep(0)
