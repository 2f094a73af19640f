"""Perception and people as a real robot meets them (issue 23, item 3): a person in front of a
placement makes the robot look again from another side before it counts or says an object is
absent; the robot approaches the person it addresses and only they answer; nobody out of
hearing range answers; after guiding, the camera says who came along. In process (the PyBullet
house) and over ROS (the house simulator), by the same rules of the map
(:mod:`sim_robots.tasks.gpsr.navigation`)."""
from __future__ import annotations

import contextlib
import math

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

from sim_robots.tasks.gpsr import primitives as p
from sim_robots.tasks.gpsr.library import gpsr_memory
from sim_robots.tasks.gpsr.navigation import HEARING_DISTANCE, addressee
from sim_robots.tasks.gpsr.world_api import SeenPerson

pytest.importorskip("pybullet")

PLACE = "dining table"
ON_IT = ["apple", "fork", "knife", "spoon"]  # episode_1's dining table
COUNT = "tell me how many objects there are on the dining table"


def _occluder_spot(house_map, planner):
    """A spot between where the robot stops for the dining table and the table: a person
    standing there hides most of what lies on it."""
    stop = planner.stand_off(planner.path_to(house_map.start_pose[:2], PLACE), PLACE,
                             near=0.1)[-1]
    tx, ty, _ = house_map.places[PLACE].pose
    return stop, (stop[0] + 0.45 * (tx - stop[0]), stop[1] + 0.45 * (ty - stop[1]))


def _house(arena, house_map, scenario="episode_1"):
    from sim_robots.tasks.gpsr.house import HouseWorld
    from sim_robots.tasks.gpsr.scenario import load_scenario
    return HouseWorld(arena, house_map, load_scenario(arena, scenario), renderer="tiny")


def _scenario(tmp_path, old: str, new: str):
    from sim_robots.tasks.gpsr.scenario import scenarios_dir
    text = (scenarios_dir() / "episode_1.yaml").read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "scenario.yaml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


def test_addressee_is_the_faced_person_in_hearing_range_in_the_robots_room(house_map):
    people = {"near but behind": (3.0, 1.5), "faced": (4.5, 2.5), "far": (5.9, 0.4),
              "next door": (4.0, 4.4)}
    pose = (4.0, 2.0, math.pi / 4)  # in the kitchen, facing north-east
    assert addressee(house_map, pose, people) == "faced"
    assert addressee(house_map, pose, people, besides={"faced"}) == "near but behind"
    assert addressee(house_map, (2.3, 0.3, 0.0), {"far": (5.9, 3.6)}) is None  # > 3 m
    assert HEARING_DISTANCE == 3.0


def test_a_person_in_front_of_a_placement_makes_the_robot_count_from_another_side(
        arena, parser, house_map, planner):
    from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
    house = _house(arena, house_map)
    stop, spot = _occluder_spot(house_map, planner)
    house.move_body(house.body_of("person", "James"), spot)
    world = HouseRobotWorld(house, parser)
    memory = gpsr_memory(world, arena)
    memory.last_question_frame = parser.parse(COUNT)
    p.queue_subtask_statement(memory)
    p.go_to_location(memory, PLACE)
    assert math.dist(world.xy, stop) < 0.2
    first = [o.name for o in world.scan(token=None).objects if o.location == PLACE]
    assert len(first) < len(ON_IT)  # from where it stopped, James hides the table
    p.count_objcats(memory)
    assert memory.count == 4 and sorted(o.name for o in memory.found_objects) == ON_IT
    assert math.dist(world.xy, stop) > 0.5  # it moved to look past him
    assert memory.say_args[0] == 4


def test_a_find_looks_from_another_side_before_saying_the_object_is_absent(
        arena, parser, house_map, planner):
    from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
    house = _house(arena, house_map)
    _, spot = _occluder_spot(house_map, planner)
    house.move_body(house.body_of("person", "James"), spot)
    world = HouseRobotWorld(house, parser)
    memory = gpsr_memory(world, arena)
    memory.last_question_frame = parser.parse("find the spoon on the dining table")
    p.queue_subtask_statement(memory)
    p.go_to_location(memory, PLACE)
    p.search_for_catobj(memory, "spoon")
    assert p.catobj_found(memory) and memory.found_objects[0].name == "spoon"


def test_only_the_addressed_person_answers_not_the_first_in_the_room(arena, parser, house_map,
                                                                     tmp_path):
    """Robin (listed first) sits on the couch, James stands at the bookcase in the same room;
    the robot is sent for the person raising their left arm: it goes up to James, and James
    answers."""
    from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
    scenario = _scenario(tmp_path, "location: counter}", "location: bookcase}")
    house = _house(arena, house_map, scenario)
    world = HouseRobotWorld(house, parser)
    memory = gpsr_memory(world, arena)
    memory.last_question_frame = parser.parse(
        "tell me the name of the person raising their left arm in the living room")
    p.queue_subtask_statement(memory)
    p.go_to_location(memory, "living room")
    p.find_any_person(memory, None, "raising their left arm")
    assert p.person_of_interest_found(memory)
    james = house.position(house.body_of("person", "James"))[:2]
    x, y, yaw = world.robot.pose
    assert math.dist((x, y), james) < 1.9  # near him, facing him
    bearing = math.atan2(james[1] - y, james[0] - x) - yaw
    assert abs(math.atan2(math.sin(bearing), math.cos(bearing))) < 0.1
    heard = []
    world.listen("names", heard.append)
    assert [f.parameters.get("name") for f in heard] == ["james"]  # not Robin


