"""The executor: runs a compiled graph against a library and a memory.

Execution rules (each is tested in ``tests/core/test_executor.py``):

* The graph is validated against the library (and the store, for nested graphs) before any node
  runs; an invalid graph raises :class:`~taig_core.errors.ValidationError` and nothing runs.
* The halt condition, when set, is evaluated before every node — IF and WHILE evaluations
  included, and before every WHILE re-evaluation. When it holds, the graph stops at once with
  outcome HALTED. A halted child graph (``run_ig``) returns control to its parent, which goes on.
* A condition's value is ``result XOR negate``; a condition returning a non-bool fails the run.
* A primitive that raises fails the run; the error names the graph, node, pid, arguments and cause.
* ``run_ig`` runs a graph from the store with the same library and memory: by name, or (without
  arguments) the name queued in memory. Nesting deeper than ``max_depth`` fails the run with a
  clear error instead of a RecursionError.
* :meth:`Executor.cancel` (any thread) fires the run's cancel token: a primitive that takes the
  token (a keyword-only ``token`` parameter, or :func:`~taig_core.cancel.current_token`) learns
  at once; the run stops before its next node in any case (outcome CANCELLED).
* While one of a graph's primitives runs, that graph's halt condition is polled every
  ``poll_period`` seconds on a shared poller thread; when it holds, the graph's token fires
  (reason :attr:`Outcome.HALTED`) and the graph stops as soon as the primitive returns — a
  halted child still returns control to its parent. A parent's ``run_ig`` node is one of its
  primitives: the parent's halt condition is polled while the child runs, and when it holds
  the child's primitive is told too (its token descends from the parent's), the child stops,
  and so does the parent. A primitive that ignores its token runs to its end first.
* A WHILE with an empty body is a wait: its condition is polled every ``poll_period`` seconds and
  the wait wakes at once on cancel. Loops with a body run at full speed; nothing sleeps otherwise.
* What each block does is the block's own rule (:meth:`taig_core.blocks.Block.execute`); the
  executor offers blocks a small API: :meth:`Executor.run_sequence`, :meth:`~Executor.act`,
  :meth:`~Executor.evaluate`, :meth:`~Executor.count`, :meth:`~Executor.check` and
  :meth:`~Executor.idle`.
* A compiled graph is bound to one library: :meth:`Executor.run` given a graph prepared for
  another library prepares it again for its own, so it never runs another library's functions.
* An observer that raises is logged and dropped for the rest of the run
  (``RunResult.observer_errors`` counts them); the run goes on, and :meth:`Executor.run` still
  raises nothing but :class:`~taig_core.errors.ValidationError`.
"""
from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from .blocks import ActionBlock, Block, Sequence
from .cancel import CANCELLED, FAILED, HALTED, CancelToken, reset_current, set_current
from .errors import GraphStructureError, PrimitiveError, TaigError, ValidationError
from .events import EventKind, ExecutionEvent, Observer
from .library import PrimitiveLibraryLike
from .memory import queued_graph
from .model import CompiledGraph, Graph, Node, compile_graph
from .outcome import Outcome  # defined there, re-exported here
from .validation import Problem, validate

try:  # numpy booleans are booleans too, when numpy is around
    import numpy as _np

    _BOOL_TYPES: tuple[type, ...] = (bool, _np.bool_)
except ImportError:  # pragma: no cover
    _BOOL_TYPES = (bool,)

_log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RunResult:
    """The outcome of one run; ``steps`` counts the nodes executed (nested graphs included);
    ``observer_errors`` counts observers that raised (each was dropped for the rest of the run)."""

    outcome: Outcome
    graph: str
    steps: int = 0
    error: str | None = None
    node_index: int | None = None
    duration: float = 0.0
    observer_errors: int = 0

    @property
    def ok(self) -> bool:
        """True when the run completed or was halted by its halt condition (:attr:`Outcome.ok`)."""
        return self.outcome.ok


class _Stop(Exception):
    """Unwinds a graph: halted (this graph only), cancelled or failed (the whole run)."""

    def __init__(self, outcome: Outcome, message: str = "", node_index: int | None = None):
        super().__init__(message)
        self.outcome = outcome
        self.message = message
        self.node_index = node_index


