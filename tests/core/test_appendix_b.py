"""The thesis's Appendix B examples run with only their imports changed; output asserted."""
from __future__ import annotations

import pytest

from taig_core import ActionPrimitive as Action
from taig_core import (
    BaseMemory,
    BasePrimitiveLibrary,
    DefaultMemory,
    ExamplePrimitiveLibrary,
    Manager,
    Outcome,
)
from taig_core import ConditionalPrimitive as Cond


@pytest.fixture(autouse=True)
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)


def test_quickstart(capsys, tmp_path):
    COUNT = "count"
    HOW_COOL = "how cool is TAIG?"
    A_SET = "fun_set"
    A_GET = "fun_get"
    A_PRINT = "print_args"
    C_LESS = "less"
    mem = DefaultMemory()
    lib = ExamplePrimitiveLibrary()
    m = Manager(memory=mem, library=lib)
    m.create_new_ig()
    m.ig.add_action(A_SET, args=[COUNT, 5])
    m.ig.add_action(A_SET, args=[HOW_COOL, "So awesome and cool."])
    m.ig.add_if(C_LESS, args=[COUNT, 10])
    m.ig.add_action(A_PRINT, args=["The count is less than %d", 10])
    m.ig.add_else()
    m.ig.add_action(A_PRINT, args=["The count is NOT less than %d", 10])
    m.ig.add_end_if()
    m.ig.add_action(A_GET, args=[HOW_COOL])
    m.save_ig("graph.ig")
    m.load_ig("graph.ig")
    result = m.run()
    assert result.outcome is Outcome.COMPLETED
    assert capsys.readouterr().out == (
        "count set to 5\n"
        "how cool is TAIG? set to So awesome and cool.\n"
        "The count is less than 10\n"
        "how cool is TAIG?: So awesome and cool.\n")
    assert (tmp_path / "graph.ig").read_text().startswith("taig_graph: 1\n")


class DefaultMemory2(BaseMemory):
    def __init__(self):
        super(DefaultMemory2, self).__init__()  # noqa: UP008 - as printed in the thesis
        self.info = {}
        self.database_connection = None
        self.counter = 0
        self.whatever = "data"

    def memory_name(self):
        return "Another_Example_Memory"


class ExamplePrimitiveLibrary2(BasePrimitiveLibrary):
    def library_name(self):
        return "Example_Primitive_Library_2"

    def list_action_primitives(self):
        return [
            Action(fn_name='set', fn=self.set_value, human_name='Set Function',
                   human_description='Sets a value in the memory.'),
            Action("print_args", self.print_args, "Print with Args",
                   "Print the first argument interpolated with the second."),
            Action("dec", self.decrement, "Decrement Key",
                   "Decrement the value found at the specified key by 1"),
        ]

    def list_conditional_primitives(self):
        return [
            Cond('less', self.check_if_less, human_name='is less',
                 human_description="Checks if the value of a certain key is less than a given "
                                   "value. (Returns true if so.)")
        ]

    @staticmethod
    def print_args(memory, text, args):
        print(text % args)

    @staticmethod
    def set_value(memory, key, value):
        memory.info[key] = value
        print('%s set to %s' % (key, value))

    @staticmethod
    def decrement(memory, key):
        value = memory.info[key] - 1
        memory.info[key] = value
        print("%s: %s (decremented)" % (key, value))

    @staticmethod
    def check_if_less(memory, key, maximum):
        value = int(memory.info[key])
        return value < maximum


def test_b4_create_save_then_run_from_file(capsys):
    mem_obj = DefaultMemory2()
    eg_library = ExamplePrimitiveLibrary2()
    igm = Manager(library=eg_library, memory=mem_obj)
    ct = "count"
    igm.create_new_ig()
    igm.ig.add_action("set", args=[ct, 6])
    igm.ig.add_loop('less', args=[ct, 1], negation=True)
    igm.ig.add_if('less', args=[ct, 3])
    igm.ig.add_action("print_args", args=["count is less than %d", 3])
    igm.ig.add_else()
    igm.ig.add_action("print_args", args=["count is greater than or equal to %d", 3])
    igm.ig.add_end_if()
    igm.ig.add_action("dec", args=[ct])
    igm.ig.add_end_loop()
    igm.save_ig("graph_filename.ig")

    igm = Manager(library=ExamplePrimitiveLibrary2(), memory=DefaultMemory2())
    igm.load_ig("graph_filename.ig")
    igm.run()
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "count set to 6"
    assert lines[1:] == [
        "count is greater than or equal to 3", "count: 5 (decremented)",
        "count is greater than or equal to 3", "count: 4 (decremented)",
        "count is greater than or equal to 3", "count: 3 (decremented)",
        "count is greater than or equal to 3", "count: 2 (decremented)",
        "count is less than 3", "count: 1 (decremented)",
        "count is less than 3", "count: 0 (decremented)",
    ]


def test_b45_halt_condition(capsys):
    igm = Manager(library=ExamplePrimitiveLibrary(), memory=DefaultMemory())
    igm.create_new_ig()
    igm.ig.set_halt_condition("less_or_no_key", args=["key1", 7], negation=True)
    igm.ig.add_action("fun_set", args=["key1", 3])
    igm.ig.add_action("inc", args=["key1"])
    igm.ig.add_action("fun_set", args=["key1", 8])
    igm.ig.add_action("print_args", args=["never printed %s", "!"])
    result = igm.run()
    assert result.outcome is Outcome.HALTED
    assert "never printed" not in capsys.readouterr().out


def test_b46_nested_graphs_explicit_and_queued(capsys):
    igm = Manager(library=ExamplePrimitiveLibrary(), memory=DefaultMemory())
    igm.create_new_ig()
    igm.ig.add_action("print_args", args=["child ran %s", "once"])
    igm.save_ig("path-to-graph-as-string")
    igm.create_new_ig()
    igm.ig.add_action(igm.library.run_ig_name, args=["path-to-graph-as-string"])
    igm.ig.add_action("queue_ig", args=["path-to-graph-as-string"])
    igm.ig.add_action(igm.library.run_ig_name)
    assert igm.run().outcome is Outcome.COMPLETED
    assert capsys.readouterr().out == "child ran once\nchild ran once\n"


def test_run_ig_is_renamed_when_a_library_defines_its_own():
    class Clash(BasePrimitiveLibrary):
        def list_action_primitives(self):
            return [Action("run_ig", lambda memory: None)]

    lib = Clash()
    assert lib.run_ig_name == "run_ig_1"
    assert lib.get("run_ig_1").runs_graph  # declared on every primitive: no probing
    assert not lib.get("run_ig").runs_graph
