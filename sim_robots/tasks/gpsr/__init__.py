"""GPSR in simulation (thesis §4.2, Appendices E-F): the task side of the robot.

- :mod:`.world_api` — the robot abilities the primitives use (speak, listen, move, scan ...);
- :mod:`.memory` — :class:`GpsrMemory`, the task state the primitives share;
- :mod:`.primitives` and :mod:`.library` — the thesis's GPSR primitives, :class:`GpsrLibrary`;
- :mod:`.store` — the thesis listings layered over the task's own graphs;
- :mod:`.fake_world` — an in-process house for tests that need no simulator.

The language front end (arena files, frames, parser) is :mod:`sim_robots.tasks.gpsr.language`, reused here.

This package file imports nothing, so the language front end (a subpackage) loads alone;
:func:`~sim_robots.tasks.gpsr.library.gpsr_memory` wires a memory to the task's graphs.
"""
