"""The block registry is open: a block kind defined here, outside taig_core, works everywhere.

``REPEAT n … END_REPEAT`` is registered by a fixture (and unregistered after, so the other tests
see only the thesis's blocks). It then compiles, validates, runs (with events, halt and cancel),
renders, is described in words, and round-trips through YAML, JSON and the listing format.
"""
from __future__ import annotations

import pytest

from taig_core import (
    EventKind,
    Executor,
    Graph,
    GraphFormatError,
    GraphStructureError,
    InteractiveManager,
    NodeType,
    Outcome,
    TraceRecorder,
    graph_from_json,
    graph_from_listing,
    graph_from_yaml,
    graph_to_dot,
    graph_to_json,
    graph_to_listing,
    graph_to_yaml,
    validate,
)
from taig_core.blocks import (
    Block,
    NodeForm,
    Role,
    Sequence,
    TaigError,
    UnknownNodeType,
    WhileBlock,
    node_spec,
    register_block,
    unregister_block,
)


class RepeatBlock(Block):
    """``REPEAT n`` body ``END_REPEAT``: the body runs n times (n a whole number ≥ 0)."""

    kind = "REPEAT"
    forms = (NodeForm("REPEAT", Role.OPEN, takes_args=True),
             NodeForm("END_REPEAT", Role.CLOSE, spellings=("ENDREPEAT",)))

    def __init__(self, node) -> None:
        super().__init__(node)
        self.body = Sequence()
        self.times = node.args[0]

    @classmethod
    def check_node(cls, node) -> None:
        if node.type.value == "REPEAT":
            n = node.args[0] if len(node.args) == 1 else None
            if type(n) is not int or n < 0:
                raise ValueError(f"a REPEAT node takes one whole number >= 0, got {list(node.args)}")

    def open(self) -> Sequence:
        return self.body

    def sequences(self) -> tuple[Sequence, ...]:
        return (self.body,)

    def execute(self, run, frame) -> None:
        for i in range(self.times):
            run.count(frame, self.node, i + 1)  # checks halt and cancel first
            run.run_sequence(self.body, frame)

    @classmethod
    def describe(cls, node, what: str) -> str:
        return f"repeat {node.args[0]} times" if node.args else "end repeat"

    def render(self, dot, entry):
        with dot.cluster(f"REPEAT {self.times}x", "#9575cd"):
            name = dot.enter(self.node, entry, shape="block")
            for src, label in dot.sequence(self.body, [(name, "")]):
                dot.edge(src, name, label or "again", "style=dashed, constraint=false")
        return [(name, "done")]


@pytest.fixture
def repeat():
    register_block(RepeatBlock)
    yield RepeatBlock
    unregister_block(RepeatBlock)


def repeat_graph(times: int = 3, inner: int | None = None) -> Graph:
    g = Graph("repeater")
    g.add_action("set", args=["n", 0])
    g.add_node("REPEAT", args=[times])
    g.add_action("inc", args=["n"])
    if inner is not None:
        g.add_node("REPEAT", args=[inner])
        g.add_action("inc", args=["inner"])
        g.add_node("END_REPEAT")
    g.add_node("END_REPEAT")
    g.add_action("log", args=["done"])
    return g


def test_repeat_compiles_validates_and_runs(repeat, library, memory):
    g = repeat_graph(3, inner=2)
    compiled = g.compile()
    assert [type(s).__name__ for s in compiled.root.steps] == ["ActionBlock", "RepeatBlock",
                                                               "ActionBlock"]
    assert validate(g, library) == []
    recorder = TraceRecorder()
    result = Executor(library, memory, observers=[recorder]).run(g)
    assert result.outcome is Outcome.COMPLETED
    assert memory.info["n"] == 3 and memory.info["inner"] == 6
    assert memory.calls[-1] == ("log", "done")
    repeats = [e.result for e in recorder.events
               if e.kind is EventKind.NODE_FINISHED and e.node_type == "REPEAT" and e.depth == 0
               and e.node_index == 1]
    assert repeats == [1, 2, 3]
    # set, 3 x (REPEAT, inc, 2 x (REPEAT, inc)), log
    assert result.steps == 1 + 3 * (2 + 2 * 2) + 1


def test_repeat_honours_halt_condition_and_zero(repeat, library, memory):
    g = repeat_graph(1000)
    g.add_node("REPEAT", args=[0])
    g.add_action("log", args=["never"])
    g.add_node("END_REPEAT")
    g.set_halt_condition("less", args=["n", 5], negation=True)  # halt once n >= 5
    result = Executor(library, memory).run(g)
    assert result.outcome is Outcome.HALTED
    assert memory.info["n"] == 5
    assert ("log", "never") not in memory.calls


@pytest.mark.parametrize("build, index, expected, detail", [
    (lambda g: g.add_node("END_REPEAT"), 0, "an ACTION, IF, WHILE or REPEAT node",
     "END_REPEAT without an open REPEAT"),
    (lambda g: (g.add_node("REPEAT", args=[2]), g.add_end_loop()), 1, "END_REPEAT",
     "END_WHILE without an open WHILE"),
    (lambda g: (g.add_loop("flag", ["x"]), g.add_node("END_REPEAT")), 1, "END_WHILE",
     "END_REPEAT without an open REPEAT"),
    (lambda g: g.add_node("REPEAT", args=[2]), None, "END_REPEAT", "never closed"),
])
def test_repeat_structure_errors(repeat, library, build, index, expected, detail):
    g = Graph("bad")
    build(g)
    with pytest.raises(GraphStructureError) as info:
        g.compile()
    assert (info.value.index, info.value.expected) == (index, expected)
    assert detail in str(info.value)
    assert [p.code for p in validate(g, library)] == ["structure"]


