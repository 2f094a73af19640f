"""Process plumbing shared by the TAIG nodes: environment, spinning, workers and ``main``.

Design: **one spinning thread per process**, running a SingleThreadedExecutor, and callbacks
that never block — they decode, hand the work to a worker thread (:class:`WorkerPool`, or a
node's own queue) and return. Primitives and graphs run on workers; encoding and publishing of
events and statuses happen on an :class:`~taig_ros.transport.endpoints.Outbox` thread, off the hot path.

Measured (benchmarks/ros_bench.py and a plain String ping-pong on this 2-core machine): a
MultiThreadedExecutor costs 3–10× a SingleThreadedExecutor per round trip (it rebuilds its wait
set, hands every callback to a pool thread and back), and far more under CPU load, where every
hand-off waits for a core and the GIL. Dropped: the MultiThreadedExecutor with a reentrant group
(the previous design), and a private inbox node spun by each waiting caller (two wait-set builds
per call, and one more spinning thread). ``rclpy.experimental.EventsExecutor`` was measured
too: with the PyPI Jazzy wheels here, spinning it in a background thread delivered no message
and spun a core (it ignored SIGTERM), so it is not used. (Re-checked for issue 14: a plain
String ping-pong with an EventsExecutor on either side, spun in the main or a background
thread, never delivered its first message, and the process ignored SIGTERM.) Node processes also shorten Python's
GIL switch interval (:data:`GIL_SWITCH_INTERVAL`), so a worker woken by the spinning thread does
not wait 5 ms for the GIL while that thread rebuilds its wait set.

**Relay spinning** (:func:`spin_until_shutdown`): a callback that would hand its work to another
thread can instead :func:`detach` — the spinning is handed to a standby thread (started when
there is none) and the callback runs the work on, in the thread that already holds the GIL and
a CPU. Under CPU load, waking a worker cost a scheduling delay on the critical path of every
call; waking the standby happens while the work runs. So a primitive server runs a call in the
thread that took it from DDS, and the interactive manager a dialogue turn in the thread that
took the utterance. Each thread spins only while it holds the relay's baton, so one thread
spins at a time, and a thread that finished its detached work stands by (or ends, when
``SPARE_THREADS`` already do). Dropped: a worker thread per call behind a queue (one more thread
wake-up per hop), and the MultiThreadedExecutor (above). Outside a relay (a
MultiThreadedExecutor, a test's own executor) :func:`detach` says no and callers hand over.
Measured with ros_bench ``--load 2`` on this shared 2-core machine (load average 8-9, the same
code with detach switched off in alternate runs): proxied call 1.97x and 2.89x Trigger with
the relay against 3.76x and 3.79x with worker hand-offs; dialogue turn 4.8x and 5.7x against
6.1x and 6.9x.

**Waiting inside a callback** (:func:`wait_until`): a callback on the relay's spinning thread
that must wait for an answer — the interactive manager's dialogue turn waiting for a remote
primitive — spins the executor meanwhile, one callback at a time, on its own thread (nested
``spin_once``). The answer's callback runs right there, and the waiting callback continues
with no thread hand-off, as if the turn were continued by the callback that delivered its
answer. Meanwhile every other callback of the node is served, so the node is never blocked.
Nested callbacks cannot :func:`detach` (the waiting callback holds the spinning), and nesting
is bounded (``MAX_NESTING``). Measured with timestamps in every process of ros_bench's
dialogue turn: the hand-off from the standby spinner to the waiting turn thread cost 0.1–0.2 ms
and the standby's wait-set rebuilds competed with the turn for the GIL; both are gone.
Dropped: continuation-passing callbacks (the core's :class:`~taig_core.InteractiveManager` is
synchronous: a turn calls primitives and uses their values on one call stack).

Results are addressed per caller (:mod:`taig_ros.nodes.primitive_server`), so a client wakes only for
its own answers (rclpy Jazzy has no content-filtered subscriptions).

Other pitfalls this module avoids:

* ``rclpy.spin_until_future_complete`` slows down with every call, so nothing here uses it:
  callers wait on ``threading`` events with timeouts.
* The PyPI ROS wheels do not set ``AMENT_PREFIX_PATH``; :func:`configure_environment` points it at
  the running Python's prefix when it is unset and that prefix holds an ament index.
"""
from __future__ import annotations

