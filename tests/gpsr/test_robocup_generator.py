"""The generator of the current RoboCup@Home set: its commands (chained ones included) parse back
to exactly their frames, in both arena formats; the thesis set's output is what it was."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from sim_robots.tasks.gpsr.language import FRAMESETS, FrameParser, contract_problems, load_arena
from sim_robots.tasks.gpsr.language.arena import default_lists_dir
from sim_robots.tasks.gpsr.language.frames import Sequence
from sim_robots.tasks.gpsr.language.generator import CommandGenerator

FIXTURES = Path(__file__).with_name("fixtures")
ROUND_TRIP = 300


@pytest.fixture(scope="module")
def md_parser():
    return FrameParser(load_arena(default_lists_dir() / "arena_md"))


@pytest.fixture(scope="module")
def cottage_parser():
    return FrameParser(load_arena(FIXTURES / "cottage_md"))


def _frames_of(command):
    return [s.frame for s in command.steps] if isinstance(command, Sequence) else [command.frame]


@pytest.mark.parametrize("which", ["xml", "md", "cottage"])
def test_round_trip_of_the_current_set(request, which):
    parser = request.getfixturevalue({"xml": "parser", "md": "md_parser",
                                      "cottage": "cottage_parser"}[which])
    generator = CommandGenerator(parser.grammar, seed=23)
    commands = [generator.generate("robocup", incomplete=i % 3 == 2) for i in range(ROUND_TRIP)]
    failures = []
    for command in commands:
        assert contract_problems(command.frame) == [], command
        got = parser.parse(command.text, "robocup")
        if got != command.frame:
            failures.append((command.text, command.frame, got))
    for text, expected, got in failures:
        print(f"FAILED {text!r}\n  expected {expected}\n  got      {got}")
    assert not failures, f"{len(failures)} of {ROUND_TRIP} commands parsed differently"
    complete = [c for i, c in enumerate(commands) if i % 3 != 2]
    assert not any(c.frame.incomplete for c in complete)
    assert all(c.frame.incomplete for c in commands[2::3])
    # the sample covers the set: every frame, and chains as often as the official mix
    assert {f for c in complete for f in _frames_of(c.frame)} == set(FRAMESETS["robocup"])
    chained = sum(isinstance(c.frame, Sequence) for c in commands)
    assert 0.4 * ROUND_TRIP <= chained <= 0.8 * ROUND_TRIP


def test_complete_current_commands_are_heard_by_gpsr(parser):
    """The task side parses in the gpsr frameset: every complete current command is a complete
    command there too (a thesis frame where the thesis set has the same command)."""
    generator = CommandGenerator(parser.grammar, seed=5)
    for _ in range(200):
        command = generator.generate("robocup")
        got = parser.parse(command.text)
        assert got.frame is not None and not got.incomplete, command.text
        assert got == command.frame or got.frame in FRAMESETS["gpsr"], command.text


def test_chained_text_agrees(parser):
    generator = CommandGenerator(parser.grammar, seed=8)
    commands = [generator.generate("robocup") for _ in range(300)]
    checked = 0
    for command in commands:
        text = command.text.lower()
        assert not re.search(r"\ba [aeiou]", text), text
        if not isinstance(command.frame, Sequence):
            continue
        name = command.frame.steps[0].parameters.get("name")
        genders = parser.arena.names.get(name.title()) if name else None
        pronoun = re.search(r"\b(follow|guide|escort|lead|take) (him|her|them)\b", text)
        if genders and pronoun:
            checked += 1
            expected = {"male": "him", "female": "her"}[next(iter(genders))] \
                if len(genders) == 1 else "them"
            assert pronoun.group(2) == expected, text
        objects = [s for s in command.frame.steps if "object" in s.parameters]
        if len(objects) > 1:  # "it" for one thing, "them" for a plural
            assert re.search(r"\b(it|them)\b", text), text
    assert checked >= 5
    said = " ".join(c.text.lower() for c in commands)
    assert all(w in said for w in (" then ", " it ", " wearing ", " persons ", " person "))


def test_the_thesis_set_is_generated_as_before(parser):
    """Benchmarks compare against this output: seed 2024, 150 complete and 150 incomplete
    commands, as the generator made them before the current set existed."""
    lines = (FIXTURES / "thesis_seed2024.jsonl").read_text(encoding="utf-8").splitlines()
    complete = CommandGenerator(parser.grammar, seed=2024)
    incomplete = CommandGenerator(parser.grammar, seed=2024)
    made = [complete.generate().to_json() for _ in range(150)]
    made += [incomplete.generate(incomplete=True).to_json() for _ in range(150)]
    assert made == [json.loads(line) for line in lines]
