"""GPSR in simulation (thesis §4.2, Appendices E-F): the task side of the robot.

- :mod:`.world_api` — the robot abilities the primitives use (speak, listen, move, scan ...);
- :mod:`.memory` — :class:`GpsrMemory`, the task state the primitives share;
- :mod:`.primitives` and :mod:`.library` — the thesis's GPSR primitives, :class:`GpsrLibrary`;
- :mod:`.store` — the thesis listings layered over the task's own graphs;
- :mod:`.fake_world` — an in-process house for tests that need no simulator.

The language front end (arena files, frames, parser) is :mod:`sim_robots.tasks.gpsr.language`, reused here.
"""
from __future__ import annotations

from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.tasks.gpsr.library import GpsrLibrary, frame_titles
from sim_robots.tasks.gpsr.memory import GpsrMemory
from sim_robots.tasks.gpsr.store import LayeredStore, gpsr_store, thesis_graphs_dir
from sim_robots.tasks.gpsr.world_api import GpsrWorld

__all__ = ["GpsrLibrary", "GpsrMemory", "LayeredStore", "gpsr_memory", "gpsr_store"]


def gpsr_memory(world: GpsrWorld, arena: Arena, store: LayeredStore | None = None) -> GpsrMemory:
    """A GPSR memory over ``world``, finding subtask graphs in ``store`` (default:
    :func:`gpsr_store`) and saying the tasks' titles from the thesis MANIFEST."""
    return GpsrMemory(world, arena, store if store is not None else gpsr_store(),
                      frame_titles(thesis_graphs_dir()))
