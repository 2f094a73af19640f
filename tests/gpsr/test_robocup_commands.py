"""The current RoboCup@Home command set (frameset ``robocup``, also heard by ``gpsr``): every
command kind, chained commands with pronoun binding, politeness, and the official verbs on the
thesis forms. Sentences here are written by hand, the way a person says them."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.language import FRAMESETS, contract_problems
from sim_robots.tasks.gpsr.language.frames import Sequence, bind_steps, frame_to_json
from taig_interfaces_py import Frame


def _step(frame):
    return (frame.frame, frame.parameters, list(frame.missing), frame.unexpected)


def _steps(command):
    return [_step(s) for s in command.steps] if isinstance(command, Sequence) else [_step(command)]


# one sentence per kind: (text, [(frame, parameters, missing, unexpected), ...])
SINGLE = [
    ("tell me how many drinks there are on the storage table",
     [("count_obj", {"category": "drink", "placement": "storage table"}, [], {})]),
    ("tell me how many waving persons are in the kitchen",
     [("count_people", {"gesture": "waving", "room": "kitchen"}, [], {})]),
    ("tell me how many people in the living room are wearing blue jackets",
     [("count_people", {"room": "living room", "clothes": "blue jacket"}, [], {})]),
    ("tell me the gesture of the person at the couch",
     [("tell_person_info", {"person_attr": "gesture", "beacon": "couch"}, [], {})]),
    ("tell me the name of the person in the bedroom",
     [("tell_person_info", {"person_attr": "name", "room": "bedroom"}, [], {})]),
    ("tell me what is the thinnest object on the desk",
     [("tell_obj_property", {"obj_property": "thinnest", "placement": "desk"}, [], {})]),
    ("tell me what is the lightest snack on the side table",
     [("tell_obj_property", {"obj_property": "lightest", "category": "snack",
                             "placement": "side table"}, [], {})]),
    ("say the time to the person raising their left arm in the bathroom",
     [("talk_person", {"talk": "the time", "gesture": "raising their left arm",
                       "room": "bathroom"}, [], {})]),
    ("follow the sitting person in the living room",
     [("follow_person", {"pose": "sitting", "room": "living room"}, [], {})]),
    ("follow the person pointing to the right at the desk",
     [("follow_person", {"gesture": "pointing to the right", "beacon": "desk"}, [], {})]),
    ("escort john from the entrance to the dining table",
     [("guide_person", {"name": "john", "beacon": "entrance", "destination": "dining table"},
       [], {})]),
    ("lead the standing person from the couch to the kitchen",
     [("guide_person", {"pose": "standing", "beacon": "couch", "destination": "kitchen"}, [], {})]),
    ("guide the person wearing an orange sweater from the bed to the corridor",
     [("guide_person", {"clothes": "orange sweater", "beacon": "bed", "destination": "corridor"},
       [], {})]),
    ("give me a cup from the sink",
     [("bring_me", {"object": "cup", "placement": "sink"}, [], {})]),
    ("tell the pose of the person at the bed to the person at the entrance",
     [("tell_info_to_person", {"person_attr": "pose", "beacon": "bed",
                               "destination": "entrance"}, [], {})]),
]

CHAINED = [
    # the examples
    ("go to the kitchen then find a waving person and guide them to the bedroom",
     [("go", {"destination": "kitchen"}, [], {}),
      ("find_person", {"gesture": "waving"}, [], {}),
      ("guide_person", {"gesture": "waving", "destination": "bedroom"}, [], {})]),
    ("take a cup from the counter and deliver it to Robin in the bedroom",
     [("take_obj", {"object": "cup", "placement": "counter"}, [], {}),
      ("deliver_obj", {"object": "cup", "name": "robin", "room": "bedroom"}, [], {})]),
    ("meet Mary in the bedroom and answer her question",
     [("meet_name", {"name": "mary", "room": "bedroom"}, [], {}),
      ("answer", {"name": "mary"}, [], {})]),
    ("Greet the person wearing a red shirt in the kitchen and tell something about yourself",
     [("greet", {"clothes": "red shirt", "room": "kitchen"}, [], {}),
      ("talk_person", {"talk": "something about yourself", "clothes": "red shirt"}, [], {})]),
    # every follow-up
    ("go to the dining table then find a knife and take it and throw it in the trash",
     [("go", {"destination": "dining table"}, [], {}),
      ("find_obj", {"object": "knife"}, [], {}),
      ("take_obj", {"object": "knife"}, [], {}),
      ("throw_obj", {"object": "knife"}, [], {})]),
    ("go to the living room then meet William and follow them",
     [("go", {"destination": "living room"}, [], {}),
      ("meet_name", {"name": "william"}, [], {}),
      ("follow_person", {"name": "william"}, [], {})]),
    ("find a lying person in the bedroom and follow them to the bathroom",
     [("find_person", {"pose": "lying", "room": "bedroom"}, [], {}),
      ("follow_person", {"pose": "lying", "destination": "bathroom"}, [], {})]),
    ("locate a banana in the kitchen then get it and put it on the desk",
     [("find_obj", {"object": "banana", "room": "kitchen"}, [], {}),
      ("take_obj", {"object": "banana"}, [], {}),
      ("place_obj", {"object": "banana", "destination": "desk"}, [], {})]),
    ("grasp the fruits from the counter and bring them to me",
     [("take_obj", {"category": "fruit", "placement": "counter"}, [], {}),
      ("deliver_me", {"category": "fruit"}, [], {})]),
    ("fetch a ball from the nightstand and give it to the waving person in the corridor",
     [("take_obj", {"object": "ball", "placement": "nightstand"}, [], {}),
      ("deliver_obj", {"object": "ball", "gesture": "waving", "room": "corridor"}, [], {})]),
    ("salute Linda in the dining room and tell the day of the week",
     [("greet", {"name": "linda", "room": "dining room"}, [], {}),
      ("talk_person", {"name": "linda", "talk": "the day of the week"}, [], {})]),
    ("meet James at the couch then find them in the bedroom",
     [("meet_name", {"name": "james", "beacon": "couch"}, [], {}),
      ("find_person", {"name": "james", "room": "bedroom"}, [], {})]),
    ("introduce yourself to Charlie in the living room and guide them to the entrance",
     [("greet", {"name": "charlie", "room": "living room"}, [], {}),
      ("guide_person", {"name": "charlie", "destination": "entrance"}, [], {})]),
    ("go to the bedroom then look for the person pointing to the left and answer a quiz",
     [("go", {"destination": "bedroom"}, [], {}),
      ("find_person", {"gesture": "pointing to the left"}, [], {}),
      ("answer", {"gesture": "pointing to the left"}, [], {})]),
]


@pytest.mark.parametrize(("text", "steps"), SINGLE + CHAINED, ids=[t for t, _ in SINGLE + CHAINED])
@pytest.mark.parametrize("frameset", ["robocup", "gpsr"])
def test_current_command(parser, frameset, text, steps):
    command = parser.parse(text, frameset)
    if frameset == "gpsr" and not isinstance(command, Sequence) and \
            command.frame in FRAMESETS["gpsr"]:
        # the thesis set has the same command: gpsr answers with its frame
        assert not command.incomplete, (text, command)
        return
    assert _steps(command) == steps, text
    assert contract_problems(command) == []


def test_every_current_frame_is_covered():
    said = {s[0] for _, steps in SINGLE + CHAINED for s in steps}
    assert said == set(FRAMESETS["robocup"])


@pytest.mark.parametrize("text", [
    "robot, take a cup from the counter and deliver it to Robin in the bedroom",
    "Please take a cup from the counter and deliver it to Robin in the bedroom",
    "could you take a cup from the counter and deliver it to Robin in the bedroom?",
    "Robot, can you please take a cup from the counter and deliver it to Robin in the bedroom",
    "would you take a cup from the counter and deliver it to Robin in the bedroom, please",
    "hey robot, I need you to take a cup from the counter and deliver it to Robin in the "
    "bedroom. Thanks!",
    "Take a cup from the counter, and then deliver it to Robin in the bedroom.",
])
def test_politeness_around_a_chained_command(parser, text):
    assert _steps(parser.parse(text)) == CHAINED[1][1]


def test_pronouns_bind_to_the_previous_step(parser):
    command = parser.parse("go to the bedroom then find a puzzle and take it and bring it to me")
    assert [s.parameters.get("object") for s in command.steps] == [None, "puzzle", "puzzle",
                                                                   "puzzle"]
    command = parser.parse("find a sitting person in the kitchen and guide them to the couch")
    assert command.steps[1].parameters == {"pose": "sitting", "destination": "couch"}
    # a pronoun with nothing named before it is missing, not invented
    steps = bind_steps([Frame(frame="go", parameters={"destination": "kitchen"}),
                        Frame(frame="follow_person")])
    assert steps[1].missing == ("name",) and steps[1].incomplete
    # what the earlier step lacked, the later one lacks too
    command = parser.parse("take a zorblat from the counter and put it on the desk", "robocup")
    assert command.steps[0].unexpected == {"object": "zorblat"}
    assert command.steps[1].missing == ("object",) and command.incomplete


def test_a_sequence_as_json(parser):
    command = parser.parse("meet Mary in the bedroom and answer her question")
    data = frame_to_json(command)
    assert data["frame"] == "sequence" and data["raw"] == command.raw
    assert [s["frame"] for s in data["steps"]] == ["meet_name", "answer"]
    assert command.frame == "sequence" and command.parameters == {}
    assert parser.steps("bring me the coke") == (parser.parse("bring me the coke"),)
    assert parser.steps("gibberish words") == (parser.parse("gibberish words"),)


@pytest.mark.parametrize(("text", "frame", "parameters"), [
    # official verbs of a task on the thesis forms: bring/fetch/carry take-and-place
    ("Bring the apple from the counter to the dining table", "takeplaceobj",
     {"object": "apple", "placement": "counter", "destination": "dining table"}),
    ("take the apple from the counter to the dining table", "takeplaceobj",
     {"object": "apple", "placement": "counter", "destination": "dining table"}),
    ("fetch the sponge and put it in the cabinet", "takeplaceobj",
     {"object": "sponge", "destination": "cabinet"}),
    ("take robert from the bed to the kitchen", "guide",
     {"name": "robert", "beacon": "bed", "destination": "kitchen"}),
    ("follow robert from the bed to the corridor", "follow",
     {"name": "robert", "beacon": "bed", "destination": "corridor"}),
    ("get to know Linda at the desk and guide her to the kitchen", "guide",
     {"name": "linda", "beacon": "desk", "destination": "kitchen"}),
    ("take the milk to robin at the couch", "deliverobjname",
     {"object": "milk", "name": "robin", "beacon": "couch"}),
])
def test_official_verbs_on_thesis_forms(parser, text, frame, parameters):
    got = parser.parse(text)
    assert (got.frame, got.parameters, got.incomplete) == (frame, parameters, False), text


@pytest.mark.parametrize(("text", "steps"), [
    ("Greet the person wearing a red shirt in the kitchen",
     [("greet", {"clothes": "red shirt", "room": "kitchen"}, [], {})]),
    ("say hello to Charlie at the couch", [("greet", {"name": "charlie", "beacon": "couch"}, [], {})]),
    ("greet mary", [("greet", {"name": "mary"}, ["room"], {})]),
    ("go to the kitchen", [("go", {"destination": "kitchen"}, [], {})]),
    ("take the bowl from the sink", [("take_obj", {"object": "bowl", "placement": "sink"}, [], {})]),
    ("meet Mary in the bedroom", [("meet_name", {"name": "mary", "room": "bedroom"}, [], {})]),
])
def test_a_first_step_said_alone(parser, text, steps):
    assert _steps(parser.parse(text)) == steps


@pytest.mark.parametrize("text", [
    "go to the kitchen then",
    "take a cup from the counter and",
    "deliver it to me",                     # a follow-up is no command on its own
    "meet mary in the bedroom and frobnicate her",
])
def test_broken_chains_are_not_commands(parser, text):
    assert parser.parse(text, "robocup").frame is None
