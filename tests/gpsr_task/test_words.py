"""What the robot says is grammatical: plurals from the arena's data (never a suffix on a
plural), gesture phrases agreeing with the person addressed, and each repaired thesis typo
spoken as repaired (the graphs the store serves, through the robot's own say)."""
from __future__ import annotations

import re

import pytest
import yaml

from sim_robots.tasks.gpsr.fake_world import FakeObject, FakePerson, FakeWorld
from sim_robots.tasks.gpsr.language.arena import ArenaObject
from sim_robots.tasks.gpsr.library import gpsr_memory
from sim_robots.tasks.gpsr.primitives import fill_template, say, say_with_args
from sim_robots.tasks.gpsr.store import gpsr_store, thesis_graphs_dir
from sim_robots.tasks.gpsr.words import addressed, count_words, plural, spoken
from taig_core import Executor, Outcome

MANIFEST = yaml.safe_load((thesis_graphs_dir() / "MANIFEST.yaml").read_text(encoding="utf-8"))
_PAIR = re.compile(r"``(?P<printed>.+?)'' -> ``(?P<here>.+?)''")
REPAIRS = [(e["file"], m["printed"], m["here"]) for e in MANIFEST["listings"]
           for note in e.get("repairs", ()) for m in _PAIR.finditer(note)]


# --- plurals -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name, expected", [
    ("knife", "knives"),  # the arena's plural attribute (Objects.xml), not "knifes"
    ("crackers", "crackers"), ("chips", "chips"), ("cookies", "cookies"),  # already plural
    ("drinks", "drinks"), ("cleaning supplies", "cleaning supplies"),  # plural categories
    ("cutlery", "cutlery"), ("milk", "milk"),  # uncountable
    ("cup", "cups"), ("glass", "glasses"), ("berry", "berries"), ("toy", "toys"),  # the rules
])
def test_plurals_from_the_arena_data_then_rules(arena, name, expected):
    assert plural(name, arena) == expected


def test_a_plural_the_arena_gives_wins_over_the_rules(arena):
    from dataclasses import replace
    odd = replace(arena, objects=(*arena.objects, ArenaObject("cactus", "plant", "cacti")))
    assert plural("cactus", odd) == "cacti"
    assert plural("cactus") != "cacti"  # without the data: the rule


def test_count_words_agree_with_the_number(arena):
    assert count_words(1, "knife", arena) == "1 knife"
    assert count_words(2, "knife", arena) == "2 knives"
    assert count_words(3, "crackers", arena) == "3 crackers"
    assert count_words(1, "person") == "1 person"
    assert count_words(0, "person") == "0 people"


def test_a_count_of_a_plural_object_says_no_suffix_twice(arena, parser):
    world = FakeWorld(arena, parser, place="side table", objects=[
        FakeObject("crackers", "snack", "side table"), FakeObject("chips", "snack", "side table")])
    store = gpsr_store()
    memory = gpsr_memory(world, arena, store)
    memory.last_question_frame = parser.parse("tell me how many crackers there are on the "
                                              "side table")
    from sim_robots.tasks.gpsr.library import GpsrLibrary
    result = Executor(GpsrLibrary(), memory, store, poll_period=0.005).run(
        store.load("count_objcat"))
    assert result.outcome is Outcome.COMPLETED, result.error
    spoken_text = " ".join(world.said)
    assert "crackerses" not in spoken_text and "1 crackers" in spoken_text


# --- gestures and agreement ----------------------------------------------------------------------
@pytest.mark.parametrize("phrase, to_them", [
    ("raising their left arm", "raising your left arm"),
    ("raising their right arm", "raising your right arm"),
    ("waving", "waving"),
    ("pointing to the left", "pointing to the left"),
])
def test_gesture_phrases_agree_with_the_person_addressed(phrase, to_them):
    assert addressed(phrase) == to_them
    assert fill_template("Hello! You must be %s.", [phrase]) == f"Hello! You must be {to_them}."
    # said of someone else, the phrase stays in the third person
    assert fill_template("I am looking for a person %s.", [phrase]) == \
        f"I am looking for a person {phrase}."


def test_deliver_to_a_gesture_greets_the_person_in_the_second_person(arena, parser):
    world = FakeWorld(arena, parser, place="couch", people=[
        FakePerson("Robin", "female", "couch", gesture="raising their left arm")])
    memory = gpsr_memory(world, arena)
    memory.say_args = ["raising their left arm", "coke", "living room"]
    say_with_args(memory, "Hello! You must be %s. My operator helped me bring the %s here at "
                          "the %s.")
    assert world.said[-1] == "Hello! You must be raising your left arm. My operator helped " \
        "me bring the coke here at the living room."


@pytest.mark.parametrize("filled, fixed", [
    ("Excuse me person wearing a orange shirt.", "Excuse me person wearing an orange shirt."),
    ("I have found 1 person who are sitting in the kitchen.",
     "I have found 1 person who is sitting in the kitchen."),
    ("I have found 2 people who are sitting in the kitchen.",
     "I have found 2 people who are sitting in the kitchen."),
    ("wearing a yellow shirt", "wearing a yellow shirt"),
])
def test_agreement_slips_of_filled_templates_are_fixed_when_spoken(arena, filled, fixed):
    assert spoken(filled) == fixed
    world = FakeWorld(arena)
    say(gpsr_memory(world, arena), filled)
    assert world.said == [fixed]


# --- the thesis's typos ----------------------------------------------------------------------------
def test_the_manifest_lists_the_repairs_of_issue_23():
    mine = {(f, p) for f, p, _ in REPAIRS}
    assert ("guidenoend.listing", "I did not find %s and the %s") in mine
    assert ("deliverobjname.listing", "the task is done. Thank you") in mine
    assert ("deliverobjfrom.listing", "at the %s. but I couldn't") in mine
    assert any(p == "int he" for _, p, _ in REPAIRS) and any(p == "cannto" for _, p, _ in REPAIRS)


@pytest.mark.parametrize("file, printed, here", REPAIRS, ids=[f"{f}:{p}" for f, p, _ in REPAIRS])
def test_each_repaired_typo_is_what_the_store_serves_the_robot(file, printed, here):
    graph = gpsr_store().load(file.removesuffix(".listing"))
    strings = [a for n in graph.nodes if n.pid in ("say", "say_with_args") for a in n.args
               if isinstance(a, str)]
    assert not any(printed in s for s in strings)
    assert any(here in s for s in strings)


def test_no_spoken_string_of_any_graph_keeps_a_known_typo():
    store = gpsr_store()
    typos = ("int he", "cannto", "wil lreturn", "theh ", "Iam ", "teh ", "wehre", "helpl",
             "brining", "ehlp", "Thank ou", "tha tno", "becaue", " th %s", "FOr ", ". but ",
             "%s and the %s to guide")
    for name in store.names():
        for node in store.load(name).nodes:
            if node.pid in ("say", "say_with_args"):
                for arg in node.args:
                    assert not any(t in str(arg) for t in typos), (name, arg)
