"""The house simulator's parts alone: each built on a real PyBullet house with no ROS node,
driven by calls the node would make, and checked by what it changes."""
from __future__ import annotations

import logging
import math
import subprocess
import sys
import threading
import time
from dataclasses import replace
from types import SimpleNamespace

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

pytest.importorskip("pybullet")

from sim_robots.tasks.gpsr.house import HouseWorld  # noqa: E402
from sim_robots.tasks.gpsr.scenario import load_scenario  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.base import (  # noqa: E402
    BASE_RADIUS,
    CMD_VEL_TIMEOUT_S,
    Base,
    point_distance,
)
from sim_robots.tasks.gpsr.sim_node.camera import Camera  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.followers import FOLLOW_BEHIND, Followers  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.gestures import Gestures  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.handovers import LEAVE_AFTER, Handovers  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.parameters import DEFAULTS, HouseParameters  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.physics import Physics  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.state import HouseState  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.truth import Truth  # noqa: E402
from sim_robots.world.config import RobotConfig  # noqa: E402
from sim_robots.world.world import SimRobot  # noqa: E402

KITCHEN = (4.6, 1.6, -math.pi / 2)
"""Between the counter (James, the bowl) and the sink."""
LIVING_ROOM = (4.0, 5.6, math.pi / 2)
"""Facing Robin on the couch."""


class Parts:
    """The parts of one house, wired as the node wires them, without ROS."""

    def __init__(self, state: HouseState) -> None:
        self.state = state
        self.base = Base(state)
        self.following = Followers(state)
        self.handovers = Handovers(state, self.following)
        self.camera = Camera(state, self.handovers)
        self.truth = Truth(state, self.following, self.handovers)
        self.gesture = Gestures(state, self.camera.detector)

    def tick(self) -> None:
        """The node's tick without its publishing."""
        state = self.state
        with state.lock:
            self.base.on_tick()
            state.sim_time += state.dt
            self.following.on_tick()
            self.handovers.on_tick()
            self.gesture.on_tick()


@pytest.fixture
def parts(arena, house_map):
    params = HouseParameters(**dict(DEFAULTS, scenario="episode_1"))
    config = replace(RobotConfig.load("pepper"), base_pose=house_map.start_pose)
    with HouseWorld(arena, house_map, load_scenario(arena, "episode_1"),
                    renderer="tiny") as house:
        robot = SimRobot(house.client, config, house.urdf_dir)
        yield Parts(HouseState(params, config, house, robot, logging.getLogger("house")))


def _twist(vx: float = 0.0, vy: float = 0.0, wz: float = 0.0) -> SimpleNamespace:
    return SimpleNamespace(linear=SimpleNamespace(x=vx, y=vy), angular=SimpleNamespace(z=wz))


