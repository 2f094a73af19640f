"""The thesis listings' repaired typos (MANIFEST ``repairs``) are repaired, no template is left
unfilled, and the listings' directory lists graphs only (not its MANIFEST)."""
from __future__ import annotations

import re

import pytest
import yaml

from sim_robots.tasks.gpsr.store import gpsr_store, thesis_graphs_dir
from taig_core import GraphStore, graph_from_listing

THESIS = thesis_graphs_dir()
MANIFEST = yaml.safe_load((THESIS / "MANIFEST.yaml").read_text(encoding="utf-8"))
_PAIR = re.compile(r"``(?P<printed>.+?)'' -> ``(?P<here>.+?)''")
REPAIRS = [(e["file"], m["printed"], m["here"]) for e in MANIFEST["listings"]
           for note in e.get("repairs", ()) for m in _PAIR.finditer(note)]


def test_manifest_lists_repairs():
    assert len(REPAIRS) >= 15
    assert {f for f, _, _ in REPAIRS} >= {"retrieveobjfrom.listing", "findobjcat.listing",
                                          "guide.listing", "guidenostart.listing"}


@pytest.mark.parametrize("file, printed, here", REPAIRS,
                         ids=[f"{f}:{p}" for f, p, _ in REPAIRS])
def test_each_repair_is_in_its_listing(file, printed, here):
    graph = graph_from_listing((THESIS / file).read_text(encoding="utf-8"))
    said = [a for n in graph.nodes for a in n.args if isinstance(a, str)]
    assert not any(printed in s for s in said)
    assert any(here in s for s in said)


def test_no_template_has_a_bare_percent():
    for path in sorted(THESIS.glob("*.listing")):
        graph = graph_from_listing(path.read_text(encoding="utf-8"))
        for node in graph.nodes:
            for arg in node.args:
                if isinstance(arg, str):
                    assert not re.search(r"%(?![sd])", arg), (path.name, arg)


def test_graph_names_leave_the_manifest_out():
    names = GraphStore(THESIS).names()
    assert "MANIFEST" not in names and "gpsr" in names
    assert "MANIFEST" not in gpsr_store().names()
    assert not gpsr_store().exists("MANIFEST")


def test_deliverobjfrom_greets_the_receiver_with_its_template_filled(arena, make_house, library,
                                                                     parser):
    from sim_robots.tasks.gpsr.library import gpsr_memory
    from taig_core import Executor, Outcome
    world = make_house(location="counter")
    store = gpsr_store()
    memory = gpsr_memory(world, arena, store)
    memory.last_question_frame = parser.parse("bring the apple from the counter to james at "
                                              "the bed")
    result = Executor(library, memory, store, poll_period=0.005).run(
        store.load("deliverobjfrom"))
    assert result.outcome is Outcome.COMPLETED, result.error
    assert "I see a person here. Excuse me, the person wearing a red helped me bring the apple " \
        "at the counter over. You must be James at the bed. Please take the object from my " \
        "helper." in world.said
    assert world.held == {"apple": "James"}
