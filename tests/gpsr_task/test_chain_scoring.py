"""The referee scores a chained command step by step (issue 23, item 5): each step gets its own
mark and reason on the score sheet; a step that failed stops the rest, which are marked not
attempted, and the whole command fails. On the referee's rules alone, and on chains served in
the PyBullet house."""
from __future__ import annotations

from pathlib import Path

import pytest

from sim_robots.tasks.gpsr.episode import run_commands
from sim_robots.tasks.gpsr.primitives import STEP_SAYS
from sim_robots.tasks.gpsr.referee import MARKS, PersonTruth, Truth, judge, step_lines
from sim_robots.tasks.gpsr.scenario import load_scenario

GUIDE = "go to the living room then find a waving person and guide them to the bed"
"""Robin sits waving on the couch (episode_1)."""
NO_BANANA = "take the banana from the bed and deliver it to Robin in the living room"
"""episode_1 has no banana on the bed."""
KITCHEN = Path(__file__).resolve().parents[1] / "gpsr" / "fixtures" / "kitchen_clothes.yaml"
"""Robin in a red shirt at the sink, James in a blue jacket at the counter."""
ROOMS = {"couch": "living room", "bed": "bedroom", "counter": "kitchen"}


def _truth(robin_at="couch", room="living room"):
    return Truth({}, {}, {}, (PersonTruth("Robin", robin_at, room, "female", "sitting",
                                          "waving"),), ROOMS)


def _step(n, title="x"):
    return STEP_SAYS.format(number=n, steps=3, title=title)


def test_the_step_lines_are_split_at_what_the_robot_says_as_it_takes_each_step():
    said = ["The task (task 1) ...", _step(1), "a", _step(2), "b", "c"]
    assert step_lines(said, 3) == [["a"], ["b", "c"], None]


def test_every_step_of_a_chain_done_right_gets_its_own_success(parser):
    said = ["The task (task 1) ...", _step(1), "I am at the living room now.",
            _step(2), "I found a person waving in the living room. The task is done.",
            _step(3), "I have guided the person waving from couch to bed. The task is done."]
    verdict = judge(parser.parse(GUIDE), said, _truth(), _truth("bed", "bedroom"))
    assert verdict.scored and verdict.success, verdict.why
    assert [(m.step, m.graph, m.mark) for m in verdict.steps] == [
        (1, "go", "success"), (2, "find_person_attr", "success"), (3, "guide", "success")]
    assert all(m.why for m in verdict.steps)
    assert "Robin was at the couch" in verdict.steps[2].why


def test_a_failed_step_stops_the_rest_and_fails_the_command(parser):
    said = ["The task (task 1) ...", _step(1), "I am at the living room now.",
            _step(2), "I did not find any person waving in the living room. The task is done.",
            "I could not complete step 2 (to find a person): I did not find a person waving. "
            "So I will not go on to guide them."]
    verdict = judge(parser.parse(GUIDE), said, _truth(), _truth())
    assert verdict.scored and not verdict.success
    assert [m.mark for m in verdict.steps] == ["success", "failed", "not attempted"]
    assert "1 there, robot said False" in verdict.steps[1].why  # Robin was there: wrong report
    assert verdict.steps[2].why == "step 2 failed, so the robot stopped"
    assert {m.mark for m in verdict.steps} <= set(MARKS)


def test_a_step_the_robot_claims_but_did_not_do_fails_though_it_went_on(parser):
    said = ["The task (task 1) ...", _step(1), "I am at the living room now.",
            _step(2), "I found a person waving in the living room. The task is done.",
            _step(3), "I have guided the person waving from couch to bed. The task is done."]
    verdict = judge(parser.parse(GUIDE), said, _truth(), _truth())  # Robin did not move
    assert not verdict.success
    assert [m.mark for m in verdict.steps] == ["success", "success", "failed"]
    assert "did not move" in verdict.steps[2].why


def test_a_chain_refused_as_a_whole_marks_every_step_not_attempted(parser):
    text = "take the apple from the counter and throw it in the trash"
    said = ["The task (task 1) ...", "... I will wait for the next command."]
    verdict = judge(parser.parse(text), said, _truth(), _truth())
    assert verdict.scored and not verdict.success
    assert [m.mark for m in verdict.steps] == ["not attempted", "not attempted"]
    assert verdict.steps[0].why.startswith("not served: the robot said")


@pytest.fixture(scope="module")
def served(arena, house_map):
    """Both chains and a single command after them, in the PyBullet house of episode_1."""
    result = run_commands(arena, house_map, load_scenario(arena, "episode_1"),
                          [NO_BANANA, GUIDE, "find the apple in the kitchen"])
    return {c.command: c for c in result.commands}


def test_a_chain_served_in_the_house_is_marked_step_by_step(served):
    result = served[GUIDE]
    v = result.verdict
    assert result.outcome == "done"
    assert v.scored and v.success, v.why
    assert [(m.graph, m.mark) for m in v.steps] == [
        ("go", "success"), ("find_person_attr", "success"), ("guide", "success")]
    assert [line for line in result.said if line.startswith("Step ")] == [
        "Step 1 of 3: to go to a place (destination living room).",
        "Step 2 of 3: to find a Person of a Certain Attribute in a Room (gesture waving).",
        "Step 3 of 3: to meet a Person at a Beacon, and Guide Them To Another Beacon "
        "(destination bed, gesture waving)."]
    steps = result.to_json()["score"]["steps"]
    assert [s["mark"] for s in steps] == ["success"] * 3 and all(s["why"] for s in steps)


def test_a_chain_whose_first_step_failed_in_the_house_is_failed_with_the_rest_unattempted(
        served):
    v = served[NO_BANANA].verdict
    assert v.scored and not v.success, v.why
    assert [(m.graph, m.mark) for m in v.steps] == [
        ("retrieveobjfrom", "failed"), ("deliverobjname", "not attempted")], v.why
    assert "banana at bed: 0 there" in v.steps[0].why
    assert "but the robot gave up: 'I could not complete step 1" in v.steps[0].why
    assert v.steps[1].why == "step 1 failed, so the robot stopped"
    assert not any(line.startswith("Step 2") for line in served[NO_BANANA].said)


def test_a_greeting_then_a_follow_by_clothes_is_marked_step_by_step(arena, house_map):
    """The current set's greetClothDscInRm with a follow-up: the thesis's talk graph ends by
    going to "The task is done." (a place it does not know), which does not fail the step."""
    text = "greet the person wearing a red shirt in the kitchen and follow them to the bedroom"
    (result,) = run_commands(arena, house_map, load_scenario(arena, KITCHEN),
                             [text]).commands
    v = result.verdict
    assert v.scored and v.success, v.why
    assert [(m.graph, m.mark) for m in v.steps] == [("talkggpplace", "success"),
                                                    ("follow", "success")]
    assert "said to Robin" in v.steps[0].why and "Robin was at the sink" in v.steps[1].why