def test_repeat_node_rules(repeat):
    g = Graph("bad")
    for args in ([], [-1], ["three"], [1.5], [1, 2]):
        with pytest.raises(ValueError, match="one whole number"):
            g.add_node("REPEAT", args=args)
    with pytest.raises(ValueError, match="takes no primitive"):
        g.add_node("REPEAT", pid="inc", args=[2])
    with pytest.raises(ValueError, match="takes no arguments"):
        g.add_node("END_REPEAT", args=[1])


def test_repeat_round_trips_yaml_json_listing(repeat):
    g = repeat_graph(3, inner=2)
    g.set_halt_condition("flag", args=["stop"])
    for write, read in ((graph_to_yaml, graph_from_yaml), (graph_to_json, graph_from_json),
                        (graph_to_listing, graph_from_listing)):
        text = write(g)
        back = read(text)
        assert back.same_structure(g), text
        assert back.nodes[1].type is NodeType("REPEAT")
    yaml_text = graph_to_yaml(g)
    assert "{type: REPEAT, args: [3]}" in yaml_text and "{type: END_REPEAT}" in yaml_text
    listing = graph_to_listing(g)
    assert "\nREPEAT 3\n    inc ``n''\n    REPEAT 2\n" in listing and "\nEND REPEAT\n" in listing
    # other spellings and a bad count read from a file
    assert graph_from_yaml("nodes:\n  - {type: repeat, args: [1]}\n  - {type: endrepeat}\n"
                           ).nodes[1].type.value == "END_REPEAT"
    with pytest.raises(GraphFormatError, match="node 0: a REPEAT node takes one whole number"):
        graph_from_yaml("nodes:\n  - {type: REPEAT, args: [x]}\n  - {type: END_REPEAT}\n")
    with pytest.raises(GraphFormatError, match="takes no pid"):
        graph_from_json('{"nodes": [{"type": "REPEAT", "pid": "inc", "args": [1]}]}')
    with pytest.raises(GraphFormatError, match="NOT can only stand after IF, WHILE or HALT"):
        graph_from_listing("START GRAPH\nREPEAT 2\nNOT inc\nEND REPEAT\nEND GRAPH\n")
    with pytest.raises(GraphFormatError, match=":2: cannot read argument starting 'x'"):
        graph_from_listing("START GRAPH\nREPEAT x\nEND REPEAT\nEND GRAPH\n")


def test_repeat_renders_and_is_described(repeat, library, memory, tmp_path):
    g = repeat_graph(3)
    dot = graph_to_dot(g, library)
    assert 'label="REPEAT 3x"' in dot and "shape=hexagon" in dot
    assert 'label="again"' in dot and 'n1 -> n4 [label="done"]' in dot
    im = InteractiveManager(library, memory, ig_dir=tmp_path)
    words = im.describe_graph(g)
    assert "step 2: repeat 3 times" in words and "step 4: end repeat" in words


def test_unregistered_block_is_unknown_everywhere(library):
    register_block(RepeatBlock)
    unregister_block(RepeatBlock)
    with pytest.raises(UnknownNodeType, match="unknown node type 'REPEAT'"):
        Graph("g").add_node("REPEAT", args=[1])
    with pytest.raises(GraphFormatError, match="'type' must be one of"):
        graph_from_yaml("nodes:\n  - {type: REPEAT, args: [1]}\n")
    with pytest.raises(UnknownNodeType):
        node_spec("REPEAT")


def test_registration_is_checked():
    class Nameless(Block):
        forms = (NodeForm("X", Role.LEAF),)

    class Clash(Block):
        kind = "LOOPISH"
        forms = (NodeForm("LOOPISH", Role.OPEN), NodeForm("LOOP", Role.CLOSE))

    class Unclosed(Block):
        kind = "OPENER"
        forms = (NodeForm("OPENER", Role.OPEN),)

    with pytest.raises(TaigError, match="must declare 'kind' and 'forms'"):
        register_block(Nameless)
    with pytest.raises(TaigError, match="already used"):
        register_block(Clash)
    with pytest.raises(TaigError, match="one OPEN"):
        register_block(Unclosed)
    with pytest.raises(TaigError, match="registered already"):
        register_block(WhileBlock)
    with pytest.raises(TaigError, match="cannot be unregistered"):
        unregister_block(WhileBlock)
    with pytest.raises(TaigError, match="not a Block"):
        register_block(dict)


def test_unknown_node_type_is_a_clear_error_at_every_entry_point():
    with pytest.raises(UnknownNodeType, match="unknown node type 'JUMP'.*ACTION, IF, ELSE"):
        Graph("g").add_node("JUMP")
    with pytest.raises(GraphFormatError, match="'type' must be one of"):
        graph_from_json('{"nodes": [{"type": "JUMP"}]}')


def test_a_block_must_say_how_it_runs_and_draws():
    class Mute(Block):
        kind = "MUTE"
        forms = (NodeForm("MUTE", Role.LEAF, takes_args=False),)

    with pytest.raises(TaigError, match="must define execute, render"):
        register_block(Mute)


def test_a_block_that_raises_fails_the_run_instead_of_escaping(library, memory):
    class Broken(Block):
        kind = "BROKEN"
        forms = (NodeForm("BROKEN", Role.LEAF, takes_args=False),)

        def execute(self, run, frame):
            raise KeyError("bug in a plug-in")

        def render(self, dot, entry):
            return entry

    register_block(Broken)
    try:
        g = Graph("broken")
        g.add_node("BROKEN")
        result = Executor(library, memory).run(g)
        assert result.outcome is Outcome.FAILED
        assert "block BROKEN at node 0" in result.error and "bug in a plug-in" in result.error
    finally:
        unregister_block(Broken)
