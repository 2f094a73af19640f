"""Changing the arena directory changes what is understood, with no code change."""
from __future__ import annotations

from sim_robots.tasks.gpsr.language import FrameParser, load_arena
from sim_robots.tasks.gpsr.language.generator import CommandGenerator
from tests.gpsr.arenas import TINY, write_arena


def test_a_second_tiny_arena_changes_the_vocabulary(tmp_path, parser):
    tiny = FrameParser(load_arena(write_arena(tmp_path / "tiny", TINY)))
    sentence = "bring me the spatula from the workbench"
    f = tiny.parse(sentence)
    assert (f.frame, f.parameters, f.incomplete) == (
        "retrieveobjfrom", {"object": "spatula", "placement": "workbench"}, False)
    f = parser.parse(sentence)  # the default arena has neither
    assert (f.frame, f.unexpected) == (
        "retrieveobjfrom", {"object": "spatula", "placement": "workbench"})
    f = tiny.parse("bring me the orange from the counter")  # and the tiny one lacks these
    assert f.unexpected == {"object": "orange", "placement": "counter"}
    f = tiny.parse("find a clapping person in the garden")
    assert f.parameters == {"gesture": "clapping", "room": "garden"} and not f.incomplete
    f = tiny.parse("follow zed from the car to the garden")
    assert f.parameters == {"name": "zed", "beacon": "car", "destination": "garden"}
    assert tiny.parse("put the hammer on the car").unexpected == {"destination": "car"}
    assert tiny.parse("what colour is the car", "questions").parameters == {
        "question": "What colour is the car?", "answer": "Red."}


def test_the_tiny_arena_round_trips(tmp_path):
    tiny = FrameParser(load_arena(write_arena(tmp_path / "tiny", TINY)))
    generator = CommandGenerator(tiny.grammar, seed=9)
    for i in range(200):
        command = generator.generate(incomplete=i % 2 == 1)
        assert tiny.parse(command.text) == command.frame, command.text
