"""The thesis's graph listings (4.2, 4.3, Appendix E) in config/graphs/thesis/ parse, compile,
match their manifest and survive a listing round trip."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from taig_core import Graph, NodeType, graph_from_listing, graph_to_listing

THESIS_DIR = Path(__file__).resolve().parents[2] / "config" / "graphs" / "thesis"
MANIFEST = yaml.safe_load((THESIS_DIR / "MANIFEST.yaml").read_text(encoding="utf-8"))
ENTRIES = MANIFEST["listings"]
CONDITION_TYPES = (NodeType.IF, NodeType.WHILE)
EXTRACTION_JUNK = ("\\", "hookrightarrow", "rightarrow", "begin{", "``", "''", "  ")


def _load(entry: dict) -> Graph:
    path = THESIS_DIR / entry["file"]
    return graph_from_listing(path.read_text(encoding="utf-8"), source=str(path))


def _pids(graph: Graph) -> set[str]:
    pids = {node.pid for node in graph.nodes if node.pid is not None}
    if graph.halt_condition is not None:
        pids.add(graph.halt_condition.pid)
    return pids


def _condition_pids(graph: Graph) -> set[str]:
    pids = {node.pid for node in graph.nodes if node.type in CONDITION_TYPES}
    if graph.halt_condition is not None:
        pids.add(graph.halt_condition.pid)
    return pids


def _shape(node):
    return None if node is None else (node.type, node.pid, node.args, node.negate)


def _strings(value):
    if isinstance(value, str):
        yield value
    elif isinstance(value, (list, tuple)):
        for item in value:
            yield from _strings(item)


@pytest.fixture(params=ENTRIES, ids=[e["file"] for e in ENTRIES])
def entry(request) -> dict:
    return request.param


def test_listing_parses_compiles_and_matches_manifest(entry):
    graph = _load(entry)
    graph.compile()
    assert len(graph.nodes) == entry["nodes"]
    assert (graph.halt_condition is not None) is entry["halt_condition"]
    assert _pids(graph) == set(entry["primitives"])
    assert _condition_pids(graph) == set(entry["conditions"])
    assert entry["primitives"] == sorted(entry["primitives"])


def test_listing_round_trip_keeps_nodes_and_halt_condition(entry):
    graph = _load(entry)
    again = graph_from_listing(graph_to_listing(graph))
    assert [_shape(n) for n in again.nodes] == [_shape(n) for n in graph.nodes]
    assert _shape(again.halt_condition) == _shape(graph.halt_condition)


def test_argument_strings_carry_no_extraction_artifacts(entry):
    graph = _load(entry)
    nodes = list(graph.nodes) + ([graph.halt_condition] if graph.halt_condition else [])
    for node in nodes:
        for text in _strings(node.args):
            assert text == text.strip(), (entry["file"], node.pid, text)
            for junk in EXTRACTION_JUNK:
                assert junk not in text, (entry["file"], node.pid, text)


def test_every_listing_file_is_in_the_manifest_once():
    files = [e["file"] for e in ENTRIES]
    assert len(files) == len(set(files))
    assert set(files) == {p.name for p in THESIS_DIR.glob("*.listing")}
    assert {p.name for p in THESIS_DIR.iterdir()} == set(files) | {"MANIFEST.yaml"}


def test_no_primitive_is_both_an_action_and_a_condition():
    actions: set[str] = set()
    conditions: set[str] = set()
    for e in ENTRIES:
        graph = _load(e)
        conditions |= _condition_pids(graph)
        actions |= {n.pid for n in graph.nodes if n.type is NodeType.ACTION}
    assert not actions & conditions


def test_gpsr_listing_reads_the_thesis_arguments():
    graph = _load(next(e for e in ENTRIES if e["file"] == "gpsr.listing"))
    first = graph.nodes[0]
    assert (first.type, first.pid, first.args) == (
        NodeType.ACTION, "say", ("Begin General Purpose Service Robot",))
    by_pid = {n.pid: n for n in graph.nodes if n.pid}
    assert by_pid["set_counter"].args == (0,)
    assert (by_pid["counter_less"].type, by_pid["counter_less"].args) == (NodeType.WHILE, (3,))
    assert by_pid["frame_heard"].negate is True
    assert by_pid["run_ig"].args == ()


def test_deliverobjfrom_halt_condition_and_nesting():
    graph = _load(next(e for e in ENTRIES if e["file"] == "deliverobjfrom.listing"))
    halt = graph.halt_condition
    assert (halt.pid, halt.args, halt.negate) == ("button_is_pressed", ("Stop Subtask",), False)
    depth, deepest = 0, 0
    for node in graph.nodes:
        if node.type in (NodeType.IF, NodeType.WHILE):
            depth += 1
            deepest = max(deepest, depth)
        elif node.type in (NodeType.END_IF, NodeType.END_WHILE):
            depth -= 1
    assert deepest == 4
    assert graph.nodes[5].args == (None,)  # search_for_catobj None


def test_not_transcribed_listings_have_reasons():
    for item in MANIFEST.get("not_transcribed", []):
        assert item["reason"]
        assert item["listing"] not in {e["listing"] for e in ENTRIES}
