"""Property tests: round trips, random utterances, random node lists."""
from __future__ import annotations

import tempfile

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taig_core import (
    DefaultMemory,
    ExamplePrimitiveLibrary,
    Graph,
    GraphStructureError,
    InteractiveManager,
    Node,
    NodeType,
    graph_from_json,
    graph_from_listing,
    graph_from_yaml,
    graph_to_json,
    graph_to_listing,
    graph_to_yaml,
)

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=False, allow_infinity=False, width=32),
    st.text(st.characters(blacklist_categories=("Cs",)), max_size=20))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=3), max_leaves=6)
pids = st.from_regex(r"[a-z][a-z0-9_]{0,12}", fullmatch=True)


@st.composite
def balanced_graphs(draw) -> Graph:
    graph = Graph(draw(st.one_of(st.none(), pids)))
    open_blocks: list[str] = []
    for _ in range(draw(st.integers(0, 25))):
        choice = draw(st.sampled_from(["action", "if", "while", "else", "close"]))
        if choice == "action":
            graph.add_action(draw(pids), draw(st.lists(values, max_size=3)))
        elif choice == "if":
            graph.add_if(draw(pids), draw(st.lists(values, max_size=2)), draw(st.booleans()))
            open_blocks.append("if")
        elif choice == "while":
            graph.add_loop(draw(pids), draw(st.lists(values, max_size=2)), draw(st.booleans()))
            open_blocks.append("while")
        elif choice == "else" and open_blocks and open_blocks[-1] == "if":
            graph.add_else()
            open_blocks[-1] = "else"
        elif choice == "close" and open_blocks:
            kind = open_blocks.pop()
            graph.add_end_loop() if kind == "while" else graph.add_end_if()
    while open_blocks:
        graph.add_end_loop() if open_blocks.pop() == "while" else graph.add_end_if()
    if draw(st.booleans()):
        graph.set_halt_condition(draw(pids), draw(st.lists(values, max_size=2)), draw(st.booleans()))
    return graph


@settings(max_examples=100, deadline=None)
@given(balanced_graphs())
def test_round_trips_yaml_json_listing(graph):
    graph.compile()
    for dump, load in ((graph_to_yaml, graph_from_yaml), (graph_to_json, graph_from_json),
                       (graph_to_listing, graph_from_listing)):
        back = load(dump(graph))
        assert back.nodes == graph.nodes, dump.__name__
        assert back.halt_condition == graph.halt_condition
    # and through both: YAML -> graph -> listing -> graph -> YAML
    again = graph_from_listing(graph_to_listing(graph_from_yaml(graph_to_yaml(graph))))
    assert graph_to_yaml(again).split("\n", 2)[2] == graph_to_yaml(graph).split("\n", 2)[2]


node_types = st.sampled_from(list(NodeType))


@settings(max_examples=300, deadline=None)
@given(st.lists(node_types, max_size=20))
def test_random_node_lists_compile_or_fail_clearly(types):
    nodes = [Node(i, t, "p" if t.takes_primitive else None) for i, t in enumerate(types)]
    try:
        Graph("random", nodes).compile()
    except GraphStructureError as exc:
        assert exc.index is None or 0 <= exc.index < len(nodes)
        assert exc.expected and "unbalanced graph" in str(exc)


_IM_DIR = tempfile.mkdtemp(prefix="taig-im-props-")


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.one_of(
    st.text(max_size=40),
    st.sampled_from(["I will teach you to x", "yes", "no", "if x is less than 3", "else",
                     "end if", "while not x is less than 2", "end loop", "done learning",
                     "run x", "undo", "never mind", "delete step 1", "insert else before step 1",
                     "show me x", "I will change x", "set x to 2", "inc x", "stop",
                     "run ../../x", "what can you do"])), max_size=12))
def test_random_utterances_never_raise(utterances):
    im = InteractiveManager(library=ExamplePrimitiveLibrary(), memory=DefaultMemory(),
                            ig_dir=_IM_DIR)
    for text in utterances:
        reply = im.parse_input_text(text)
        assert isinstance(reply, str)
        assert "something went wrong" not in reply, (text, reply)
