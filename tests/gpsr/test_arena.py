"""Arena files: the default arena, the lists and their overrides, and every way to be wrong."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.language import ArenaError, FrameParser, load_arena
from sim_robots.tasks.gpsr.language.arena import XML_FILES, default_lists_dir, normalise
from tests.gpsr.arenas import TINY, copy_default, write_arena


def test_default_arena_has_the_size_the_issue_asks_for(arena):
    assert len(arena.rooms) == 6 and len(arena.locations) == 15
    assert len(arena.categories) == 8 and len(arena.objects) == 30
    assert len(arena.names) == 10 and len(arena.gestures) == 5 and len(arena.questions) == 10
    assert arena.names["Charlie"] == {"female", "male"}  # listed under both genders
    coat_rack = arena.location("coat rack")
    assert coat_rack is not None and not coat_rack.beacon and not coat_rack.placement
    assert all(src.parent == default_lists_dir() for src in arena.sources.values())


def test_talk_phrases_have_answers(arena):
    import datetime

    when = datetime.datetime(2026, 12, 15, 9, 30)
    assert arena.talk_phrase("what day is today").say(when) == "Today is Tuesday, December 15."
    assert arena.talk_phrase("The time").say(when) == "It is 09:30."
    assert arena.talk_phrase("a joke").say(when)
    assert arena.talk_phrase("the weather") is None


def test_normalise():
    assert normalise("  Robot, BRING me the Coke!! ") == "robot bring me the coke"
    assert normalise("what\u2019s 'this'?") == "what's this"


def test_an_arena_of_only_the_xml_files_uses_the_default_lists(tmp_path):
    arena = load_arena(write_arena(tmp_path / "tiny", TINY))
    assert arena.obj_properties == load_arena().obj_properties
    assert {src.parent for src in arena.sources.values()} == {default_lists_dir()}


def test_an_arena_list_overrides_the_default(tmp_path):
    directory = write_arena(tmp_path / "tiny", {
        **TINY, "obj_properties.yaml": "obj_properties: [shiniest, dullest]\n",
        "yesno.yaml": '"yes": ["aye"]\n"no": ["nay"]\n'})
    parser = FrameParser(load_arena(directory))
    assert parser.arena.sources["obj_properties.yaml"] == directory / "obj_properties.yaml"
    f = parser.parse("find the shiniest hammer in the garage")
    assert (f.frame, f.parameters) == (
        "findobjcatextreme", {"obj_property": "shiniest", "object": "hammer", "room": "garage"})
    assert parser.parse("find the largest hammer in the garage").unexpected == {
        "obj_property": "largest"}
    assert parser.parse("aye", "yesno").frame == "yes"
    assert parser.parse("yes", "yesno").frame is None


@pytest.mark.parametrize(("file", "text", "message"), [
    ("Locations.xml", "<rooms><room name='a'>", "Locations.xml: not well-formed XML"),
    ("Locations.xml", "<houses/>", "root element must be <rooms>, got <houses>"),
    ("Locations.xml", "<rooms><room/></rooms>", "<room> needs a non-empty attribute 'name'"),
    ("Locations.xml", "<rooms><room name='a'><location name='b' isBeacon='maybe'/></room></rooms>",
     "isBeacon must be \"true\" or \"false\""),
    ("Locations.xml", "<rooms><room name='a'><spot name='b'/></room></rooms>",
     "unexpected <spot> inside <room>"),
    ("Locations.xml", "<rooms><room name='a'/><room name='A'/></rooms>", "room 'A' is listed twice"),
    ("Locations.xml", "<rooms><room name='hall'><location name='hall'/></room></rooms>",
     "'hall' is both a room and a location"),
    ("Objects.xml", "<categories><category name='c' defaultLocation='moon' room='bedroom'>"
     "<object name='o'/></category></categories>", "defaultLocation 'moon' is not a location"),
    ("Objects.xml", "<categories><category name='c' defaultLocation='bed' room='attic'>"
     "<object name='o'/></category></categories>", "room 'attic' is not a room"),
    ("Objects.xml", "<categories><category name='apple' defaultLocation='bed' room='bedroom'>"
     "<object name='apple'/></category></categories>", "'apple' is both a category and an object"),
    ("Names.xml", "<names><name>Ann</name></names>", "needs a gender attribute"),
    ("Names.xml", "<names/>", "no <name> listed"),
    ("Names.xml", "<names><name gender='robot'>Ann</name></names>",
     "<name>Ann</name> has gender 'robot', not one of male, female"),
    ("Questions.xml", "<questions><question><q>Why?</q></question></questions>",
     "exactly one <q> and one <a>"),
    ("Gestures.xml", "<gestures><gesture name='wave'/><gesture name='Wave'/></gestures>",
     "gesture 'Wave' is listed twice"),
])
def test_bad_xml_is_named(tmp_path, file, text, message):
    directory = copy_default(tmp_path / "arena")
    (directory / file).write_text(text, encoding="utf-8")
    with pytest.raises(ArenaError, match=message.replace("(", r"\(").replace(")", r"\)")) as info:
        load_arena(directory)
    assert file in str(info.value)


@pytest.mark.parametrize("text", [
    '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]><rooms>'
    '<room name="&b;"/></rooms>',
    '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]><rooms>'
    '<room name="&x;"/></rooms>',
])
def test_entities_are_refused_not_expanded(tmp_path, text):
    directory = copy_default(tmp_path / "arena")
    (directory / "Locations.xml").write_text(text, encoding="utf-8")
    with pytest.raises(ArenaError, match="Locations.xml: refused unsafe XML"):
        load_arena(directory)


@pytest.mark.parametrize(("file", "text", "message"), [
    ("talk.yaml", "talk: [{phrase: hi}]", r"talk\[0\] must be \{phrase: text, answer: text\}"),
    ("talk.yaml", "talk: [{phrase: hi, answer: 'at {noon}'}]", "answer has a bad field"),
    ("poses.yaml", "poses: [sitting]", "poses must map each value to its phrases"),
    ("yesno.yaml", "yes: [aye]\nno: [nay]\n", "missing key 'yes' \\(quote it"),
    ("genders.yaml", "genders: {male: [man], female: [man]}", "genders phrase 'man' is listed twice"),
    ("obj_properties.yaml", "obj_properties: nope: [", "not valid YAML"),
    ("obj_properties.yaml", "- a list", "expected a mapping at the top level"),
])
def test_bad_lists_are_named(tmp_path, file, text, message):
    directory = copy_default(tmp_path / "arena")
    (directory / file).write_text(text, encoding="utf-8")
    with pytest.raises(ArenaError, match=message) as info:
        load_arena(directory)
    assert file in str(info.value)


def test_missing_directory_and_file(tmp_path):
    with pytest.raises(ArenaError, match="not an arena directory"):
        load_arena(tmp_path / "nowhere")
    directory = copy_default(tmp_path / "arena")
    (directory / XML_FILES[1]).unlink()
    with pytest.raises(ArenaError, match="Objects.xml: missing"):
        load_arena(directory)


def test_ambiguous_vocabulary_is_refused(tmp_path):
    files = dict(TINY)
    files["Gestures.xml"] = "<gestures><gesture name='sitting'/></gestures>"  # also a pose
    with pytest.raises(ArenaError, match="'sitting' is both a"):
        FrameParser(load_arena(write_arena(tmp_path / "a", files)))
