"""The physics thread and the sim clock: ticks of ``1/odom_rate`` sim seconds, paced to
``time_scale``, with the sim time on ``/clock``.

What a tick does is the node's (:meth:`~.node.HouseSimNode.tick`); this part keeps the pace.
A busy machine makes the simulation fall behind the wall clock (past :data:`MAX_LAG_S` it stops
catching up) rather than skip ticks, so no frame a scan needs is dropped. PyBullet steps only
when a part asks (:meth:`Physics.step`): everything else in the house is kinematic.
"""
from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import pybullet as p

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.wiring import publisher

MAX_LAG_S = 1.0
"""Wall seconds the physics may fall behind its pace before it stops trying to catch up."""


class Physics:
    """Runs ``tick`` every ``state.dt`` sim seconds on a thread of its own, from :meth:`start`
    until :meth:`stop`."""

    def __init__(self, state: HouseState, tick: Callable[[], None]) -> None:
        self.state = state
        self._tick = tick
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="house-physics", daemon=True)
        self._clock_pub: Any = None

    def setup(self, node: Any) -> None:
        """Create the ``/clock`` publisher (when ``publish_clock``)."""
        from rosgraph_msgs.msg import Clock  # deferred: see wiring

        self._clock = Clock
        if self.state.params.publish_clock:
            self._clock_pub = publisher(node, topics.CLOCK, Clock)

    def advance(self) -> None:
        """Advance the sim clock one tick (with the state's lock held)."""
        self.state.sim_time += self.state.dt

    def step(self) -> None:
        """Step PyBullet for one tick (the arms' motors move toward their targets)."""
        steps = max(1, round(self.state.dt * self.state.config.sim_rate_hz))
        for _ in range(steps):
            p.stepSimulation(physicsClientId=self.state.house.client)

    def publish_clock(self, stamp: Any) -> None:
        """Publish ``stamp`` on ``/clock`` (nothing when ``publish_clock`` is off)."""
        if self._clock_pub is not None:
            self._clock_pub.publish(self._clock(clock=stamp))

    def start(self) -> None:
        """Start the physics thread."""
        self._thread.start()

    def stop(self) -> None:
        """Ask the physics thread to stop after the tick it is in."""
        self._stop.set()

    def join(self) -> None:
        """Wait (at most 5 s) for the physics thread to end (after :meth:`stop`)."""
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)

    def _loop(self) -> None:
        pace = self.state.dt / self.state.params.time_scale
        due = time.monotonic()
        while not self._stop.is_set():
            try:
                self._tick()
            except Exception as exc:  # noqa: BLE001 - a bad tick is logged; the house goes on
                self.state.logger.error(f"physics tick failed: {type(exc).__name__}: {exc}")
            due += pace
            now = time.monotonic()
            if now - due > MAX_LAG_S:
                due = now  # too far behind to catch up: the simulation runs slower than asked
            self._stop.wait(max(0.0, due - now))
