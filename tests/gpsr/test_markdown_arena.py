"""Arenas in the current competition data layout (names/names.md, maps/*.md, objects/objects.md):
the shipped one describes the same house as the XML default; a second one of our own changes
what is understood with no code change; bad files are refused in one sentence naming the entry."""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from sim_robots.tasks.gpsr.language import ArenaError, FrameParser, load_arena
from sim_robots.tasks.gpsr.language.arena import MD_FILES, default_lists_dir

FIXTURES = Path(__file__).with_name("fixtures")
MD_DEFAULT = default_lists_dir() / "arena_md"


def test_the_shipped_markdown_arena_is_the_default_house(arena):
    md = load_arena(MD_DEFAULT)
    assert (md.layout, arena.layout) == ("md", "xml")
    assert md.rooms == arena.rooms
    assert [(loc.name, loc.room, loc.placement) for loc in md.locations] == \
        [(loc.name, loc.room, loc.placement) for loc in arena.locations]
    assert all(loc.beacon for loc in md.locations)  # the layout has no beacon flag
    assert [(c.name, c.default_location, c.room, c.objects) for c in md.categories] == \
        [(c.name, c.default_location, c.room, c.objects) for c in arena.categories]
    assert md.names == arena.names
    assert (md.gestures, md.questions) == (arena.gestures, arena.questions)
    assert md.categories[4].plural == "cleaning supplies"  # the heading's plural, spaces for _


def test_a_second_arena_of_our_own(cottage=FIXTURES / "cottage_md"):
    arena = load_arena(cottage)
    assert arena.rooms == ("hall", "study", "kitchenette", "lounge", "loft")
    assert [loc.name for loc in arena.locations if loc.placement] == [
        "shoe rack", "writing desk", "pantry shelf", "stove", "sofa", "low table", "futon"]
    assert arena.location("writing desk").room == "study"
    assert [(c.name, c.default_location) for c in arena.categories] == [
        ("stationery", "writing desk"), ("grocery", "pantry shelf"), ("sweet", "low table"),
        ("pillow", "futon")]
    assert arena.names["Alex"] == frozenset()      # no gender column value: no gender
    assert list(arena.names).count("Sophie") == 1  # listed twice, as official files do
    parser = FrameParser(arena)
    command = parser.parse("Robot, please take the glue stick from the writing desk and put "
                           "it on the futon", "robocup")
    assert [(s.frame, s.parameters) for s in command.steps] == [
        ("take_obj", {"object": "glue stick", "placement": "writing desk"}),
        ("place_obj", {"object": "glue stick", "destination": "futon"})]
    f = parser.parse("tell me how many groceries there are on the pantry shelf", "robocup")
    assert (f.frame, f.parameters) == ("count_obj", {"category": "grocery",
                                                     "placement": "pantry shelf"})
    f = parser.parse("bring me the rice from the stove")  # a thesis command in the new house
    assert (f.frame, f.parameters) == ("retrieveobjfrom", {"object": "rice", "placement": "stove"})
    f = parser.parse("bring me the apple from the counter")  # the default house's words
    assert f.unexpected == {"object": "apple", "placement": "counter"}


def test_official_files_without_our_columns_load(tmp_path):
    """The competition's own files (no gender, no room column, unused numbers, a name listed
    twice, a category with no location) are read; what they do not say stays empty."""
    directory = shutil.copytree(FIXTURES / "cottage_md", tmp_path / "official")
    (directory / "names/names.md").write_text(
        "## Names\n| Names | \n| ------------ | \n| Sophie         | \n| Noah | \n| Sophie |\n")
    (directory / "maps/location_names.md").write_text(
        "## Locations\n| Number | Name  | Object Category\n| ------------ | ----------- | "
        "----------- |\n| 1 | writing desk (p) | stationery |\n| 2 | - |\n| 3 | futon (p) |\n"
        "| 4 | armchair |\n\n(p) indicated whether objects can be placed at the location\n")
    arena = load_arena(directory)
    assert arena.names == {"Sophie": frozenset(), "Noah": frozenset()}
    assert [(loc.name, loc.room, loc.placement) for loc in arena.locations] == [
        ("writing desk", "", True), ("futon", "", True), ("armchair", "", False)]
    assert arena.categories[0].default_location == "writing desk"
    assert arena.categories[1].default_location == ""
    f = FrameParser(arena).parse("follow Noah from the armchair to the study")
    assert (f.frame, f.parameters) == ("follow", {"name": "Noah".lower(), "beacon": "armchair",
                                                  "destination": "study"})