import os
import queue
import sys
import threading
import time
from collections.abc import Callable, Iterable
from typing import Any

DEFAULT_THREADS = 1
"""Spinning threads per node process: one (callbacks never block; workers do the work)."""
GIL_SWITCH_INTERVAL = 0.0005
"""Seconds a thread waiting for the GIL waits before asking for it (Python's default, 5 ms, is
what a worker waited behind the spinning thread's wait-set rebuild under CPU load)."""
MAX_WORKERS = 64
"""Most jobs a :class:`WorkerPool` runs at once; more are refused, loudly, by the caller."""
STANDBY_PERIOD = 1.0
"""How often (s) a standby thread of a relay checks for shutdown while it waits for the baton."""
WAIT_PERIOD = 0.1
"""Longest gap (s) between two checks of a :func:`wait_until` condition."""
POLL_PERIOD = 0.005
"""How often (s) :func:`wait_until` polls a condition that has no event."""
MAX_NESTING = 16
"""Deepest nesting of :func:`wait_until` spinning on one thread (a callback waiting while a
callback it let run waits...); deeper waits are plain waits."""
SPARE_THREADS = 2
"""Standby threads a relay keeps (one to take over the spinning, one more because a thread
that has just finished its detached work is often not back yet when the next call detaches)."""


def configure_environment(environ: dict[str, str] | None = None) -> None:
    """Set what rclpy needs before ``rclpy.init``, keeping anything already set.

    DDS discovery stays on this machine (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, and the
    deprecated ``ROS_LOCALHOST_ONLY`` is dropped so it cannot conflict) and
    ``AMENT_PREFIX_PATH`` gets the venv's prefix when the wheels left it unset.
    """
    env = os.environ if environ is None else environ
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.pop("ROS_LOCALHOST_ONLY", None)
    if not env.get("AMENT_PREFIX_PATH"):
        index = os.path.join(sys.prefix, "share", "ament_index")
        if os.path.isdir(index):
            env["AMENT_PREFIX_PATH"] = sys.prefix


SAFE_DOMAINS = range(10, 102)
"""The ROS domain ids the project picks by itself. ROS 2 advises 0–101 on Linux: above that,
DDS's ports (7400 + 250 per domain) reach the kernel's ephemeral range (from 32768), and a
port taken by some connection makes discovery fail now and then. 0–9 are left to people."""


def domain_for(seed: int) -> int:
    """A domain id of :data:`SAFE_DOMAINS` for ``seed`` (e.g. a process id and a counter)."""
    return SAFE_DOMAINS[seed % len(SAFE_DOMAINS)]


def choose_domain(environ: dict[str, str] | None = None) -> int:
    """The ROS domain for a demo or benchmark fleet: ``ROS_DOMAIN_ID`` when it is set (the
    user's choice, e.g. to watch the fleet with their own tools), otherwise one derived from
    this process's id (:func:`domain_for`), so that two fleets started on one machine do not
    meet. The choice is written back to ``environ`` (default: this process's environment)."""
    env = os.environ if environ is None else environ
    env.setdefault("ROS_DOMAIN_ID", str(domain_for(os.getpid())))
    return int(env["ROS_DOMAIN_ID"])


_spinning = threading.local()
"""``relay``: the :class:`_Relay` whose baton this thread holds while it spins."""


