"""What every part of the house simulator shares: the house, the robot in it (its config and
profile, and its endpoints' names), the sim clock and the one lock.

Each part (:mod:`.base`, :mod:`.followers`, :mod:`.handovers`, ...) owns one concern and reads
or changes the simulated state only while it holds :attr:`HouseState.lock`, whichever thread it
runs on (physics, ROS callbacks, the people). Nothing here touches ROS, so the parts can be
built and tested without a node.
"""
from __future__ import annotations

import threading
from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.sim_node.parameters import HouseParameters
from sim_robots.world.config import RobotConfig
from sim_robots.world.world import SimRobot


class HouseState:
    """The shared state of one house simulator (module doc)."""

    def __init__(self, params: HouseParameters, config: RobotConfig, house: HouseWorld,
                 robot: SimRobot, logger: Any) -> None:
        self.params = params
        self.config = config
        self.house = house
        self.robot = robot
        self.topics = topics.topics_of(config)
        """The house's endpoints with the robot's own names (its speaker, its buttons, ...)."""
        self.logger = logger
        """Where the parts log (``info``, ``warning``, ``error``): the node's logger."""
        self.lock = threading.RLock()
        """Held for every read or change of the simulated state (physics, ROS, people)."""
        self.spoken_to: list[str] = []
        """Who heard each line the robot said to a person, in order (the people's node
        adds to it; the truth reports it)."""
        self.sim_time = 0.0
        """Sim seconds since start; only the physics thread advances it."""
        self.dt = 1.0 / params.odom_rate
        """Sim seconds per physics tick."""
