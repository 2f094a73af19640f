"""The Manager: the thesis's facade holding one library, one memory and one graph.

Typical use (thesis Appendix B)::

    m = Manager(library=ExamplePrimitiveLibrary(), memory=DefaultMemory())
    m.create_new_ig()
    m.ig.add_action("fun_set", args=["count", 5])
    m.save_ig("graph.ig")
    m.load_ig("graph.ig")
    m.run()

Memories and libraries with lifecycle hooks (:mod:`taig_core.lifecycle`) are set up on the first
:meth:`Manager.run` (or by :meth:`Manager.setup`) and shut down by :meth:`Manager.shutdown` — or
at the end of ``with Manager(...) as m:``, whatever happened inside::

    with Manager(library=RobotLibrary(), memory=RobotMemory()) as m:
        m.load_ig("find_me")
        m.run()

Graph names are resolved in ``ig_dir`` through a :class:`~taig_core.store.GraphStore` (nested
``run_ig`` graphs too). A name that contains a directory is taken as a file path — that is for
programs; names that come from dialogue always go through the store's safe-name rules.

:meth:`Manager.run` keeps the validated, compiled program of the last graph it ran and runs it
again while nothing it depends on changed (:class:`_Prepared`): the same graph object with the
same nodes and halt condition (nodes are immutable, so any edit — a builder call or a change to
``ig.nodes`` itself — shows), the same library offering the same primitives, and the same store
still holding the nested graphs the validation found. Comparing those, not a version counter
bumped by the graph's methods, sees edits to the public ``ig.nodes`` list too.
"""
from __future__ import annotations

import logging
import os
import threading
from collections.abc import Iterable
from pathlib import Path
from types import TracebackType
from typing import Any

from .errors import TaigError
from .events import Observer
from .executor import Executor, RunResult
from .formats import load_graph, save_graph
from .library import PrimitiveLibraryLike
from .lifecycle import LifecycleError, Lifecycles, SetupContext
from .model import CompiledGraph, Graph, Node
from .store import GraphStore


class _Prepared:
    """A compiled, validated graph and what its validation depended on."""

    __slots__ = ("graph", "nodes", "halt", "library", "primitives", "store", "children",
                 "compiled")

    def __init__(self, graph: Graph, library: PrimitiveLibraryLike, store: GraphStore,
                 compiled: CompiledGraph) -> None:
        self.graph = graph
        self.nodes: list[Node] = list(graph.nodes)
        self.halt = graph.halt_condition
        self.library = library
        self.primitives = tuple(library.primitives())
        self.store = store
        self.children = [str(n.args[0]) for n in graph.nodes
                         if n.pid is not None and n.args and library.get(n.pid) is not None
                         and library.get(n.pid).runs_graph]
        self.compiled = compiled

    def still_valid(self, graph: Graph, library: PrimitiveLibraryLike, store: GraphStore) -> bool:
        """True while nothing the validation read has changed (cheap: identity compares)."""
        return (graph is self.graph and library is self.library and store is self.store
                and graph.halt_condition == self.halt and graph.nodes == self.nodes
                and tuple(library.primitives()) == self.primitives
                and all(store.exists(child) for child in self.children))


