"""``sim/snapshot`` (std_srvs/Trigger): pictures of the house for a person to look at — the
map with the robot's trail, and the camera's view in four headings — written to
``snapshot_dir`` (:mod:`sim_robots.tasks.gpsr.pictures`).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.detector import Detector
from sim_robots.tasks.gpsr.pictures import save_pictures
from sim_robots.tasks.gpsr.sim_node.base import Base
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.world.bridge import answer_snapshot


class Snapshots:
    """The snapshot service of the house (module doc)."""

    def __init__(self, state: HouseState, detector: Detector, base: Base) -> None:
        self.state = state
        self.detector = detector
        self.base = base

    def setup(self, node: Any) -> None:
        """Create the ``sim/snapshot`` service."""
        from std_srvs.srv import Trigger  # deferred: see wiring

        node.create_service(Trigger, topics.SNAPSHOT.name, self._on_snapshot)

    def snapshot(self) -> list[Path]:
        """Write the map with the robot's trail and the camera's views to ``snapshot_dir``
        (:func:`~sim_robots.tasks.gpsr.pictures.save_pictures`); their paths."""
        state = self.state
        with state.lock:
            return save_pictures(self.detector, list(self.base.trail), tuple(state.robot.pose),
                                 state.params.snapshot_dir)

    def _on_snapshot(self, request: Any, response: Any) -> Any:
        return answer_snapshot(self.snapshot, response)
