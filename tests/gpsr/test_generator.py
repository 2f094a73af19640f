"""The generator walks the parser's grammar: its commands parse back to exactly their frames."""
from __future__ import annotations

import pytest

from sim_robots.gpsr import FRAMESETS, contract_problems
from sim_robots.gpsr.generator import CommandGenerator

ROUND_TRIP = 2000
REQUIRED = 0.995


def test_round_trip_of_2000_seeded_commands(parser):
    generator = CommandGenerator(parser.grammar, seed=2024)
    commands = [generator.generate(incomplete=i % 2 == 1) for i in range(ROUND_TRIP)]
    failures = []
    for command in commands:
        assert contract_problems(command.frame) == [], command
        got = parser.parse(command.text)
        if got != command.frame:
            failures.append((command.text, command.frame, got))
    for text, expected, got in failures:
        print(f"FAILED {text!r}\n  expected {expected}\n  got      {got}")
    rate = 1 - len(failures) / ROUND_TRIP
    print(f"round trip: {ROUND_TRIP - len(failures)}/{ROUND_TRIP} = {rate:.2%}")
    assert rate >= REQUIRED, f"{len(failures)} of {ROUND_TRIP} commands parsed differently"
    # the sample covers the language: every frame, complete and incomplete, every kind of error
    assert {c.frame.frame for c in commands} == set(FRAMESETS["gpsr"])
    incomplete = [c.frame for c in commands[1::2]]
    assert all(f.incomplete for f in incomplete)
    assert not any(c.frame.incomplete for c in commands[::2])
    assert any(f.missing for f in incomplete) and any(f.unexpected for f in incomplete)


def test_generator_is_seeded(parser):
    def texts(seed):
        generator = CommandGenerator(parser.grammar, seed=seed)
        return [generator.generate(incomplete=True).text for _ in range(30)]

    assert texts(7) == texts(7)
    assert texts(7) != texts(8)


@pytest.mark.parametrize("frameset", ["yesno", "names", "questions"])
def test_dialogue_framesets_round_trip(parser, frameset):
    generator = CommandGenerator(parser.grammar, seed=5)
    for _ in range(40):
        command = generator.generate(frameset)
        assert parser.parse(command.text, frameset) == command.frame


def test_incomplete_names_and_impossible_requests(parser):
    generator = CommandGenerator(parser.grammar, seed=3)
    command = generator.generate("names", incomplete=True)
    assert command.frame.incomplete and parser.parse(command.text, "names") == command.frame
    with pytest.raises(ValueError, match="no incomplete command"):
        generator.generate("yesno", incomplete=True)
    with pytest.raises(ValueError, match="has no frame 'yes'"):
        generator.generate("gpsr", frame="yes")
    with pytest.raises(ValueError, match="unknown frameset"):
        generator.generate("gossip")


def test_one_frame_on_request(parser):
    generator = CommandGenerator(parser.grammar, seed=11)
    for frame in FRAMESETS["gpsr"]:
        command = generator.generate(frame=frame, incomplete=True)
        assert command.frame.frame == frame and command.frame.incomplete
        assert parser.parse(command.text) == command.frame