class _Relay:
    """Leader/follower spinning of one executor (see the module docstring).

    The baton is ``holder`` under one condition variable that also guards the counts, so taking
    the baton and leaving the standby count happen together: ``_standby`` is exact, a
    :meth:`detach` that sees a standby hands over to it rather than starting a thread, and a
    thread that finished its detached work ends only when ``SPARE_THREADS`` really stand by.
    (A plain lock as the baton left a window in which a thread had taken it but still counted as
    standing by, and threads ended and were started again under load.)
    """

    def __init__(self, executor: Any, on_error: Callable[[Exception], None] | None,
                 max_threads: int) -> None:
        self.executor = executor
        self.on_error = on_error
        self.max_threads = max_threads
        self.holder: threading.Thread | None = None
        self._cond = threading.Condition()
        self._threads = 1
        self._standby = 0
        self._started: list[threading.Thread] = []
        self.nesting = 0
        """Callbacks of the holder now waiting in :func:`wait_until` (nested spinning)."""

    @property
    def standing_by(self) -> int:
        """Threads now waiting for the baton (a detach hands the spinning to one of them)."""
        with self._cond:
            return self._standby

    def ended(self) -> bool:
        return not self.executor.context.ok() or self.executor._is_shutdown  # noqa: SLF001

    def wake(self) -> None:
        """Wake every standby thread (at shutdown, so that they end now)."""
        with self._cond:
            self._cond.notify_all()

    def loop(self, first: bool) -> None:
        """Stand by for the baton, then spin while holding it, until a callback detaches; after
        the detached work, stand by again (or end when enough do; ``first`` stays, so
        :func:`spin_until_shutdown` returns only at shutdown, or at ``KeyboardInterrupt``, which
        only the main thread gets, wherever it is). The holder keeps the baton from one
        ``spin_once`` to the next."""
        me = threading.current_thread()
        try:
            while not self.ended():
                with self._cond:
                    self._standby += 1
                    try:
                        while self.holder is not None:
                            if self.ended():
                                return
                            self._cond.wait(STANDBY_PERIOD)
                    finally:
                        self._standby -= 1
                    if self.ended():
                        return
                    self.holder = me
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

    def _spin_once(self) -> bool:
        """One ``spin_once``; True when spinning must end."""
        from rclpy.executors import ExternalShutdownException
        from rclpy.impl.implementation_singleton import rclpy_implementation

        context = self.executor.context
        try:
            self.executor.spin_once()  # as spin() waits; shutdown and new work wake it
        except rclpy_implementation.InvalidHandle:
            return not context.ok()
        except (ExternalShutdownException, KeyboardInterrupt):
            return True
        except Exception as exc:  # noqa: BLE001 - shutting down mid-wait raises RCLError
            if not context.ok():
                return True
            if self.on_error is None:
                raise
            self.on_error(exc)
        return False

    def join(self, timeout: float) -> None:
        """Wait (at most ``timeout`` s in all) for the threads this relay started to end (the
        executor is shut down): none may be inside rclpy when the context is destroyed."""
        end = time.monotonic() + timeout
        with self._cond:
            threads = list(self._started)
        for thread in threads:
            if thread is not threading.current_thread():
                thread.join(max(0.0, end - time.monotonic()))

    def spin_nested(self, timeout: float) -> bool:
        """From a callback of this relay's spinning thread: run at most one more callback (or
        wait ``timeout`` s); False when spinning must end (shutdown)."""
        if self.ended():
            return False
        self.nesting += 1
        try:
            from rclpy.executors import ExternalShutdownException
            from rclpy.impl.implementation_singleton import rclpy_implementation

            try:
                self.executor.spin_once(timeout_sec=max(0.0, timeout))
            except rclpy_implementation.InvalidHandle:
                pass
            except ExternalShutdownException:
                return False
            except Exception as exc:  # noqa: BLE001 - a nested callback raised: as spin does
                if self.ended():
                    return False
                if self.on_error is None:
                    raise
                self.on_error(exc)
            return not self.ended()
        finally:
            self.nesting -= 1

    def detach(self) -> bool:
        with self._cond:
            if self._standby == 0:
                if self._threads >= self.max_threads:
                    return False
                self._threads += 1
                thread = threading.Thread(target=self.loop, args=(False,), name="ros-spin",
                                          daemon=True)
                self._started = [t for t in self._started if t.is_alive()] + [thread]
                thread.start()
            self.holder = None
            self._cond.notify()
        return True


def detach() -> bool:
    """From a callback: hand the spinning to a standby thread and go on in this one.

    True when this callback now runs outside the executor (it may block; the node is spun by
    another thread meanwhile). False when it cannot: not a relay's spinning thread (a
    MultiThreadedExecutor's callback), or ``MAX_WORKERS`` threads are busy — the caller then
    hands over its work or refuses it.
    """
    relay = _holding()
    if relay is None or relay.nesting:
        return False  # a nested callback cannot take the spinning from the waiting one
    _spinning.relay = None
    return relay.detach()


