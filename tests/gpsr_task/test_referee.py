"""The referee scores what the robot said against the house's ground truth, per frame family,
and says which frames it does not score."""
from __future__ import annotations

from dataclasses import replace

import pytest

from sim_robots.tasks.gpsr.frame_plans import OWN_SUBTASKS
from sim_robots.tasks.gpsr.house import HouseWorld
from sim_robots.tasks.gpsr.language.frames import FRAMESETS
from sim_robots.tasks.gpsr.language.grammar import CommandGrammar
from sim_robots.tasks.gpsr.referee import NOT_SCORED, RULES, PersonTruth, Truth, judge, take_truth
from sim_robots.tasks.gpsr.scenario import load_scenario
from taig_interfaces_py import Frame

TRUTH = Truth(
    objects={"apple": ("counter", "kitchen"), "orange": ("counter", "kitchen"),
             "coke": ("sink", "kitchen")},
    categories={"apple": "fruit", "orange": "fruit", "coke": "drink"},
    shapes={"apple": ((0.08, 0.08, 0.08), 0.2), "orange": ((0.1, 0.1, 0.1), 0.25),
            "coke": ((0.07, 0.07, 0.12), 0.35)},
    people=(PersonTruth("Robin", "couch", "living room", "female", "sitting", "waving"),
            PersonTruth("James", "bed", "bedroom", "male", "lying", None)),
    rooms={"couch": "living room", "bed": "bedroom", "counter": "kitchen", "sink": "kitchen",
           "desk": "bedroom", "entrance": "corridor"},
    talk={"the day of the week": "It is Tuesday.", "the time": "It is 16:05."},
    start_room="corridor")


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
    # the negative of each rule above
    (_f("countgp", room="living room", pose="sitting"),
     ["I have found 2 people who are sitting in the living room."], False),
    (_f("find_threecat", category="fruit", room="kitchen"),  # names the three (both there)
     ["I found 2 fruits (apple and orange) at the kitchen in total. The task is done."], True),
    (_f("find_threecat", category="fruit", room="kitchen"),  # a count names none
     ["I found 2 fruits at the kitchen in total. The task is done."], False),
    (_f("find_threecat", category="fruit", room="kitchen"),  # one named is not there
     ["I found 3 fruits (apple, orange and coke) at the kitchen in total."], False),
    (_f("find_person_attr", room="bedroom", gesture="waving"),
     ["I found a person waving in the bedroom. The task is done."], False),
    (_f("find_person_attr", room="bedroom", gesture="waving"),
     ["I did not find any person waving in the bedroom. The task is done."], True),
    (_f("ngpperson", person_attr="pose", beacon="couch"),
     ["The person I found at the couch was standing. The task is done."], False),
    (_f("ngpperson", person_attr="gender", beacon="bed"),
     ["The person I found at the bed was male. The task is done."], True),
    (_f("ngpperson", person_attr="gender", beacon="desk"),
     ["The person I found at the desk was male. The task is done."], False),
    (_f("findobjcat", object="coke", room="kitchen"), ["I cannot find the coke here."], False),
])
def test_rules(frame, said, success):
    verdict = judge(frame, said, TRUTH, TRUTH)
    assert verdict.scored and verdict.success is success, verdict.why


def _after(**changes) -> Truth:
    """TRUTH with some objects held (``held={obj: holder}``), some moved (``moved={obj:
    placement}``), people moved (``people={name: location}``) or other fields changed."""
    held = {o: (h, {"operator": "corridor", "Robin": "living room",
                    "James": "bedroom"}[h]) for o, h in changes.pop("held", {}).items()}
    objects = {o: v for o, v in TRUTH.objects.items() if o not in held}
    objects.update({o: (pl, TRUTH.rooms[pl]) for o, pl in changes.pop("moved", {}).items()})
    people = tuple(replace(q, location=loc, room=TRUTH.rooms.get(loc, loc))
                   if (loc := changes.get("people", {}).get(q.name)) else q
                   for q in TRUTH.people)
    changes.pop("people", None)
    return replace(TRUTH, objects=objects, held=held, people=people, **changes)


FOUND_ROBIN = "I went to the room you asked me to go to and I found Robin."
TOLD = "Hello! Nice to meet you. My operator asked me to tell you It is Tuesday.."


