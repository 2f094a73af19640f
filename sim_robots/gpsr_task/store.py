"""Where the GPSR task finds its graphs: the thesis's listings, then the task's own graphs.

:class:`LayeredStore` reads graphs from several :class:`~taig_core.GraphStore` directories, the
first that holds a name winning; it is read-only (the thesis graphs are data, and a graph the
operator teaches goes to a store of its own). :func:`gpsr_store` layers
``config/graphs/thesis/`` over ``config/gpsr/graphs/`` (which holds ``gpsr_not_served``).
Dropped: copying the listings into a task directory (two copies to keep in step).
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from sim_robots.config import config_dir
from taig_core import Graph, GraphStore
from taig_core.errors import GraphNotFoundError


class LayeredStore:
    """Read-only graph store over several stores (see the module doc)."""

    def __init__(self, stores: Sequence[GraphStore]) -> None:
        if not stores:
            raise ValueError("a layered store needs one store at least")
        self.stores = tuple(stores)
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
        return holder.load(name)

    def names(self) -> list[str]:
        """Every graph name of every layer, sorted."""
        return sorted({n for s in self.stores for n in s.names()})


def thesis_graphs_dir() -> Path:
    """``config/graphs/thesis/``: the thesis's GPSR listings."""
    return config_dir() / "graphs" / "thesis"


def task_graphs_dir() -> Path:
    """``config/gpsr/graphs/``: the GPSR task's own graphs."""
    return config_dir() / "gpsr" / "graphs"


def gpsr_store() -> LayeredStore:
    """The thesis listings over the task's own graphs."""
    return LayeredStore([GraphStore(thesis_graphs_dir()), GraphStore(task_graphs_dir())])
