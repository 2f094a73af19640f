"""In the PyBullet house: a scan looks at several head pitches (low furniture close by), and what people carry for the robot moves with them — the referee's truth sees it in
their hands or on the placement it was left on."""
from __future__ import annotations

import math

import pytest

from sim_robots.tasks.gpsr.episode import run_commands
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
from sim_robots.tasks.gpsr.scenario import Clothes, Person, Scenario, load_scenario


@pytest.fixture
def scenario(arena):
    return load_scenario(arena, "episode_1")


def test_a_scan_sees_low_and_high_furniture_close_by(arena, parser, house_map, scenario):
    objects = {**scenario.object_locations, "teddy bear": "nightstand", "puzzle": "nightstand",
               "chocolate bar": "side table"}
    with HouseWorld(arena, house_map, Scenario(scenario.path, (), objects),
                    renderer="tiny") as house:
        world = HouseRobotWorld(house, parser)
        for place, wanted in (("nightstand", {"teddy bear", "puzzle"}),
                              ("side table", {"chocolate bar"})):
            assert world.go_to(place, token=None)
            seen = {o.name for o in world.scan(token=None).objects if o.location == place}
            ahead = {o.name for o in world.detector.scan(*world.xy).objects
                     if o.location == place}
            assert wanted <= seen, place
            assert not wanted <= ahead, place  # the head had to move to see them


def test_a_helper_carries_the_object_to_the_destination(arena, parser, house_map, planner,
                                                        scenario):
    people = (*scenario.people,
              Person("Linda", "female", Clothes("white", "shirt"), "standing", None, "desk"))
    objects = {**scenario.object_locations, "coke": "desk"}
    houses = []
    episode = run_commands(arena, house_map, Scenario(scenario.path, people, objects),
                           ["take the coke from the desk to the dining table"], parser=parser,
                           planner=planner, on_house=lambda h, w: houses.append(
                               (h.where_is("coke"), dict(w.held))))
    result = episode.commands[0]
    assert result.outcome == "done", result.said
    assert result.verdict.scored and result.verdict.success, result.verdict.why
    assert houses == [("dining table", {})]  # its body lies on the table


def test_the_operator_hands_the_object_to_the_person_named(arena, parser, house_map, planner,
                                                           scenario):
    episode = run_commands(arena, house_map, scenario,
                           ["bring the cup to mary at the bed"], parser=parser, planner=planner)
    result = episode.commands[0]
    assert result.verdict.scored and result.verdict.success, (result.verdict.why, result.said)
    assert "held by Mary" in result.verdict.why


def test_the_robot_stops_short_of_a_spot_that_is_not_free(planner, house_map):
    spot = house_map.places["cabinet"].spot
    assert not planner.is_free(*spot)  # the goal is its nearest free cell
    path = planner.path_to((9.1, 6.0), "cabinet")
    cut = planner.stand_off(path, "cabinet")
    assert 0.7 < math.dist(cut[-1], spot) < 1.0


def test_each_parent_run_is_given_its_own_commands(arena, parser, house_map, planner, scenario,
                                                   monkeypatch):
    """A run cancelled before it took its commands does not shift them into the next run: the
    second run starts with the fourth command (as over ROS, where the operator is given each
    run's three)."""
    from types import SimpleNamespace

    from sim_robots.tasks.gpsr import episode
    given: list[list[str]] = []

    class Cancelled:
        """An executor whose run is cancelled at once, having taken no command."""

        def __init__(self, _library, memory, _store, **_kwargs) -> None:
            given.append(list(memory.world.operator))

        def run(self, _graph):
            return SimpleNamespace(outcome=SimpleNamespace(value="cancelled"), error="test")

        def cancel(self) -> None:
            """Nothing runs."""

    monkeypatch.setattr(episode, "Executor", Cancelled)
    commands = ["find the apple in the kitchen", "count the fruits on the counter",
                "tell me the name of the person at the bed", "find the cup in the office"]
    result = run_commands(arena, house_map, scenario, commands, parser=parser, planner=planner)
    assert given == [commands[:3], commands[3:]]
    assert [r.outcome for r in result.commands] == ["not reached"] * 4


def test_a_person_lying_on_any_beacon_furniture_is_at_that_beacon(arena, house_map, scenario):
    """A lying person's body stays over what they lie on (at the desk, whose end is near the
    bathroom wall, they were once put in the bathroom)."""
    from sim_robots.tasks.gpsr.truth_wire import person_location

    beacons = [pl for pl in house_map.places.values() if pl.beacon and pl.furniture]
    names = sorted(arena.names)[:len(beacons)]
    people = tuple(Person(n, sorted(arena.names[n])[0], Clothes("white", "shirt"), "lying", None,
                          pl.name)
                   for n, pl in zip(names, beacons))
    with HouseWorld(arena, house_map, Scenario(scenario.path, people,
                                               scenario.object_locations),
                    renderer="tiny") as house:
        for q, pl in zip(people, beacons):
            x, y, _ = house.position(house.body_of("person", q.name))
            assert person_location(house_map, x, y) == (pl.name, pl.room), q.location