def test_a_person_out_of_hearing_range_does_not_answer(arena, parser, house_map):
    from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
    house = _house(arena, house_map)
    world = HouseRobotWorld(house, parser)
    assert world.go_to("storage table", token=None)
    house.move_body(house.body_of("person", "John"), (6.5, 0.6))  # same room, ~5 m away
    heard = []
    world.listen("yesno", heard.append)
    assert heard == [] and world.followers == []
    john = SeenPerson("male", "standing", None, "yellow", (6.5, 0.6, 0.9), None, key="John")
    assert world.approach_person(john, token=None)
    world.listen("yesno", heard.append)
    assert [f.frame for f in heard] == ["no"]  # John is scripted unhelpful; now he hears


def test_after_guiding_the_camera_says_whether_the_person_came_along(arena, parser, house_map):
    """James says yes to be guided to the bedroom; once he walks along, once he stays behind:
    the robot's look around at the destination tells which."""
    from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
    for stays in (False, True):
        house = _house(arena, house_map)
        world = HouseRobotWorld(house, parser)
        memory = gpsr_memory(world, arena)
        memory.last_question_frame = parser.parse(
            "guide the person at the counter to the bedroom")
        p.queue_subtask_statement(memory)
        p.go_to_location(memory, "counter")
        p.find_any_person(memory)
        heard = []
        world.listen("yesno", heard.append)
        assert [f.frame for f in heard] == ["yes"] and world.followers
        if stays:
            world.followers.clear()  # said yes, and then did not come
        p.go_to_location(memory, "bed")
        p.look_for_companion(memory)
        assert p.person_followed(memory) is not stays


# --- over ROS: the house simulator and the robot's RosGpsrWorld in one process ----------------
@contextlib.contextmanager
def _ros_house(tmp_path, scenario=None):
    import rclpy
    from rclpy.parameter import Parameter

    from sim_robots.tasks.gpsr.scenario import scenarios_dir
    from sim_robots.tasks.gpsr.sim_node.node import HouseSimNode
    from taig_ros.runtime import SpinThread
    from taig_ros.testing.context import ros_context

    with ros_context() as context:
        node = rclpy.create_node("gpsr_sim", namespace="/pepper", context=context,
                                 parameter_overrides=[
                                     Parameter("scenario", value=str(
                                         scenario or scenarios_dir() / "episode_1.yaml")),
                                     Parameter("time_scale", value=6.0),
                                     Parameter("snapshot_dir", value=str(tmp_path))])
        sim = HouseSimNode(node)
        robot = rclpy.create_node("robot", namespace="/pepper", context=context)
        spin = SpinThread([node, robot], context=context)
        try:
            yield sim, robot
        finally:
            spin.stop()
            sim.close()
            robot.destroy_node()
            node.destroy_node()


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_over_ros_a_person_in_front_of_a_placement_is_looked_past(arena, parser, house_map,
                                                                  planner, tmp_path):
    pytest.importorskip("rclpy")
    from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld
    stop, spot = _occluder_spot(house_map, planner)
    with _ros_house(tmp_path) as (sim, robot):
        with sim.state.lock:
            sim.state.house.move_body(sim.state.house.body_of("person", "James"), spot)
        world = RosGpsrWorld(robot, arena, house_map, planner=planner)
        try:
            assert world.wait_for_odometry(20.0)
            memory = gpsr_memory(world, arena)
            memory.last_question_frame = parser.parse(COUNT)
            p.queue_subtask_statement(memory)
            p.go_to_location(memory, PLACE)
            assert math.dist(world.pose[:2], stop) < 0.2
            p.count_objcats(memory)
            assert sorted(o.name for o in memory.found_objects) == ON_IT
            assert math.dist(world.pose[:2], stop) > 0.5
        finally:
            world.close()


@pytest.mark.ros
@pytest.mark.timeout(240)
def test_over_ros_only_the_addressed_person_answers(arena, parser, house_map, planner,
                                                    tmp_path):
    """As in process: Robin on the couch, James at the bookcase; sent for the person raising
    their left arm, the robot faces James and only James answers."""
    pytest.importorskip("rclpy")
    import time

    from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld
    scenario = _scenario(tmp_path, "location: counter}", "location: bookcase}")
    with _ros_house(tmp_path, scenario) as (sim, robot):
        world = RosGpsrWorld(robot, arena, house_map, planner=planner)
        try:
            assert world.wait_for_odometry(20.0)
            memory = gpsr_memory(world, arena)
            memory.last_question_frame = parser.parse(
                "tell me the name of the person raising their left arm in the living room")
            p.queue_subtask_statement(memory)
            p.go_to_location(memory, "living room")
            p.find_any_person(memory, None, "raising their left arm")
            assert p.person_of_interest_found(memory)
            world.listen("names", lambda frame: None)
            world.say("What is your name?")
            deadline = time.monotonic() + 30.0
            while not sim.people.answered and time.monotonic() < deadline:
                time.sleep(0.1)
            assert sim.people.answered == [("James", "my name is James")]
        finally:
            world.close()