class Manager:
    """Associates a graph with a primitive library and a memory, and builds, saves and runs it."""

    def __init__(
        self,
        library: PrimitiveLibraryLike | None = None,
        memory: Any = None,
        ig_dir: str | os.PathLike = ".",
        *,
        poll_period: float = 0.05,
        max_depth: int = 16,
        observers: Iterable[Observer] = (),
    ) -> None:
        self.library = library
        self.memory = memory
        self.ig: Graph | None = None
        self.poll_period = poll_period
        self.max_depth = max_depth
        self.observers: list[Observer] = list(observers)
        self._ig_dir = Path(ig_dir)
        self._store = GraphStore(self._ig_dir)
        self._executor: Executor | None = None
        self._prepared: _Prepared | None = None
        self._lock = threading.Lock()
        self._lifecycles = Lifecycles()
        self._default_context: SetupContext | None = None

    @property
    def ig_dir(self) -> Path:
        """The directory graphs are saved to and loaded from."""
        return self._ig_dir

    @ig_dir.setter
    def ig_dir(self, value: str | os.PathLike) -> None:
        self._ig_dir = Path(value)
        self._store = GraphStore(self._ig_dir)

    @property
    def store(self) -> GraphStore:
        """The graph store over ``ig_dir``."""
        return self._store

    def set_library(self, library: PrimitiveLibraryLike) -> None:
        """Use another library for later runs (the graph is kept)."""
        self.library = library

    def set_memory(self, memory: Any) -> None:
        """Use another memory for later runs."""
        self.memory = memory

    def create_new_ig(self, name: str | None = None) -> Graph:
        """Start a new, empty graph; it becomes ``self.ig``."""
        self.ig = Graph(name)
        return self.ig

    @staticmethod
    def _is_path(name: str | os.PathLike) -> bool:
        text = os.fspath(name)
        return isinstance(name, Path) or os.sep in text or (os.altsep or "\0") in text

    def save_ig(self, name: str | os.PathLike, fmt: str | None = None) -> Path:
        """Save the current graph (atomically) and return the file written."""
        if self.ig is None:
            raise TaigError("there is no graph to save: call create_new_ig() or load_ig() first")
        if self._is_path(name):
            return save_graph(name, self.ig, fmt)
        return self._store.save(os.fspath(name), self.ig, fmt)

    def load_ig(self, name: str | os.PathLike) -> Graph:
        """Load a graph by name (or file path); it becomes ``self.ig``."""
        if self._is_path(name):
            self.ig = load_graph(name)
        else:
            self.ig = self._store.load(os.fspath(name))
        return self.ig

    # --- lifecycle -------------------------------------------------------------------------
    def setup(self, context: SetupContext | None = None) -> None:
        """Set up the memory, then the library, unless done already (``run`` calls this).

        ``context`` defaults to a :class:`SetupContext` with the ``taig.manager`` logger. A
        memory or library swapped in later is set up at the next run. When a hook raises, what
        this call was setting up is shut down again and :class:`LifecycleError` is raised.
        """
        if context is None:
            context = self._default_context
            if context is None:
                context = self._default_context = SetupContext(
                    logger=logging.getLogger("taig.manager"), host=type(self).__name__)
        self._lifecycles.setup((self.memory, self.library), context)

    def shutdown(self) -> None:
        """Shut down what :meth:`setup` set up, newest first (the library, then the memory).

        Every hook runs even when one raises; then :class:`LifecycleError` names the failures.
        A later run sets the objects up again.
        """
        self._lifecycles.shutdown()

    def __enter__(self) -> Manager:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        try:
            self.shutdown()
        except LifecycleError:
            if exc is None:
                raise
            logging.getLogger("taig.manager").exception("shutdown after an error failed")

    def make_executor(self) -> Executor:
        """An executor over this manager's library, memory and store."""
        if self.library is None:
            raise TaigError("the manager has no primitive library")
        return Executor(self.library, self.memory, self._store, poll_period=self.poll_period,
                        max_depth=self.max_depth, observers=self.observers)

    def run(self, graph: Graph | None = None) -> RunResult:
        """Run ``graph`` (default: the current graph) to its end; see :class:`Executor`.

        The graph is validated and compiled on the first run and again only after the graph,
        the library or the store changed (see the module docstring).

        The memory and the library are set up once the graph validated, on the first run
        (:meth:`setup`). Raises :class:`~taig_core.errors.ValidationError` for a graph that
        cannot run and :class:`~taig_core.lifecycle.LifecycleError` when a setup hook fails;
        in both cases no node runs. Everything that happens during the run is in the result.
        """
        graph = graph if graph is not None else self.ig
        if graph is None:
            raise TaigError("there is no graph to run: call create_new_ig() or load_ig() first")
        executor = self.make_executor()
        prepared = self._prepared
        if prepared is None or not prepared.still_valid(graph, self.library, self._store):
            prepared = self._prepared = _Prepared(graph, self.library, self._store,
                                                  executor.prepare(graph))
        self.setup()  # after validation: a graph that cannot run sets nothing up
        with self._lock:
            self._executor = executor
        try:
            return executor.run(prepared.compiled)
        finally:
            with self._lock:
                self._executor = None

    def run_ig(self, name: str) -> RunResult:
        """Load graph ``name`` from the store and run it (``self.ig`` is left alone)."""
        return self.run(self._store.load(name))

    def cancel(self) -> bool:
        """Cancel the graph running now, from any thread; False when nothing runs."""
        with self._lock:
            executor = self._executor
        if executor is None:
            return False
        executor.cancel()
        return True

    @property
    def running(self) -> bool:
        """True while a graph started by :meth:`run` is running."""
        with self._lock:
            return self._executor is not None