class _Frame:
    """Per-graph state while it runs.

    ``running`` is the node whose primitive runs now (None between primitives); the poller
    evaluates the halt condition only while it is set. The poller holds ``lock`` and sets
    ``polling`` around its evaluation; the executor, having cleared ``running``, waits on the
    lock only when it finds ``polling`` set — so the two never evaluate the halt condition at
    once, and the executor pays no lock per node.
    """

    __slots__ = ("name", "depth", "halt", "halt_fn", "halt_args", "halt_neg", "token", "running",
                 "polling", "lock")

    def __init__(self, name: str, depth: int, halt: Node | None, library: PrimitiveLibraryLike,
                 token: CancelToken):
        self.name = name
        self.depth = depth
        self.halt = halt
        self.token = token
        self.running: Node | None = None
        self.polling = False
        self.lock = threading.Lock()
        if halt is not None:
            prim = library.get(halt.pid)  # validated before the run
            self.halt_fn = prim.fn
            self.halt_args = halt.args
            self.halt_neg = halt.negate


class _HaltPoller:
    """One daemon thread polling the halt conditions of every run that has one.

    Shared by all executors (a ROS executor node makes one per run), so a run pays for a thread
    only once; the thread ends after ``linger`` seconds with nothing to poll. Each run is polled
    at its own executor's ``poll_period``. Dropped: a thread per run — its start-up costs as much
    as a few hundred nodes.
    """

    def __init__(self, linger: float = 2.0) -> None:
        self._cond = threading.Condition()
        self._due: dict[Executor, float] = {}
        self._thread: threading.Thread | None = None
        self._linger = linger

    def add(self, executor: Executor) -> None:
        with self._cond:
            self._due[executor] = time.monotonic() + executor.poll_period
            if self._thread is None:
                self._thread = threading.Thread(target=self._loop, name="taig-halt-poller",
                                                daemon=True)
                self._thread.start()
            self._cond.notify()

    def remove(self, executor: Executor) -> None:
        with self._cond:
            self._due.pop(executor, None)

    def _loop(self) -> None:
        with self._cond:
            while True:
                if not self._due:
                    self._cond.wait(self._linger)
                    if not self._due:
                        self._thread = None
                        return
                    continue
                now = time.monotonic()
                wake = min(self._due.values())
                if wake > now:
                    self._cond.wait(wake - now)
                    continue
                ready = [ex for ex, t in self._due.items() if t <= now]
                for ex in ready:
                    self._due[ex] = now + ex.poll_period
                self._cond.release()
                try:
                    for ex in ready:
                        try:
                            ex._poll_halt()
                        except Exception:  # noqa: BLE001 - the poller serves every executor
                            _log.exception("halt-condition poll failed")
                finally:
                    self._cond.acquire()


_POLLER = _HaltPoller()


