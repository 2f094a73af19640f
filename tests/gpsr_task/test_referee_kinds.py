"""The referee for every command kind: a right and a wrong serving of each, and the score
sheet's reason; find-three names the three, guide and follow need the right person moved to
the destination, and an unserved command is scored as failed, saying why."""
from __future__ import annotations

from dataclasses import replace

import pytest

from sim_robots.tasks.gpsr.referee import PersonTruth, Truth, judge
from taig_interfaces_py import Frame

TRUTH = Truth(
    objects={"apple": ("counter", "kitchen"), "orange": ("counter", "kitchen"),
             "pear": ("counter", "kitchen"), "banana": ("counter", "kitchen"),
             "coke": ("storage table", "dining room"), "cup": ("sink", "kitchen")},
    categories={"apple": "fruit", "orange": "fruit", "pear": "fruit", "banana": "fruit",
                "coke": "drink", "cup": "container", "milk": "drink"},
    shapes={"apple": ((0.08, 0.08, 0.08), 0.2), "orange": ((0.1, 0.1, 0.1), 0.25),
            "pear": ((0.07, 0.07, 0.1), 0.18), "banana": ((0.2, 0.05, 0.05), 0.15),
            "coke": ((0.07, 0.07, 0.12), 0.35), "cup": ((0.09, 0.09, 0.1), 0.2)},
    people=(PersonTruth("Robin", "couch", "living room", "female", "sitting", "waving"),
            PersonTruth("James", "counter", "kitchen", "male", "standing", None)),
    rooms={"couch": "living room", "bed": "bedroom", "counter": "kitchen", "sink": "kitchen",
           "storage table": "dining room", "entrance": "corridor"},
    talk={"the time": "It is 16:05."}, start_room="corridor")


def _f(frame_name, **parameters):
    return Frame(frame=frame_name, raw="", parameters=parameters)


def _moved(**people):
    """TRUTH with people moved (name -> (location, room))."""
    moved = tuple(replace(q, location=people[q.name][0], room=people[q.name][1])
                  if q.name in people else q for q in TRUTH.people)
    return replace(TRUTH, people=moved)


def _judge(frame, said, after=TRUTH):
    return judge(frame, said, TRUTH, after)


# --- find three: names the three ---------------------------------------------------------------
def test_find_three_names_three_that_are_there():
    frame = _f("find_threecat", category="fruits", room="kitchen")
    v = _judge(frame, ["I found 3 fruits (apple, pear and banana) at the kitchen in total."])
    assert v.scored and v.success, v.why
    assert "robot named ['apple', 'banana', 'pear']" in v.why


@pytest.mark.parametrize("said, reason", [
    (["I found 3 fruits at the kitchen in total."], "robot named none"),  # a bare count
    (["I found 2 fruits (apple and pear) at the kitchen in total."], "3 to name"),
    (["I found 3 fruits (apple, pear and coke) at the kitchen in total."], "coke not there"),
])
def test_find_three_fails_on_a_count_too_few_or_a_wrong_one(said, reason):
    v = _judge(_f("find_threecat", category="fruits", room="kitchen"), said)
    assert v.scored and not v.success and reason in v.why, v.why


def test_find_three_with_fewer_there_names_them_all_and_with_none_says_so():
    frame = _f("find_threecat", category="drinks", room="dining room")
    assert _judge(frame, ["I found 1 drink (coke) at the dining room in total."]).success
    assert not _judge(frame, ["I found 0 drinks at the dining room in total."]).success
    none = _f("find_threecat", category="drinks", room="bedroom")
    v = _judge(none, ["I found 0 drinks at the bedroom in total. The task is done."])
    assert v.success and "none there" in v.why, v.why


# --- guide and follow: the right person at the destination ------------------------------------
@pytest.mark.parametrize("kind", ["guide", "follow"])
def test_guide_and_follow_succeed_when_the_person_named_ends_at_the_destination(kind):
    frame = _f(kind, name="james", beacon="counter", destination="bed")
    v = _judge(frame, ["The task is done."], _moved(James=("bed", "bedroom")))
    assert v.scored and v.success, v.why
    assert "James was at the counter" in v.why and "bedroom" in v.why


@pytest.mark.parametrize("kind", ["guide", "follow"])
def test_nobody_moved_is_a_failure_not_a_success(kind):
    # the destination is in the person's own room: staying put used to pass
    frame = _f(kind, name="james", beacon="counter", destination="sink")
    v = _judge(frame, ["We have reached our destination."])
    assert v.scored and not v.success, v.why
    assert "did not move" in v.why and ("guided" in v.why or "followed" in v.why)


def test_a_guide_to_where_the_person_already_is_needs_no_move():
    frame = _f("guidenostart", name="james", beacon="counter", destination="counter")
    v = _judge(frame, ["The task is done."])
    assert v.scored and v.success and "already the destination" in v.why, v.why


@pytest.mark.parametrize("kind", ["guide", "follow"])
def test_someone_else_at_the_destination_does_not_count(kind):
    frame = _f(kind, name="james", beacon="counter", destination="bed")
    v = _judge(frame, ["The task is done."], _moved(Robin=("bed", "bedroom")))
    assert v.scored and not v.success and "James" in v.why, v.why


