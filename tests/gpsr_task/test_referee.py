"""The referee scores what the robot said against the house's ground truth, per frame family,
and says which frames it does not score."""
from __future__ import annotations

import pytest

from sim_robots.gpsr_task.house import HouseWorld
from sim_robots.gpsr_task.referee import PersonTruth, Truth, judge, take_truth
from sim_robots.gpsr_task.scenario import load_scenario
from taig_interfaces_py import Frame

TRUTH = Truth(
    objects={"apple": ("counter", "kitchen"), "orange": ("counter", "kitchen"),
             "coke": ("sink", "kitchen")},
    categories={"apple": "fruit", "orange": "fruit", "coke": "drink"},
    shapes={"apple": ((0.08, 0.08, 0.08), 0.2), "orange": ((0.1, 0.1, 0.1), 0.25),
            "coke": ((0.07, 0.07, 0.12), 0.35)},
    people=(PersonTruth("Robin", "couch", "living room", "female", "sitting", "waving"),),
    rooms={"couch": "living room", "bed": "bedroom", "counter": "kitchen"})


def _f(frame_name, **parameters):
    return Frame(frame=frame_name, raw="", parameters=parameters)


@pytest.mark.parametrize("frame, said, success", [
    (_f("findobjcat", object="apple", room="kitchen"), ["I found the apple in the kitchen."],
     True),
    (_f("findobjcat", category="fruit", room="kitchen"),
     ["I could not find the fruit in the kitchen. The task is done."], False),
    (_f("findobjcat", object="pear", room="kitchen"),
     ["I cannot find the pear here in the kitchen."], True),
    (_f("count_objcat", category="fruit", placement="counter"),
     ["I found 2 fruits at the counter in total. The task is done."], True),
    (_f("count_objcat", object="coke", placement="counter"),
     ["I found 1 coke at the counter in total."], False),
    (_f("countgp", room="living room", pose="sitting"),
     ["I have found 1 person who are sitting in the living room."], True),
    (_f("findobjcatextreme", obj_property="heaviest", room="kitchen"),
     ["I have found the heaviest coke in the kitchen. The task is done."], True),
    (_f("findobjcatextreme", obj_property="biggest", category="fruit", room="kitchen"),
     ["I have found the biggest apple in the kitchen. The task is done."], False),
    (_f("find_person_attr", room="living room", gesture="waving"),
     ["I found a person waving in the living room. The task is done."], True),
    (_f("ngpperson", person_attr="pose", beacon="couch"),
     ["The person I found at the couch was sitting. The task is done."], True),
])
def test_rules(frame, said, success):
    verdict = judge(frame, said, TRUTH, TRUTH)
    assert verdict.scored and verdict.success is success, verdict.why


def test_guide_is_scored_on_where_the_person_ended():
    frame = _f("guide", name="robin", beacon="couch", destination="bed")
    moved = Truth(TRUTH.objects, TRUTH.categories, TRUTH.shapes,
                  (PersonTruth("Robin", "bed", "bedroom", "female", "sitting", "waving"),),
                  TRUTH.rooms)
    assert judge(frame, [], TRUTH, moved).success
    assert not judge(frame, [], TRUTH, TRUTH).success


def test_unscored_frames_say_why():
    verdict = judge(_f("placeobj", destination="bed"), ["..."], TRUTH, TRUTH)
    assert (verdict.scored, verdict.why) == (False, "no referee rule for 'placeobj' yet")
    incomplete = Frame(frame="findobjcat", raw="", parameters={"object": "apple"},
                       incomplete=True, missing=("room",))
    assert not judge(incomplete, [], TRUTH, TRUTH).scored


def test_truth_is_read_from_the_house(arena, house_map):
    scenario = load_scenario(arena, "episode_1")
    with HouseWorld(arena, house_map, scenario, renderer="tiny") as house:
        truth = take_truth(house, {q.name: q.location for q in scenario.people})
    assert truth.objects["apple"] == ("dining table", "dining room")
    assert {q.name: q.room for q in truth.people}["Mary"] == "bedroom"