class Executor:
    """Runs graphs. One run at a time per executor; :meth:`cancel` may come from any thread."""

    def __init__(
        self,
        library: PrimitiveLibraryLike,
        memory: Any = None,
        store: Any = None,
        *,
        poll_period: float = 0.05,
        max_depth: int = 16,
        observers: Iterable[Observer] = (),
        validate_first: bool = True,
    ) -> None:
        if poll_period <= 0:
            raise ValueError("poll_period must be positive")
        self.library = library
        self.memory = memory
        self.store = store
        self.poll_period = float(poll_period)
        self.max_depth = int(max_depth)
        self.observers: list[Observer] = list(observers)
        self.validate_first = validate_first
        self._token = CancelToken()
        self._running = threading.Lock()
        self._steps = 0
        self._frames: list[_Frame] = []
        self._polled = False
        self._observers: list[Observer] = []  # this run's (a raising one is dropped)
        self._observer_errors = 0

    # --- public ----------------------------------------------------------------------------
    @property
    def running(self) -> bool:
        """True while a run is in progress."""
        return self._running.locked()

    def cancel(self) -> None:
        """Cancel the current run (thread-safe): its token fires, so a primitive that takes the
        token stops early; the run stops before its next node either way (CANCELLED)."""
        self._token.cancel(CANCELLED, "cancelled by Executor.cancel()")

    def halt_subtask(self, message: str = "halted by request") -> str | None:
        """Halt only the innermost running nested graph (thread-safe), as its halt condition
        would: its token fires (reason :attr:`Outcome.HALTED`), it stops, and its parent goes on (thesis
        §4.2.3 "Stop Subtask"). The halted graph's name, or None when no nested graph runs."""
        frames = list(self._frames)
        if len(frames) < 2:
            return None
        frame = frames[-1]
        frame.token.cancel(HALTED, message)
        return frame.name

    @property
    def token(self) -> CancelToken:
        """The current run's root token (fires on :meth:`cancel`); graphs get child tokens."""
        return self._token

    def add_observer(self, observer: Observer) -> None:
        """Add an observer; it receives every event of later runs."""
        self.observers.append(observer)

    def prepare(self, graph: Graph) -> CompiledGraph:
        """Compile, validate and bind ``graph`` to this executor's library, ready to run.

        :meth:`run` does this itself; prepare once to run the same graph many times (with any
        executor over the same library).
        """
        return self._prepare(graph)

    def run(self, graph: Graph | CompiledGraph, name: str | None = None) -> RunResult:
        """Run ``graph`` to its end and say how it ended.

        Raises :class:`ValidationError` (before anything runs) when the graph does not fit the
        library — unbalanced blocks included; every problem of the run is reported in the
        result, never raised. (Calling ``run`` while this executor runs another graph is a
        programming error: :class:`TaigError`.) A compiled graph bound to another library is
        prepared again for this one.
        """
        if isinstance(graph, CompiledGraph):
            compiled = graph
            graph = compiled.graph
            if compiled.library is not self.library:
                compiled = self._prepare(graph)
        else:
            compiled = self._prepare(graph)
        name = name or graph.name or "graph"
        if not self._running.acquire(blocking=False):
            raise TaigError("this executor is already running a graph")
        self._token = CancelToken()
        self._steps = 0
        self._observers = list(self.observers)
        self._observer_errors = 0
        start = time.monotonic()
        try:
            outcome, error, index = self._run_graph(compiled, name, 0, self._token)
        finally:
            if self._polled:
                _POLLER.remove(self)
                self._polled = False
            self._running.release()
        return RunResult(outcome, name, self._steps, error, index, time.monotonic() - start,
                         self._observer_errors)

    # --- the API blocks run with (see taig_core.blocks.Block.execute) ----------------------
    def run_sequence(self, seq: Sequence, frame: _Frame) -> None:
        """Run ``seq``'s steps in order. Each node is checked (cancel, halt condition) right
        before it runs — by :meth:`act`, :meth:`evaluate` and :meth:`count`, and here for the
        inlined plain action."""
        token = frame.token
        halting = frame.halt is not None
        fast = not self._observers
        memory = self.memory
        for step in seq.steps:
            node = step.node
            if fast and step.plain:  # ActionBlock.execute -> act(), inlined: most of a graph
                if halting or token.fired:
                    self.check(frame, node)
                self._steps += 1
                frame.running = node
                try:
                    step.fn(memory, *step.args)
                except Exception as exc:  # noqa: BLE001
                    raise self._raised(frame, node, exc) from exc
                frame.running = None
                if frame.polling:
                    self._after_poll(frame)
            else:
                try:
                    step.execute(self, frame)
                except _Stop:
                    raise
                except Exception as exc:  # noqa: BLE001 - a block's own bug must not escape
                    raise _Stop(Outcome.FAILED, f"block {node.type.value} at node {node.id} of "
                                f"graph '{frame.name}' raised {type(exc).__name__}: {exc}",
                                node.id) from exc

    def act(self, block: Block, frame: _Frame) -> None:
        """Check, then run an ACTION block's primitive (a nested graph for ``run_ig``)."""
        node = block.node
        if frame.halt is not None or frame.token.fired:
            self.check(frame, node)
        observed = bool(self._observers)
        if observed:
            self._emit(EventKind.NODE_STARTED, frame, node)
        self._steps += 1
        if block.nested:
            frame.running = node  # its halt condition is polled while the child runs
            try:
                self._run_nested(node, frame)
            finally:
                frame.running = None
                if frame.polling:
                    self._after_poll(frame)
        else:
            self._call(block, frame)
        if observed:
            self._emit(EventKind.NODE_FINISHED, frame, node)

    def evaluate(self, block: Block, frame: _Frame) -> bool:
        """Check, then evaluate a block's condition primitive: ``result XOR negate``."""
        node = block.node
        if frame.halt is not None or frame.token.fired:
            self.check(frame, node)
        observed = self._observers
        if observed:
            self._emit(EventKind.NODE_STARTED, frame, node)
        self._steps += 1
        frame.running = node  # _call(), inlined: a loop evaluates its condition every turn
        try:
            if block.token_kw:
                value = block.fn(self.memory, *node.args, token=frame.token)
            else:
                value = block.fn(self.memory, *node.args)
        except Exception as exc:  # noqa: BLE001
            raise self._raised(frame, node, exc) from exc
        frame.running = None
        if frame.polling:
            self._after_poll(frame)
        if value is not True and value is not False and not isinstance(value, _BOOL_TYPES):
            raise _Stop(Outcome.FAILED, self._non_bool(frame, node, value), node.id)
        result = bool(value) ^ node.negate
        if observed:
            self._emit(EventKind.NODE_FINISHED, frame, node, result)
        return result

    def count(self, frame: _Frame, node: Node, result: Any = None) -> None:
        """Check, then count a step that runs no primitive (e.g. a plug-in block's own node)."""
        if frame.halt is not None or frame.token.fired:
            self.check(frame, node)
        self._steps += 1
        if self._observers:
            self._emit(EventKind.NODE_STARTED, frame, node)
            self._emit(EventKind.NODE_FINISHED, frame, node, result)

    def check(self, frame: _Frame, node: Node) -> None:
        """Stop here if the run was cancelled or the graph halted (token or halt condition)."""
        if frame.token.fired:
            raise self._token_stop(frame, node.id)
        if frame.halt is not None:
            try:
                value = frame.halt_fn(self.memory, *frame.halt_args)
            except Exception as exc:  # noqa: BLE001 - reported, not swallowed
                raise _Stop(Outcome.FAILED, self._failure(frame, frame.halt, exc, "halt condition"),
                            node.id) from exc
            if not isinstance(value, _BOOL_TYPES):
                raise _Stop(Outcome.FAILED, self._non_bool(frame, frame.halt, value, "halt condition"),
                            node.id)
            if bool(value) ^ frame.halt_neg:
                raise _Stop(Outcome.HALTED,
                            f"halt condition {frame.halt.describe()} held before node {node.id}",
                            node.id)

    def idle(self, frame: _Frame, node: Node) -> None:
        """Wait one ``poll_period``; stop at once if the run is cancelled or halted meanwhile."""
        if frame.token.wait(self.poll_period):
            raise self._token_stop(frame, node.id)

    # --- internals -------------------------------------------------------------------------
    def _prepare(self, graph: Graph) -> CompiledGraph:
        """Compile, validate and bind; every problem (unbalanced blocks too) is a
        :class:`ValidationError`, so :meth:`run` keeps its promise."""
        try:
            compiled: CompiledGraph | None = compile_graph(graph)
        except GraphStructureError as exc:
            if not self.validate_first:
                raise ValidationError([Problem("structure", str(exc), exc.index)]) from exc
            compiled = None  # validate() reports it, beside every other problem
        if self.validate_first:
            problems = validate(graph, self.library, self.store, compiled=compiled)
            if problems:
                raise ValidationError(problems)
        assert compiled is not None  # a structure problem was reported above
        self._bind(compiled.root)
        compiled.library = self.library
        return compiled

    def _bind(self, seq: Sequence) -> None:
        """Give each step its primitive's function and declared shape (``takes_token``,
        ``runs_graph``): the executor reads the :class:`~taig_core.primitives.Primitive`,
        never the function's signature."""
        get = self.library.get
        for step in seq.steps:
            pid = step.node.pid
            if pid is not None:
                prim = get(pid)
                if prim is None:
                    raise ValidationError([Problem("unknown_pid", f"node {step.node.id}: unknown "
                                                   f"primitive '{pid}'", step.node.id)])
                step.fn = prim.fn
                step.token_kw = prim.takes_token
                if type(step) is ActionBlock:
                    step.nested = prim.runs_graph
                    step.plain = not (step.nested or step.token_kw)
            for child in step.sequences():
                self._bind(child)

    def _emit(self, kind: EventKind, frame: _Frame, node: Node | None = None, result: Any = None,
              message: str = "") -> None:
        event = ExecutionEvent(
            kind,
            frame.name,
            frame.depth,
            None if node is None else node.id,
            None if node is None else node.type.value,
            None if node is None else node.pid,
            () if node is None else node.args,
            result,
            message,
        )
        failed = None
        for observer in self._observers:
            try:
                observer(event)
            except Exception:  # noqa: BLE001 - an observer must not change the run
                _log.exception("observer %r raised on %s; it gets no more events of this run",
                               observer, kind.value)
                failed = [observer] if failed is None else failed + [observer]
        if failed is not None:
            self._observer_errors += len(failed)
            self._observers = [o for o in self._observers if o not in failed]

    def _run_graph(self, compiled: CompiledGraph, name: str, depth: int, parent: CancelToken):
        frame = _Frame(name, depth, compiled.graph.halt_condition, self.library,
                       CancelToken(parent))
        if frame.halt is not None and not self._polled:
            _POLLER.add(self)
            self._polled = True
        self._frames.append(frame)
        current = set_current(frame.token)
        if self._observers:
            self._emit(EventKind.GRAPH_STARTED, frame)
        try:
            self.run_sequence(compiled.root, frame)
            if frame.token.fired:  # fired while the last primitive ran
                raise self._token_stop(frame, None)
        except _Stop as stop:
            return self._stopped(frame, stop)
        finally:
            reset_current(current)
            self._frames.pop()
            frame.token.detach()
        if self._observers:
            self._emit(EventKind.GRAPH_FINISHED, frame, result=Outcome.COMPLETED.value)
        return Outcome.COMPLETED, None, None

    def _stopped(self, frame: _Frame, stop: _Stop):
        """Report how a graph stopped (events) and return (outcome, error, node index)."""
        kind = _STOP_EVENTS[stop.outcome]
        if self._observers:
            self._emit(kind, frame, message=stop.message)
            self._emit(EventKind.GRAPH_FINISHED, frame, result=stop.outcome.value)
        return stop.outcome, (stop.message or None), stop.node_index

    def _token_stop(self, frame: _Frame, index: int | None, exc: BaseException | None = None
                    ) -> _Stop:
        """The stop for a fired token: its reason and message, and where the graph stopped."""
        token = frame.token
        where = f"before node {index}" if index is not None else "at its end"
        message = f"{token.message}; graph '{frame.name}' stopped {where}"
        if exc is not None:
            message += f" (its primitive then raised {type(exc).__name__}: {exc})"
        return _Stop(token.reason or CANCELLED, message, index)

    def _poll_halt(self) -> None:
        """On the poller thread: evaluate the halt condition of every running graph whose node
        runs now — the innermost graph's primitive, and each parent's ``run_ig`` node — the
        outermost first (its token fires its children's too)."""
        for frame in list(self._frames):
            node = frame.running
            if node is not None and frame.halt is not None and not frame.token.fired:
                self._poll_frame(frame, node)

    def _poll_frame(self, frame: _Frame, node: Node) -> None:
        with frame.lock:
            frame.polling = True
            try:
                if frame.running is not node:  # it returned meanwhile; the executor checks next
                    return
                try:
                    value = frame.halt_fn(self.memory, *frame.halt_args)
                except Exception as exc:  # noqa: BLE001 - reported through the token
                    frame.token.cancel(FAILED, self._failure(frame, frame.halt, exc,
                                                             "halt condition"))
                    return
            finally:
                frame.polling = False
            if not isinstance(value, _BOOL_TYPES):
                frame.token.cancel(FAILED, self._non_bool(frame, frame.halt, value,
                                                          "halt condition"))
            elif bool(value) ^ frame.halt_neg:
                frame.token.cancel(HALTED, f"halt condition {frame.halt.describe()} of graph "
                                           f"'{frame.name}' held while its node {node.id} ran")

    @staticmethod
    def _after_poll(frame: _Frame) -> None:
        """The poller is evaluating the halt condition: let it finish before going on."""
        with frame.lock:
            pass

    def _call(self, block: Block, frame: _Frame) -> Any:
        """Run a node's primitive (with the graph's token when it takes one)."""
        node = block.node
        frame.running = node
        try:
            if block.token_kw:
                value = block.fn(self.memory, *node.args, token=frame.token)
            else:
                value = block.fn(self.memory, *node.args)
        except Exception as exc:  # noqa: BLE001
            raise self._raised(frame, node, exc) from exc
        frame.running = None
        if frame.polling:
            self._after_poll(frame)
        return value

    def _raised(self, frame: _Frame, node: Node, exc: Exception) -> _Stop:
        """The stop for a primitive that raised: failed — or the halt/cancel it was told of."""
        frame.running = None
        if frame.token.fired:
            return self._token_stop(frame, node.id, exc)
        return _Stop(Outcome.FAILED, self._failure(frame, node, exc), node.id)

    def _run_nested(self, node: Node, frame: _Frame) -> None:
        if node.args:
            child_name = node.args[0]
        else:
            child_name = queued_graph(self.memory)
            if not child_name:
                raise _Stop(Outcome.FAILED,
                            f"node {node.id} of '{frame.name}': run_ig without a graph name and "
                            "no graph queued in memory", node.id)
        if frame.depth + 1 > self.max_depth:
            raise _Stop(Outcome.FAILED,
                        f"node {node.id} of '{frame.name}': nested graphs deeper than "
                        f"{self.max_depth} levels (does '{child_name}' run itself?)", node.id)
        if self.store is None:
            raise _Stop(Outcome.FAILED,
                        f"node {node.id} of '{frame.name}': cannot run graph '{child_name}': "
                        "this executor has no graph store", node.id)
        # Loaded, validated and bound again on every run: an edited or newly taught graph takes
        # effect at its next run_ig, and a library whose primitives changed (a remote server
        # restarted) is checked anew. Dropped: a cache of compiled nested graphs — load and
        # prepare measured 0.4-0.8 ms for the GPSR subtask graphs, and the cache would have to
        # track file edits and library changes.
        try:
            child = self.store.load(str(child_name))
            compiled = self._prepare(child)
        except TaigError as exc:
            raise _Stop(Outcome.FAILED,
                        f"node {node.id} of '{frame.name}': cannot run graph '{child_name}': {exc}",
                        node.id) from exc
        outcome, error, index = self._run_graph(compiled, str(child_name), frame.depth + 1,
                                                frame.token)
        if outcome in (Outcome.FAILED, Outcome.CANCELLED):
            raise _Stop(outcome, error or "", node.id)

    @staticmethod
    def _failure(frame: _Frame, node: Node, exc: BaseException, what: str | None = None) -> str:
        where = what or f"node {node.id} ({node.type.value})"
        return (f"{where} of graph '{frame.name}': primitive '{node.pid}' with arguments "
                f"{list(node.args)!r} raised {type(exc).__name__}: {exc}")

    @staticmethod
    def _non_bool(frame: _Frame, node: Node, value: Any, what: str | None = None) -> str:
        where = what or f"node {node.id} ({node.type.value})"
        return (f"{where} of graph '{frame.name}': condition '{node.pid}' returned "
                f"{type(value).__name__} {value!r}, not a bool")


_STOP_EVENTS = {Outcome.HALTED: EventKind.HALTED, Outcome.CANCELLED: EventKind.CANCELLED,
                Outcome.FAILED: EventKind.FAILED}

__all__ = ["Executor", "Outcome", "RunResult", "PrimitiveError"]
