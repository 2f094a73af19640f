"""The GPSR primitive library: every primitive of the thesis's GPSR task (Figures 4.4, 4.5 and
Appendix F) with the thesis's ids, names and descriptions, bound to the functions of
:mod:`sim_robots.tasks.gpsr.primitives`.

:data:`ACTIONS` and :data:`CONDITIONS` are the table; :data:`SPELLING_ALIASES` adds the other spellings
of an id the thesis uses (the same function, so every listing runs as printed). Three primitives the listings use are in no table of the thesis (``is_cat``,
``get_obj_loc`` in Appendix E; ``button_is_pressed`` only in Figure 4.5): their names and
descriptions are ours, marked in :data:`NOT_IN_APPENDIX_F`. Appendix F spells the id
``positive_repsonse`` (an alias here); the listings use ``positive_response``.
"""
from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from sim_robots.tasks.gpsr import primitives as p
from sim_robots.tasks.gpsr.language.arena import Arena
from sim_robots.tasks.gpsr.memory import GpsrMemory
from sim_robots.tasks.gpsr.store import (
    LayeredStore,
    gpsr_store,
    task_graphs_dir,
    thesis_graphs_dir,
)
from sim_robots.tasks.gpsr.world_api import GpsrWorld
from taig_core import ActionPrimitive, BasePrimitiveLibrary, ConditionalPrimitive
from taig_core.safe_yaml import read_yaml_file

Row = tuple[str, Callable[..., Any], str, str]

ACTIONS: tuple[Row, ...] = (
    ("add_location", p.add_location, "Process Location from Frame",
     "Add any beacons, placements, or rooms specified in the most recent Frame to appropriate "
     "locations in memory (destinations and say_args)"),
    ("answer_question_gpsr", p.answer_question_gpsr, "Answer Frame (GPSR)",
     "Answer a question asked by a human in the context of a GPSR subtask interaction"),
    ("approach_obj", p.approach_obj, "Approach Object", "Approach object in front of Pepper"),
    ("begin_frame_listen", p.begin_frame_listen, "Listen for Frame",
     "Listen for a command or statement (subscribe to topic to which the speech module will "
     "publish frame information)"),
    ("clear_subtask_info", p.clear_subtask_info, "Clear Subtask Info",
     "Clear values in memory after GPSR subtask is complete"),
    ("count_ppl_with_attr", p.count_ppl_with_attr, "Count People With Attribute",
     "Count the number of people who have a particular attribute"),
    ("count_objcats", p.count_objcats, "Count ObjCats",
     "search the room in order to count how many of the object or category there are. if none "
     "is specified, retrieve from memory. save this inormation to memory and queue it in "
     "say_args"),
    ("find_any_person", p.find_any_person, "Search For Person",
     "Look arond until Pepper sees any human"),
    ("find_person_in_place", p.find_person_in_place, "Find Person In Place",
     "Search for a person by spinning in a circle until the person is found"),
    ("get_obj_loc", p.get_obj_loc, "Get Object Location",
     "Look up the default location of the object (or category) and make it the next place to "
     "go to"),
    ("follow_person", p.follow_person, "Follow Person",
     "Follow the person found last, tracking them in the camera and keeping a distance, "
     "until they stop; note whether they stopped at the subtask's destination"),
    ("look_for_companion", p.look_for_companion, "Look For Companion",
     "After guiding or following a person, look around with the camera for someone who looks "
     "like them and has come along; note whether they did (person_followed tells)"),
    ("end_step", p.end_step, "End Chained Step",
     "For a chained GPSR command, judge the step just served; when it failed, say why and "
     "drop the steps after it"),
    ("go_to_location", p.go_to_location, "Go To Location",
     "Go to the Location specified by the string passed as argument. If string is None, go to "
     "a location specified in memory."),
    ("inc_counter", p.inc_counter, "Increment Counter", "Increment the counter variable by 1"),
    ("init_head", p.init_head, "Initialize Head", "Put head facing forward and up"),
    ("learn_name_from_frame", p.learn_name_from_frame, "Learn Name From Frame",
     "put name learned from recent frame into memroy and say_args"),
    ("load_gpsr_by_frame", p.load_gpsr_by_frame, "Load GPSR TAIG for Subtask",
     "For GPSR, determine the appropriate TAIG to run as a child graph based on the command "
     "frame, and note this graph in memory"),
    ("match_frame", p.match_frame, "Match Frame",
     "Check the last speech heard (or series of speech), and determin the Frame of the "
     "question being asked / statement being made. Specify this frame on "
     "memory.last_question_frame"),
    ("point", p.point, "Point At Location of Interest", "Point at a specified coordinate"),
    ("put_down_arm", p.put_down_arm, "Put Down Arm", "Pepper lowers any raised arms"),
    ("queue_subtask_statement", p.queue_subtask_statement, "Queue Subtask Statement",
     "For GPSR, parse a command frame and and add parameter information to memory"),
    ("report_human_attribute", p.report_human_attribute, "Report Human Attribute",
     "Save a person's attributes and room they are in to say_args in memory"),
    ("sa_frame", p.sa_frame, "Set Say Args for Frame",
     "Set [say] arguments on memory from the frame in preparation for repeating the question "
     "or command in Pepper's own words"),
    ("sa_question_gpsr", p.sa_question_gpsr, "Set Say Args for Frame (GPSR)",
     "Set [say] arguments on memory from the frame in preparation for repeating the GPSR "
     "command in Pepper's own words"),
    ("say", p.say, "Say", "Perform Text to Speech on the Input Argument"),
    ("say_with_args", p.say_with_args, "Say With Args",
     "Perform Text to Speech on Input Argument as a template, filling in certain strings from "
     "say_args list in memory"),
    ("search_extreme_objcat", p.search_extreme_objcat, "Search for Object with Property",
     "search current room for a specified object that has the specified property (if not "
     "explicitly specified, object and attribute retrieved from memory). announce when done "
     "searching, and save information to memory"),
    ("search_for_catobj", p.search_for_catobj, "Search For CatObj",
     "Search the current room for the specified thing (if object, search for the object, if a "
     "category, search for any object in that category) Pepper will go to the center of the "
     "room and spin around, or for a large room, go to certain specific points in the room "
     "and spin around in those locations in order to search"),
    ("set_answer_gpsr", p.set_answer_gpsr, "Set Answer GSPR",
     "queue say_args in memory with appropriate conversation starter that Pepper was "
     "requested to use to begin a conversation with a person during a GPSR subtask"),
    ("take_step", p.take_step, "Take Chained Step",
     "For a chained GPSR command, make its next step the frame to serve"),
    ("set_counter", p.set_counter, "Set Counter", "Set the counter variable to a value"),
    ("set_helper_info", p.set_helper_info, "Set Helper Info",
     "If Pepper has found a human during the most recent search, save their detected "
     "attributes to memory (i.e. shirt color) in preparation for asking them for help moving "
     "an object"),
    ("set_say_args_deliver_obj_from", p.set_say_args_deliver_obj_from,
     "Setup Say Args for Deliver Object From",
     "in the Deliver Object From subtask, take the information about locations, person name, "
     "and object and queue them in say_args in memory to be put into say args templates when "
     "say_args is next called"),
)
"""Appendix F's actions (plus ``get_obj_loc``), as (id, function, name, description)."""

