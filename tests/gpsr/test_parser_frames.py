"""Every frame of the contract: a complete sentence, paraphrases, and incomplete ones (a missing
parameter, an unexpected value), parsed with the default arena."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.language import CONTRACTS, FRAMESETS, contract_problems

# (text, frame, parameters, missing, unexpected); frameset gpsr
COMMANDS = [
    # findobjcat
    ("find the apple in the kitchen", "findobjcat", {"object": "apple", "room": "kitchen"}, [], {}),
    ("find the fruits in the kitchen", "findobjcat", {"category": "fruit", "room": "kitchen"}, [], {}),
    ("Robot, could you please look for some Apples in the Kitchen?", "findobjcat",
     {"object": "apple", "room": "kitchen"}, [], {}),
    ("navigate to the bedroom and locate the teddy bear", "findobjcat",
     {"room": "bedroom", "object": "teddy bear"}, [], {}),
    ("find the apple", "findobjcat", {"object": "apple"}, ["room"], {}),
    ("find the apple in the sink", "findobjcat", {"object": "apple"}, [], {"room": "sink"}),
    ("find the pasta in the kitchen", "findobjcat", {"room": "kitchen"}, [], {"object": "pasta"}),
    # findobjcatextreme
    ("tell me what's the biggest fruit on the counter", "findobjcatextreme",
     {"obj_property": "biggest", "category": "fruit", "placement": "counter"}, [], {}),
    ("find the largest apple in the bedroom", "findobjcatextreme",
     {"obj_property": "largest", "object": "apple", "room": "bedroom"}, [], {}),
    ("Please tell me which is the heaviest drink at the storage table.", "findobjcatextreme",
     {"obj_property": "heaviest", "category": "drink", "placement": "storage table"}, [], {}),
    ("find the lightest cutlery in the kitchen", "findobjcatextreme",
     {"obj_property": "lightest", "category": "cutlery", "room": "kitchen"}, [], {}),
    ("find the largest in the bedroom", "findobjcatextreme",
     {"obj_property": "largest", "room": "bedroom"}, ["object"], {}),
    ("find the largest apple in the bed", "findobjcatextreme",
     {"obj_property": "largest", "object": "apple"}, [], {"room": "bed"}),
    # findthreecatextreme
    ("tell me which are the three heaviest objects on the side table", "findthreecatextreme",
     {"obj_property": "heaviest", "placement": "side table"}, [], {}),
    ("tell me what are the three smallest snacks at the desk", "findthreecatextreme",
     {"obj_property": "smallest", "category": "snack", "placement": "desk"}, [], {}),
    ("robot, locate the three lightest fruits at the counter", "findthreecatextreme",
     {"obj_property": "lightest", "category": "fruit", "placement": "counter"}, [], {}),
    ("tell me which are the three heaviest objects", "findthreecatextreme",
     {"obj_property": "heaviest"}, ["placement"], {}),
    ("tell me which are the three heaviest apples on the side table", "findthreecatextreme",
     {"obj_property": "heaviest", "placement": "side table"}, [], {"category": "apples"}),
    # find_threecat
    ("find three drinks in the kitchen", "find_threecat", {"category": "drink", "room": "kitchen"},
     [], {}),
    ("search for three Toys in the bedroom!", "find_threecat",
     {"category": "toy", "room": "bedroom"}, [], {}),
    ("find three drinks", "find_threecat", {"category": "drink"}, ["room"], {}),
    ("find three drinks in the couch", "find_threecat", {"category": "drink"}, [], {"room": "couch"}),
    # count_objcat
    ("tell me how many fruits there are on the side table", "count_objcat",
     {"category": "fruit", "placement": "side table"}, [], {}),
    ("how many apples are there on the counter?", "count_objcat",
     {"object": "apple", "placement": "counter"}, [], {}),
    ("count the spoons at the dining table", "count_objcat",
     {"object": "spoon", "placement": "dining table"}, [], {}),
    ("tell me how many fruits there are", "count_objcat", {"category": "fruit"}, ["placement"], {}),
    ("tell me how many fruits there are on the coat rack", "count_objcat", {"category": "fruit"},
     [], {"placement": "coat rack"}),
    # nameperson
    ("tell me the name of the person at the entrance", "nameperson", {"beacon": "entrance"}, [], {}),
    ("tell me the name of the person in the living room", "nameperson", {"room": "living room"},
     [], {}),
    ("Robot, tell me who is the person at the couch", "nameperson", {"beacon": "couch"}, [], {}),
    ("tell me the name of the person", "nameperson", {}, ["beacon"], {}),
    ("tell me the name of the person at the fridge", "nameperson", {}, [], {"beacon": "fridge"}),
    # ngpperson
    ("tell me the gender of the person in the bedroom", "ngpperson",
     {"person_attr": "gender", "room": "bedroom"}, [], {}),
    ("tell me the pose of the person at the desk", "ngpperson",
     {"person_attr": "pose", "beacon": "desk"}, [], {}),
    ("could you tell me the posture of the person in the kitchen", "ngpperson",
     {"person_attr": "pose", "room": "kitchen"}, [], {}),
    ("tell me the gender of the person", "ngpperson", {"person_attr": "gender"}, ["beacon"], {}),
    ("tell me the gender of the person in the garage", "ngpperson", {"person_attr": "gender"},
     [], {"room": "garage"}),
    ("tell me the height of the person in the bedroom", "ngpperson", {"room": "bedroom"},
     [], {"person_attr": "height"}),
    # countgp
    ("tell me how many people in the dining room are boys", "countgp",
     {"room": "dining room", "gender": "male"}, [], {}),
    ("tell me how many people in the dining room are sitting", "countgp",
     {"room": "dining room", "pose": "sitting"}, [], {}),
    ("How many people are lying down in the bedroom?", "countgp",
     {"pose": "lying", "room": "bedroom"}, [], {}),
    ("how many people in the kitchen are women", "countgp", {"room": "kitchen", "gender": "female"},
     [], {}),
    ("tell me how many boys are there in the bedroom", "countgp",
     {"gender": "male", "room": "bedroom"}, [], {}),
    ("tell me how many people in the dining room are", "countgp", {"room": "dining room"},
     ["gender"], {}),
    ("tell me how many people in the dining room are dancing", "countgp",
     {"room": "dining room"}, [], {"gender": "dancing"}),
    # find_person_attr
    ("find a waving person in the corridor", "find_person_attr",
     {"gesture": "waving", "room": "corridor"}, [], {}),
    ("look for a person raising their left arm in the kitchen", "find_person_attr",
     {"gesture": "raising their left arm", "room": "kitchen"}, [], {}),
    ("find a sitting person in the bedroom", "find_person_attr",
     {"pose": "sitting", "room": "bedroom"}, [], {}),
    ("locate a female person in the bathroom", "find_person_attr",
     {"gender": "female", "room": "bathroom"}, [], {}),
    ("find a waving person", "find_person_attr", {"gesture": "waving"}, ["room"], {}),
    ("find a person in the corridor", "find_person_attr", {"room": "corridor"}, ["gesture"], {}),
    ("find a jumping person in the corridor", "find_person_attr", {"room": "corridor"}, [],
     {"gesture": "jumping"}),
    # talk_nameplace
    ("say what day is today to charlie at the couch", "talk_nameplace",
     {"talk": "what day is today", "name": "charlie", "beacon": "couch"}, [], {}),
    ("tell Robin at the desk a joke", "talk_nameplace",
     {"name": "robin", "beacon": "desk", "talk": "a joke"}, [], {}),
    ("go to the bookcase, meet john and tell him the time", "talk_nameplace",
     {"beacon": "bookcase", "name": "john", "talk": "the time"}, [], {}),
    ("say the time to charlie", "talk_nameplace", {"talk": "the time", "name": "charlie"},
     ["beacon"], {}),
    ("say the weather to charlie at the couch", "talk_nameplace",
     {"name": "charlie", "beacon": "couch"}, [], {"talk": "weather"}),
    ("say howdy to charlie at the couch", "talk_nameplace",
     {"name": "charlie", "beacon": "couch"}, [], {"talk": "howdy"}),
    ("say the time to zorro at the couch", "talk_nameplace",
     {"talk": "the time", "beacon": "couch"}, [], {"name": "zorro"}),
    # talkggpplace
    ("navigate to the living room, find a waving person and say what day is today", "talkggpplace",
     {"room": "living room", "gesture": "waving", "talk": "what day is today"}, [], {}),
    ("Go to the kitchen then look for a sitting person and tell them something about yourself.",
     "talkggpplace", {"room": "kitchen", "pose": "sitting", "talk": "something about yourself"},
     [], {}),
    ("navigate to the living room, find a person and say the time", "talkggpplace",
     {"room": "living room", "talk": "the time"}, ["gesture"], {}),
    ("navigate to the sink, find a waving person and say the time", "talkggpplace",
     {"gesture": "waving", "talk": "the time"}, [], {"room": "sink"}),
    # retrieveobj
    ("bring me the orange", "retrieveobj", {"object": "orange"}, [], {}),
    ("Could you please give me a coke?", "retrieveobj", {"object": "coke"}, [], {}),
    ("get me some chips", "retrieveobj", {"object": "chips"}, [], {}),
    ("bring me the", "retrieveobj", {}, ["object"], {}),
    ("bring me the fruit", "retrieveobj", {}, [], {"object": "fruit"}),
    ("bring me the pasta", "retrieveobj", {}, [], {"object": "pasta"}),
    # retrieveobjfrom
    ("bring me the orange from the counter", "retrieveobjfrom",
     {"object": "orange", "placement": "counter"}, [], {}),
    ("go to the counter, take the orange and bring it to me", "retrieveobjfrom",
     {"placement": "counter", "object": "orange"}, [], {}),
    ("bring me the orange from the", "retrieveobjfrom", {"object": "orange"}, ["placement"], {}),
    ("bring me the orange from the kitchen", "retrieveobjfrom", {"object": "orange"}, [],
     {"placement": "kitchen"}),
    # deliverobjfrom
    ("go to the dining table, find the crackers and bring them to charlie at the sink",
     "deliverobjfrom", {"placement": "dining table", "object": "crackers", "name": "charlie",
                        "beacon": "sink"}, [], {}),
    ("navigate to the counter locate the paprika and deliver it to robin at the desk",
     "deliverobjfrom", {"placement": "counter", "object": "paprika", "name": "robin",
                        "beacon": "desk"}, [], {}),
    ("bring the soap from the cabinet to mary at the bed", "deliverobjfrom",
     {"object": "soap", "placement": "cabinet", "name": "mary", "beacon": "bed"}, [], {}),
    ("go to the dining table, find the crackers and bring them to charlie", "deliverobjfrom",
     {"placement": "dining table", "object": "crackers", "name": "charlie"}, ["beacon"], {}),
    ("go to the dining table, find the crackers and bring them to charlie at the fridge",
     "deliverobjfrom", {"placement": "dining table", "object": "crackers", "name": "charlie"},
     [], {"beacon": "fridge"}),
    # deliverobjname
    ("deliver the fork to robin at the desk", "deliverobjname",
     {"object": "fork", "name": "robin", "beacon": "desk"}, [], {}),
    ("Please, hand a spoon to William at the couch.", "deliverobjname",
     {"object": "spoon", "name": "william", "beacon": "couch"}, [], {}),
    ("deliver the fork to robin", "deliverobjname", {"object": "fork", "name": "robin"},
     ["beacon"], {}),
    ("deliver the fork to bob at the desk", "deliverobjname", {"object": "fork", "beacon": "desk"},
     [], {"name": "bob"}),
    # deliverobjgesture
    ("deliver the fork to the person raising their right arm in the corridor",
     "deliverobjgesture", {"object": "fork", "gesture": "raising their right arm",
                           "room": "corridor"}, [], {}),
    ("bring the ball to the waving person in the living room", "deliverobjgesture",
     {"object": "ball", "gesture": "waving", "room": "living room"}, [], {}),
    ("deliver the fork to the person in the corridor", "deliverobjgesture",
     {"object": "fork", "room": "corridor"}, ["gesture"], {}),
    ("deliver the fork to the person raising their right arm in the desk", "deliverobjgesture",
     {"object": "fork", "gesture": "raising their right arm"}, [], {"room": "desk"}),
    # placeobj
    ("take this object and put it on the storage table", "placeobj",
     {"destination": "storage table"}, [], {}),
    ("place this object on the nightstand", "placeobj", {"destination": "nightstand"}, [], {}),
    ("take this object and put it", "placeobj", {}, ["destination"], {}),
    ("put this object on the entrance", "placeobj", {}, [], {"destination": "entrance"}),
    # takeplaceobj
    ("pick up the grape juice and place it on the storage table", "takeplaceobj",
     {"object": "grape juice", "destination": "storage table"}, [], {}),
    ("take the coke from the counter to the dining table", "takeplaceobj",
     {"object": "coke", "placement": "counter", "destination": "dining table"}, [], {}),
    ("grasp the towel from the cabinet and leave it on the bed", "takeplaceobj",
     {"object": "towel", "placement": "cabinet", "destination": "bed"}, [], {}),
    ("put the cups on the sink", "takeplaceobj", {"object": "cup", "destination": "sink"}, [], {}),
    ("take the apple to the couch", "takeplaceobj", {"object": "apple", "destination": "couch"},
     [], {}),
    ("pick up the grape juice and place it", "takeplaceobj", {"object": "grape juice"},
     ["destination"], {}),
    ("pick up the grape juice and place it on the living room", "takeplaceobj",
     {"object": "grape juice"}, [], {"destination": "living room"}),
    # guide
    ("lead charlie to the bookcase, you will find them at the couch", "guide",
     {"name": "charlie", "destination": "bookcase", "beacon": "couch"}, [], {}),
    ("guide Robert from the desk to the kitchen", "guide",
     {"name": "robert", "beacon": "desk", "destination": "kitchen"}, [], {}),
    ("meet mary at the bed and escort her to the entrance", "guide",
     {"name": "mary", "beacon": "bed", "destination": "entrance"}, [], {}),
    ("lead charlie to the bookcase, you will find them at the", "guide",
     {"name": "charlie", "destination": "bookcase"}, ["beacon"], {}),
    ("lead charlie to the bookcase, you will find them at the tv stand", "guide",
     {"name": "charlie", "destination": "bookcase"}, [], {"beacon": "tv stand"}),
    # guidenothing
    ("meet charlie and guide them", "guidenothing", {"name": "charlie"}, [], {}),
    ("find Linda and accompany her", "guidenothing", {"name": "linda"}, [], {}),
    ("meet and guide them", "guidenothing", {}, ["name"], {}),
    ("meet zorro and guide him", "guidenothing", {}, [], {"name": "zorro"}),
    # guidenostart
    ("guide charlie to the bookcase", "guidenostart", {"name": "charlie", "destination": "bookcase"},
     [], {}),
    ("meet james and lead him to the kitchen", "guidenostart",
     {"name": "james", "destination": "kitchen"}, [], {}),
    ("guide charlie to the", "guidenostart", {"name": "charlie"}, ["destination"], {}),
    ("guide charlie to the apple", "guidenostart", {"name": "charlie"}, [], {"destination": "apple"}),
    # guidenoend
    ("meet charlie at the couch and guide them", "guidenoend", {"name": "charlie", "beacon": "couch"},
     [], {}),
    ("guide mary from the entrance", "guidenoend", {"name": "mary", "beacon": "entrance"}, [], {}),
    ("meet charlie at the and guide them", "guidenoend", {"name": "charlie"}, ["beacon"], {}),
    ("meet charlie at the garden and guide them", "guidenoend", {"name": "charlie"}, [],
     {"beacon": "garden"}),
    # follow
    ("follow robert from the bed to the corridor", "follow",
     {"name": "robert", "beacon": "bed", "destination": "corridor"}, [], {}),
    ("meet robert at the bed and follow him", "follow", {"name": "robert", "beacon": "bed"}, [], {}),
    ("meet robert at the bed and follow him to the kitchen", "follow",
     {"name": "robert", "beacon": "bed", "destination": "kitchen"}, [], {}),
    ("follow robert from the", "follow", {"name": "robert"}, ["beacon"], {}),
    ("follow robert from the bed to the spoon", "follow", {"name": "robert", "beacon": "bed"}, [],
     {"destination": "spoon"}),
]

# forms a team member says that the first grammar missed (one row each)
COMMANDS += [
    ("tell me the biggest fruit on the counter", "findobjcatextreme",
     {"obj_property": "biggest", "category": "fruit", "placement": "counter"}, [], {}),
    ("What is the smallest drink in the kitchen?", "findobjcatextreme",
     {"obj_property": "smallest", "category": "drink", "room": "kitchen"}, [], {}),
    ("how many apples are on the counter", "count_objcat",
     {"object": "apple", "placement": "counter"}, [], {}),
    ("what's the name of the person at the entrance", "nameperson", {"beacon": "entrance"},
     [], {}),
    ("who is the person in the kitchen", "nameperson", {"room": "kitchen"}, [], {}),
    ("tell me the name of the person on the couch", "nameperson", {"beacon": "couch"}, [], {}),
    ("say the time to charlie next to the couch", "talk_nameplace",
     {"talk": "the time", "name": "charlie", "beacon": "couch"}, [], {}),
    ("deliver the fork to robin near the desk", "deliverobjname",
     {"object": "fork", "name": "robin", "beacon": "desk"}, [], {}),
    ("fetch the orange", "retrieveobj", {"object": "orange"}, [], {}),
    ("take the orange from the counter and bring it to me", "retrieveobjfrom",
     {"object": "orange", "placement": "counter"}, [], {}),
    ("guide charlie", "guidenothing", {"name": "charlie"}, [], {}),
    ("follow robert", "follow", {"name": "robert"}, ["beacon"], {}),
    ("follow robert to the corridor", "follow", {"name": "robert", "destination": "corridor"},
     ["beacon"], {}),
    ("please robot, bring me the orange", "retrieveobj", {"object": "orange"}, [], {}),
    ("OK robot: bring me the orange, thank you", "retrieveobj", {"object": "orange"},
     [], {}),
    ("bring me the orange please robot", "retrieveobj", {"object": "orange"}, [], {}),
    # "on/at the X" where the form wants a room: the frame, with the place unexpected as room
    ("find the apple on the counter", "findobjcat", {"object": "apple"}, [], {"room": "counter"}),
    ("find a waving person at the couch", "find_person_attr", {"gesture": "waving"}, [],
     {"room": "couch"}),
]

DIALOGUE = [
    ("names", "hi, I am robin", "name", {"name": "robin"}, [], {}),
    ("yesno", "okay", "yes", {}, [], {}),
    ("yesno", "ok robot, yes", "yes", {}, [], {}),
    ("names", "Hello! My name's Charlie.", "name", {"name": "charlie"}, [], {}),
    ("names", "good morning, call me bob", "name", {}, [], {"name": "bob"}),
    ("questions", "do you know which room has the bookcase", "question",
     {"question": "Which room has the bookcase?", "answer": "The bookcase is in the living room."},
     [], {}),
    ("yesno", "yes", "yes", {}, [], {}),
    ("yesno", "Yeah!", "yes", {}, [], {}),
    ("yesno", "of course", "yes", {}, [], {}),
    ("yesno", "sure, please", "yes", {}, [], {}),
    ("yesno", "no", "no", {}, [], {}),
    ("yesno", "Nope.", "no", {}, [], {}),
    ("yesno", "no way", "no", {}, [], {}),
    ("yesno", "I won't", "no", {}, [], {}),
    ("names", "my name is Charlie", "name", {"name": "charlie"}, [], {}),
    ("names", "I am Robin.", "name", {"name": "robin"}, [], {}),
    ("names", "call me john", "name", {"name": "john"}, [], {}),
    ("names", "Mary", "name", {"name": "mary"}, [], {}),
    ("names", "I am Zorro", "name", {}, [], {"name": "zorro"}),
    ("names", "my name is", "name", {}, ["name"], {}),
    ("questions", "how many legs does a spider have", "question",
     {"question": "How many legs does a spider have?", "answer": "A spider has eight legs."}, [], {}),
    ("questions", "Robot, WHO WROTE THE PLAY HAMLET?", "question",
     {"question": "Who wrote the play Hamlet?", "answer": "William Shakespeare wrote Hamlet."},
     [], {}),
]

NOTHING = [
    ("gpsr", ""), ("gpsr", "   "), ("gpsr", "hello there"), ("gpsr", "what is the capital of france"),
    ("gpsr", "yes"), ("gpsr", "the the the"), ("gpsr", "find " * 200), ("yesno", "banana"),
    ("yesno", "bring me the orange"), ("names", "apple"), ("questions", "what is your favourite colour"),
    ("questions", "bring me the orange"),
]


def _check(parser, frameset, text, frame, parameters, missing, unexpected):
    got = parser.parse(text, frameset)
    assert (got.frame, got.parameters, list(got.missing), got.unexpected) == (
        frame, parameters, missing, unexpected), text
    assert got.raw == text
    assert got.incomplete == bool(missing or unexpected)
    assert contract_problems(got) == []


@pytest.mark.parametrize("case", COMMANDS, ids=lambda c: c[0][:60])
def test_command(parser, case):
    _check(parser, "gpsr", *case)


@pytest.mark.parametrize("case", DIALOGUE, ids=lambda c: f"{c[0]}:{c[1]}")
def test_dialogue(parser, case):
    _check(parser, *case)


@pytest.mark.parametrize("case", NOTHING, ids=lambda c: f"{c[0]}:{c[1][:30]}")
def test_nothing_matched_gives_the_null_frame(parser, case):
    frameset, text = case
    got = parser.parse(text, frameset)
    assert got.frame is None and got.raw == text
    assert not (got.parameters or got.missing or got.unexpected or got.incomplete)


def test_every_frame_has_complete_missing_and_unexpected_cases():
    cases: dict[str, set[str]] = {}
    for _text, frame, _params, missing, unexpected in COMMANDS:
        kind = "missing" if missing else "unexpected" if unexpected else "complete"
        cases.setdefault(frame, set()).add(kind)
    assert set(cases) == set(FRAMESETS["gpsr"])
    assert all(kinds == {"complete", "missing", "unexpected"} for kinds in cases.values()), cases
    counts = {frame: sum(1 for c in COMMANDS if c[1] == frame and not c[3] and not c[4])
              for frame in cases}
    assert all(n >= 2 for n in counts.values()), counts  # a form and at least one paraphrase


def test_grammar_frames_are_the_contract(parser):
    for frameset, frames in FRAMESETS.items():
        assert parser.grammar.frames(frameset) == list(frames)
    assert set(CONTRACTS) == {f for frames in FRAMESETS.values() for f in frames}


def test_every_slot_reports_under_a_contract_key(parser):
    from taig_interfaces_py.messages import FRAME_PARAMETER_KEYS

    keys = {meaning.key for meaning in parser.grammar.slot_rules.values()}
    assert keys <= FRAME_PARAMETER_KEYS


def test_thesis_examples(parser):
    f = parser.parse("find the largest apple in the bedroom")
    assert (f.frame, f.parameters, f.incomplete) == (
        "findobjcatextreme", {"obj_property": "largest", "object": "apple", "room": "bedroom"},
        False)
    f = parser.parse("find the largest apple in the bed")
    assert (f.frame, f.parameters, f.unexpected, f.incomplete) == (
        "findobjcatextreme", {"obj_property": "largest", "object": "apple"}, {"room": "bed"}, True)
    f = parser.parse("bring me the")
    assert (f.frame, f.missing, f.incomplete) == ("retrieveobj", ("object",), True)


def test_unknown_frameset_is_an_error(parser):
    with pytest.raises(ValueError, match="unknown frameset 'gossip'"):
        parser.parse("yes", "gossip")


def test_parsing_is_deterministic(arena, parser):
    from sim_robots.tasks.gpsr.language import FrameParser

    other = FrameParser(arena)
    for text, *_ in COMMANDS:
        assert other.parse(text) == parser.parse(text) == parser.parse(text)


FIGURE_4_3 = [
    ("navigate to the living room find a waving person and say what day is today", "talkggpplace"),
    ("tell me the gender of the person at the entrance", "ngpperson"),
    ("tell me the name of the person in the living room", "nameperson"),
    ("tell me how many people in the dining room are boys", "countgp"),
    ("find the lightest cutlery in the kitchen", "findobjcatextreme"),
    ("tell me how many fruits there are on the side table", "count_objcat"),
    ("pick up the grape juice and place it on the storage table", "takeplaceobj"),
    ("bring me the orange", "retrieveobj"),
    ("deliver the fork to the person raising their right arm in the corridor", "deliverobjgesture"),
    ("navigate to the counter locate the paprika and deliver it to robin at the desk",
     "deliverobjfrom"),
    ("follow robert from the bed to the corridor", "follow"),
    ("lead charlie to the bookcase you will find them at the couch", "guide"),
    ("go to the dining table find the crackers and bring it to Charlie at the sink",
     "deliverobjfrom"),  # section 4.2.4
]


@pytest.mark.parametrize(("text", "frame"), FIGURE_4_3, ids=lambda v: str(v)[:50])
def test_the_thesis_commands_are_complete_frames(parser, text, frame):
    got = parser.parse(text)
    assert (got.frame, got.incomplete) == (frame, False), got
