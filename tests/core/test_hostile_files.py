"""Hostile graph files are refused with a clear GraphFormatError; the limits of what a message can
carry are checked when a graph is validated, before any node runs.

The files under ``fixtures/hostile`` are the attacks: an alias bomb (~470 bytes that expand to
9**9 strings), arguments nested 5000 levels deep as YAML, JSON and listing, and arguments one
level beyond the wire's depth (with their neighbour one level within it).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from taig_core import (
    Executor,
    Graph,
    GraphFormatError,
    GraphStore,
    ValidationError,
    graph_from_json,
    graph_from_listing,
    graph_from_yaml,
    load_graph,
    validate,
)
from taig_core.limits import MAX_ARGS_CHARS, MAX_DEPTH, MAX_ITEMS, MAX_STRING, value_problem
from taig_interfaces_py import PrimitiveCall, deadline_in
from taig_interfaces_py.schema import SchemaError, check_json_value

HOSTILE = Path(__file__).parent / "fixtures" / "hostile"


def nested(levels: int, leaf: object = 1) -> object:
    value = leaf
    for _ in range(levels):
        value = [value]
    return value


@pytest.mark.parametrize("name, line, problem", [
    ("alias_bomb.yaml", 8, "YAML alias *a is not allowed"),
    ("deep_args.yaml", 4, f"nested deeper than a message can carry ({MAX_DEPTH} levels"),
    ("deep_args.json", None, f"nested deeper than a message can carry ({MAX_DEPTH} levels"),
    ("deep_args.listing", 3, f"nested deeper than a message can carry ({MAX_DEPTH} levels"),
    ("depth_17.yaml", 4, f"nested deeper than a message can carry ({MAX_DEPTH} levels"),
])
def test_hostile_files_are_refused_with_file_line_and_reason(name, line, problem):
    path = HOSTILE / name
    with pytest.raises(GraphFormatError) as caught:
        load_graph(path)
    assert problem in caught.value.problem
    assert caught.value.source == str(path)
    assert caught.value.line == line


def test_deep_files_are_refused_even_with_a_small_recursion_limit():
    """The checks never recurse per level: they hold with a limit far below the nesting."""
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(150)
    try:
        for name in ("deep_args.yaml", "deep_args.json", "deep_args.listing"):
            with pytest.raises(GraphFormatError):
                load_graph(HOSTILE / name)
    finally:
        sys.setrecursionlimit(old)


def test_the_deepest_arguments_the_wire_carries_load_and_fit_a_message():
    graph = load_graph(HOSTILE / "depth_16.yaml")
    args = graph.nodes[0].args
    assert args == (nested(15),)
    call = PrimitiveCall(request_id="r1", pid="log", args=args, deadline=deadline_in(5))
    assert call.args == args  # the wire takes what loading took
    with pytest.raises(SchemaError, match="nested deeper"):
        check_json_value([nested(16)], "args")  # and refuses what loading refuses


def test_yaml_anchors_without_aliases_still_load():
    graph = graph_from_yaml("nodes:\n  - &first {type: ACTION, pid: log, args: [hi]}\n")
    assert graph.nodes[0].args == ("hi",)


@pytest.mark.parametrize("digits", [5000])
def test_huge_integers_are_a_format_error_in_every_format(digits):
    number = "1" * digits
    with pytest.raises(GraphFormatError, match="invalid YAML"):
        graph_from_yaml(f"nodes:\n  - {{type: ACTION, pid: log, args: [{number}]}}\n")
    with pytest.raises(GraphFormatError, match="invalid JSON"):
        graph_from_json(f'{{"nodes": [{{"type": "ACTION", "pid": "log", "args": [{number}]}}]}}')
    with pytest.raises(GraphFormatError):
        graph_from_listing(f"START GRAPH\nlog [{number}]\nEND GRAPH\n")


def test_loading_refuses_arguments_too_large_for_a_message():
    text = "x" * (MAX_STRING + 1)
    with pytest.raises(GraphFormatError, match=f"more than {MAX_STRING}"):
        graph_from_json('{"nodes": [{"type": "ACTION", "pid": "log", "args": ["%s"]}]}' % text)
    with pytest.raises(GraphFormatError, match=f"more than the {MAX_ARGS_CHARS}"):
        graph_from_listing('START GRAPH\nlog ["%s", "%s"]\nEND GRAPH\n'
                           % ("y" * (MAX_ARGS_CHARS // 2), "y" * (MAX_ARGS_CHARS // 2)))


@pytest.mark.parametrize("args, problem", [
    (["key", nested(MAX_DEPTH)], f"nested deeper than {MAX_DEPTH} levels"),
    (["key", "z" * (MAX_STRING + 1)], f"more than {MAX_STRING}"),
    (["key", list(range(MAX_ITEMS + 1))], f"more than {MAX_ITEMS}"),
    (["a" * 600_000, "b" * 600_000], f"more than the {MAX_ARGS_CHARS} a message may carry"),
    (["key", "\x00" * 200_000], f"more than the {MAX_ARGS_CHARS} a message may carry"),
    (["key", ["a" * 600_000, ["b" * 600_000]]], f"more than the {MAX_ARGS_CHARS} a message"),
    (["key", {"k" * 600_000: 1, "j" * 600_000: 2}], f"more than the {MAX_ARGS_CHARS} a message"),
    (["key", [10**300] * 4000], f"more than the {MAX_ARGS_CHARS} a message may carry"),
], ids=["depth", "string", "items", "total", "escapes", "nested-total", "keys", "big-ints"])
def test_validation_reports_arguments_beyond_the_wire_limits_before_any_node_runs(
        library, memory, store, args, problem):
    graph = Graph("too_big")
    graph.add_action("log", args=["first"])
    graph.add_action("set", args=args)
    problems = validate(graph, library, store)
    assert [p.code for p in problems] == ["limits"]
    assert problems[0].node_index == 1
    assert problem in problems[0].message and "beyond what a message can carry" in problems[0].message
    with pytest.raises(ValidationError):
        Executor(library, memory, store).run(graph)
    assert memory.calls == []  # node 0 never ran


@pytest.mark.parametrize("args", [
    ["a" * (MAX_ARGS_CHARS - 4)],  # 2 quotes and 2 brackets: exactly the limit
    ["\x00" * (MAX_ARGS_CHARS // 6 - 1)],  # escaped 6 to 1, just within
    [{"k" * 1000: [1.5, None, True, -(10**17)]}] * 100,
    [10**300, "x" * 1000],
], ids=["at-limit", "escapes-within", "maps", "big-int"])
def test_arguments_within_the_limits_pass_validation(library, store, args):
    """The cheap size bound never refuses what fits: near the limit it measures exactly."""
    graph = Graph("fits")
    graph.add_action("log", args=["first"])
    graph.add_node("ACTION", "log", args)
    assert [p.code for p in validate(graph, library, store) if p.code == "limits"] == []


def test_validation_checks_the_halt_condition_arguments_too(library, store):
    graph = Graph("halt")
    graph.set_halt_condition("less", args=["k", nested(MAX_DEPTH)])
    graph.add_action("log", args=["x"])
    problems = validate(graph, library, store)
    assert [(p.code, p.node_index) for p in problems] == [("limits", None)]
    assert problems[0].message.startswith("halt condition:")


def test_value_problem_walks_shared_lists_as_often_as_they_appear():
    """An in-memory alias bomb (shared lists) is counted as sent, and stops at the budget."""
    value: object = ["lol"] * 9
    for _ in range(8):
        value = [value] * 9
    assert value_problem(value) == f"more than {MAX_ARGS_CHARS} values in all"


def test_graphs_written_today_still_load_and_validate(library, store):
    graph = Graph("fine")
    graph.add_action("set", args=["key", {"deep": nested(MAX_DEPTH - 2)}])
    store.save("fine", graph)
    loaded = store.load("fine")
    assert loaded.nodes == graph.nodes
    assert validate(loaded, library, store) == []


def test_store_refuses_a_hostile_file_it_holds(tmp_path):
    store = GraphStore(tmp_path)
    (tmp_path / "bomb.yaml").write_bytes((HOSTILE / "alias_bomb.yaml").read_bytes())
    with pytest.raises(GraphFormatError, match="alias"):
        store.load("bomb")


def test_only_regular_files_of_bounded_size_are_read(tmp_path, monkeypatch):
    from taig_core import formats

    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with pytest.raises(GraphFormatError, match="not a regular file"):
        load_graph(fifo)  # would block forever on open
    big = tmp_path / "big.yaml"
    big.write_text("nodes: []\n" + "#" * 200 + "\n")
    monkeypatch.setattr(formats, "MAX_GRAPH_FILE_BYTES", 100)
    with pytest.raises(GraphFormatError, match="larger than 100 bytes"):
        load_graph(big)
    monkeypatch.setattr(formats, "MAX_GRAPH_FILE_BYTES", 1000)
    assert load_graph(big).nodes == []


def test_line_endings_read_as_before(tmp_path):
    path = tmp_path / "crlf.listing"
    path.write_bytes(b"START GRAPH\r\nlog ``hi''\r\nEND GRAPH\r\n")
    assert load_graph(path).nodes[0].args == ("hi",)


def test_a_graph_too_deep_to_load_is_not_saved_either(store):
    graph = Graph("deep")
    graph.add_action("log", args=[nested(5000)])
    with pytest.raises(GraphFormatError, match="node 0: arguments nested deeper"):
        store.save("deep", graph)
    assert not store.directory.exists()  # nothing written, not even the directory
