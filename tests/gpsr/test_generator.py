"""The generator walks the parser's grammar: its commands parse back to exactly their frames."""
from __future__ import annotations

import re

import pytest

from sim_robots.tasks.gpsr.language import FRAMESETS, contract_problems, normalise
from sim_robots.tasks.gpsr.language.generator import CommandGenerator, indefinite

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


@pytest.fixture(scope="module")
def sample(parser):
    generator = CommandGenerator(parser.grammar, seed=99)
    return [generator.generate(incomplete=i % 3 == 2) for i in range(600)]


def _article_before(text: str, phrase: str) -> str | None:
    m = re.search(rf"\b(the|a|an|some) {re.escape(phrase)}\b", text)
    return m.group(1) if m else None


def test_articles_agree_with_the_next_word(parser, sample):
    texts = [normalise(c.text) for c in sample]
    for text in texts:
        assert not re.search(r"\ba [aeiou]", text), text            # "a apple"
        assert not re.search(r"\ban [^aeiou]", text), text          # "an kitchen"
        assert not re.search(r"\b(the|a|an|some)$", text), text      # "spot an" (empty slot)
        assert not re.search(r"\b(the|a|an|some) (the|a|an|some|in|on|at|to|and|then)\b",
                             text), text
    vocabulary = parser.grammar.vocabulary
    complete = [normalise(c.text) for c in sample if not c.frame.incomplete]
    for cls in ("name", "talk"):  # proper names and phrases with their own article take none
        for phrase in vocabulary.classes[cls]:
            assert not any(_article_before(t, phrase) for t in complete), phrase
    rooms = [p for p in vocabulary.classes["room"] if any(f" {p}" in t for t in texts)]
    assert rooms and all(_article_before(t, p) in (None, "the") for t in texts for p in rooms)
    # both kinds of indefinite article are said, each where it belongs
    assert any(" an " in t for t in texts) and any(" a " in t for t in texts)


def test_number_and_pronouns_agree(parser, sample):
    vocabulary = parser.grammar.vocabulary
    plurals = set(vocabulary.plural_of["category"].values())
    singular = set(vocabulary.plural_of["category"]) - plurals
    checked = []
    for command in sample:
        text = normalise(command.text)
        for cue in ("three", "many") if not command.frame.incomplete else ():
            for word in singular:  # "three drinks", never "three drink"
                assert not re.search(rf"\b{cue} (\w+ )?{word}\b", text), text
        value = command.frame.parameters.get("name")
        genders = parser.arena.names.get(value.title()) if value else None
        pronoun = re.search(r"\b(him|her|them)\b", text)
        if command.frame.frame == "guidenothing" and genders and pronoun:
            checked.append(text)
            assert pronoun.group(1) == ({"male": "him", "female": "her"}[next(iter(genders))]
                                        if len(genders) == 1 else "them"), text
    assert len(checked) >= 5
    said = " ".join(normalise(c.text) for c in sample)
    assert " it " in said and " them " in said


def test_politeness_is_said_once(sample):
    asking = r"(could you|can you|would you|will you|i want you to|i need you to)"
    for command in sample:
        text = normalise(command.text)
        assert not re.search(rf"{asking} (\w+ )?{asking}", text), text
        assert not re.search(r"\b(please|kindly) (please|kindly)\b", text), text


def test_indefinite_article_by_sound():
    assert [indefinite(w) for w in ("apple", "fork", "hour", "unit", "umbrella", "orange",
                                    "european", "one", "item")] == \
        ["an", "a", "an", "a", "an", "an", "a", "a", "an"]
