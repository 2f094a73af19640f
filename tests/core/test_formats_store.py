"""Graph files: YAML/JSON/listing round trips, load errors, the graph store's safety rules."""
from __future__ import annotations

import json
import os
import time

import pytest

from taig_core import (
    Graph,
    GraphFormatError,
    GraphNameError,
    GraphNotFoundError,
    GraphStore,
    graph_from_json,
    graph_from_listing,
    graph_from_yaml,
    graph_to_json,
    graph_to_listing,
    graph_to_yaml,
    load_graph,
    save_graph,
)
from taig_core.store import normalize_graph_name


def sample() -> Graph:
    g = Graph("sample", description="a bit of everything")
    g.set_halt_condition("less_or_no_key", args=["key1", 7], negation=True)
    g.add_action("fun_set", args=["count", 5])
    g.add_loop("less", args=["count", 1], negation=True)
    g.add_if("less", args=["count", 3])
    g.add_action("print_args", args=["count is less than %d", 3])
    g.add_else()
    g.add_action("print_args", args=["it's ''quoted'' \n twice", 2.5])
    g.add_end_if()
    g.add_action("dec", args=["count"])
    g.add_end_loop()
    g.add_action("odd", args=[None, True, [1, "two"], {"k": "v"}, -3, ""])
    g.add_action("run_ig")
    return g


@pytest.mark.parametrize("dump, load", [(graph_to_yaml, graph_from_yaml),
                                        (graph_to_json, graph_from_json),
                                        (graph_to_listing, graph_from_listing)])
def test_round_trips_are_lossless(dump, load):
    g = sample()
    back = load(dump(g))
    assert back.nodes == g.nodes
    assert back.halt_condition == g.halt_condition
    assert back.name == g.name and back.description == g.description


def test_yaml_carries_schema_version_and_reads_like_a_listing():
    text = graph_to_yaml(sample())
    assert text.startswith("taig_graph: 1\n")
    assert "  - {type: WHILE, pid: less, args: [count, 1], negate: true}" in text


def test_listing_format_reads_thesis_style():
    text = """
    START GRAPH
    say ``Begin General Purpose Service Robot''
    set_counter [0]
    WHILE counter_less [3]
        begin_frame_listen ``gpsr_category_2''
        WHILE NOT frame_heard
        END LOOP
        find_any_person [None, None]
        go_to_location None
    END LOOP
    END GRAPH
    """
    g = graph_from_listing(text)
    assert [n.type.value for n in g.nodes] == [
        "ACTION", "ACTION", "WHILE", "ACTION", "WHILE", "END_WHILE", "ACTION", "ACTION",
        "END_WHILE"]
    assert g.nodes[1].args == (0,)
    assert g.nodes[4].negate and g.nodes[4].pid == "frame_heard"
    assert g.nodes[6].args == (None, None)
    assert g.nodes[7].args == (None,)
    g.compile()


@pytest.mark.parametrize("text, line, problem", [
    ("say ``hi''\n", 1, "expected 'START GRAPH'"),
    ("START GRAPH\nsay ``unclosed\nEND GRAPH\n", 2, "never closed"),
    ("START GRAPH\nsay hello\nEND GRAPH\n", 2, "quote text"),
    ("START GRAPH\nsay ``x''\n", None, "never closed by 'END GRAPH'"),
    ("START GRAPH\nEND GRAPH\nsay ``late''\n", 3, "after 'END GRAPH'"),
])
def test_listing_errors_name_line_and_problem(text, line, problem):
    with pytest.raises(GraphFormatError) as info:
        graph_from_listing(text, source="bad.listing")
    assert info.value.line == line
    assert problem in str(info.value)
    assert str(info.value).startswith("bad.listing")


@pytest.mark.parametrize("text, line, problem", [
    ("nodes: [\n", 2, "invalid YAML"),
    ("taig_graph: 9\nnodes: []\n", 1, "unsupported schema version"),
    ("nodes:\n  - {type: ACTION}\n", 2, "needs a string 'pid'"),
    ("nodes:\n  - {type: ACTION, pid: a}\n  - {type: JUMP}\n", 3, "'type' must be one of"),
    ("nodes:\n  - {type: ACTION, pid: a, args: 5}\n", 2, "'args' must be a list"),
    ("nodes:\n  - {type: ACTION, pid: a, negate: true}\n", 2, "only IF and WHILE"),
    ("nodes:\n  - {type: ELSE, pid: a}\n", 2, "takes no pid"),
    ("name: x\n", None, "'nodes' must be a list"),
    ("nodes: []\nbogus: 1\n", 1, "unknown top-level field"),
    ("!!python/object:os.system {}\n", 1, "invalid YAML"),
])
def test_yaml_errors_name_line_and_problem(text, line, problem):
    with pytest.raises(GraphFormatError) as info:
        graph_from_yaml(text, source="g.yaml")
    assert problem in str(info.value)
    assert info.value.line == line