def test_the_parts_load_without_ros_and_people_without_the_node():
    code = ("import sys, numpy\n"
            "import sim_robots.tasks.gpsr.sim_node.people\n"
            "assert 'sim_robots.tasks.gpsr.sim_node.node' not in sys.modules\n"
            "import sim_robots.tasks.gpsr.sim_node.node\n"
            "assert 'rclpy' not in sys.modules, 'rclpy loaded before main() set its environment'\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr


def test_point_distance_is_to_the_segment():
    assert point_distance(1.0, 1.0, (0.0, 0.0), (2.0, 0.0)) == pytest.approx(1.0)
    assert point_distance(3.0, 0.0, (0.0, 0.0), (2.0, 0.0)) == pytest.approx(1.0)
    assert point_distance(0.0, 2.0, (0.0, 0.0), (0.0, 0.0)) == pytest.approx(2.0)


def test_the_base_drives_and_stops_when_cmd_vel_goes_quiet(parts):
    base, state = parts.base, parts.state
    base.place(1.0, 1.0, 0.0)
    base.on_cmd_vel(_twist(vx=0.2))
    ticks = 0
    while state.robot.twist != (0.0, 0.0, 0.0):
        parts.tick()
        ticks += 1
        assert ticks < 100, "the base never stopped"
    assert CMD_VEL_TIMEOUT_S < state.sim_time <= CMD_VEL_TIMEOUT_S + 2 * state.dt
    assert state.robot.pose[0] == pytest.approx(1.0 + 0.2 * (ticks - 1) * state.dt)
    assert base.trail[-1][0] > 1.0


def test_the_base_stops_short_of_a_wall_and_is_not_put_outside(parts):
    base, state = parts.base, parts.state
    base.place(1.5, 3.0, 0.0)  # corridor, facing the kitchen wall (x = 2)
    for _ in range(100):
        base.on_cmd_vel(_twist(vx=0.4))
        parts.tick()
    assert 1.6 < state.robot.pose[0] <= 2.0 - BASE_RADIUS + 1e-6
    with pytest.raises(ValueError, match="in no room"):
        base.place(-5.0, -5.0, 0.0)


def test_a_helper_carries_the_object_and_hands_it_over_when_asked(parts):
    base, following, handovers = parts.base, parts.following, parts.handovers
    base.place(*KITCHEN)
    assert following.addressed_person(3.0) == "James"
    following.follow("James")
    handovers.take_up("James", "bowl")
    assert handovers.held == {"bowl": "James"}
    base.place(*LIVING_ROOM)
    parts.tick()
    house = parts.state.house
    james = house.position(house.body_of("person", "James"))[:2]
    assert math.dist(james, following.behind()) < 1e-3
    assert math.dist(james, parts.state.robot.pose[:2]) == pytest.approx(FOLLOW_BEHIND)
    bowl = house.position(house.body_of("object", "bowl"))[:2]
    assert math.dist(bowl, james) < 1e-3  # in James's hands
    assert handovers.release_followers(1.0) == ["James"]
    assert handovers.held == {"bowl": "James"} and not following.who
    handovers.hand_over()
    assert handovers.held == {"bowl": "Robin"}


def test_what_carriers_still_hold_is_left_where_they_stopped(parts):
    base, following, handovers = parts.base, parts.following, parts.handovers
    base.place(*KITCHEN)
    following.follow("James")
    handovers.take_up("James", "bowl")
    base.place(*LIVING_ROOM)
    handovers.release_followers(1.0)
    here = handovers.placement_here()
    assert here is not None
    parts.tick()
    assert handovers.held == {"bowl": "James"}  # the robot has not moved on yet
    x, y, yaw = LIVING_ROOM
    base.place(x + LEAVE_AFTER + 0.1, y, yaw)
    parts.tick()
    assert handovers.held == {} and parts.state.house.where_is("bowl") == here


def test_the_truth_key_changes_with_who_follows(parts):
    parts.base.place(*LIVING_ROOM)
    before, pose = parts.truth.key()
    assert pose == pytest.approx(LIVING_ROOM)
    parts.following.follow("Robin")
    after, _ = parts.truth.key()
    assert after != before


def test_a_carried_object_is_not_detected(parts):
    parts.base.place(*KITCHEN)
    seen = {o.name for o in parts.camera.detections(*KITCHEN)["objects"]}
    assert "bowl" in seen
    parts.handovers.take_up("James", "bowl")
    assert "bowl" not in {o.name for o in parts.camera.detections(*KITCHEN)["objects"]}


def test_a_head_gesture_pitches_the_camera_and_moves_the_joint(parts):
    gesture, state = parts.gesture, parts.state
    gesture.on_gesture('{"gesture": "head", "pitch": -0.3}')
    assert gesture.head_pitch == -0.3
    for _ in range(40):
        parts.tick()
    assert state.robot.targets["HeadPitch"] > 0.0  # Pepper's HeadPitch is positive down
    with pytest.raises(ValueError, match="unknown field"):
        gesture.on_gesture('{"gesture": "rest", "pitch": 1}')
    with pytest.raises(ValueError, match="pitch"):
        gesture.on_gesture('{"gesture": "head", "pitch": 9}')


def test_the_physics_thread_keeps_its_pace_and_survives_a_failing_tick():
    errors: list[str] = []
    state = SimpleNamespace(dt=0.05, params=SimpleNamespace(time_scale=2.0),
                            logger=SimpleNamespace(error=errors.append))
    ticks: list[float] = []
    enough = threading.Event()

    def tick():
        ticks.append(time.monotonic())
        if len(ticks) == 2:
            raise RuntimeError("bad tick")
        if len(ticks) >= 5:
            enough.set()

    physics = Physics(state, tick)
    physics.start()
    try:
        assert enough.wait(10.0), "the physics thread did not go on ticking"
    finally:
        physics.stop()
        physics.join()
    assert errors == ["physics tick failed: RuntimeError: bad tick"]
    pace = state.dt / state.params.time_scale  # never faster than this (a busy machine: slower)
    assert ticks[4] - ticks[0] >= 4 * pace - 1e-3


def test_a_carrier_named_as_the_taker_keeps_what_they_brought(parts):
    """The bench's Mary-carries-to-Mary case in the house simulator (as in process)."""
    base, following, handovers = parts.base, parts.following, parts.handovers
    base.place(*KITCHEN)
    following.follow("James")
    handovers.take_up("James", "bowl")
    base.place(*LIVING_ROOM)
    parts.tick()
    assert handovers.release_followers(1.0) == ["James"]
    handovers.hand_over(["You must be James. Please take it from my helper."])
    assert handovers.held == {"bowl": "James"}  # not handed to Robin, nor left later
    base.place(*KITCHEN)
    parts.tick()
    assert handovers.held == {"bowl": "James"}


def test_a_leader_sets_off_at_the_robots_next_words_not_at_their_yes(parts):
    """Over ROS the person asked to walk ahead left on their yes, while the robot was still
    listening, and was out of sight before it began to follow (the bench's lost Linda)."""
    from sim_robots.tasks.gpsr.sim_node.people import PeopleNode

    base, state = parts.base, parts.state
    base.place(*KITCHEN)
    people = PeopleNode(state, parts.following, parts.handovers)
    said = []
    people.node = SimpleNamespace(get_logger=lambda: logging.getLogger("people"))
    people.text_pub = SimpleNamespace(publish=lambda msg: said.append(msg.data))
    people._string = lambda data: SimpleNamespace(data=data)
    words = lambda text: SimpleNamespace(data=text)  # noqa: E731
    people._on_speech(words("Would you please walk ahead of me, James, from the counter to "
                            "the bedroom? I will follow you. Please answer yes or no."))
    people._on_frameset(words("yesno"))
    deadline = time.monotonic() + 10.0
    while not said and time.monotonic() < deadline:
        state.sim_time += 0.5
        people._say_due()
        time.sleep(0.05)
    assert said == ["yes"]
    assert not parts.following.leading  # he waits for the robot
    people._on_speech(words("Thank you. Please go ahead."))
    assert list(parts.following.leading) == ["James"]