CONDITIONS: tuple[Row, ...] = (
    ("button_is_pressed", p.button_is_pressed, "Button Is Pressed",
     "Are any of the specified buttons (displayed on Pepper's screen) pressed since they were "
     "displayed (or since last reset)?"),
    ("catobj_found", p.catobj_found, "Is Category or Object Found",
     "Has a Category or Object been found in the most recent search"),
    ("counter_less", p.counter_less, "Is Counter Less Than",
     "Check if the counter variable is less than the passed argument x"),
    ("found_objcat_extreme", p.found_objcat_extreme, "Found ObjCat Extreme",
     "Has recent search resulted in finding an object (or object in a particular category) "
     "matching the appropriate attributes, and been stored in memory?"),
    ("frame_heard", p.frame_heard, "Has Frame Been Heard",
     "Check if any frame has been detected since listening was last begun"),
    ("helper_response_heard", p.helper_response_heard, "Helper Response Heard",
     "Has a request for help been answered (in any manner)"),
    ("human_attr_found", p.human_attr_found, "Found Person of Particular Attribute",
     "Has recent search discovered a person matching the particular attributes noted in "
     "memory?"),
    ("is_answer_question_gpsr", p.is_answer_question_gpsr, "Is Answer Question GPSR",
     "Is the GPSR task involving answering a question from a person?"),
    ("is_cat", p.is_cat, "Is Category",
     "Does the command name a category of objects rather than an object?"),
    ("is_report_name", p.is_report_name, "Report Name", "Is Pepper to report a person's name?"),
    ("step_left", p.step_left, "Chained Step Left",
     "Does the chained GPSR command have a step to take, with no step failed so far?"),
    ("person_found", p.person_found, "Is Person Found",
     "has a person been found in the most recent search"),
    ("person_followed", p.person_followed, "Person Followed",
     "Did the person followed last stop at the destination of the subtask (after "
     "look_for_companion: did the person guided come along)?"),
    ("person_of_interest_found", p.person_of_interest_found, "Found Person of Interest",
     "Has recent search populated persons_of_interest in memory (ie because they have a "
     "certain attribute)"),
    ("positive_response", p.positive_response, "Positive Response",
     "Assuming the most recent frame was either a \"yes\" or \"no\" category of response from "
     "a human, was the response \"yes\"/\"agree\" etc?"),
)
"""Appendix F's conditions (plus ``button_is_pressed`` of Figure 4.5 and ``is_cat``)."""

