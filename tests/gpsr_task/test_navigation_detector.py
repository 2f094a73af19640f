"""Navigation plans around walls and furniture through the doors; the simulated detector finds
bodies in the camera's segmentation mask, honouring occlusion and the field of view."""
from __future__ import annotations

import math

import pytest

from sim_robots.tasks.gpsr.detector import Detector
from sim_robots.tasks.gpsr.navigation import NavigationError, Planner, twist_towards


@pytest.fixture(scope="module")
def house(open_episode_house):
    with open_episode_house() as world:
        yield world


@pytest.mark.parametrize("start, goal, rooms", [
    ("designated_start", "bed", ["corridor", "kitchen", "living room", "bedroom"]),
    ("couch", "dining table", ["living room", "kitchen", "dining room"]),
    ("kitchen", "cabinet", ["kitchen", "living room", "bedroom", "bathroom"]),
])
def test_paths_go_through_doors_around_furniture(start, goal, rooms, planner, house_map):
    path = planner.path_to(planner.goal(start), goal)
    assert planner.path_is_clear(path)
    assert path[-1] == planner.goal(goal)
    visited = []
    for (ax, ay), (bx, by) in zip(path, path[1:]):
        for k in range(21):
            room = house_map.room_at(ax + (bx - ax) * k / 20, ay + (by - ay) * k / 20)
            if room and (not visited or visited[-1] != room):
                visited.append(room)
    assert visited == rooms
    straight = math.dist(path[0], path[-1])
    length = sum(math.dist(a, b) for a, b in zip(path, path[1:]))
    assert straight <= length < 2.5 * straight


def test_furniture_and_walls_are_not_free(planner, house_map):
    bed = house_map.places["bed"]
    assert not planner.is_free(*bed.pose[:2])
    assert not planner.is_free(6.0, 3.0)  # in the kitchen / dining room wall
    assert planner.is_free(6.0, 2.0)  # their door


def test_unknown_and_unreachable_goals_are_named(planner):
    with pytest.raises(NavigationError, match="'garage' is neither a room nor a location"):
        planner.goal("garage")
    with pytest.raises(NavigationError, match=r"the goal \(8\.30, 7\.15\) is not free"):
        planner.plan(planner.goal("kitchen"), (8.3, 7.15))


def test_following_the_twists_reaches_the_goal_without_touching_anything(planner, house_map):
    touching = Planner(house_map, margin=0.0)  # free: the robot's disc touches nothing
    path = planner.path_to(planner.goal("designated_start"), "couch")
    x, y, yaw = (*path[0], 0.0)
    dt, target = 0.05, 1
    for _ in range(4000):
        final = target == len(path) - 1
        if math.dist((x, y), path[target]) < (0.05 if final else 0.2):
            if final:
                break
            target += 1
            continue
        v, w = twist_towards((x, y, yaw), path[target], final=final)
        yaw += w * dt
        x, y = x + v * math.cos(yaw) * dt, y + v * math.sin(yaw) * dt
        assert touching.is_free(x, y), (x, y)
    assert math.dist((x, y), path[-1]) < 0.05


def test_the_detector_sees_a_person_in_front_and_reads_her(house):
    detector = Detector(house)
    seen = detector.detect(4.0, 5.5, math.pi / 2)  # living room, facing the couch
    robin = next(d for d in seen if d.name == "Robin")
    assert robin.kind == "person" and robin.pixels > 100
    assert math.dist(robin.position[:2], house.position(robin.body)[:2]) < 0.6
    scan = detector.scan(4.0, 5.5)
    person = next(q for q in scan.people if q.key == "Robin")
    assert (person.gender, person.pose, person.gesture, person.shirt_colour, person.location) \
        == ("female", "sitting", "waving", "red", "couch")


def test_the_detector_honours_occlusion_and_the_field_of_view(house):
    """James stands in front of the counter (banana, orange, pear from west to east)."""
    detector = Detector(house)

    def seen_from(x, y, yaw=None):
        yaw = math.atan2(0.35 - y, 3.8 - x) if yaw is None else yaw
        return {d.name for d in detector.detect(x, y, yaw)} & {"banana", "orange", "pear",
                                                                "James"}
    assert seen_from(2.9, 2.0) == {"banana", "orange", "James"}  # he hides the pear
    assert seen_from(4.8, 2.0) == {"orange", "pear", "James"}  # and from there the banana
    assert seen_from(3.8, 1.6) == {"James"}  # right behind him: nothing else
    assert seen_from(2.9, 2.0, yaw=math.pi / 2) == set()  # facing away


def test_a_scan_reports_its_own_room_only(house):
    scan = Detector(house).scan(4.0, 2.2)
    in_kitchen = {o for o, where in house.scenario.object_locations.items()
                  if house.map.places[where].room == "kitchen"}
    names = {o.name for o in scan.objects}
    assert scan.room == "kitchen"
    assert {"pear", "bowl"} <= names <= in_kitchen  # milk etc. show through the door: left out
    assert {q.key for q in scan.people} == {"James"}
    pear = next(o for o in scan.objects if o.name == "pear")
    assert (pear.category, pear.location) == ("fruit", "counter")
