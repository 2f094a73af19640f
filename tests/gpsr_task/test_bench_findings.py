"""Regressions found by the GPSR task benchmark (``benchmarks/gpsr_task_bench.py``, issue 23's
proof): each test is one command the benchmark saw fail, in a house made for it by hand, in
process (the same primitives and house serve it over ROS).

- A person sitting or lying at a table or desk did so on its top, among the objects: no
  viewpoint could see past them, and the robot counted nothing there.
- "Guide Michael", the operator saying he is at the desk: the robot spoke to whoever was
  first in the room (Mary, lying on the bed beside it), who followed instead of him.
- People had no question to ask; a named person was put anywhere but in the room named;
  deliveries to a person by pose or clothes and extremes of "any object" had no plan.
- The person an object was for carried it there themselves, and put it down.
"""
from __future__ import annotations

from dataclasses import replace

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

from sim_robots.tasks.gpsr.scenario import Person, load_scenario

pytest.importorskip("pybullet")

STUCK = 30.0
"""Wall seconds of no progress before the scripted operator steps in: generous, so that a busy
machine does not end a run these tests need served."""


def _with(arena, *people: Person, objects: dict[str, str] | None = None):
    """episode_1 with ``people`` added (one at each of their beacons: whoever stood there is
    dropped, as is anyone of their names) and ``objects`` moved."""
    base = load_scenario(arena, "episode_1")
    taken, names = {q.location for q in people}, {q.name for q in people}
    kept = tuple(q for q in base.people if q.location not in taken and q.name not in names)
    return replace(base, people=kept + people,
                   object_locations={**base.object_locations, **(objects or {})})


@pytest.mark.parametrize("pose", ["lying", "sitting"])
def test_a_person_at_a_desk_is_not_on_its_top_but_a_person_on_a_bed_is(arena, house_map,
                                                                        pose):
    from sim_robots.tasks.gpsr.house import SEAT_MAX, HouseWorld

    desk, bed = house_map.places["desk"], house_map.places["bed"]
    assert desk.size[2] > SEAT_MAX >= bed.size[2]
    scenario = _with(arena, Person("Jennifer", "female", None, pose, None, "desk"),
                     Person("Mary", "female", None, "lying", None, "bed"))
    with HouseWorld(arena, house_map, scenario, renderer="tiny") as house:
        jx, jy, jz = house.position(house.body_of("person", "Jennifer"))
        _, _, mz = house.position(house.body_of("person", "Mary"))
    assert jz < desk.size[2] / 2  # on the floor (or a chair's height), not on the desk top
    assert not desk.covers(jx, jy)
    assert mz > bed.size[2]  # lying on the bed, as before


def test_a_person_lying_at_high_furniture_lies_wholly_in_its_room(arena, house_map):
    """Lying on the floor at the bookcase, Mary's legs went through the wall into the bedroom,
    where the robot at the desk saw 'a woman at the desk' (over ROS) or at the bookcase."""
    import pybullet as pb

    from sim_robots.tasks.gpsr.house import SEAT_MAX, HouseWorld

    high = [loc.name for loc in arena.locations if loc.beacon
            and house_map.places[loc.name].furniture
            and house_map.places[loc.name].size[2] > SEAT_MAX]
    assert "bookcase" in high and "desk" in high
    names = sorted(n for n, g in arena.names.items() if "female" in g)[:len(high)]
    people = [Person(n, "female", None, "lying", None, b) for n, b in zip(names, high)]
    base = load_scenario(arena, "episode_1")
    scenario = replace(base, people=tuple(people))
    with HouseWorld(arena, house_map, scenario, renderer="tiny") as house:
        for q in people:
            (x0, y0, _), (x1, y1, _) = pb.getAABB(house.body_of("person", q.name),
                                                  physicsClientId=house.client)
            room = house_map.places[q.location].room
            inset = 0.15
            for x, y in ((x0 + inset, y0 + inset), (x1 - inset, y1 - inset),
                         (x0 + inset, y1 - inset), (x1 - inset, y0 + inset)):
                assert house_map.room_at(x, y) == room, (q.location, (x, y))


