"""Thirty commands written by hand in ordinary GPSR phrasing (not by our generator), both command
sets mixed, parsed in the ``gpsr`` frameset the task uses: each reads as the command it is."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.language import contract_problems
from sim_robots.tasks.gpsr.language.frames import Sequence

# (text, frame or [step frames], parameters of the frame or of the last step)
HAND_WRITTEN = [
    ("Robot, please bring me a coke from the storage table", "retrieveobjfrom",
     {"object": "coke", "placement": "storage table"}),
    ("Could you go to the kitchen and find a pear for me", "findobjcat",
     {"room": "kitchen", "object": "pear"}),
    ("Can you tell me how many people are sitting in the living room", "countgp",
     {"pose": "sitting", "room": "living room"}),
    ("please guide William from the entrance to the bedroom", "guide",
     {"name": "william", "beacon": "entrance", "destination": "bedroom"}),
    ("Would you follow Linda from the desk to the kitchen please", "follow",
     {"name": "linda", "beacon": "desk", "destination": "kitchen"}),
    ("Hey robot, take the sponge from the cabinet and put it on the sink", "takeplaceobj",
     {"object": "sponge", "placement": "cabinet", "destination": "sink"}),
    ("Robot could you find the waving person in the dining room and tell them the time",
     ["find_person", "talk_person"], {"talk": "the time", "gesture": "waving"}),
    ("please go to the bedroom then meet John and guide him to the kitchen",
     ["go", "meet_name", "guide_person"], {"name": "john", "destination": "kitchen"}),
    ("bring the milk from the storage table to the counter", "takeplaceobj",
     {"object": "milk", "placement": "storage table", "destination": "counter"}),
    ("greet Robert in the living room and follow him", ["greet", "follow_person"],
     {"name": "robert"}),
    ("Could you please greet the woman in the kitchen", "greet",
     {"gender": "female", "room": "kitchen"}),
    ("find a person wearing a yellow coat in the corridor and answer their question",
     ["find_person", "answer"], {"clothes": "yellow coat"}),
    ("give the orange to Jennifer at the couch", "deliverobjname",
     {"object": "orange", "name": "jennifer", "beacon": "couch"}),
    ("Please fetch a bowl from the sink and give it to me", "retrieveobjfrom",
     {"object": "bowl", "placement": "sink"}),
    ("tell me the name of the person at the couch", "nameperson", {"beacon": "couch"}),
    ("Robot, count the cups on the sink", "count_objcat", {"object": "cup", "placement": "sink"}),
    ("locate the lightest fruit on the counter", "findobjcatextreme",
     {"obj_property": "lightest", "category": "fruit", "placement": "counter"}),
    ("escort the person wearing a gray jacket from the bed to the entrance please",
     "guide_person", {"clothes": "gray jacket", "beacon": "bed", "destination": "entrance"}),
    ("Say something about yourself to the lying person in the bedroom", "talk_person",
     {"talk": "something about yourself", "pose": "lying", "room": "bedroom"}),
    ("tell me what is the heaviest object on the desk", "tell_obj_property",
     {"obj_property": "heaviest", "placement": "desk"}),
    ("follow the standing person at the bookcase", "follow_person",
     {"pose": "standing", "beacon": "bookcase"}),
    ("would you look for a ball in the bedroom then take it and place it on the desk",
     ["find_obj", "take_obj", "place_obj"], {"object": "ball", "destination": "desk"}),
    ("navigate to the kitchen then find a fork and take it and bring it to me",
     ["go", "find_obj", "take_obj", "deliver_me"], {"object": "fork"}),
    ("pick up the crackers from the side table and throw them in the trash",
     ["take_obj", "throw_obj"], {"object": "crackers"}),
    ("please tell the name of the person at the bed to the person at the couch",
     "tell_info_to_person", {"person_attr": "name", "beacon": "bed", "destination": "couch"}),
    ("Robot, get acquainted with Michael in the corridor and lead them to the dining room",
     ["meet_name", "guide_person"], {"name": "michael", "destination": "dining room"}),
    ("can you tell me how many standing persons are in the kitchen", "count_people",
     {"pose": "standing", "room": "kitchen"}),
    ("put the apple on the dining table", "takeplaceobj",
     {"object": "apple", "destination": "dining table"}),
    ("go to the couch and meet Mary and accompany her to the bathroom",
     ["go", "meet_name", "guide_person"], {"name": "mary", "destination": "bathroom"}),
    ("Robot, please say hello to James in the bedroom and tell him a joke",
     ["greet", "talk_person"], {"talk": "a joke", "name": "james"}),
]


@pytest.mark.parametrize(("text", "frame", "parameters"), HAND_WRITTEN,
                         ids=[t for t, _, _ in HAND_WRITTEN])
def test_a_hand_written_command(parser, text, frame, parameters):
    command = parser.parse(text)
    assert not command.incomplete and contract_problems(command) == [], (text, command)
    if isinstance(frame, list):
        assert isinstance(command, Sequence), (text, command)
        assert [s.frame for s in command.steps] == frame
        assert command.steps[-1].parameters == parameters
    else:
        assert (command.frame, command.parameters) == (frame, parameters)