SPELLING_ALIASES: dict[str, str] = {
    "clear_subtask_statement": "clear_subtask_info",
    "report_human_attr": "report_human_attribute",
    "begin_qframe_listen": "begin_frame_listen",
    "positive_repsonse": "positive_response",
}
"""Other spellings of an id in the thesis: the listings print the first three (Listing 4.2,
E.12, 4.3) where Appendix F names the primitive otherwise; Appendix F spells the last. Each
alias is the same primitive under that id, so every graph runs as printed."""

NOT_IN_APPENDIX_F = frozenset({"get_obj_loc", "is_cat", "button_is_pressed", "follow_person",
                               "person_followed", "look_for_companion", "step_left",
                               "take_step", "end_step"})
"""Primitives that Appendix F does not list (their names and descriptions, except Figure 4.5's
``button_is_pressed``, are ours): three the listings use; the three of our own follow graph
(``config/gpsr/graphs/follow.listing``; the thesis prints no follow listing), of which
``look_for_companion`` and ``person_followed`` also end the guide listings (E.17-E.20, the
nodes marked ours in their MANIFEST): the camera checks who came along; and the three of our
``gpsr_sequence`` graph, which serves a chained command step by step."""

_TITLE = re.compile(r'TAIG for "(?P<title>[^"]+)"')


def frame_titles(thesis_dir: str | Path) -> dict[str, str]:
    """Each subtask graph's task in words (``findobjcat`` -> ``to find an object in a room``),
    from the listings' titles in the thesis directory's MANIFEST.yaml."""
    manifest = read_yaml_file(Path(thesis_dir) / "MANIFEST.yaml")  # GraphFormatError if bad
    titles = {}
    for entry in manifest["listings"]:
        found = _TITLE.search(entry.get("title", ""))
        if found is not None:
            words = found.group("title").rstrip(".")
            titles[Path(entry["file"]).stem] = "to " + words[0].lower() + words[1:]
    return titles


class GpsrLibrary(BasePrimitiveLibrary):
    """The thesis's GPSR primitives for the simulated robot (memory:
    :class:`~sim_robots.tasks.gpsr.memory.GpsrMemory`)."""

    def library_name(self) -> str:
        return "gpsr"

    def list_action_primitives(self) -> list[ActionPrimitive]:
        return [ActionPrimitive(*row) for row in _with_aliases(ACTIONS)]

    def list_conditional_primitives(self) -> list[ConditionalPrimitive]:
        return [ConditionalPrimitive(*row) for row in _with_aliases(CONDITIONS)]


def _with_aliases(rows: tuple[Row, ...]) -> list[Row]:
    by_pid = {row[0]: row for row in rows}
    return [*rows, *((alias, *by_pid[pid][1:]) for alias, pid in SPELLING_ALIASES.items()
                     if pid in by_pid)]


def gpsr_memory(world: GpsrWorld, arena: Arena, store: LayeredStore | None = None) -> GpsrMemory:
    """A GPSR memory over ``world``, finding subtask graphs in ``store`` (default:
    :func:`gpsr_store`) and saying the tasks' titles from the MANIFESTs (the thesis's, then
    the task's own graphs')."""
    return GpsrMemory(world, arena, store if store is not None else gpsr_store(),
                      gpsr_titles())


def gpsr_titles() -> dict[str, str]:
    """Every subtask graph's task in words: the thesis listings' titles, and our own graphs'
    (``config/gpsr/graphs/MANIFEST.yaml``)."""
    return {**frame_titles(task_graphs_dir()), **frame_titles(thesis_graphs_dir())}
