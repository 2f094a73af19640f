"""The GPSR library holds every primitive of the thesis (Figures 4.4, 4.5, Appendix F) and every
thesis graph validates against it; the repaired listings say what was rebuilt."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from sim_robots.tasks.gpsr.language.frames import CONTRACT, FRAMESETS
from sim_robots.tasks.gpsr.library import NOT_IN_APPENDIX_F, SPELLING_ALIASES, frame_titles
from sim_robots.tasks.gpsr.primitives import ALIASES, FALLBACKS, NOT_SERVED_GRAPH, SUBTASKS
from sim_robots.tasks.gpsr.store import thesis_graphs_dir
from taig_core import PrimitiveKind, graph_from_listing, validate

THESIS = thesis_graphs_dir()
LISTINGS = sorted(p.stem for p in THESIS.glob("*.listing"))

APPENDIX_F_ACTIONS = {
    "add_location": "Process Location from Frame", "answer_question_gpsr": "Answer Frame (GPSR)",
    "approach_obj": "Approach Object", "begin_frame_listen": "Listen for Frame",
    "clear_subtask_info": "Clear Subtask Info", "count_ppl_with_attr": "Count People With Attribute",
    "count_objcats": "Count ObjCats", "find_any_person": "Search For Person",
    "find_person_in_place": "Find Person In Place", "go_to_location": "Go To Location",
    "inc_counter": "Increment Counter", "init_head": "Initialize Head",
    "learn_name_from_frame": "Learn Name From Frame",
    "load_gpsr_by_frame": "Load GPSR TAIG for Subtask", "match_frame": "Match Frame",
    "point": "Point At Location of Interest", "put_down_arm": "Put Down Arm",
    "queue_subtask_statement": "Queue Subtask Statement",
    "report_human_attribute": "Report Human Attribute", "run_ig": "Run Graph",
    "sa_frame": "Set Say Args for Frame", "sa_question_gpsr": "Set Say Args for Frame (GPSR)",
    "say": "Say", "say_with_args": "Say With Args",
    "search_extreme_objcat": "Search for Object with Property",
    "search_for_catobj": "Search For CatObj", "set_answer_gpsr": "Set Answer GSPR",
    "set_counter": "Set Counter", "set_helper_info": "Set Helper Info",
    "set_say_args_deliver_obj_from": "Setup Say Args for Deliver Object From",
}
APPENDIX_F_CONDITIONS = {
    "catobj_found": "Is Category or Object Found", "counter_less": "Is Counter Less Than",
    "found_objcat_extreme": "Found ObjCat Extreme", "frame_heard": "Has Frame Been Heard",
    "helper_response_heard": "Helper Response Heard",
    "human_attr_found": "Found Person of Particular Attribute",
    "is_answer_question_gpsr": "Is Answer Question GPSR", "is_report_name": "Report Name",
    "person_found": "Is Person Found", "person_of_interest_found": "Found Person of Interest",
    "positive_repsonse": "Positive Response", "button_is_pressed": "Button Is Pressed",
}


def test_every_thesis_primitive_is_there_with_its_name_and_description(library):
    for table, kind in ((APPENDIX_F_ACTIONS, PrimitiveKind.ACTION),
                        (APPENDIX_F_CONDITIONS, PrimitiveKind.CONDITION)):
        for pid, name in table.items():
            prim = library.get(pid)
            assert prim is not None, pid
            assert prim.kind is kind, pid
            if pid != "run_ig":
                assert (prim.human_name, bool(prim.human_description)) == (name, True), pid


def test_aliases_are_the_same_primitive(library):
    for alias, pid in SPELLING_ALIASES.items():
        assert library[alias].fn is library[pid].fn
        assert library[alias].kind is library[pid].kind
    assert set(library.pids()) >= NOT_IN_APPENDIX_F


@pytest.mark.parametrize("name", [*LISTINGS, NOT_SERVED_GRAPH])
def test_thesis_graph_validates_against_the_gpsr_library(name, library, store):
    assert [str(p) for p in validate(store.load(name), library, store)] == []


def test_every_command_frame_has_a_subtask_row():
    commands = set(FRAMESETS["gpsr"])
    assert set(SUBTASKS) == commands
    for frame, (say_specs, dest_specs) in SUBTASKS.items():
        keys = {k for g in CONTRACT[frame] for k in g.keys}
        for spec in say_specs + dest_specs:
            assert set(ALIASES.get(spec, (spec,))) & keys or spec in FALLBACKS, (frame, spec)


def test_every_command_frame_has_a_graph_follow_ours(store):
    assert {f for f in FRAMESETS["gpsr"] if not store.exists(f)} == set()
    assert not (THESIS / "follow.listing").exists()  # the thesis prints no follow listing


def test_frame_titles_come_from_the_manifest():
    titles = frame_titles(THESIS)
    assert titles["findobjcat"] == "to find an object in a room"
    assert titles["countgp"] == "to report how many people in a room satisfy certain criteria"


def test_repaired_listings_say_what_was_rebuilt():
    manifest = yaml.safe_load((THESIS / "MANIFEST.yaml").read_text(encoding="utf-8"))
    rebuilt = {e["file"]: e for e in manifest["listings"] if e.get("reconstructed")}
    assert set(rebuilt) == {"findobjcat.listing", "countgp.listing", "guidenostart.listing"}
    for file, entry in rebuilt.items():
        assert any(n.startswith("REPAIRED") for n in entry["notes"]), file
        assert "RECONSTRUCTED" in Path(THESIS / file).read_text(encoding="utf-8")
    assert manifest["not_transcribed"] == []
    # E.9 keeps the two nodes the seed printed, as its last two.
    countgp = graph_from_listing((THESIS / "countgp.listing").read_text(encoding="utf-8"))
    tail = [(n.pid, n.args) for n in countgp.nodes[-2:]]
    assert tail == [("go_to_location", ("designated_start",)),
                    ("say_with_args", ("I have found %s who are %s in the %s.",))]
