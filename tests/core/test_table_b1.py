"""Table B.1 (the Builder Phrases), Figure 5.4's dialogue word for word, and the §9.2 edits.

The library here is Figure 5.2's: its nine primitives with the figure's matchFn / argparseFn /
paramDescFn, repaired where the figure cannot be what ran (it reads "move forward [.0-9]+" but the
dialogue says "one meter"; WHEN_MEETING's "when is my meeting" must also hear "State meeting
time"; SAY's description quotes its text, as the dialogue's reply does).
"""
from __future__ import annotations

import math

import pytest

from taig_core import (
    ActionPrimitive,
    BasePrimitiveLibrary,
    BuilderPhrases,
    ConditionalPrimitive,
    DefaultMemory,
    Graph,
    IMState,
    InteractiveManager,
    NodeType,
)
from taig_core.blocks import (
    Block,
    NodeForm,
    Role,
    Sequence,
    Words,
    register_block,
    unregister_block,
)


# --- Figure 5.2's library ------------------------------------------------------------------------
class PepperMemory(DefaultMemory):
    """A robot on a turntable with a person at ``person`` radians; what it said and did."""

    def __init__(self, person: float = 2.34) -> None:
        super().__init__()
        self.heading = 0.0
        self.person = person
        self.moved = 0.0
        self.said: list[str] = []
        self.person_found = False


class Figure52Library(BasePrimitiveLibrary):
    def library_name(self) -> str:
        return "Figure_5_2"

    def list_action_primitives(self):
        return [
            ActionPrimitive("say", self.say, "SAY", "Say something.",
                            match_re_or_fn=r"say (.*)", argparse_re_or_fn=r"say (.*)",
                            parsed_description="say '%s'"),
            ActionPrimitive("rotate", self.rotate, "ROTATE", "Rotate in place.",
                            match_re_or_fn=r"rotate (right|left) [0-9.]+ radians?",
                            argparse_re_or_fn=r"rotate (right|left) ([0-9.]+) radians?",
                            parsed_description=lambda a: "rotate %s radians %s" % (a[0], a[1])),
            ActionPrimitive("person_found", self.mark_found, "PERSON_FOUND", "Mark found.",
                            match_re_or_fn=r"mark person found",
                            parsed_description="mark person as found"),
            ActionPrimitive("move_forward", self.move_forward, "MOVE_FORWARD", "Move forward.",
                            match_re_or_fn=r"move forward (?:[.0-9]+|one) meters?",
                            argparse_re_or_fn=r"move forward ([0-9.]+|one) meters?",
                            parsed_description="move forward %s meters"),
            ActionPrimitive("what_time", self.what_time, "WHAT_TIME", "Tell the time.",
                            match_re_or_fn=r".*what time.*", parsed_description="what time is it?"),
            ActionPrimitive("when_meeting", self.when_meeting, "WHEN_MEETING", "The meeting.",
                            match_re_or_fn=r"when is my meeting|state meeting time",
                            parsed_description="When is my meeting"),
            ActionPrimitive("thank_you", self.thank_you, "THANK_YOU", "you are welcome",
                            match_re_or_fn=r"thank you"),
            ActionPrimitive("break_down", self.break_down, "BREAK", "Always fails.",
                            match_re_or_fn=r"break down"),
        ]

    def list_conditional_primitives(self):
        return [
            ConditionalPrimitive("is_done_searching", self.done_searching, "IS_DONE_SEARCHING",
                                 "Person found.", match_re_or_fn=r"Person found",
                                 parsed_description="person found"),
            ConditionalPrimitive("is_human_visible", self.human_visible, "IS_HUMAN_VISIBLE",
                                 "A human is visible.", match_re_or_fn=r".*human.*visible.*",
                                 parsed_description="a human is visible"),
        ]

    @staticmethod
    def say(memory, text):
        memory.said.append(text)

    @staticmethod
    def rotate(memory, direction, radians):
        memory.heading += float(radians) * (1 if direction.lower() == "left" else -1)

    @staticmethod
    def mark_found(memory):
        memory.person_found = True

    @staticmethod
    def move_forward(memory, meters):
        memory.moved += 1.0 if meters == "one" else float(meters)

    @staticmethod
    def what_time(memory):
        memory.said.append("Current time is 10:00")

    @staticmethod
    def when_meeting(memory):
        memory.said.append("Your meeting is at 3 pm")

    @staticmethod
    def thank_you(memory):
        memory.said.append("You are welcome")

    @staticmethod
    def break_down(memory):
        raise RuntimeError("motor stalled")

    @staticmethod
    def done_searching(memory):
        return memory.person_found

    @staticmethod
    def human_visible(memory):
        return abs(memory.heading % (2 * math.pi) - memory.person) < 0.3