@pytest.mark.parametrize("frame, said, after, success", [
    # bring: the object ends with the operator; absent, the robot says it is not found
    (_f("retrieveobj", object="coke"), [], _after(held={"coke": "operator"}), True),
    (_f("retrieveobj", object="coke"), [], _after(held={"coke": "James"}), False),
    (_f("retrieveobj", object="coke"), [], _after(), False),
    (_f("retrieveobjfrom", object="coke", placement="counter"),
     ["I cannot find the object here. I will go back."], _after(), True),
    (_f("retrieveobjfrom", object="coke", placement="counter"), ["I found coke in counter."],
     _after(), False),
    # deliver: the object ends in the named person's hands
    (_f("deliverobjname", object="coke", name="robin", beacon="couch"), [],
     _after(held={"coke": "Robin"}), True),
    (_f("deliverobjname", object="coke", name="robin", beacon="couch"), [],
     _after(held={"coke": "James"}), False),
    (_f("deliverobjfrom", object="apple", placement="counter", name="robin", beacon="couch"),
     [], _after(held={"apple": "Robin"}), True),
    (_f("deliverobjfrom", object="apple", placement="counter", name="robin", beacon="couch"),
     [], _after(), False),
    (_f("deliverobjname", object="coke", name="james", beacon="couch"),
     ["I cannot find james here to deliver the coke to."], _after(), True),
    (_f("deliverobjname", object="coke", name="james", beacon="couch"),
     ["Hello! You must be james."], _after(held={"coke": "Robin"}), False),
    (_f("deliverobjname", object="coke", name="james", beacon="couch"), [],
     _after(held={"coke": "James"}), True),  # James was not at the couch, but has it
    (_f("deliverobjgesture", object="coke", gesture="waving", room="living room"), [],
     _after(held={"coke": "Robin"}), True),
    (_f("deliverobjgesture", object="coke", gesture="waving", room="living room"), [],
     _after(held={"coke": "operator"}), False),
    # place: the object ends on the destination
    (_f("placeobj", destination="desk"), [], _after(operator_object="desk"), True),
    (_f("placeobj", destination="desk"), [], _after(), False),
    (_f("placeobj", destination="desk"), [], _after(operator_object="bed"), False),
    (_f("takeplaceobj", object="coke", destination="desk"), [], _after(moved={"coke": "desk"}),
     True),
    (_f("takeplaceobj", object="coke", placement="sink", destination="desk"), [],
     _after(held={"coke": "James"}), False),
    (_f("takeplaceobj", object="coke", placement="counter", destination="desk"),
     ["I cannot find the object here. I will go back"], _after(), True),
    # talk: the talk phrase's answer is said exactly when the person is there
    (_f("talk_nameplace", name="robin", beacon="couch", talk="the day of the week"), [TOLD],
     _after(), True),
    (_f("talk_nameplace", name="robin", beacon="couch", talk="the day of the week"),
     ["I will go back now."], _after(), False),
    (_f("talk_nameplace", name="james", beacon="couch", talk="the day of the week"), [TOLD],
     _after(), False),
    (_f("talkggpplace", room="living room", gesture="waving", talk="the time"),
     ["My operator asked me to tell you It is 16:06."], _after(), True),
    (_f("talkggpplace", room="bedroom", gesture="waving", talk="the time"),
     ["My operator asked me to tell you It is 16:06."], _after(), False),
    # name: the name told is that of the person there
    (_f("nameperson", beacon="couch"), [FOUND_ROBIN], _after(), True),
    (_f("nameperson", beacon="couch"), ["Your name is James.", FOUND_ROBIN, "Task Complete"],
     _after(), True),
    (_f("nameperson", beacon="couch"), ["Hello Robin.", "I found James.", "Task Complete"],
     _after(), False),
    (_f("nameperson", beacon="couch"), [FOUND_ROBIN.replace("Robin", "James")], _after(),
     False),
    (_f("nameperson", beacon="couch"), [FOUND_ROBIN.replace("Robin", "someone")], _after(),
     False),
    (_f("nameperson", room="kitchen"), ["I did not find anyone at kitchen."], _after(), True),
    (_f("ngpperson", person_attr="name", room="bedroom"),
     [FOUND_ROBIN.replace("Robin", "James")], _after(), True),
    # guide and follow: the person named ends in the destination's room
    (_f("guide", name="robin", beacon="couch", destination="bed"), [],
     _after(people={"Robin": "bed"}), True),
    (_f("guide", name="robin", beacon="couch", destination="bed"), [], _after(), False),
    (_f("guide", name="james", beacon="couch", destination="kitchen"), [],
     _after(people={"Robin": "counter"}), False),  # someone else was guided
    (_f("guide", name="james", beacon="couch", destination="kitchen"),
     ["I cannot find james here to guide from couch to kitchen. I will return."], _after(),
     True),
    (_f("guidenostart", name="robin", destination="bedroom"), [],
     _after(people={"Robin": "bed"}), True),
    (_f("guidenostart", name="robin", destination="kitchen"), [],
     _after(people={"Robin": "bed"}), False),
    (_f("guidenoend", name="james", beacon="bed", destination="kitchen"), [],
     _after(people={"James": "counter"}), True),
    (_f("guidenothing", name="james", beacon="bed", destination="kitchen"), [], _after(),
     False),
    (_f("follow", name="robin", beacon="couch", destination="kitchen"), [],
     _after(people={"Robin": "counter"}), True),
    (_f("follow", name="robin", beacon="couch", destination="kitchen"), [], _after(), False),
    # three extremes: all of the three (here: both) best, ties either way
    (_f("findthreecatextreme", obj_property="lightest", placement="counter"),
     ["I have found the lightest apple and orange in the counter."], _after(), True),
    (_f("findthreecatextreme", obj_property="lightest", placement="counter"),
     ["I have found the lightest apple in the counter."], _after(), False),
])
def test_rules_on_where_things_ended(frame, said, after, success):
    verdict = judge(frame, said, TRUTH, after)
    assert verdict.scored and verdict.success is success, verdict.why