def _holding() -> _Relay | None:
    relay = getattr(_spinning, "relay", None)
    if relay is None or relay.holder is not threading.current_thread():
        return None
    return relay


def on_spinning_thread() -> bool:
    """True in a callback run by a relay's spinning thread (not detached): there
    :func:`wait_until` spins the executor while it waits."""
    return _holding() is not None


def wait_until(ready: Callable[[], bool], timeout: float,
               event: threading.Event | None = None, period: float = WAIT_PERIOD) -> bool:
    """Wait up to ``timeout`` s for ``ready()``; True once it holds.

    In a callback of a relay's spinning thread (:func:`on_spinning_thread`) the executor is spun
    meanwhile, one callback at a time, on this very thread (nested in the waiting callback): the
    awaited answer is delivered here and the wait ends with no thread hand-off, and the node goes
    on being served — this callback waits but does not block the node. Nesting deeper than
    ``MAX_NESTING`` waits plainly instead. Elsewhere ``event`` (set when ``ready()`` may have
    become true) is waited on, or ``ready()`` polled, at least every ``period`` s.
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


def spin_until_shutdown(executor: Any,
                        on_error: Callable[[Exception], None] | None = None,
                        max_threads: int = MAX_WORKERS) -> None:
    """Spin ``executor`` until it or its context shuts down, surviving concurrent destruction.

    Callbacks may :func:`detach` (at most ``max_threads`` threads in all). Returns on shutdown
    (``ExternalShutdownException``, ``KeyboardInterrupt``, or an error raised while the context
    is going down). Any other error — a callback that raised — is given to ``on_error`` and
    spinning goes on; without ``on_error`` it propagates.
    """
    relay = _Relay(executor, on_error, max_threads)
    executor.taig_relay = relay  # for shutdown_executor
    relay.loop(first=True)


def shutdown_executor(executor: Any, timeout: float = 5.0) -> None:
    """Shut ``executor`` down and wait (bounded) for every thread spinning it to leave rclpy.

    A MultiThreadedExecutor's callbacks may still be running when ``shutdown`` returns (rclpy
    7.1 does not wait for them), and it raises their errors only at its next ``spin_once``: one
    cut short by the shutdown (rclpy's "cannot use Destroyable because destruction was
    requested") would be printed at exit as an exception "never retrieved". So the callbacks
    are waited for (within ``timeout``) and their errors taken here; any error other than
    that one is printed with what it is.
    """
    from rclpy.exceptions import InvalidHandle

    end = time.monotonic() + timeout
    executor.shutdown(timeout_sec=timeout)
    for task in list(getattr(executor, "_futures", ())):  # MultiThreadedExecutor's callbacks
        while not task.done() and time.monotonic() < end:
            time.sleep(0.005)
        error = task.exception() if task.done() else None
        if error is not None and not isinstance(error, InvalidHandle):
            print(f"a ROS callback failed as its executor shut down: {type(error).__name__}: "
                  f"{error}", file=sys.stderr)
    relay = getattr(executor, "taig_relay", None)
    if relay is not None:
        relay.wake()
        relay.join(timeout)


def hand_over() -> None:
    """Yield the GIL right after handing work to another thread (from a callback).

    Without it the spinning thread goes on to rebuild its wait set — Python work holding the
    GIL — while the thread just woken (a worker, a waiting caller) waits for it; measured, the
    yield takes about a tenth off a proxied call's round trip. It never blocks.
    """
    time.sleep(0)


def make_executor(num_threads: int = DEFAULT_THREADS, context: Any = None) -> Any:
    """A SingleThreadedExecutor (the default), or a MultiThreadedExecutor for ``num_threads`` > 1
    (only for test code whose callbacks block)."""
    from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor

    if num_threads <= 1:
        return SingleThreadedExecutor(context=context)
    return MultiThreadedExecutor(num_threads=num_threads, context=context)


class SpinThread:
    """An executor (single-threaded by default) spinning ``nodes`` in a background thread until
    :meth:`stop`."""

    def __init__(self, nodes: Iterable[Any], num_threads: int = DEFAULT_THREADS,
                 context: Any = None) -> None:
        self.executor = make_executor(num_threads, context)
        for node in nodes:
            self.executor.add_node(node)
        self._thread = threading.Thread(target=self._spin, name="ros-spin", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        spin_until_shutdown(self.executor)

    def stop(self, timeout: float = 5.0) -> None:
        """Stop spinning and wait (at most ``timeout`` s) for the spin thread."""
        shutdown_executor(self.executor, timeout)
        self._thread.join(timeout)


class PoolFull(RuntimeError):
    """:meth:`WorkerPool.submit` refused a job: every worker is busy and the pool is at its cap."""


class WorkerPool:
    """Threads for blocking work handed over by callbacks.

    A job goes to an idle worker when there is one, else to a new thread (up to ``max_workers``),
    so a long job never delays a short one; idle workers wait on one queue and stay for reuse.
    A full pool raises :class:`PoolFull` at once, so the caller can refuse with a reason.
    Dropped: ``concurrent.futures.ThreadPoolExecutor`` — it queues jobs behind busy workers once
    at its cap, which is how eight abandoned calls used to starve every later one.
    """

    def __init__(self, name: str, max_workers: int = MAX_WORKERS) -> None:
        self.name = name
        self.max_workers = max_workers
        self._jobs: queue.SimpleQueue[Callable[[], None] | None] = queue.SimpleQueue()
        self._lock = threading.Lock()
        self._threads = 0
        self._idle = 0
        self._closed = False

    @property
    def busy(self) -> int:
        """Workers running a job now."""
        with self._lock:
            return self._threads - self._idle

    def submit(self, job: Callable[[], None]) -> None:
        """Run ``job()`` on a worker; :class:`PoolFull` when all ``max_workers`` are busy."""
        with self._lock:
            if self._closed:
                raise PoolFull(f"{self.name} workers are shut down")
            if self._idle > 0:
                self._idle -= 1
            elif self._threads >= self.max_workers:
                raise PoolFull(f"all {self.max_workers} {self.name} workers are busy")
            else:
                self._threads += 1
                threading.Thread(target=self._loop, name=f"{self.name}-{self._threads}",
                                 daemon=True).start()
        self._jobs.put(job)

    def _loop(self) -> None:
        while True:
            job = self._jobs.get()
            if job is None:
                return
            try:
                job()
            except Exception:  # noqa: BLE001 - a job reports its own errors; this is a last net
                import traceback

                traceback.print_exc()
            with self._lock:
                self._idle += 1

    def close(self) -> None:
        """Let idle workers exit (running jobs finish on their own; workers are daemons)."""
        with self._lock:
            self._closed = True
            count = self._threads
        for _ in range(count):
            self._jobs.put(None)


def run_node(make_node: Callable[[], Any], args: list[str] | None = None,
             num_threads: int = DEFAULT_THREADS) -> int:
    """The body of a node's ``main``: init, build, spin until SIGINT/SIGTERM, clean up.

    ``make_node`` builds the node after ``rclpy.init`` — or a list of nodes, all spun by the
    process's one executor and spinning thread (as a component container holds its
    components); they are closed and destroyed in reverse order. When it raises (a bad
    parameter, a library that cannot be imported) the reason is printed and the exit status is 2.
    """
    configure_environment()
    import rclpy

    sys.setswitchinterval(GIL_SWITCH_INTERVAL)
    rclpy.init(args=sys.argv if args is None else args)
    nodes: list[Any] = []
    executor = None
    try:
        try:
            made = make_node()
        except Exception as exc:  # noqa: BLE001 - startup errors end the process with a reason
            print(f"error: {type(exc).__name__}: {exc}", file=sys.stderr, flush=True)
            return 2
        nodes = list(made) if isinstance(made, (list, tuple)) else [made]
        executor = make_executor(num_threads)
        for node in nodes:
            executor.add_node(node)
        logger = nodes[0].get_logger()
        spin_until_shutdown(executor, lambda exc: logger.error(
            f"a callback raised {type(exc).__name__}: {exc} (the node goes on)"))
        return 0
    finally:
        for node in reversed(nodes):
            close = getattr(node, "close", None)
            if close is not None:
                close()
        if executor is not None:
            shutdown_executor(executor, 5.0)
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown()