def manager(tmp_path, **phrases) -> InteractiveManager:
    return InteractiveManager(Figure52Library(), PepperMemory(),
                              BuilderPhrases().replace(**phrases) if phrases else None,
                              ig_dir=tmp_path / "graphs", poll_period=0.001)


def talk(im: InteractiveManager, *lines: str) -> list[str]:
    return [im.parse_input_text(line) for line in lines]


# --- Figure 5.4, word for word -------------------------------------------------------------------
# (what the human says, exactly as printed; what Pepper answers in the thesis; our answer)
FIGURE_5_4 = [
    ("Pepper, what time is it?", "Executed 'what time is it?'", "Executed 'what time is it?'."),
    ("Move forward one meter.", "Executed move forward one meters",
     "Executed 'move forward one meters'."),
    ("I will teach you to spin_search", "I will learn to spin search?",
     "I will learn to spin_search?"),
    ("Yes", "Ok, I am ready to learn. What is first?", "Ok, I am ready to learn. What is first?"),
    ("While not person found",
     "I should a start a while loop with negated condition 'person found'?",
     "I should start a while loop with negated condition 'person found'?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("Rotate left 0.78 radians", "I should rotate by radians 0.78?",
     "I should rotate left radians 0.78?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("If human is visible",
     "I should start an IF condition with condition 'if human is visible'?",
     "I should start an IF condition with condition 'a human is visible'?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("Mark person found", "I should mark person as found?", "I should mark person as found?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("ELSE", "I should add an ELSE clause to the IF condition?",
     "I should add an ELSE clause to the IF condition?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ('Say "No one is in front of me."', "I should say 'no one is in front of me'?",
     "I should say 'No one is in front of me.'?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("End if", "I should end the IF condition?", "I should end the IF condition?"),
    ("Yes", "Okay, what's next?", "Ok, what's next?"),
    ("End loop", "I should end the loop?", "I should end the loop?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("Done Learning", "I have learned spin_search", "I have learned spin_search."),
    ("I will teach you to find me and remind me of a meeting",
     "I will learn to find me and remind me of a meeting",
     "I will learn to find me and remind me of a meeting?"),
    ("Yes", "Ok, what's first?", "Ok, I am ready to learn. What is first?"),
    ("Run spin search", "I should run the graph spin_search?",
     "I should run the graph spin_search?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("State meeting time", "I should 'when is my meeting?'",
     "I should answer 'When is my meeting'?"),
    ("Yes", "Ok, what's next?", "Ok, what's next?"),
    ("Done learning", "I have learned find_me_and_remind_me_of_a_meeting'",
     "I have learned find_me_and_remind_me_of_a_meeting."),
    ("Run find and remind me of a meeting", "(P executes task)",
     "Finished running find_me_and_remind_me_of_a_meeting (completed)."),
    ("Thank you.", "You are welcome", "Executed 'you are welcome'."),
]


def test_figure_5_4_word_for_word(tmp_path):
    im = manager(tmp_path)
    memory = im.memory
    for said, _thesis, ours in FIGURE_5_4:
        reply = im.parse_input_text(said)
        assert reply == ours, said
        assert "  " not in reply and not reply.startswith("I should when"), reply
    spin = im.store.load("spin_search")
    assert [(n.type, n.pid, n.args, n.negate) for n in spin.nodes] == [
        (NodeType.WHILE, "is_done_searching", (), True),
        (NodeType.ACTION, "rotate", ("left", "0.78"), False),
        (NodeType.IF, "is_human_visible", (), False),
        (NodeType.ACTION, "person_found", (), False),
        (NodeType.ELSE, None, (), False),
        (NodeType.ACTION, "say", ("No one is in front of me.",), False),
        (NodeType.END_IF, None, (), False),
        (NodeType.END_WHILE, None, (), False),
    ]
    remind = im.store.load("find_me_and_remind_me_of_a_meeting")
    assert [(n.pid, n.args) for n in remind.nodes] == [("run_ig", ("spin_search",)),
                                                       ("when_meeting", ())]
    assert memory.person_found and memory.moved == 1.0
    assert memory.said[0] == "Current time is 10:00"
    assert memory.said[-2:] == ["Your meeting is at 3 pm", "You are welcome"]
    assert memory.said.count("No one is in front of me.") == 2  # two turns saw no one


def test_close_graph_names_resolve_only_when_one_name_is_close(tmp_path):
    im = manager(tmp_path)
    for name in ("find_me_and_remind_me_of_a_meeting", "greet"):
        g = Graph(name)
        g.add_action("say", ["hi"])
        im.store.save(name, g)
    assert im.parse_input_text("run greet") == "Finished running greet (completed)."
    assert im.parse_input_text("run find and remind me of a meeting").startswith(
        "Finished running find_me_and_remind_me_of_a_meeting")
    assert im.parse_input_text("run remind") == "Could not find or run graph remind."
    assert im.parse_input_text("show me find and remind me of a meeting") == (
        "find_me_and_remind_me_of_a_meeting: It has 1 steps: step 1: say 'hi'.")
    g = Graph("find_and_remind_me_of_a_meeting_now")
    g.add_action("say", ["hi"])
    im.store.save(g.name, g)  # now two names are equally close: none is guessed
    assert im.parse_input_text("run find and remind me of a meeting") == (
        "Could not find or run graph find_and_remind_me_of_a_meeting.")


# --- Table B.1: every key, changed, changes what the IM hears or says ---------------------------
TEACH = ("I will teach you to wave", "yes")
TABLE_B1 = {
    # key: (override, lines, expected last reply)
    "teach_you": ("teach me to (.+)", ["teach me to wave"], "I will learn to wave?"),
    "confirm_pos": ("righty-o", ["I will teach you to wave", "righty-o"],
                    "Ok, I am ready to learn. What is first?"),
    "confirm_neg": ("nah", ["I will teach you to wave", "nah"], "Ok."),
    "teaching_done": ("that is all", [*TEACH, "say hi", "yes", "that is all"],
                      "I have learned wave."),
    "h_if_cond": (r"when (?P<neg>not )?(?P<cmd>.+)", [*TEACH, "when human is visible"],
                  "I should start an IF condition with condition 'a human is visible'?"),
    "h_while_cond": (r"as long as (?P<neg>not )?(?P<cmd>.+)", [*TEACH, "as long as not person found"],
                     "I should start a while loop with negated condition 'person found'?"),
    "h_else": ("otherwise", [*TEACH, "otherwise"], "I should add an ELSE clause to the IF condition?"),
    "h_end_if": ("fi", [*TEACH, "fi"], "I should end the IF condition?"),
    "h_end_loop": ("go round again", [*TEACH, "go round again"], "I should end the loop?"),
    "run_ig": ("do (.+)", ["do greet"], "Finished running greet (completed)."),
    "agent_start": ("Hello.", [], "Hello."),
    "exec_prim_success": ("Done: <desc>.", ["say hi"], "Done: say 'hi'."),
    "exec_prim_fail": ("I failed at <prim_id>.", ["break down"],
                       "I failed at break_down. I tried to Always fails., but it failed: "
                       "RuntimeError: motor stalled"),
    "exec_graph_success": ("<name> is done.", ["run greet"], "greet is done."),
    "exec_graph_fail": ("No <prim_id> here.", ["run ghost"], "No ghost here."),
    "build_new_graph": ("Learn <name>?", ["I will teach you to wave"], "Learn wave?"),
    "yes_learn": ("Go.", [*TEACH], "Go."),
    "no_learn": ("Fine.", ["I will teach you to wave", "no"], "Fine."),
    "unclear_confirm": ("Yes or no?", ["I will teach you to wave", "maybe"], "Yes or no?"),
    "unclear_learn": ("Huh?", [*TEACH, "juggle"], "Huh?"),
    "confirm_new_primitive": ("Add <cond> <name>?", [*TEACH, "say hi"], "Add say 'hi'?"),
    "new_primitive_confirmed_pos": ("Added.", [*TEACH, "say hi", "yes"], "Added."),
    "new_primitive_confirmed_neg": ("Dropped.", [*TEACH, "say hi", "no"], "Dropped."),
    "confirm_add_run_graph_name": ("nest <name>", [*TEACH, "run greet"], "I should nest greet?"),
    "new_run_graph_not_exist": ("Nothing at <location>.", [*TEACH, "run ghost"], "Nothing at {ghost}."),
    "done_building_graph": ("Saved <name>.", [*TEACH, "say hi", "yes", "done learning"],
                            "Saved wave."),
}


def test_table_b1_lists_every_key_of_the_thesis():
    fields = set(BuilderPhrases.field_names())
    assert set(TABLE_B1) <= fields
    assert len(TABLE_B1) == 26  # the rows of Table B.1


@pytest.mark.parametrize("key", list(TABLE_B1))
def test_each_table_b1_phrase_is_used(tmp_path, key):
    override, lines, expected = TABLE_B1[key]
    im = manager(tmp_path, **{key: override})
    greet = Graph("greet")
    greet.add_action("say", ["hello"])
    im.store.save("greet", greet)
    replies = talk(im, *lines) if lines else [im.start_message()]
    assert replies[-1] == expected.format(ghost=im.store.path_for("ghost"))
    # with the default phrases the same lines end otherwise: the key made the difference
    plain = manager(tmp_path / "plain")
    plain.store.save("greet", greet)
    default = talk(plain, *lines)[-1] if lines else plain.start_message()
    assert default != replies[-1]


def test_default_patterns_mean_what_table_b1_says():
    p = BuilderPhrases()
    assert p.match("teach_you", "I will teach you to wave").group(1) == "wave"
    assert all(p.match("confirm_pos", w) for w in ("yes", "yeah", "y", "Yes."))
    assert not p.match("confirm_pos", "yesterday") and p.match("confirm_neg", "no")
    assert p.match("teaching_done", "done learning") and p.match("teaching_done", "done teaching")
    for phrase, said in (("h_if_cond", "if"), ("h_while_cond", "while"), ("h_while_cond", "loop")):
        for neg in ("not ", "don't ", "dont "):
            m = p.match(phrase, f"{said} {neg}person found")
            assert m.group("neg") and m.group("cmd") == "person found", (phrase, neg)
        assert p.match(phrase, f"{said} person found").group("neg") is None
    assert p.match("h_else", "else") and p.match("h_end_if", "end if")
    assert p.match("h_end_loop", "end loop") and p.match("run_ig", "run x").group(1) == "x"
    assert p.agent_start == "Beginning interactive graph runner and builder."
    assert p.build_new_graph == "I will learn to <name>?"
    assert p.yes_learn == "Ok, I am ready to learn. What is first?"
    assert p.confirm_new_primitive == "I should <cond> <name>?"
    assert p.confirm_add_run_graph_name == "run the graph <name>"
    assert p.done_building_graph == "I have learned <name>."


# --- <cond>: IF, WHILE, NOT ------------------------------------------------------------------------
def test_cond_is_filled_with_if_while_and_not(tmp_path):
    im = manager(tmp_path, cond_if="IF <not>", cond_while="WHILE <not>", cond_not="NOT")
    replies = talk(im, *TEACH, "while not person found", "yes", "if human is visible", "yes",
                   "if not human is visible", "no", "say hi", "yes", "end if")
    assert replies[2] == "I should WHILE NOT 'person found'?"
    assert replies[4] == "I should IF 'a human is visible'?"
    assert replies[6] == "I should IF NOT 'a human is visible'?"
    assert replies[8] == "I should say 'hi'?"  # no <cond>: no double space
    assert replies[10] == "I should end the IF condition?"
    assert not any("  " in r for r in replies)


def test_fill_takes_a_space_with_an_empty_placeholder():
    fill = BuilderPhrases.fill
    assert fill("I should <cond> <name>?", {"cond": "", "name": "x"}) == "I should x?"
    assert fill("I should <cond> <name>?", {"cond": "end the loop", "name": ""}) == (
        "I should end the loop?")
    assert fill("<cond> <name>", {"cond": "", "name": "y"}) == "y"


def test_a_question_is_confirmed_as_something_to_answer(tmp_path):
    im = manager(tmp_path)
    assert talk(im, *TEACH, "what time is it")[-1] == "I should answer 'what time is it'?"
    assert talk(im, "yes", "when is my meeting")[-1] == "I should answer 'When is my meeting'?"


# --- exec_prim_fail -----------------------------------------------------------------------------------
def test_exec_prim_fail_is_sent_when_a_primitive_fails(tmp_path):
    im = manager(tmp_path)
    reply = im.parse_input_text("break down")
    assert reply.startswith("Could not find or run primitive break_down.")
    assert "RuntimeError: motor stalled" in reply
    assert im.state is IMState.WAITING
    assert im.parse_input_text("say hi") == "Executed 'say 'hi''."


def test_a_primitive_stopped_on_request_is_not_a_failure(tmp_path):
    import threading

    from taig_core import PrimitiveLibrary

    started = threading.Event()

    def drive(memory, *, token):
        started.set()
        token.wait(10.0)
        raise RuntimeError("stopped early")

    im = InteractiveManager(PrimitiveLibrary([ActionPrimitive(
        "drive", drive, "Drive", "drive on", match_re_or_fn="drive")]), DefaultMemory(),
        ig_dir=tmp_path)
    replies: list[str] = []
    speaker = threading.Thread(target=lambda: replies.append(im.parse_input_text("drive")))
    speaker.start()
    assert started.wait(10)
    assert im.parse_input_text("stop") == "Stopping drive on."
    speaker.join(10)
    assert replies == ["I tried to drive on, but it failed: RuntimeError: stopped early"]


# --- undo: the last edit, whatever it was ----------------------------------------------------------
class SectionLibrary(Figure52Library):
    """Figure 5.2 plus §5.1.1's ROTATE (degrees or radians) and a bare "rotate"."""

    def list_action_primitives(self):
        return [p for p in super().list_action_primitives() if p.pid != "rotate"] + [
            ActionPrimitive("rotate", self.turn, "Rotate", "Rotate in place.",
                            match_re_or_fn=r"^rotate(?: .* (?:degrees|radians))?$",
                            argparse_re_or_fn=r"rotate (.*) (degrees|radians)",
                            parsed_description=lambda a: "rotate %s %s" % tuple(a)
                            if a else "rotate 45 degrees"),
        ]

    @staticmethod
    def turn(memory, amount="45", unit="degrees"):
        memory.heading += float(amount) if unit == "radians" else math.radians(float(amount))


def section_manager(tmp_path) -> InteractiveManager:
    return InteractiveManager(SectionLibrary(), PepperMemory(), ig_dir=tmp_path / "graphs")


def teach_greet(im: InteractiveManager) -> None:
    talk(im, "I will teach you to greet", "yes", "say hello", "yes", "rotate", "yes",
         "done learning")
    assert [n.pid for n in im.store.load("greet").nodes] == ["say", "rotate"]


def test_undo_undoes_the_last_edit_whatever_it_was(tmp_path):
    im = section_manager(tmp_path)
    teach_greet(im)
    assert im.parse_input_text("I will change greet").startswith("I am changing greet.")
    assert im.parse_input_text("undo") == im.p.nothing_to_undo  # nothing edited yet
    assert im.parse_input_text("delete step 1") == "I deleted step 1: say 'hello'."
    assert im.parse_input_text("insert say good morning before step 1") == (
        "I inserted say 'good morning' before step 1.")
    assert [n.args for n in im.ig.nodes] == [("good morning",), ()]
    assert im.parse_input_text("undo") == "I removed step 1: say 'good morning'. What's next?"
    assert [n.pid for n in im.ig.nodes] == ["rotate"]
    assert im.parse_input_text("undo") == "I put back step 1: say 'hello'. What's next?"
    assert [(n.pid, n.args) for n in im.ig.nodes] == [("say", ("hello",)), ("rotate", ())]
    assert [n.id for n in im.ig.nodes] == [0, 1]
    assert im.parse_input_text("undo") == im.p.nothing_to_undo
    talk(im, "say bye", "yes")
    assert im.parse_input_text("undo") == "I removed step 3: say 'bye'. What's next?"
    assert im.parse_input_text("done learning") == "I have learned greet."
    assert [n.pid for n in im.store.load("greet").nodes] == ["say", "rotate"]


# --- bulk edits (§9.2) -------------------------------------------------------------------------------
def test_change_every_say_while_building_is_confirmed_and_undoable(tmp_path):
    im = section_manager(tmp_path)
    talk(im, "I will teach you to greet", "yes", "say hello", "yes", "rotate", "yes",
         "say bye", "yes")
    assert im.parse_input_text("change every say to have the text good morning") == (
        "In greet, I should change step 1 from say 'hello' to say 'good morning'; "
        "step 3 from say 'bye' to say 'good morning'?")
    assert im.state is IMState.CONFIRM_ADD
    assert im.parse_input_text("yes") == "Ok, I changed 2 steps of greet."
    assert [n.args for n in im.ig.nodes] == [("good morning",), (), ("good morning",)]
    assert im.parse_input_text("undo") == "I changed 2 steps of greet back."
    assert [n.args for n in im.ig.nodes] == [("hello",), (), ("bye",)]
    assert im.parse_input_text("change all says to good night").startswith("In greet, I should")
    assert im.parse_input_text("no") == "Ok, what's next?"
    assert [n.args for n in im.ig.nodes] == [("hello",), (), ("bye",)]
    assert im.state is IMState.LEARN_WAITING


def test_in_greet_change_rotate_from_waiting_saves_and_undo_restores(tmp_path):
    im = section_manager(tmp_path)
    teach_greet(im)
    saved = []
    im.on_saved = lambda name, graph: saved.append((name, [n.args for n in graph.nodes]))
    assert im.parse_input_text("in greet, change rotate to 90 degrees") == (
        "In greet, I should change step 2 from rotate 45 degrees to rotate 90 degrees?")
    assert (im.state, im.ig_name, len(im.ig.nodes)) == (IMState.CONFIRM_ADD, "greet", 2)
    assert im.parse_input_text("yes") == "Ok, I changed 1 step of greet."
    assert (im.state, im.ig_name) == (IMState.WAITING, None)
    assert [n.args for n in im.store.load("greet").nodes] == [("hello",), ("90", "degrees")]
    assert im.parse_input_text("undo") == "I changed 1 step of greet back."
    assert [n.args for n in im.store.load("greet").nodes] == [("hello",), ()]
    assert saved == [("greet", [("hello",), ("90", "degrees")]), ("greet", [("hello",), ()])]
    assert im.parse_input_text("undo") == im.p.nothing_to_undo
    # refused: no; unknown words; a primitive the graph does not use; no graph named
    assert im.parse_input_text("in greet, change rotate to 1 radians").endswith("radians?")
    assert im.parse_input_text("no") == "Ok." and im.state is IMState.WAITING
    assert [n.args for n in im.store.load("greet").nodes] == [("hello",), ()]
    assert im.parse_input_text("in greet, change rotate to fast").startswith(
        "I cannot tell how to change rotate to 'fast'")
    assert im.parse_input_text("in greet, change move forward to 2 meters") == (
        "greet has no step that uses move forward.")
    assert im.parse_input_text("change every say to hi") == im.p.change_which_graph
    assert im.parse_input_text("in ghost, change say to hi") == (
        "Could not find or run graph ghost.")


# --- a registered block is taught by voice from its own words ------------------------------------
class RepeatBlock(Block):
    """``REPEAT n`` body ``END_REPEAT`` with no words of its own (they are made from its name)."""

    kind = "REPEAT"
    forms = (NodeForm("REPEAT", Role.OPEN, takes_args=True),
             NodeForm("END_REPEAT", Role.CLOSE))

    def __init__(self, node) -> None:
        super().__init__(node)
        self.body = Sequence()

    @classmethod
    def check_node(cls, node) -> None:
        if node.type.value == "REPEAT" and (len(node.args) != 1 or type(node.args[0]) is not int):
            raise ValueError(f"a REPEAT node takes one whole number, got {list(node.args)}")

    def open(self):
        return self.body

    def sequences(self):
        return (self.body,)

    def execute(self, run, frame) -> None:
        for i in range(self.node.args[0]):
            run.count(frame, self.node, i + 1)
            run.run_sequence(self.body, frame)

    @classmethod
    def describe(cls, node, what: str) -> str:
        return f"repeat {node.args[0]} times" if node.args else "end repeat"

    def render(self, dot, entry):
        return [(dot.enter(self.node, entry, shape="block"), "")]


class SpokenRepeat(RepeatBlock):
    """The same block with its own words (and a confirmation of its own)."""

    words = {"REPEAT": Words("h_repeat", "cond_repeat", r"(?:repeat|do) (?P<n>\d+) times",
                             "repeat the next steps <args> times"),
             "END_REPEAT": Words("h_end_repeat", "cond_end_repeat", r"end (?:repeat|times)",
                                 "end the repeat")}

    @classmethod
    def args_from_words(cls, name, match):
        return (int(match.group("n")),)


@pytest.fixture(params=[RepeatBlock, SpokenRepeat], ids=["made-words", "own-words"])
def repeat(request):
    register_block(request.param)
    yield request.param
    unregister_block(request.param)


def test_a_registered_block_is_taught_by_voice(tmp_path, repeat):
    im = manager(tmp_path)
    own = repeat is SpokenRepeat
    replies = talk(im, "I will teach you to cheer", "yes",
                   "repeat 3 times" if own else "repeat 3", "yes", "say hooray", "yes",
                   "end times" if own else "end repeat", "yes", "done learning")
    assert replies[2] == ("I should repeat the next steps 3 times?" if own
                          else "I should repeat 3 times?")
    assert replies[6] == ("I should end the repeat?" if own else "I should end repeat?")
    assert replies[-1] == "I have learned cheer."
    nodes = im.store.load("cheer").nodes
    assert [(n.type.value, n.args) for n in nodes] == [
        ("REPEAT", (3,)), ("ACTION", ("hooray",)), ("END_REPEAT", ())]
    assert im.parse_input_text("run cheer") == "Finished running cheer (completed)."
    assert im.memory.said == ["hooray"] * 3
    # the block's own rules refuse bad words, and its words can be overridden by key
    talk(im, "I will teach you to bad", "yes")
    if not own:
        assert im.parse_input_text("repeat three").startswith(
            "I cannot add that: a REPEAT node takes one whole number, got ['three']")
    im2 = InteractiveManager(Figure52Library(), PepperMemory(), ig_dir=tmp_path / "g2",
                             phrases=BuilderPhrases(blocks={"h_end_repeat": "stop repeating"}))
    assert talk(im2, *TEACH, "stop repeating")[-1].endswith("end repeat?" if not own
                                                               else "end the repeat?")


def test_blocks_phrases_load_from_yaml(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("builder_phrases:\n  blocks:\n    h_repeat: 'do (?P<args>\\d+) times'\n")
    assert BuilderPhrases.from_yaml(path).blocks == {"h_repeat": r"do (?P<args>\d+) times"}
    path.write_text("builder_phrases:\n  blocks: [1]\n")
    with pytest.raises(Exception, match="'blocks' must map keys to strings"):
        BuilderPhrases.from_yaml(path)
    path.write_text("builder_phrases:\n  blocks:\n    h_repeat: '(unclosed'\n")
    with pytest.raises(Exception, match="invalid regular expression"):
        BuilderPhrases.from_yaml(path)


def test_interactive_py_names_no_block_kind():
    from pathlib import Path

    import taig_core.interactive as module

    source = Path(module.__file__).read_text()
    for word in ("NodeType.IF", "NodeType.WHILE", "NodeType.ELSE", "NodeType.END_IF",
                 "NodeType.END_WHILE", "h_if_cond", "h_while_cond", "h_end_loop"):
        assert word not in source, word