def test_guide_without_a_destination_is_not_scored():
    verdict = judge(_f("guidenoend", name="robin", beacon="couch"), [], TRUTH, TRUTH)
    assert not verdict.scored and "destination" in verdict.why
    verdict = judge(_f("follow", name="robin", beacon="couch"), [], TRUTH, TRUTH)
    assert verdict.scored and not verdict.success and "did not move" in verdict.why


def test_talk_without_answers_in_the_truth_is_not_scored():
    frame = _f("talk_nameplace", name="robin", beacon="couch", talk="the day of the week")
    bare = replace(TRUTH, talk={})
    verdict = judge(frame, [TOLD], bare, bare)
    assert not verdict.scored and "talk.yaml" in verdict.why


def test_every_frame_of_the_generator_has_a_rule_or_a_reason(arena):
    frames = set(CommandGrammar(arena).frames("gpsr"))
    assert frames == set(FRAMESETS["gpsr"])
    assert frames <= set(RULES) | set(NOT_SCORED)
    # no rule for a frame that is not said, but for our own graphs serving the current set
    assert set(RULES) | set(NOT_SCORED) <= frames | set(OWN_SUBTASKS)
    assert all(NOT_SCORED.values())
    for name, why in NOT_SCORED.items():
        assert judge(_f(name), [], TRUTH, TRUTH).why == why


def test_unserved_commands_are_scored_as_failed_and_say_why():
    incomplete = Frame(frame="findobjcat", raw="", parameters={"object": "apple"},
                       incomplete=True, missing=("room",))
    verdict = judge(incomplete, [], TRUTH, TRUTH)
    assert verdict.scored and not verdict.success and "incomplete" in verdict.why
    verdict = judge(Frame(frame=None, raw="sing a song"), [], TRUTH, TRUTH)
    assert verdict.scored and not verdict.success and "not understood" in verdict.why


def test_truth_is_read_from_the_house(arena, house_map):
    scenario = load_scenario(arena, "episode_1")
    with HouseWorld(arena, house_map, scenario, renderer="tiny") as house:
        people = {q.name: q.location for q in scenario.people}
        truth = take_truth(house, people)
        carried = take_truth(house, people, held={"apple": "Mary", "cup": "operator"},
                             operator_at="designated_start", operator_object="desk")
    assert truth.objects["apple"] == ("dining table", "dining room")
    assert {q.name: q.room for q in truth.people}["Mary"] == "bedroom"
    assert truth.start_room == "corridor" and truth.held == {}
    assert set(truth.talk) == {t.phrase for t in arena.talk}
    assert carried.held == {"apple": ("Mary", "bedroom"), "cup": ("operator", "corridor")}
    assert "apple" not in carried.objects and carried.operator_object == "desk"
