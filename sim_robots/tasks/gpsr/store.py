"""Where the GPSR task finds its graphs: the thesis's listings, then the task's own graphs.

:class:`LayeredStore` reads graphs from several :class:`~taig_core.GraphStore` directories, the
first that holds a name winning; it is read-only (the thesis graphs are data, and a graph the
operator teaches goes to a store of its own). :func:`gpsr_store` layers
``config/graphs/thesis/`` over ``config/gpsr/graphs/`` (which holds ``gpsr_not_served``), and gives every
subtask graph the Stop Subtask halt condition. The listings are read where they are, never
copied (one copy to keep).
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from sim_robots.world.config import config_dir
from taig_core import Graph, GraphStore
from taig_core.errors import GraphNotFoundError


class LayeredStore:
    """Read-only graph store over several stores (see the module doc).

    ``halt`` = (pid, args) gives every loaded graph without a halt condition that one, except
    the graphs named in ``keep``: the thesis (§4.2.3) makes Stop Subtask every subtask's halt
    condition, though only Listing 4.3 prints it.
    """

    def __init__(self, stores: Sequence[GraphStore], halt: tuple[str, list] | None = None,
                 keep: Sequence[str] = ()) -> None:
        if not stores:
            raise ValueError("a layered store needs one store at least")
        self.stores = tuple(stores)
        self.halt = halt
        self.keep = frozenset(keep)
        self.directory = " + ".join(str(s.directory) for s in self.stores)

    def __repr__(self) -> str:
        return f"LayeredStore({self.directory})"

    def _holder(self, name: str) -> GraphStore | None:
        return next((s for s in self.stores if s.exists(name)), None)

    def exists(self, name: str) -> bool:
        """True when any layer holds graph ``name``."""
        return self._holder(name) is not None

    def load(self, name: str) -> Graph:
        """Graph ``name`` from the first layer holding it; GraphNotFoundError when none does."""
        holder = self._holder(name)
        if holder is None:
            raise GraphNotFoundError(f"no graph named '{name}' in {self.directory}")
        graph = holder.load(name)
        if self.halt is not None and graph.halt_condition is None and name not in self.keep:
            graph.set_halt_condition(self.halt[0], self.halt[1])
        return graph

    def names(self) -> list[str]:
        """Every graph name of every layer, sorted."""
        return sorted({n for s in self.stores for n in s.names()})


def thesis_graphs_dir() -> Path:
    """``config/graphs/thesis/``: the thesis's GPSR listings."""
    return config_dir() / "graphs" / "thesis"


def task_graphs_dir() -> Path:
    """``config/gpsr/graphs/``: the GPSR task's own graphs."""
    return config_dir() / "gpsr" / "graphs"


PARENT_GRAPH = "gpsr"
"""The GPSR parent graph (Listing 4.2): it runs the subtasks and has no halt condition."""
SEQUENCE_GRAPH = "gpsr_sequence"
"""The parent's graph of a chained command (ours): it runs one subtask graph per step and has
no halt condition either (Stop Subtask halts the step, and the chain then stops)."""
STOP_SUBTASK_HALT = ("button_is_pressed", ["Stop Subtask"])
"""The halt condition of every subtask graph (Listing 4.3's)."""


def gpsr_store(stop_subtask: bool = True) -> LayeredStore:
    """The thesis listings over the task's own graphs; with ``stop_subtask`` every subtask
    graph is halted by the tablet's Stop Subtask button, as in the thesis's §4.2.3."""
    return LayeredStore([GraphStore(thesis_graphs_dir()), GraphStore(task_graphs_dir())],
                        halt=STOP_SUBTASK_HALT if stop_subtask else None, keep=[PARENT_GRAPH, SEQUENCE_GRAPH])
