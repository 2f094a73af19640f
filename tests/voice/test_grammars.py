"""The generated grammars: GPSR per frameset from the parser's Lark grammar and the arena, the
dialogue from the Builder Phrases and the library's match patterns, and a new arena word heard
with no code change."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.language.arena import load_arena
from sim_robots.tasks.gpsr.language.generator import CommandGenerator
from sim_robots.tasks.gpsr.language.grammar import CommandGrammar
from sim_robots.tasks.gpsr.language.speech_grammar import gpsr_grammars
from taig_interfaces_py import LibraryDescription, PrimitiveDescription
from taig_ros.voice import GrammarContext, GrammarError, SpeechGrammar, words_of
from taig_ros.voice.dialogue import dialogue_grammars, expand
from tests.gpsr.arenas import TINY, write_arena
from tests.voice.audio import utterance


@pytest.fixture(scope="module")
def default_grammars():
    return gpsr_grammars(GrammarContext())


def test_every_generated_command_is_a_sentence_of_its_grammar(default_grammars):
    generator = CommandGenerator(CommandGrammar(load_arena()), seed=3)
    for frameset, grammar in (("gpsr", "gpsr"), ("robocup", "gpsr"), ("yesno", "yesno"),
                              ("names", "names"), ("questions", "questions")):
        for command in generator.generate_many(40, frameset=frameset):
            assert default_grammars[grammar].accepts(command.text), (frameset, command.text)
    # incomplete commands (a slot left empty) are heard as said: the parser reports them
    for command in generator.generate_many(20, frameset="gpsr", incomplete=True):
        if not getattr(command.frame, "unexpected", None):
            assert default_grammars["gpsr"].accepts(command.text), command.text


def test_the_grammars_refuse_what_their_frameset_does_not_say(default_grammars):
    assert not default_grammars["yesno"].accepts("bring me the orange from the counter")
    assert not default_grammars["gpsr"].accepts("yes")
    assert not default_grammars["gpsr"].accepts("bring me the orange and")  # a partial path
    assert default_grammars["location"].accepts("she is at the bed")
    assert not default_grammars["location"].accepts("she is at the moon")
    assert default_grammars["open"].open_vocabulary
    assert set(default_grammars) >= {"gpsr", "robocup", "yesno", "names", "questions",
                                     "location", "open"}


def test_a_new_arena_word_is_pronounced_and_heard(tmp_path):
    from taig_ros.voice import Recognizer

    files = dict(TINY)
    files["Objects.xml"] = TINY["Objects.xml"].replace(
        '<object name="hammer"/>', '<object name="hammer"/><object name="zorblat"/>')
    arena = write_arena(tmp_path / "arena", files)
    grammars = gpsr_grammars(GrammarContext(arena=str(arena)))
    assert grammars["gpsr"].accepts("bring me the zorblat")
    recognizer = Recognizer({"gpsr": grammars["gpsr"]})
    assert "zorblat" in recognizer.pronunciations_added  # not in the dictionary: made offline
    heard = recognizer.decode(utterance("bring me the zorblat"), "gpsr")
    assert heard.text == "bring me the zorblat" and heard.grammar == "gpsr"
    assert heard.confidence >= 0.5
    heard = recognizer.decode(utterance("bring me the hammer", "rms"), "gpsr")
    assert heard.text == "bring me the hammer"


def test_regex_patterns_expand_to_their_sentences():
    assert expand(r"y(?:es|eah|ep)?") == ["y", "y", "y", "yes", "yeah", "yep"]
    assert expand(r"never ?mind|forget it") == ["nevermind", "never mind", "forget it"]
    assert expand(r"delete step (\d+)") == ["delete step \x00number\x00"]


def test_the_dialogue_grammar_hears_phrases_primitives_and_graphs():
    library = LibraryDescription(library="lib", server="s", instance_id="i1", primitives=(
        PrimitiveDescription(pid="wave", kind="action", name="wave",
                             match_pattern=r"wave (?:your )?(left|right) (?:arm|hand)", has_match=True),
        PrimitiveDescription(pid="see_red", kind="condition", name="see red",
                             match_pattern=r"(?:you )?see (?:a |the )?red (?:card|ball)",
                             has_match=True),
    ))
    grammar = dialogue_grammars(GrammarContext(library=library,
                                               graph_names=("greet_guest",)))["dialogue"]
    for said in ("i will teach you to greet guest", "wave your left arm", "if you see a red card",
                 "while not see the red ball", "run greet guest", "undo", "stop",
                 "done teaching", "what can you do", "delete step three", "end if", "yes"):
        assert grammar.accepts(said), said
    assert not grammar.accepts("wave your purple arm")
    assert not grammar.accepts("run")


def test_bad_grammars_are_refused():
    with pytest.raises(GrammarError, match="recursive"):
        SpeechGrammar("g", {"s": "a <s>"}).check()
    with pytest.raises(GrammarError, match="unknown rule"):
        SpeechGrammar("g", {"s": "a <t>"}).check()
    with pytest.raises(GrammarError, match="no start rule"):
        SpeechGrammar("g", {"t": "a"})
    assert words_of("Bring me the 7-up, please!") == ["bring", "me", "the", "7", "up", "please"]