def test_json_errors_have_line_numbers():
    with pytest.raises(GraphFormatError) as info:
        graph_from_json('{\n "nodes": [\n }', source="g.json")
    assert info.value.line == 3


def test_load_missing_file_creates_nothing(tmp_path):
    target = tmp_path / "nowhere" / "g.yaml"
    with pytest.raises(GraphFormatError, match="no such graph file"):
        load_graph(target)
    assert not (tmp_path / "nowhere").exists()
    store = GraphStore(tmp_path / "store")
    with pytest.raises(GraphNotFoundError):
        store.load("ghost")
    assert not (tmp_path / "store").exists()


def test_save_and_load_by_suffix(tmp_path):
    g = sample()
    for suffix in (".yaml", ".json", ".listing", ".ig"):
        path = save_graph(tmp_path / f"g{suffix}", g)
        assert load_graph(path).nodes == g.nodes
    assert json.loads((tmp_path / "g.json").read_text())["taig_graph"] == 1
    with pytest.raises(GraphFormatError, match="unknown graph file suffix"):
        save_graph(tmp_path / "g.pickle", g)


def test_atomic_write_leaves_old_file_when_writing_fails(tmp_path, monkeypatch):
    path = tmp_path / "g.yaml"
    save_graph(path, sample())
    before = path.read_text()

    def broken_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="disk full"):
        save_graph(path, Graph("other"))
    assert path.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.yaml"]  # no temp file left


@pytest.mark.parametrize("name", ["../../x", "/etc/passwd", "a/b", "a\\b", "..", ".hidden",
                                  "", "   ", "x\x00y", "bad:name", "a" * 300])
def test_unsafe_names_rejected(store, name):
    with pytest.raises(GraphNameError):
        store.save(name, Graph())
    assert not store.directory.exists()


def test_names_normalised_and_case_insensitive_lookup(store):
    assert normalize_graph_name("  spin   search ") == "spin_search"
    path = store.save("Spin Search", Graph())
    assert path.name == "Spin_Search.yaml"
    assert store.exists("spin search") and store.exists("SPIN_SEARCH")
    assert store.load("spin search").name == "Spin_Search"
    store.save("graph.ig", Graph())
    assert store.path_for("graph.ig").name == "graph.ig"
    assert store.names() == ["Spin_Search", "graph"]
    assert store.delete("graph") and not store.exists("graph.ig")


@pytest.fixture
def umask():
    """Set a umask for the test, and restore the old one after it."""
    old = os.umask(0o022)
    try:
        yield os.umask
    finally:
        os.umask(old)


@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_graphs_are_written_with_the_users_umask(store, umask, mask, mode):
    umask(mask)
    path = store.save("shared", sample())
    assert path.stat().st_mode & 0o777 == mode
    path = store.save("shared", Graph("again"))  # a rewrite too (a new file replaces the old)
    assert path.stat().st_mode & 0o777 == mode


def test_stale_temp_files_of_a_killed_save_are_removed(store):
    store.save("kept", sample())
    directory = store.directory
    stale = [directory / ".kept.yaml.ab12cd34.tmp", directory / ".gone.json.x_y_z_01.tmp"]
    fresh = directory / ".kept.yaml.0f0f0f0f.tmp"  # a save in progress in another process
    other = [directory / ".notes.tmp", directory / ".kept.pickle.ab12cd34.tmp"]  # not ours
    for path in [*stale, fresh, *other]:
        path.write_text("half a graph")
    old = time.time() - 3600
    for path in [*stale, *other]:
        os.utime(path, (old, old))
    store.save("another", Graph())
    left = sorted(p.name for p in directory.iterdir())
    assert left == sorted(["kept.yaml", "another.yaml", fresh.name] + [p.name for p in other])
    assert store.names() == ["another", "kept"]


def test_remove_stale_temp_files_reports_what_it_removed(store):
    assert store.remove_stale_temp_files() == []  # no directory yet: nothing, and none created
    assert not store.directory.exists()
    store.save("g", Graph())
    leftover = store.directory / ".g.yaml.12345678.tmp"
    leftover.write_text("")
    assert store.remove_stale_temp_files(max_age=60) == []
    assert store.remove_stale_temp_files(max_age=-1) == [leftover]
    assert not leftover.exists()