@pytest.mark.parametrize("robot", ["pepper", "tiago"])
def test_a_person_lying_at_the_desk_does_not_hide_what_is_on_it(arena, parser, house_map,
                                                                planner, robot):
    from sim_robots.tasks.gpsr.episode import run_commands

    scenario = _with(arena, Person("Jennifer", "female", None, "lying", None, "desk"),
                     objects={"paprika": "desk"})
    (result,) = run_commands(arena, house_map, scenario,
                             ["Tell me how many paprikas at the desk thank you"],
                             parser=parser, planner=planner, stuck_after=STUCK,
                             robot=robot).commands
    assert result.verdict.success, (result.verdict.why, result.said)
    assert any("found 1 paprika" in line for line in result.said)


def test_a_named_person_is_met_where_the_operator_said_not_whoever_is_first(
        arena, parser, house_map, planner):
    from sim_robots.tasks.gpsr.episode import run_commands

    scenario = _with(arena, Person("Michael", "male", None, "standing", None, "desk"),
                     Person("Mary", "female", None, "lying", None, "bed"))
    episode = run_commands(arena, house_map, scenario, ["please robot can you escort michael "
                                                        "please!"],
                           parser=parser, planner=planner, stuck_after=STUCK)
    (result,) = episode.commands
    assert result.frame.frame == "guidenothing" and result.outcome == "done"
    assert result.verdict.success, (result.verdict.why, result.said)
    assert "Michael was at the desk" in result.verdict.why


def test_a_person_asked_for_a_question_asks_one_of_the_arena(arena, parser, house_map,
                                                             planner):
    """'meet Linda ... and then answer a question': people had no question, so the robot
    waited for one until the operator pressed Stop Subtask."""
    from sim_robots.tasks.gpsr.episode import run_commands
    from sim_robots.tasks.gpsr.fake_world import question_of

    question = question_of(arena, "Linda")
    assert question in {q.text for q in arena.questions}
    assert question_of(arena, "LINDA") == question  # one per name, whatever the spelling
    scenario = _with(arena, Person("Linda", "female", None, "standing", None, "sink"))
    scenario = replace(scenario, people=tuple(q for q in scenario.people
                                              if q.name == "Linda" or q.location != "counter"))
    (result,) = run_commands(arena, house_map, scenario,
                             ["meet linda in the kitchen and then answer a question"],
                             parser=parser, planner=planner, stuck_after=STUCK).commands
    assert result.outcome == "done", result.said
    assert any(line.startswith("The answer to your question is") for line in result.said)


def test_fitting_puts_a_person_named_in_a_room_at_a_beacon_of_that_room(arena, parser):
    import random

    from sim_robots.tasks.gpsr.fitting import fit_scenario

    base = load_scenario(arena, "episode_1")
    frame = parser.parse("meet linda in the kitchen and then answer a question").steps[0]
    assert frame.parameters.get("room") == "kitchen" and not frame.parameters.get("beacon")
    for seed in range(5):
        fitted = fit_scenario(arena, base, [frame], random.Random(seed))
        linda = next(q for q in fitted.people if q.name == "Linda")
        assert arena.location(linda.location).room == "kitchen"
        assert len({q.location for q in fitted.people}) == len(fitted.people)


def test_deliver_to_a_person_by_pose_or_clothes_has_a_plan(parser):
    """'... and give it to the person sitting in the bathroom': no plan served deliver_obj
    with a pose or clothes, only with a gesture."""
    from sim_robots.tasks.gpsr.frame_plans import plan_of

    for text, value in [("fetch a milk from the storage table and give it to the person "
                         "sitting in the bathroom please", "sitting"),
                        ("get a coke from the side table and then deliver it to the person "
                         "lying in the bedroom", "lying")]:
        step = parser.parse(text).steps[1]
        assert step.frame == "deliver_obj"
        plan = plan_of(step)
        assert plan.problem is None, plan.problem
        assert plan.frame.frame == "deliverobjgesture"
        assert plan.frame.parameters["gesture"] == value


