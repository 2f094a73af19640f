"""The Interactive Manager: Figure 5.4's dialogue, robustness, and the §9.2 additions."""
from __future__ import annotations

import threading
import time

import pytest

from sim_robots.tasks.search_and_deliver.library import (
    FakeRobot,
    SearchAndDeliverLibrary,
    SearchAndDeliverMemory,
)
from taig_core import (
    BuilderPhrases,
    DefaultMemory,
    ExamplePrimitiveLibrary,
    IMState,
    InteractiveManager,
    NodeType,
)

FIGURE_5_4 = [
    ("Pepper, what time is it?", "Executed 'what time is it?'."),
    ("Move forward one meter.", "Executed 'move forward one meters'."),
    ("I will teach you to spin_search", "I will learn to spin_search?"),
    ("Yes", "Ok, I am ready to learn. What is first?"),
    ("While not person found", "I should start a while loop with negated condition 'person found'?"),
    ("Yes", "Ok, what's next?"),
    ("Rotate left 0.78 radians", "I should rotate left 0.78 radians?"),
    ("Yes", "Ok, what's next?"),
    ("If human is visible", "I should start an IF condition with condition 'a human is visible'?"),
    ("Yes", "Ok, what's next?"),
    ("Mark person found", "I should mark person as found?"),
    ("Yes", "Ok, what's next?"),
    ("ELSE", "I should add an ELSE clause to the IF condition?"),
    ("Yes", "Ok, what's next?"),
    ('Say "No one is in front of me."', "I should say 'No one is in front of me.'?"),
    ("Yes", "Ok, what's next?"),
    ("End if", "I should end the IF condition?"),
    ("Yes", "Ok, what's next?"),
    ("End loop", "I should end the loop?"),
    ("Yes", "Ok, what's next?"),
    ("Done Learning", "I have learned spin_search."),
    ("I will teach you to find me and remind me of a meeting",
     "I will learn to find me and remind me of a meeting?"),
    ("Yes", "Ok, I am ready to learn. What is first?"),
    ("Run spin search", "I should run the graph spin_search?"),
    ("Yes", "Ok, what's next?"),
    ("State meeting time", "I should answer 'when is my meeting'?"),
    ("Yes", "Ok, what's next?"),
    ("Done learning", "I have learned find_me_and_remind_me_of_a_meeting."),
    ("Run find and remind me of a meeting",  # the thesis's words: "me" is missing
     "Finished running find_me_and_remind_me_of_a_meeting (completed)."),
    ("Thank you.", "Executed 'you are welcome'."),
]


@pytest.fixture
def pepper(tmp_path):
    memory = SearchAndDeliverMemory(FakeRobot(person_bearing=2.0, fov=0.5))
    im = InteractiveManager(library=SearchAndDeliverLibrary(), memory=memory,
                            ig_dir=tmp_path / "graphs", poll_period=0.01)
    return im, memory


def test_figure_5_4_dialogue_builds_the_figure_5_3_graphs(pepper):
    im, memory = pepper
    for said, expected in FIGURE_5_4:
        assert im.parse_input_text(said) == expected, said
    spin = im.store.load("spin_search")
    assert [(n.type, n.pid, n.args, n.negate) for n in spin.nodes] == [
        (NodeType.WHILE, "person_found", (), True),
        (NodeType.ACTION, "rotate", ("left", "0.78"), False),
        (NodeType.IF, "human_visible", (), False),
        (NodeType.ACTION, "mark_person_found", (), False),
        (NodeType.ELSE, None, (), False),
        (NodeType.ACTION, "say", ("No one is in front of me.",), False),
        (NodeType.END_IF, None, (), False),
        (NodeType.END_WHILE, None, (), False),
    ]
    remind = im.store.load("find_me_and_remind_me_of_a_meeting")
    assert [(n.pid, n.args) for n in remind.nodes] == [
        ("run_ig", ("spin_search",)), ("when_meeting", ())]
    robot = memory.robot
    assert memory.person_found and robot.human_visible()  # it turned until the person was seen
    assert robot.position == 1.0
    assert robot.said[-2:] == ["Your meeting is at 3 pm.", "You are welcome"]
    assert im.state is IMState.WAITING


