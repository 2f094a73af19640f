"""Clothes (issue 23, item 2): people in scenarios wear clothes with a colour and a type (every
form a scenario accepts; none listed stays valid), the camera's detector reports them in
process and on the wire, and every kind of command that names clothes is served, the robot
addressing the person who wears them and the referee checking it was that person — in
process and over ROS."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from sim_robots.tasks.gpsr.language import load_arena
from sim_robots.tasks.gpsr.language.arena import default_lists_dir
from sim_robots.tasks.gpsr.referee import PersonTruth, Truth, judge
from sim_robots.tasks.gpsr.scenario import Clothes, ScenarioError, load_scenario
from taig_interfaces_py import Frame

FIXTURES = Path(__file__).resolve().parents[1] / "gpsr" / "fixtures"

KITCHEN = FIXTURES / "kitchen_clothes.yaml"
"""Two people in the kitchen in different clothes, one with none listed, one in the older
``shirt:`` form (a red shirt, in another room)."""

COMMANDS = {
    "greet": "greet the person wearing a red shirt in the kitchen",
    "find": "find a person wearing a blue jacket in the kitchen",
    "count": "tell me how many people in the kitchen are wearing red shirts",
    "guide": "guide the person wearing a red shirt from the sink to the desk",
    "tell": "tell a joke to the person wearing a blue jacket in the kitchen",
    "follow": "find a person wearing a blue jacket in the kitchen and follow them to the "
              "bedroom",
}


@pytest.fixture
def kitchen():
    return KITCHEN


def test_every_scenario_form_of_clothes_is_read_and_none_stays_valid(arena, kitchen):
    people = {q.name: q.clothes for q in load_scenario(arena, kitchen).people}
    assert people == {"James": Clothes("blue", "jacket"), "Robin": Clothes("red", "shirt"),
                      "Mary": None, "John": Clothes("red", "shirt")}
    assert str(people["James"]) == "blue jacket"


def test_the_default_scenarios_dress_everyone_in_both_arena_formats(arena):
    md = load_arena(default_lists_dir() / "arena_md")
    for name in ("episode_1", "episode_2"):
        xml_people = load_scenario(arena, name).people
        assert all(q.clothes is not None for q in xml_people), name
        assert load_scenario(md, name).people == xml_people, name
    kinds = {q.clothes.type for n in ("episode_1", "episode_2")
             for q in load_scenario(arena, n).people}
    assert len(kinds) >= 4  # not only shirts


def test_the_cottage_dresses_its_people_from_its_own_clothes(tmp_path):
    cottage = load_arena(FIXTURES / "cottage_md")
    assert "teal" in cottage.colours and "scarf" in cottage.clothes
    people = load_scenario(cottage, FIXTURES / "cottage_scenario.yaml").people
    assert {q.name: q.clothes for q in people} == {
        "Sophie": Clothes("teal", "scarf"), "Noah": Clothes("navy", "hoodie"), "Priya": None}
    bad = yaml.safe_load((FIXTURES / "cottage_scenario.yaml").read_text("utf-8"))
    bad["people"][0]["clothes"] = "teal jacket"  # the default house's, not the cottage's
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(bad), encoding="utf-8")
    with pytest.raises(ScenarioError, match="person 'Sophie': type of clothes 'jacket' is "
                                            "not one of scarf, hoodie, shirt"):
        load_scenario(cottage, tmp_path / "bad.yaml")


def test_the_detector_reads_colour_and_type_and_nothing_when_none_listed(arena, house_map,
                                                                        parser, kitchen):
    from sim_robots.tasks.gpsr.house import HouseWorld
    from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
    with HouseWorld(arena, house_map, load_scenario(arena, kitchen), renderer="tiny") as house:
        world = HouseRobotWorld(house, parser)
        assert world.go_to("kitchen", token=None)
        seen = {q.key: q for q in world.scan(token=None).people}
        assert (seen["James"].shirt_colour, seen["James"].clothes) == ("blue", "jacket")
        assert seen["Robin"].wearing == "red shirt"
        assert seen["Robin"].fits("wearing a red shirt") and seen["Robin"].fits("red")
        assert not seen["James"].fits("wearing a blue shirt")  # the colour, not the type
        assert world.go_to("bed", token=None)
        mary = next(q for q in world.scan(token=None).people if q.key == "Mary")
        assert (mary.shirt_colour, mary.clothes, mary.wearing) == ("", None, None)
        assert not mary.fits("wearing a red shirt")


def _by_kind(results):
    return {kind: next(r for r in results if r.command == text)
            for kind, text in COMMANDS.items()}


def test_every_clothes_command_is_served_in_process_for_the_person_wearing_them(
        arena, house_map, kitchen):
    from sim_robots.tasks.gpsr.episode import run_commands
    result = run_commands(arena, house_map, load_scenario(arena, kitchen),
                          list(COMMANDS.values()))
    got = _by_kind(result.commands)
    for kind in ("greet", "find", "count", "guide", "tell"):
        r = got[kind]
        assert r.outcome == "done", (kind, r.said)
        assert r.verdict.scored and r.verdict.success, (kind, r.verdict.why)
    assert "to Robin" in got["greet"].verdict.why  # the one in the red shirt heard it
    assert "I found a person wearing a blue jacket in the kitchen. The task is done." \
        in got["find"].said
    assert "I have found 1 person who is wearing a red shirt in the kitchen." \
        in got["count"].said
    assert "Robin was at the sink" in got["guide"].verdict.why
    assert "to James" in got["tell"].verdict.why
    follow = got["follow"]
    assert follow.subtask_graph == "find_person_attr+follow" and follow.outcome == "done"
    assert "I have followed the person wearing a blue jacket from the counter to the " \
        "bedroom. The task is done." in follow.said


def _truth(spoken_to):
    people = (PersonTruth("Robin", "sink", "kitchen", "female", "standing", None, "red",
                          "shirt"),
              PersonTruth("James", "counter", "kitchen", "male", "standing", None, "blue",
                          "jacket"),
              PersonTruth("Mary", "bed", "bedroom", "female", "lying", None))
    return Truth({}, {}, {}, people, {"sink": "kitchen", "counter": "kitchen", "desk": "bedroom"},
                 talk={"hello": "Hello"}, spoken_to=tuple(spoken_to))


GREET = Frame(frame="greet", raw="greet the person wearing a red shirt in the kitchen",
              parameters={"clothes": "red shirt", "room": "kitchen"})


@pytest.mark.parametrize("heard, success, why", [
    (["Robin"], True, "to Robin"),
    (["James"], False, "but to James, not to a person wearing a red shirt"),
    ([], False, "but to nobody"),
])
def test_the_referee_checks_the_greeting_reached_the_person_in_those_clothes(heard, success,
                                                                            why):
    verdict = judge(GREET, ["Hello"], _truth([]), _truth(heard))
    assert verdict.scored and verdict.success is success and why in verdict.why, verdict


def test_the_referee_guides_and_counts_by_clothes():
    before, after = _truth([]), _truth([])
    moved = Truth({}, {}, {}, (
        PersonTruth("Robin", "desk", "bedroom", "female", "standing", None, "red", "shirt"),
        *before.people[1:]), before.rooms, spoken_to=())
    guide = Frame(frame="guide_person", raw="x", parameters={
        "clothes": "red shirt", "beacon": "sink", "destination": "desk"})
    assert judge(guide, ["I have guided"], before, moved).success
    assert not judge(guide, ["I have guided"], before, after).success  # nobody moved
    wrong = Frame(frame="guide_person", raw="x", parameters={
        "clothes": "blue jacket", "beacon": "sink", "destination": "desk"})
    assert not judge(wrong, ["I have guided"], before, moved).success  # nobody so at the sink
    count = Frame(frame="count_people", raw="x", parameters={"room": "kitchen",
                                                             "clothes": "red shirt"})
    assert judge(count, ["I have found 1 person"], before, after).success
    assert not judge(count, ["I have found 2 people"], before, after).success


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(280)
def test_clothes_commands_over_ros_address_the_person_wearing_them(tmp_path, kitchen, arena):
    """The whole fleet (``taig-gpsr run --ros``): the camera's detections carry the clothes,
    the robot greets and guides the person in them, and the referee, on the house's truth
    (who heard the robot), scores each served."""
    import contextlib
    import io
    import json

    from sim_robots.tasks.gpsr import cli

    texts = [COMMANDS["greet"], COMMANDS["guide"], COMMANDS["count"]]
    (tmp_path / "commands.txt").write_text("\n".join(texts) + "\n", encoding="utf-8")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = cli.main(["run", "--ros", "--scenario", str(kitchen), "--commands",
                           str(tmp_path / "commands.txt"), "--stuck-after", "8",
                           "--time-scale", "6", "--out", str(tmp_path)])
    results = {r["command"]: r for r in map(json.loads, printed.getvalue().splitlines())}
    assert status == 0, results
    for text in texts:
        score = results[text]["score"]
        assert results[text]["outcome"] == "done" and score["scored"] and score["success"], \
            (text, score, results[text]["said"])
    assert "to Robin" in results[COMMANDS["greet"]]["score"]["why"]