def test_the_thickest_object_on_a_placement_is_any_object_there(arena, parser, house_map,
                                                                 planner):
    """'tell me what is the thickest object on the sink' (no category): the robot said it was
    missing the object."""
    from sim_robots.tasks.gpsr.episode import run_commands

    scenario = _with(arena, objects={"bowl": "sink", "plate": "sink"})
    (result,) = run_commands(arena, house_map, scenario,
                             ["tell me what is the thickest object on the sink"],
                             parser=parser, planner=planner, stuck_after=STUCK).commands
    assert result.outcome == "done", result.said
    shapes = house_map.objects
    thickest = max(("bowl", "plate"), key=lambda o: min(shapes[o].size[:2]))
    assert any(f"found the thickest {thickest}" in line for line in result.said), result.said


def test_the_person_an_object_is_for_keeps_it_when_they_carried_it():
    """Mary, alone in the bedroom, helped carry the teddy bear to herself at the desk and put
    it down when the robot asked her to take it 'from my helper' (the rule of both modes; the
    house simulator's side is in test_sim_node_parts.py)."""
    from sim_robots.tasks.gpsr.fake_world import carrier_is_taker

    assert carrier_is_taker({"Mary"}, ["You must be Mary at the desk. Please take it from "
                                       "my helper."])
    assert not carrier_is_taker({"Robin", "operator"}, ["You must be Mary. Please take it "
                                                        "from my operator."])
    assert not carrier_is_taker({"operator"}, ["Hello operator. Please take it from my "
                                               "operator."])


def test_a_person_asked_to_lead_with_no_destination_walks_to_a_place_of_their_own(
        arena, parser, house_map, planner):
    """'follow James from the cabinet': the robot named only where he was, so he 'led' it to
    the cabinet, stayed, and the referee saw nobody followed."""
    from sim_robots.tasks.gpsr.episode import run_commands
    from sim_robots.tasks.gpsr.fake_world import lead_goal

    asked = ["Would you please walk ahead of me, James, from the cabinet to the destination? "
             "I will follow you."]
    goal = lead_goal(arena, asked, "James", "bathroom")
    assert goal is not None and arena.location(goal).room != "bathroom"
    assert lead_goal(arena, asked, "JAMES", "bathroom") == goal  # one per name
    to_bed = ["Would you please walk ahead of me, James, from the cabinet to the bed?"]
    assert lead_goal(arena, to_bed, "James", "bathroom") == "bed"  # a place named is kept
    scenario = _with(arena, Person("James", "male", None, "standing", None, "cabinet"))
    (result,) = run_commands(arena, house_map, scenario,
                             ["please would you follow james from the cabinet"],
                             parser=parser, planner=planner, stuck_after=STUCK).commands
    assert result.frame.frame == "follow" and result.outcome == "done"
    assert result.verdict.success, (result.verdict.why, result.said)
    assert f"at the {goal}" in result.verdict.why


def test_asked_to_bring_an_object_nowhere_in_the_house_the_operator_says_no(
        arena, parser, house_map, planner):
    """'carry the tray to Linda' with no tray in the house: the scripted operator said yes,
    brought nothing, and the robot told Linda to take it from them."""
    from sim_robots.tasks.gpsr.episode import operator_answers, run_commands

    scenario = _with(arena, Person("Linda", "female", None, "standing", None,
                                   "dining table"))
    assert "tray" not in scenario.object_locations
    command = "okay robot carry the tray to linda at the dining table."
    (result,) = run_commands(arena, house_map, scenario, [command], parser=parser,
                             planner=planner, stuck_after=STUCK).commands
    assert result.verdict.success, (result.verdict.why, result.said)
    assert not any("take it from my operator" in line for line in result.said)
    present = replace(scenario, object_locations={**scenario.object_locations,
                                                  "tray": "storage table"})
    (again,) = run_commands(arena, house_map, present, [command], parser=parser,
                            planner=planner, stuck_after=STUCK).commands
    assert any("take it from my operator" in line for line in again.said), again.said
    assert operator_answers(arena, parser.parse("hand the tray to linda at the couch"),
                            _truth_of(arena, house_map, present))[0] == ["yes"]


def _truth_of(arena, house_map, scenario):
    from sim_robots.tasks.gpsr.house import HouseWorld
    from sim_robots.tasks.gpsr.referee import take_truth

    with HouseWorld(arena, house_map, scenario, renderer="tiny") as house:
        return take_truth(house, {q.name: q.location for q in scenario.people})