def test_guide_to_the_wrong_room_fails_naming_the_goal():
    frame = _f("guide", name="james", beacon="counter", destination="bed")
    v = _judge(frame, ["The task is done."], _moved(James=("couch", "living room")))
    assert not v.success and "goal: the bed" in v.why, v.why


def test_a_follow_the_robot_says_it_lost_fails_though_the_person_walked_there():
    frame = _f("follow", name="james", beacon="counter", destination="bed")
    said = ["I lost james on the way from the counter. I am at the couch."]
    v = _judge(frame, said, _moved(James=("bed", "bedroom")))
    assert v.scored and not v.success and "I lost james" in v.why, v.why


def test_a_follow_without_a_destination_needs_the_person_to_have_moved():
    frame = _f("follow", name="james", beacon="counter")
    assert _judge(frame, ["The task is done."], _moved(James=("couch", "living room"))).success
    v = _judge(frame, ["The task is done."])
    assert v.scored and not v.success and "did not move" in v.why


def test_a_person_not_at_the_beacon_is_reported_missing():
    frame = _f("follow", name="james", beacon="couch", destination="bed")
    assert _judge(frame, ["I cannot find james here to follow from the couch."]).success
    v = _judge(frame, ["I have followed james."])
    assert not v.success and "was not at couch" in v.why


# --- an unserved command is scored as failed ------------------------------------------------
def test_a_follow_answered_with_no_plan_is_scored_failed():
    frame = _f("follow", name="james", beacon="counter", destination="bed")
    said = ["You asked me to follow james. But I have no plan for the task 'follow'. I will "
            "wait for the next command."]
    v = _judge(frame, said, _moved(James=("bed", "bedroom")))  # even if James walked there
    assert v.scored and not v.success
    assert v.why.startswith("not served") and "I have no plan" in v.why


def test_not_understood_and_incomplete_commands_are_scored_failed():
    v = _judge(Frame(frame=None, raw="dance on the table"), [])
    assert v.scored and not v.success and "not understood" in v.why
    incomplete = Frame(frame="follow", raw="follow robin", parameters={"name": "robin"},
                       incomplete=True, missing=("beacon",))
    v = _judge(incomplete, ["You asked me ... I will wait for the next command."])
    assert v.scored and not v.success and "incomplete" in v.why and "beacon" in v.why


# --- every other kind: right, wrong, and why ---------------------------------------------------
AFTER_BRING = replace(TRUTH, held={"apple": ("operator", "corridor")},
                      objects={k: v for k, v in TRUTH.objects.items() if k != "apple"})
AFTER_DELIVER = replace(TRUTH, held={"coke": ("Robin", "living room")},
                        objects={k: v for k, v in TRUTH.objects.items() if k != "coke"})
AFTER_PLACE = replace(TRUTH, objects={**TRUTH.objects, "cup": ("bed", "bedroom")})

KINDS = [
    ("find", _f("findobjcat", object="apple", room="kitchen"),
     ["I found the apple in the kitchen."], ["I could not find the apple."], TRUTH, "1 there"),
    ("bring", _f("retrieveobjfrom", object="apple", placement="counter"), ["Done."], ["Done."],
     AFTER_BRING, "ended held by operator"),
    ("deliver", _f("deliverobjname", name="robin", object="coke", beacon="couch"), ["Done."],
     ["Done."], AFTER_DELIVER, "held by Robin"),
    ("place", _f("takeplaceobj", object="cup", placement="sink", destination="bed"),
     ["Done."], ["Done."], AFTER_PLACE, "ended on the bed"),
    ("count", _f("count_objcat", category="fruits", placement="counter"),
     ["I found 4 fruits at the counter in total."], ["I found 3 fruits at the counter."], TRUTH,
     "4 there, robot said"),
    ("extreme", _f("findobjcatextreme", obj_property="heaviest", category="fruits",
                   placement="counter"), ["I have found the heaviest orange in the counter."],
     ["I have found the heaviest pear in the counter."], TRUTH, "the heaviest at counter"),
    ("person", _f("find_person_attr", gesture="waving", room="living room"),
     ["I found a person waving in the living room."], ["I did not find any person waving."],
     TRUTH, "1 there"),
    ("name", _f("nameperson", beacon="couch"), ["The person I found at the couch was Robin."],
     ["The person I found at the couch was James."], TRUTH, "at couch: ['Robin']"),
    ("talk", _f("talk_nameplace", name="robin", beacon="couch", talk="the time"),
     ["It is 16:07."], ["Hello."], TRUTH, "the answer 'It is 16:05.'"),
]


@pytest.mark.parametrize("kind, frame, right, wrong, after, reason", KINDS,
                         ids=[k[0] for k in KINDS])
def test_every_kind_scores_right_and_wrong_with_a_reason(kind, frame, right, wrong, after,
                                                         reason):
    good = _judge(frame, right, after)
    assert good.scored and good.success, (kind, good.why)
    assert reason in good.why, good.why
    bad = _judge(frame, wrong, TRUTH if kind in ("bring", "deliver", "place") else after)
    assert bad.scored and not bad.success, (kind, bad.why)
    assert bad.why, kind
