"""The ground truth for scoring on ``sim/house_truth`` (latched): sent at start and again on
every change a referee would score — a person's location, room or following, the robot's room
or its resting place, what people hold, who heard the robot's last line.

Not while the robot drives (its pose then changes every tick): the truth carries the pose of a
robot at rest only, so a drive costs one message at its end.
"""
from __future__ import annotations

from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.fake_world import OPERATOR
from sim_robots.tasks.gpsr.sim_node.followers import Followers
from sim_robots.tasks.gpsr.sim_node.handovers import Handovers
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.truth_wire import house_truth, person_location


class Truth:
    """The house's truth publisher (module doc)."""

    def __init__(self, state: HouseState, following: Followers, handovers: Handovers) -> None:
        self.state = state
        self.following = following
        self.handovers = handovers
        self._seq = 0
        self._key: Any = None

    def setup(self, node: Any) -> None:
        """Create the ``sim/house_truth`` publisher."""
        from taig_ros.transport.endpoints import envelope_publisher  # deferred: see wiring

        self.truth_pub = envelope_publisher(node, topics.HOUSE_TRUTH)

    def key(self) -> tuple[Any, tuple[float, float, float]]:
        """What the truth says now, as a comparable key, and the robot's pose (lock held)."""
        state, house = self.state, self.state.house
        x, y, yaw = state.robot.pose
        moving = state.robot.twist != (0.0, 0.0, 0.0)
        people = []
        for q in house.scenario.people:
            px, py, _ = house.position(house.body_of("person", q.name))
            people.append((q.name, person_location(house.map, px, py),
                           q.name in self.following.who))
        rest = None if moving else (round(x, 2), round(y, 2), round(yaw, 2))
        key = (house.map.room_at(x, y), rest, tuple(people),
               tuple(sorted(self.handovers.held.items())), self.following.operator_room_now(),
               self.handovers.operator_object_at, len(state.spoken_to))
        return key, (x, y, yaw)

    def publish(self, force: bool = False) -> None:
        """Publish the truth when it changed since the last one (always when ``force``)."""
        from taig_ros.transport.endpoints import publish  # deferred: see wiring

        state = self.state
        with state.lock:
            key, pose = self.key()
            if key == self._key and not force:
                return
            self._key = key
            self._seq += 1
            truth = house_truth(state.house, seq=self._seq, stamp=state.sim_time,
                                robot_pose=pose,
                                following=tuple(n for n in self.following.who if n != OPERATOR),
                                held=self.handovers.held,
                                operator_room=self.following.operator_room_now(),
                                operator_object=self.handovers.operator_object_at,
                                spoken_to=state.spoken_to)
        publish(self.truth_pub, truth)