def test_confirmations_must_match_the_whole_reply(pepper):
    im, _ = pepper
    im.parse_input_text("I will teach you to wave")
    assert im.parse_input_text("yellow") == im.p.unclear_confirm
    assert im.state is IMState.CONFIRM_LEARN
    assert im.parse_input_text("noodles") == im.p.unclear_confirm
    assert im.parse_input_text("YES!") == im.p.yes_learn
    im.parse_input_text("say hello")
    assert im.parse_input_text("yesterday") == im.p.unclear_confirm
    assert im.state is IMState.CONFIRM_ADD
    assert im.parse_input_text("No.") == im.p.new_primitive_confirmed_neg
    assert im.ig.nodes == []


def test_unknown_things_get_clear_replies_and_never_raise(pepper):
    im, _ = pepper
    assert "don't understand" in im.parse_input_text("juggle the cats")
    assert "don't understand" in im.parse_input_text(None)
    assert "Could not find or run graph" in im.parse_input_text("run nothing here")
    assert "cannot use" in im.parse_input_text("run ../../etc/passwd")
    assert "cannot use" in im.parse_input_text("I will teach you to ../../x")
    assert im.state is IMState.WAITING
    im.parse_input_text("I will teach you to x")
    im.parse_input_text("yes")
    assert "does not seem to exist" in im.parse_input_text("run ghost graph")
    assert "don't know a condition" in im.parse_input_text("if the moon is blue")
    assert im.parse_input_text("dance wildly") == im.p.unclear_learn


def test_primitive_raising_in_waiting_leaves_state_unchanged(pepper):
    im, _ = pepper
    reply = im.parse_input_text("rotate left banana radians")
    assert "don't understand" in reply  # not a number: no match at all
    im.library.get("rotate").fn = lambda memory, d, r: 1 / 0
    reply = im.parse_input_text("rotate left 1 radians")
    assert reply.startswith("Could not find or run primitive rotate. I tried to rotate left 1 "
                            "radians, but it failed: ZeroDivisionError")
    assert im.state is IMState.WAITING


def test_unbalanced_graph_is_not_saved(pepper):
    im, _ = pepper
    for text in ("I will teach you to broken", "yes", "while not person found", "yes"):
        im.parse_input_text(text)
    reply = im.parse_input_text("done learning")
    assert reply.startswith("I cannot save broken yet:") and "END_WHILE" in reply
    assert not im.store.exists("broken")
    assert im.state is IMState.LEARN_WAITING


def test_run_graph_only_added_if_it_exists_and_never_mind_abandons(pepper):
    im, _ = pepper
    for text in ("I will teach you to first", "yes", "say one", "yes", "done learning"):
        im.parse_input_text(text)
    for text in ("I will teach you to second", "yes"):
        im.parse_input_text(text)
    assert im.parse_input_text("run first") == "I should run the graph first?"
    im.parse_input_text("yes")
    assert im.parse_input_text("never mind") == "Ok, I forgot second without saving it."
    assert not im.store.exists("second") and im.state is IMState.WAITING


def test_questions_undo_show_and_editing_in_place(pepper):
    im, _ = pepper
    assert "Rotate" in im.parse_input_text("What can you do?")
    assert im.parse_input_text("what have you learned") == "I have not learned any graphs yet."
    for text in ("I will teach you to greet", "yes", "say hello", "yes", "say goodbye", "yes"):
        im.parse_input_text(text)
    assert im.parse_input_text("undo") == "I removed step 2: say 'goodbye'. What's next?"
    im.parse_input_text("say bye")
    im.parse_input_text("yes")
    im.parse_input_text("done learning")
    assert im.parse_input_text("what have you learned") == "I know these graphs: greet."
    assert im.parse_input_text("show me greet") == (
        "greet: It has 2 steps: step 1: say 'hello'; step 2: say 'bye'.")
    assert im.parse_input_text("I will change greet").startswith("I am changing greet.")
    assert im.parse_input_text("delete step 1") == "I deleted step 1: say 'hello'."
    assert im.parse_input_text("insert say hi there before step 1") == (
        "I inserted say 'hi there' before step 1.")
    assert "There is no step 9" in im.parse_input_text("delete step 9")
    assert im.parse_input_text("done learning") == "I have learned greet."
    assert [n.args for n in im.store.load("greet").nodes] == [("hi there",), ("bye",)]