@pytest.mark.parametrize(("file", "text", "message"), [
    ("maps/room_names.md", "## Rooms\n| Name |\n| --- |\n", "the table lists no room"),
    ("maps/room_names.md", "| Name |\n| --- |\n| hall |\n| Hall |\n",
     "line 4: the room 'Hall' is listed twice"),
    ("maps/location_names.md", "| Number | Name | Object Category | Room |\n| - | - | - | - |\n"
     "| 1 | sofa (p) | | attic |\n", "line 3: the room 'attic' of location 'sofa' is not a room "
     "of maps/room_names.md"),
    ("maps/location_names.md", "| Number | Name | Object Category |\n| - | - | - |\n"
     "| 1 | sofa (p) | toys |\n", "line 3: the object category 'toys' of location 'sofa' is not "
     "a class of objects/objects.md"),
    ("maps/location_names.md", "| Number | Name | Object Category |\n| - | - | - |\n"
     "| 1 | sofa |\n| 2 | Sofa (p) |\n", "line 4: the location 'Sofa' is listed twice"),
    ("maps/location_names.md", "| Number | Name | Object Category |\n| - | - | - |\n"
     "| 1 | loft |\n", "line 3: 'loft' is both a room and a location"),
    ("objects/objects.md", "| Objectname |\n| pencil |\n",
     "line 2: the object 'pencil' comes before any '# Class plural (singular)' heading"),
    ("objects/objects.md", "# Pens\n| pen |\n",
     "line 1: the heading '# Pens' is not of the form '# Class plural (singular)'"),
    ("objects/objects.md", "# Class pens (pen)\n| Objectname |\n|:--:|\n",
     "line 1: the category 'pen' lists no object"),
    ("objects/objects.md", "# Class pens (pen)\n| biro |\n| ink |\n# Class inks (ink)\n| nib |\n",
     "line 3: 'ink' is both a category and an object"),
    ("names/names.md", "| Names | Gender |\n| -- | -- |\n| Ann | robot |\n",
     "the name 'Ann' has gender 'robot', not one of male, female"),
    ("names/names.md", "## Names\n", "the table lists no name"),
])
def test_bad_markdown_is_named_in_one_sentence(tmp_path, file, text, message):
    directory = shutil.copytree(FIXTURES / "cottage_md", tmp_path / "arena")
    (directory / file).write_text(text, encoding="utf-8")
    with pytest.raises(ArenaError) as info:
        load_arena(directory)
    error = str(info.value)
    assert error.startswith(str(directory / file) + ": "), error
    assert message in error
    sentence = error[len(str(directory / file)) + 2:]
    sentence = re.sub(r"^line \d+: ", "", sentence)
    assert ": " not in sentence.split(" (from ")[0] and ". " not in sentence, error


def test_a_missing_markdown_file_is_named(tmp_path):
    directory = shutil.copytree(FIXTURES / "cottage_md", tmp_path / "arena")
    (directory / MD_FILES[3]).unlink()
    with pytest.raises(ArenaError, match=r"objects\.md: missing \(an arena directory of the "
                                         r"competition layout holds names/names\.md"):
        load_arena(directory)


def test_markdown_lists_can_be_the_arenas_own(tmp_path):
    directory = shutil.copytree(FIXTURES / "cottage_md", tmp_path / "arena")
    (directory / "gestures.yaml").write_text("gestures: [waving, clapping]\n")
    (directory / "clothes.yaml").write_text("colours: [teal]\nclothes: {scarf: scarves}\n")
    arena = load_arena(directory)
    assert arena.gestures == ("waving", "clapping")
    f = FrameParser(arena).parse("tell me how many people in the loft are wearing teal scarves")
    assert (f.frame, f.parameters) == ("count_people", {"room": "loft", "clothes": "teal scarf"})
    (directory / "clothes.yaml").write_text("colours: [teal]\nclothes: [scarf]\n")
    with pytest.raises(ArenaError, match="clothes.yaml: clothes must map each type of clothes "
                                         "to its plural"):
        load_arena(directory)