def test_stop_from_another_thread_halts_a_dialogue_run(tmp_path):
    memory = SearchAndDeliverMemory(FakeRobot(person_bearing=2.0, fov=0.0001))  # never found
    im = InteractiveManager(library=SearchAndDeliverLibrary(), memory=memory,
                            ig_dir=tmp_path, poll_period=0.01)
    for text in ("I will teach you to spin", "yes", "while not person found", "yes",
                 "rotate left 0.1 radians", "yes", "end loop", "yes", "done learning"):
        im.parse_input_text(text)
    replies: list[str] = []
    runner = threading.Thread(target=lambda: replies.append(im.parse_input_text("run spin")))
    runner.start()
    deadline = time.monotonic() + 5
    while not im.running and time.monotonic() < deadline:
        time.sleep(0.005)
    assert "busy running spin" in im.parse_input_text("say hello")
    assert im.parse_input_text("stop") == "Stopping spin."
    runner.join(5)
    assert not runner.is_alive()
    assert replies == ["I stopped running spin."]
    assert im.parse_input_text("stop") == "Nothing is running."


@pytest.mark.timeout(30)
def test_a_primitive_said_in_dialogue_gets_a_token_that_stop_fires(tmp_path):
    """A cooperative primitive called straight from WAITING is given the cancel token, as the
    executor would give it (thesis-style ones are called as before), and "stop" interrupts it."""
    from taig_core import ActionPrimitive, PrimitiveLibrary, current_token

    started, seen = threading.Event(), []

    def drive(memory, *, token):
        seen.append(token is current_token())
        started.set()
        seen.append(token.wait(60.0))  # True: woken by "stop", long before its 60 s

    library = PrimitiveLibrary([ActionPrimitive("drive", drive, "Drive", "drive for a minute",
                                                match_re_or_fn="drive")])
    im = InteractiveManager(library=library, memory=DefaultMemory(), ig_dir=tmp_path)
    replies: list[str] = []
    speaker = threading.Thread(target=lambda: replies.append(im.parse_input_text("drive")))
    speaker.start()
    assert started.wait(10)
    assert im.parse_input_text("stop") == "Stopping drive for a minute."
    speaker.join(10)
    assert seen == [True, True] and replies == ["Executed 'drive for a minute'."]
    assert im.parse_input_text("stop") == "Nothing is running."


def test_every_outcome_has_its_reply(tmp_path):
    from taig_core import Outcome, RunResult

    im = InteractiveManager(library=ExamplePrimitiveLibrary(), ig_dir=tmp_path)
    replies = {o: im.describe_result("g", RunResult(o, "g", error="why")) for o in Outcome}
    assert replies[Outcome.COMPLETED] == "Finished running g (completed)."
    assert replies[Outcome.REJECTED] == "Could not find or run graph g. (refused: why)"
    assert len(set(replies.values())) == len(Outcome)


def test_builder_phrases_are_configurable(tmp_path):
    path = tmp_path / "phrases.yaml"
    path.write_text("builder_phrases:\n  confirm_pos: 'righty-o'\n  yes_learn: 'Go ahead.'\n")
    phrases = BuilderPhrases.from_yaml(path)
    im = InteractiveManager(library=ExamplePrimitiveLibrary(), memory=DefaultMemory(),
                            phrases=phrases, ig_dir=tmp_path)
    im.parse_input_text("I will teach you to count")
    assert im.parse_input_text("yes") == phrases.unclear_confirm
    assert im.parse_input_text("Righty-o!") == "Go ahead."
    path.write_text("builder_phrases:\n  not_a_phrase: 'x'\n")
    with pytest.raises(Exception, match="unknown Builder Phrase"):
        BuilderPhrases.from_yaml(path)


def test_ig_dir_can_be_reassigned(tmp_path):
    im = InteractiveManager(library=ExamplePrimitiveLibrary(), memory=DefaultMemory(),
                            ig_dir=tmp_path / "a")
    im.ig_dir = tmp_path / "b"
    for text in ("I will teach you to count", "yes", "set x to 3", "yes", "done learning"):
        im.parse_input_text(text)
    assert (tmp_path / "b" / "count.yaml").exists()
    assert not (tmp_path / "a").exists()


def test_primitives_matched_in_library_order_and_conditions_answer(tmp_path, capsys):
    im = InteractiveManager(library=ExamplePrimitiveLibrary(), memory=DefaultMemory(),
                            ig_dir=tmp_path)
    assert im.parse_input_text("set apples to 4") == "Executed 'Set the value of 'apples' to '4''."
    assert capsys.readouterr().out == "apples set to 4\n"
    assert im.parse_input_text("apples is less than 10") == (
        "the value of 'apples' is less than 10: yes.")


def test_shipped_builder_phrases_file_matches_the_defaults():
    from pathlib import Path

    shipped = Path(__file__).resolve().parents[2] / "config" / "builder_phrases.yaml"
    assert BuilderPhrases.from_yaml(shipped) == BuilderPhrases()
