"""The GPSR primitives of the thesis (Figures 4.4, 4.5 and Appendix F), as functions of a
:class:`~sim_robots.tasks.gpsr.memory.GpsrMemory`.

Every function takes the memory first and acts through ``memory.world`` (the robot's abilities,
:mod:`sim_robots.tasks.gpsr.world_api`); the long ones (moving, scanning) take the cancel token
keyword-only, so Stop Subtask or a cancel reaches them on the way.

The per-frame knowledge the thesis kept in its ``queue_subtask_statement`` is data here:
:data:`SUBTASKS` gives, for each command frame, the parameters its first ``say_with_args``
template is filled from and the places ``go_to_location None`` visits in turn. A parameter spec
is a frame key or an alias of :data:`ALIASES` (``objcat`` = ``object`` or ``category``).

``say_with_args`` fills each ``%s`` / ``%d`` from ``memory.say_args`` in order (a ``%`` followed
by anything else is printed as it stands; a phrase said to the person addressed, "You must be
%s", agrees: "raising your left arm"); everything said passes
:func:`~sim_robots.tasks.gpsr.words.spoken` (``an orange shirt``); a template wanting
more arguments than are queued is an error naming both. A place the map does not know (the
thesis's E.3 sends the robot to ``The task is done.``) is said aloud and the robot stays put.

A search of a room (the command named a room, not a location: "find the apple in the kitchen")
looks around where the robot stands, then from each location of that room in turn, as the
thesis's ``search_for_catobj`` describes for a large room; a find stops at the first spot that
shows what it looks for, a count or an extreme visits them all. A search at a location, or at
the start, is one look around.
"""
from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from typing import Any

from sim_robots.tasks.gpsr import frame_plans
from sim_robots.tasks.gpsr.frame_plans import OWN_SUBTASKS, SUCCESS, Chain, place_of, plan_of
from sim_robots.tasks.gpsr.language.arena import Arena, normalise
from sim_robots.tasks.gpsr.language.frames import Sequence as FrameSequence
from sim_robots.tasks.gpsr.memory import GpsrMemory, Subtask
from sim_robots.tasks.gpsr.words import ADDRESSING, addressed, count_words, forms, spoken
from sim_robots.tasks.gpsr.world_api import Scan, SeenObject, SeenPerson
from taig_core import CancelToken
from taig_interfaces_py import Frame

ALIASES: dict[str, tuple[str, ...]] = {
    "objcat": ("object", "category"),
    "gpg": ("gesture", "pose", "gender"),
    "genderpose": ("gender", "pose"),
    "where": ("beacon", "room"),
    "place": ("placement", "room"),
    "goal": ("destination",),
}
"""Parameter specs that stand for whichever of several frame keys the frame carries."""

FALLBACKS: dict[str, str] = {"object": "object", "category": "objects", "goal": "destination"}
"""What a template says for an optional parameter the command left out."""

SUBTASKS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "findobjcat": (("objcat", "room"), ("room",)),
    "findobjcatextreme": (("obj_property", "objcat", "place"), ("place",)),
    "findthreecatextreme": (("obj_property", "category", "placement"), ("placement",)),
    "find_threecat": (("category", "room"), ("room",)),
    "count_objcat": (("objcat", "placement"), ("placement",)),
    "nameperson": (("where",), ("where",)),
    "ngpperson": (("person_attr", "where"), ("where",)),
    "countgp": (("genderpose", "room"), ("room",)),
    "find_person_attr": (("gpg", "room"), ("room",)),
    "talk_nameplace": (("name", "beacon", "talk"), ("beacon",)),
    "talkggpplace": (("gpg", "room", "talk"), ("room",)),
    "retrieveobj": (("object",), ()),
    "retrieveobjfrom": (("object", "placement"), ("placement",)),
    "deliverobjfrom": (("object", "placement", "name", "beacon"), ("placement", "beacon")),
    "deliverobjname": (("name", "object", "beacon"), ("beacon",)),
    "deliverobjgesture": (("gesture", "object", "room"), ("room",)),
    "placeobj": (("object", "destination"), ("destination",)),
    "takeplaceobj": (("object", "placement", "destination"), ("placement", "destination")),
    "guide": (("name", "beacon", "destination"), ("beacon", "destination")),
    "guidenothing": (("name",), ()),
    "guidenostart": (("name", "destination"), ("destination",)),
    "guidenoend": (("name", "beacon"), ("beacon",)),
    "follow": (("name", "beacon", "goal"), ("beacon", "destination")),
}
"""Each command frame: (say-argument specs, destination specs)."""

EXTREMES: dict[str, tuple[Callable[[SeenObject], float], bool]] = {
    "biggest": (lambda o: o.size[0] * o.size[1] * o.size[2], True),
    "largest": (lambda o: o.size[0] * o.size[1] * o.size[2], True),
    "smallest": (lambda o: o.size[0] * o.size[1] * o.size[2], False),
    "heaviest": (lambda o: o.mass, True),
    "lightest": (lambda o: o.mass, False),
    "thinnest": (lambda o: min(o.size[0], o.size[1]), False),
    "thickest": (lambda o: min(o.size[0], o.size[1]), True),
    "tallest": (lambda o: o.size[2], True),
    "shortest": (lambda o: o.size[2], False),
}
"""Each object property of ``obj_properties.yaml``: (measure, True when the largest wins)."""

EXTREME_COUNT = {"findthreecatextreme": 3}
"""How many objects an extreme search keeps, per frame (one unless listed)."""

DESIGNATED_START = "designated_start"
"""The place the listings send the robot back to between commands."""

STOP_SUBTASK = "Stop Subtask"
"""The tablet button that halts a subtask (thesis §4.2.3)."""

_PLACEHOLDER = re.compile(r"%[sd]")


class GpsrTaskError(RuntimeError):
    """A GPSR primitive cannot do what the graph asks (the message says what and why)."""


# --- helpers -----------------------------------------------------------------------------------
def _param(subtask: Subtask | None, spec: str) -> str | None:
    if subtask is None:
        return None
    for key in ALIASES.get(spec, (spec,)):
        value = subtask.parameters.get(key)
        if value:
            return value
    return FALLBACKS.get(spec)


def _target(memory: GpsrMemory, given: Any) -> str | None:
    """The object or category to look for: ``given``, else the subtask's."""
    return str(given) if given is not None else _param(memory.subtask, "objcat")


ANY_OBJECT = ("object", "objects")
"""A target that is any object ("the thickest object on the sink")."""


def _matches(obj: SeenObject, target: str | None) -> bool:
    if target is None or normalise(target) in ANY_OBJECT:
        return True
    key = normalise(target)
    return key in {normalise(f) for f in (*forms(obj.name), *forms(obj.category))}


def _here(memory: GpsrMemory, scan: Scan) -> list[SeenObject]:
    """The objects of ``scan`` where the command sent the robot: on that placement when it went
    to a location (the desk, not anywhere in the bedroom), else anywhere in the room."""
    place = memory.place
    if place is None or memory.arena.location(place) is None:
        return list(scan.objects)
    return [o for o in scan.objects if normalise(o.location) == normalise(place)]


def _room_named(memory: GpsrMemory) -> str | None:
    """The room the command sent the robot to, when it named a room (not a location)."""
    place = memory.place
    if place is None or memory.arena.location(place) is not None:
        return None
    return next((r for r in memory.arena.rooms if normalise(r) == normalise(place)), None)


def _search(memory: GpsrMemory, token: CancelToken | None,
            done: Callable[[Scan], bool] | None = None) -> Scan:
    """Look around where the robot is; when the command named only a room, also from each of
    the room's locations in turn (the arena's), until ``done`` is true of what was seen so
    far. The scans' union (each object and person once, as first seen)."""
    world = memory.world
    scan = world.scan(token=token)
    room = _room_named(memory)
    if room is None:
        return _look_past(memory, scan, token, done)
    spots = [loc.name for loc in memory.arena.locations
             if normalise(loc.room) == normalise(room) and world.knows(loc.name)]
    for spot in spots:
        if (done is not None and done(scan)) or (token is not None and token.cancelled):
            break
        if world.go_to(spot, token=token):
            scan = union_scans(scan, world.scan(token=token))
    return scan


def _look_past(memory: GpsrMemory, scan: Scan, token: CancelToken | None,
               done: Callable[[Scan], bool] | None) -> Scan:
    """At a placement, look again from the map's other viewpoints of it
    (:meth:`~sim_robots.tasks.gpsr.world_api.GpsrWorld.viewpoints`) before anything is said
    absent: a find from each in turn until ``done`` (with nobody seen in front of it, from one),
    a count or an extreme from one when a person stands at it (they may hide what lies
    behind them). ``scan`` united with what those looks saw."""
    place = memory.place
    location = memory.arena.location(place) if place is not None else None
    if location is None or not location.placement:
        return scan
    occluders = [q.position for q in scan.people
                 if q.location is not None and normalise(q.location) == normalise(place)]
    if (done(scan) if done is not None else not occluders):
        return scan
    spots = memory.world.viewpoints(location.name, occluders)
    for spot in spots if done is not None and occluders else spots[:1]:
        if token is not None and token.cancelled:
            break
        if memory.world.approach(spot, token=token):
            scan = union_scans(scan, memory.world.scan(token=token))
        if done is not None and done(scan):
            break
    return scan


def union_scans(a: Scan, b: Scan) -> Scan:
    """What ``a`` and ``b`` saw (in ``a``'s room), each object and person once, as ``a`` saw
    them when both did."""
    names = {o.name for o in a.objects}
    keys = {q.key or q.position for q in a.people}
    return Scan(a.room, a.objects + tuple(o for o in b.objects if o.name not in names),
                a.people + tuple(q for q in b.people if (q.key or q.position) not in keys))


def _people_here(memory: GpsrMemory, scan: Scan) -> list[SeenPerson]:
    """The people of ``scan`` the robot is looking for: at the person's beacon when it is
    there ("the person at the bookcase", not the one on the couch beside it; a person the
    detector placed at no location counts), else anyone in the room (a helper for an object
    at a placement, "or anyone in this room"). The person's beacon is the command's, or, for a
    named person, where the operator said they are (``add_location [0]``: "guide Michael",
    "at the desk" — not Mary lying on the bed beside it)."""
    place = memory.place
    subtask = memory.subtask
    beacon = _param(subtask, "beacon")
    if beacon is None and subtask is not None and _param(subtask, "name") \
            and subtask.destinations and memory.arena.location(subtask.destinations[0]):
        beacon = subtask.destinations[0]  # a map location, not a room: anyone in it counts
    if place is None or beacon is None or normalise(beacon) != normalise(place):
        return list(scan.people)
    return [q for q in scan.people if q.location is None
            or normalise(q.location) == normalise(place)]


def _where(memory: GpsrMemory, scan: Scan | None = None) -> str:
    """Where the robot is, as the command named it (the place it went to), else its room."""
    if memory.place is not None:
        return memory.place
    return scan.room if scan is not None else memory.world.current_room()


def _then_the_rest(memory: GpsrMemory, head: list[Any]) -> list[Any]:
    """``head`` (what was found and where) followed by the rest of the command after its
    object and place: who and where to deliver to, or the destination."""
    subtask = memory.subtask
    later = SUBTASKS.get(subtask.frame, ((), ()))[0][2:] if subtask is not None else ()
    return head + [v for v in (_param(subtask, s) for s in later) if v]


def _person_has(person: SeenPerson, value: str | None) -> bool:
    """True when the description ``value`` (a gesture, pose, gender or clothes) fits
    ``person`` as the detector read them (:func:`~sim_robots.tasks.gpsr.looks.fits`)."""
    return person.fits(value)


# --- speech and frames -------------------------------------------------------------------------
def say(memory: GpsrMemory, text: Any = "") -> None:
    """Say ``text`` (its agreement slips fixed, :func:`~sim_robots.tasks.gpsr.words.spoken`)."""
    text = spoken(str(text))
    memory.said.append(text)
    memory.world.say(text)


def fill_template(template: str, args: Sequence[Any]) -> str:
    """``template`` with each ``%s``/``%d`` replaced by the next of ``args``; one said to the
    person addressed ("You must be %s") in the second person
    (:func:`~sim_robots.tasks.gpsr.words.addressed`)."""
    wanted = len(_PLACEHOLDER.findall(template))
    if wanted > len(args):
        raise GpsrTaskError(f"say_with_args {template!r} needs {wanted} argument(s), memory has "
                            f"{len(args)}: {list(args)!r}")
    values = iter(args)

    def fill(match: re.Match) -> str:
        value = str(next(values))
        return addressed(value) if ADDRESSING.search(template[:match.start()]) else value
    return _PLACEHOLDER.sub(fill, template)


def say_with_args(memory: GpsrMemory, template: Any) -> None:
    """Say ``template`` filled from ``memory.say_args``."""
    say(memory, fill_template(str(template), memory.say_args))


FRAMESETS: dict[str, str] = {
    "gpsr_category_2": "gpsr", "yesno": "yesno", "name": "names", "names": "names",
    "predefined": "questions", "predfined": "questions", "location": "location",
}
"""The framesets the thesis's graphs listen in, and the front end's frameset for each
(``location`` is answered by :func:`sim_robots.tasks.gpsr.language.location.location_frame`, not by the
command grammar)."""


def begin_frame_listen(memory: GpsrMemory, frameset: Any) -> None:
    """Listen for a frame of the thesis's ``frameset`` (forgets the last one heard)."""
    name = FRAMESETS.get(str(frameset))
    if name is None:
        raise GpsrTaskError(f"begin_frame_listen: unknown frameset {frameset!r} (known: "
                            f"{', '.join(FRAMESETS)})")
    memory.begin_listening(name)


def frame_heard(memory: GpsrMemory) -> bool:
    """True once a frame has been heard since listening began."""
    return memory.frame is not None


def match_frame(memory: GpsrMemory) -> None:
    """Keep the frame just heard as ``memory.last_question_frame``."""
    frame = memory.frame
    if frame is None:
        raise GpsrTaskError("match_frame: no frame has been heard")
    memory.last_question_frame = frame


def describe_frame(frame: Frame | FrameSequence | None, titles: dict[str, str]) -> str:
    """What the robot understood of ``frame``, in words: a frame of the current set by the
    graph that serves it (:func:`~sim_robots.tasks.gpsr.frame_plans.plan_of`), a chained
    command step by step ("..., and then ...")."""
    if isinstance(frame, FrameSequence):
        return ", and then ".join(describe_frame(step, titles) for step in frame.steps)
    if frame is None or frame.frame is None:
        return repr(frame.raw) if frame is not None else "nothing"
    graph = next((alt.graph for alt in frame_plans.PLANS.get(frame.frame, ())
                  if alt.graph in titles and all(frame.parameters.get(k) for k in alt.needs)),
                 frame.frame)  # the graph that serves it (without a place: the first it fits)
    what = titles.get(graph, f"to do the task {frame.frame!r}")
    if not frame.parameters:
        return what
    details = ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in frame.parameters.items())
    return f"{what} ({details})"


def sa_frame(memory: GpsrMemory) -> None:
    """Queue say_args (task number, what was understood) to repeat the command."""
    memory.say_args = [memory.counter + 1,
                       describe_frame(memory.last_question_frame, memory.frame_titles)]


def queue_subtask_statement(memory: GpsrMemory, _param_path: Any = None) -> None:
    """Read the command frame into ``memory.subtask`` (its parameters and route) and queue the
    say_args of its first template. The argument is the thesis's parameter path (unused)."""
    frame = memory.last_question_frame
    if frame is None or frame.frame is None:
        memory.subtask = None
        return
    say_specs, dest_specs = SUBTASKS.get(frame.frame) or OWN_SUBTASKS.get(frame.frame, ((), ()))
    parameters = dict(frame.parameters)
    if parameters.get("name"):
        parameters["name"] = _spelled(memory, parameters["name"])
    if "placement" in (*say_specs, *dest_specs) and not parameters.get("placement"):
        home = default_location(memory.arena, parameters.get("object"))
        if home is not None:  # an optional placement left out: where the object usually is
            parameters["placement"] = home
    subtask = Subtask(frame.frame, parameters)
    subtask.destinations = [v for v in (_param(subtask, s) for s in dest_specs) if v]
    memory.subtask = subtask
    memory.say_args = [v for v in (_param(subtask, s) for s in say_specs) if v is not None]


def _spelled(memory: GpsrMemory, name: str) -> str:
    """``name`` as the arena writes it (the parser reports names in lower case)."""
    return next((n for n in memory.arena.names if normalise(n) == normalise(name)), name)


def clear_subtask_info(memory: GpsrMemory, _param_path: Any = None) -> None:
    """Forget the subtask (or chained command) just served and take the Stop Subtask button
    off the tablet."""
    memory.clear_subtask()
    memory.chain = None
    memory.world.show_buttons(())


def load_gpsr_by_frame(memory: GpsrMemory) -> None:
    """Queue the subtask graph the command frame names (through the graph store).

    A frame of the current set is served by the graph the table maps it onto
    (:func:`~sim_robots.tasks.gpsr.frame_plans.plan_of`; ``last_question_frame`` becomes the
    frame that graph reads). A chained command queues :data:`SEQUENCE_GRAPH`, which takes its
    steps one by one (:func:`take_step`) and loads each here. A frame that matched nothing, one
    the parser found incomplete, one without a subtask graph, or a chained command with such a
    step queues :data:`NOT_SERVED_GRAPH` instead, with say_args saying what was understood and
    what is missing; the parent then goes on to the next command."""
    frame = memory.last_question_frame
    chain: Chain | None = getattr(memory, "chain", None)
    understood = describe_frame(frame, memory.frame_titles)
    if isinstance(frame, FrameSequence):
        bad, here = None, None
        for i, step in enumerate(frame.steps):  # every step servable, before the first runs
            plan = plan_of(step, here)
            problem = _problem(memory, step, plan)
            if problem is not None:
                bad = (i, step, problem)
                break
            here = place_of(plan.frame) or here
        if bad is None:
            memory.chain = Chain(frame.raw, tuple(frame.steps), tuple(
                describe_frame(step, memory.frame_titles) for step in frame.steps))
            memory.queue_ig_as_primitive(SEQUENCE_GRAPH)
            return
        memory.say_args = [understood, f"for step {bad[0] + 1} "
                                       f"({describe_frame(bad[1], memory.frame_titles)}), "
                                       f"{bad[2]}"]
        memory.queue_ig_as_primitive(NOT_SERVED_GRAPH)
        return
    plan = plan_of(frame, chain.here if chain is not None else None) \
        if frame is not None and frame.frame is not None else None
    problem = _problem(memory, frame, plan)
    if problem is None:
        memory.last_question_frame = plan.frame
        if chain is not None:
            chain.graphs.append(plan.graph)
            chain.here = place_of(plan.frame) or chain.here
        memory.queue_ig_as_primitive(plan.graph)
        memory.world.show_buttons((STOP_SUBTASK,))
        return
    if chain is not None:
        chain.graphs.append(NOT_SERVED_GRAPH)
        chain.stopped = problem
    memory.say_args = [understood, problem]
    memory.queue_ig_as_primitive(NOT_SERVED_GRAPH)


def _problem(memory: GpsrMemory, frame: Frame | None, plan: frame_plans.Plan | None) -> str | None:
    """Why ``frame`` (planned as ``plan``) cannot be served, or None."""
    if frame is None or frame.frame is None:
        return "I could not match it to any task I know"
    if frame.incomplete:
        gaps = [f"the {k.replace('_', ' ')}" for k in frame.missing]
        gaps += [f"a {k.replace('_', ' ')} instead of {v!r}" for k, v in frame.unexpected.items()]
        return f"I am missing {' and '.join(gaps)}"
    if plan is None or plan.frame is None:
        return plan.problem if plan is not None else "I have no plan for it"
    if not memory.store.exists(plan.graph):
        return f"I have no plan for the task {frame.frame!r}"
    return None


NOT_SERVED_GRAPH = "gpsr_not_served"
"""The graph queued for a command the robot cannot serve (config/gpsr/graphs/)."""
SEQUENCE_GRAPH = "gpsr_sequence"
"""The graph queued for a chained command (config/gpsr/graphs/): one subtask graph per step."""
CHAIN_FAILURES = ("I could not reach the", "I do not know the place")
"""What the robot says when it did not get where a step sent it (that step failed; a place it
does not know fails a step only when the step was to go there, :func:`missed_places`: the
thesis's E.3 sends the robot to ``The task is done.`` once it is done)."""
_UNKNOWN_PLACE = re.compile(r"^I do not know the place '(?P<place>.*)'\. I will stay here\.$")


def missed_places(said: Sequence[str], destinations: Sequence[str] | None) -> list[str]:
    """The lines of ``said`` saying the robot did not get where it was sent: it could not
    reach a place, or does not know one of ``destinations`` (None: any place it does not
    know)."""
    goals = None if destinations is None else {normalise(d) for d in destinations}
    missed = []
    for line in said:
        unknown = _UNKNOWN_PLACE.match(line)
        if line.startswith(CHAIN_FAILURES[0]) or (unknown is not None and (
                goals is None or normalise(unknown.group("place")) in goals)):
            missed.append(line)
    return missed


def _chain(memory: GpsrMemory, pid: str) -> Chain:
    chain = getattr(memory, "chain", None)
    if chain is None:
        raise GpsrTaskError(f"{pid}: no chained command is being served")
    return chain


def step_left(memory: GpsrMemory) -> bool:
    """True while the chained command has a step to take and no step failed."""
    chain = _chain(memory, "step_left")
    return chain.stopped is None and chain.index < len(chain.steps)


STEP_SAYS = "Step {number} of {steps}: {title}."
"""What the robot says as it takes a step of a chained command (the referee marks each step
by what was said after it, :data:`STEP_LINE`)."""
STEP_LINE = re.compile(r"^Step (\d+) of (\d+): ")
"""How a line that starts a step (:data:`STEP_SAYS`) begins."""


def take_step(memory: GpsrMemory) -> None:
    """Make the chained command's next step the frame to serve, saying which step it is
    (:data:`STEP_SAYS`; what the last step found is forgotten; the Stop Subtask button is
    reset when the step's graph is loaded)."""
    chain = _chain(memory, "take_step")
    memory.clear_subtask()
    memory.last_question_frame = chain.steps[chain.index]
    memory.step_said_from = len(memory.said)
    say(memory, STEP_SAYS.format(number=chain.index + 1, steps=len(chain.steps),
                                 title=chain.titles[chain.index]))
    chain.index += 1


def end_step(memory: GpsrMemory) -> None:
    """Judge the step just served: not served, halted by Stop Subtask, not reached, or its
    graph's success condition (:data:`~sim_robots.tasks.gpsr.frame_plans.SUCCESS`) false. A
    failed step with steps after it ends the chain, and the robot says why."""
    chain = _chain(memory, "end_step")
    graph = chain.graphs[-1] if chain.graphs else NOT_SERVED_GRAPH
    said = memory.said[getattr(memory, "step_said_from", 0):]
    why = chain.stopped
    if why is None and STOP_SUBTASK in memory.world.pressed_buttons():
        why = "I was stopped"
    if why is None and missed_places(
            said, memory.subtask.destinations if memory.subtask is not None else None):
        why = "I did not get there"
    check = SUCCESS.get(graph)
    if why is None and check is not None and not _CHECKS[check](memory):
        why = _failed_because(memory, check)
    if why is None:  # "... then find a waving person and guide them": where they were found
        seen = [*memory.persons_of_interest, *memory.found_people, *memory.found_objects]
        chain.here = next((x.location for x in seen if x.location), chain.here)
        return
    chain.stopped = why
    rest = chain.titles[chain.index:]
    if rest:
        say(memory, f"I could not complete step {chain.index} "
                    f"({chain.titles[chain.index - 1]}): {why}. So I will not go on "
                    f"{_and(list(rest))}.")


def _failed_because(memory: GpsrMemory, check: str) -> str:
    """Why a step whose success condition ``check`` is false failed, in words."""
    if check in ("catobj_found", "found_objcat_extreme"):
        return f"I did not find the {_param(memory.subtask, 'objcat') or 'object'}"
    who = _param(memory.subtask, "name") or (
        f"a person {_param(memory.subtask, 'gpg')}" if _param(memory.subtask, "gpg")
        else "the person")
    if check == "person_followed" and memory.subtask is not None \
            and memory.subtask.frame.startswith("guide"):
        return f"{who} did not come along" if memory.found_people else f"I did not find {who}"
    if check == "person_followed":
        return f"I could not follow {who} all the way"
    return f"I did not find {who}"


def chain_of(memory: GpsrMemory) -> Chain | None:
    """The chained command being served, or None."""
    return getattr(memory, "chain", None)


# --- counter -----------------------------------------------------------------------------------
def set_counter(memory: GpsrMemory, value: Any) -> None:
    """Set the counter to ``value``."""
    memory.counter = int(value)


def inc_counter(memory: GpsrMemory) -> None:
    """Increment the counter by 1."""
    memory.counter += 1


def counter_less(memory: GpsrMemory, x: Any) -> bool:
    """True while the counter is below ``x``."""
    return memory.counter < int(x)


# --- motion ------------------------------------------------------------------------------------
def go_to_location(memory: GpsrMemory, location: Any = None, *,
                   token: CancelToken | None = None) -> None:
    """Go to ``location``; None: the subtask's next destination."""
    if location is None:
        subtask = memory.subtask
        if subtask is None or subtask.next_destination >= len(subtask.destinations):
            say(memory, "I do not know where to go.")
            return
        place = subtask.destinations[subtask.next_destination]
        subtask.next_destination += 1
    else:
        place = str(location)
        if place.strip().lower() == DESIGNATED_START:  # the listings print it either case
            place = memory.start
    if not memory.world.knows(place):
        say(memory, f"I do not know the place '{place}'. I will stay here.")
        return
    if memory.world.go_to(place, token=token):
        memory.place = None if place == memory.start else place
    elif not (token and token.cancelled):
        say(memory, f"I could not reach the {place}.")


def add_location(memory: GpsrMemory, index: Any) -> None:
    """Put the place named in the last frame at position ``index`` of the route, and queue
    say_args (the person's name, then the route)."""
    frame = memory.frame
    subtask = memory.subtask
    if subtask is None:
        raise GpsrTaskError("add_location: no subtask is being served")
    place = None
    if frame is not None:
        place = next((frame.parameters[k] for k in ("beacon", "placement", "room", "destination")
                      if frame.parameters.get(k)), None)
    if place is None:
        say(memory, "I did not understand that place.")
        return
    subtask.destinations.insert(int(index), place)
    name = _param(subtask, "name")
    memory.say_args = ([name] if name else []) + list(subtask.destinations)


def default_location(arena: Arena, objcat: str | None) -> str | None:
    """Where the object (or category) usually is (Objects.xml), or None."""
    key = normalise(objcat or "")
    return next((c.default_location for c in arena.categories
                 if key == normalise(c.name) or key in (normalise(o) for o in c.objects)), None)


def get_obj_loc(memory: GpsrMemory, objcat: Any = None) -> None:
    """Route to the default location of the object (or category) and queue say_args
    (object, location)."""
    target = _target(memory, objcat)
    home = default_location(memory.arena, target)
    if memory.subtask is None or home is None:
        raise GpsrTaskError(f"get_obj_loc: no default location known for {target!r}")
    memory.subtask.destinations.insert(memory.subtask.next_destination, home)
    memory.say_args = [target, home]


def approach_obj(memory: GpsrMemory, _which: Any = None, *,
                 token: CancelToken | None = None) -> None:
    """Approach the object found last (E.15 prints an argument, None)."""
    if memory.found_objects:
        memory.world.approach(memory.found_objects[0].position, token=token)


def point(memory: GpsrMemory, target: Any = None) -> None:
    """Point at ``target`` (x, y, z), else at the object found last."""
    if target is not None:
        memory.world.point_at(tuple(float(v) for v in target))
    elif memory.found_objects:
        memory.world.point_at(memory.found_objects[0].position)


def put_down_arm(memory: GpsrMemory) -> None:
    """Lower any raised arm."""
    memory.world.lower_arms()


def init_head(memory: GpsrMemory) -> None:
    """Face the head forward and up."""
    memory.world.init_head()


# --- objects -----------------------------------------------------------------------------------
def search_for_catobj(memory: GpsrMemory, objcat: Any = None, *,
                      token: CancelToken | None = None) -> None:
    """Look around for the object (or any object of the category); queue say_args (object,
    [category,] where) when found."""
    target = _target(memory, objcat)
    scan = _search(memory, token, lambda s: any(_matches(o, target) for o in _here(memory, s)))
    memory.found_objects = [o for o in _here(memory, scan) if _matches(o, target)]
    if memory.found_objects:
        seen = memory.found_objects[0]
        memory.say_args = _then_the_rest(memory, [
            *([seen.name, seen.category] if is_cat(memory) else [seen.name]),
            _where(memory, scan)])
    else:
        memory.say_args = _then_the_rest(memory, [target or "object", _where(memory, scan)])


def catobj_found(memory: GpsrMemory) -> bool:
    """True when the last search found the object or category."""
    return bool(memory.found_objects)


def is_cat(memory: GpsrMemory) -> bool:
    """True when the subtask names a category rather than an object."""
    return memory.subtask is not None and bool(memory.subtask.parameters.get("category")) \
        and not memory.subtask.parameters.get("object")


def count_objcats(memory: GpsrMemory, objcat: Any = None, *,
                  token: CancelToken | None = None) -> None:
    """Count the objects of the object or category here; queue say_args (count, what, where)."""
    target = _target(memory, objcat)
    scan = _search(memory, token)
    found = [o for o in _here(memory, scan) if _matches(o, target)]
    named = NAMED_COUNT.get(memory.subtask.frame if memory.subtask else "")
    if named is not None:  # find three: keep and name (at most) three of them
        found = found[:named]
    memory.found_objects = found
    memory.count = len(found)
    what = target or "object"
    words = count_words(len(found), what, memory.arena).split(" ", 1)[1]
    if named is not None and found:
        words += f" ({_and([o.name for o in found])})"
    memory.say_args = [len(found), words, _where(memory, scan)]


NAMED_COUNT = {"find_threecat": 3}
"""Count frames that find (at most) so many objects and name them (per frame)."""


def _and(items: Sequence[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return items[0] if len(items) == 1 else f"{', '.join(items[:-1])} and {items[-1]}"


def search_extreme_objcat(memory: GpsrMemory, prop: Any = None, objcat: Any = None, *,
                          token: CancelToken | None = None) -> None:
    """Find the object(s) with the property (``biggest`` ...) here; queue say_args
    (property, object(s), where)."""
    prop = str(prop) if prop is not None else _param(memory.subtask, "obj_property")
    if prop is None or normalise(prop) not in EXTREMES:
        raise GpsrTaskError(f"search_extreme_objcat: unknown property {prop!r} (known: "
                            f"{', '.join(EXTREMES)})")
    measure, largest = EXTREMES[normalise(prop)]
    target = _target(memory, objcat)
    scan = _search(memory, token)
    found = sorted((o for o in _here(memory, scan) if _matches(o, target)), key=measure,
                   reverse=largest)
    keep = EXTREME_COUNT.get(memory.subtask.frame if memory.subtask else "", 1)
    memory.found_objects = found[:keep]
    memory.extreme = found[0] if found else None
    names = " and ".join(o.name for o in memory.found_objects) or (target or "object")
    memory.say_args = [prop, names, _where(memory, scan)]


def found_objcat_extreme(memory: GpsrMemory) -> bool:
    """True when the last extreme search found an object."""
    return memory.extreme is not None


# --- people ------------------------------------------------------------------------------------
def _look_for_people(memory: GpsrMemory, value: str | None, token: CancelToken | None,
                     everyone: bool = False) -> Scan:
    """Search for people (:func:`_search`: until one with ``value`` is seen, or the whole room
    when counting ``everyone``); at a location, those at it (:func:`_people_here`). Unless
    counting, the robot then approaches the person it will address (the first with ``value``),
    so that only they answer it."""
    scan = _search(memory, token, None if everyone else
                   lambda s: any(_person_has(q, value) for q in s.people))
    memory.found_people = _people_here(memory, scan)
    memory.persons_of_interest = [p for p in memory.found_people if _person_has(p, value)]
    if not everyone and memory.found_people:  # the one to talk to: go up to them, first
        chosen = (memory.persons_of_interest or memory.found_people)[0]
        memory.found_people = [chosen, *(q for q in memory.found_people if q is not chosen)]
        memory.world.approach_person(chosen, token=token)
    return scan


def find_any_person(memory: GpsrMemory, _attr: Any = None, value: Any = None, *,
                    token: CancelToken | None = None) -> None:
    """Look around for people; those with the subtask's gesture, pose or gender (or ``value``)
    are the persons of interest."""
    wanted = str(value) if value is not None else _param(memory.subtask, "gpg")
    _look_for_people(memory, wanted, token)


def find_person_in_place(memory: GpsrMemory, *, token: CancelToken | None = None) -> None:
    """Turn around where the robot is until it sees a person (one full turn)."""
    _look_for_people(memory, None, token)


def person_found(memory: GpsrMemory) -> bool:
    """True when the last search saw a person."""
    return bool(memory.found_people)


def person_of_interest_found(memory: GpsrMemory) -> bool:
    """True when the last search saw a person with the wanted attribute."""
    return bool(memory.persons_of_interest)


def count_ppl_with_attr(memory: GpsrMemory, value: Any = None, *,
                        token: CancelToken | None = None) -> None:
    """Count the people here with the subtask's gender or pose; queue say_args
    (count, attribute, where)."""
    wanted = str(value) if value is not None else _param(memory.subtask, "genderpose")
    scan = _look_for_people(memory, wanted, token, everyone=True)
    memory.count = len(memory.persons_of_interest)
    memory.say_args = [count_words(memory.count, "person"), wanted, _where(memory, scan)]


FOLLOW_DISTANCE = 1.0
"""How far (m) the robot keeps behind a person it follows."""


def _room_of(memory: GpsrMemory, place: str) -> str:
    """The room of a map location, or ``place`` itself (a room)."""
    location = memory.arena.location(place)
    return location.room if location is not None else place


def follow_person(memory: GpsrMemory, _which: Any = None, *,
                  token: CancelToken | None = None) -> None:
    """Follow the person found last (tracking them with the camera, :data:`FOLLOW_DISTANCE`
    behind) until they stop; the subtask's next destination is where they should stop.
    Queue say_args (name, where they started, where they stopped)."""
    subtask = memory.subtask
    if not memory.found_people:
        raise GpsrTaskError("follow_person: no person has been found to follow")
    person = (memory.persons_of_interest or memory.found_people)[0]
    goal = None
    if subtask is not None and subtask.next_destination < len(subtask.destinations):
        goal = subtask.destinations[subtask.next_destination]
        subtask.next_destination += 1
    start = _where(memory)
    ended = memory.world.track_person(person, FOLLOW_DISTANCE, token=token)
    room = memory.world.current_room()
    memory.followed = ended is not None and (goal is None or (
        normalise(ended.location or "") == normalise(goal)
        or normalise(room) == normalise(_room_of(memory, goal))))
    if memory.followed and goal is not None:
        memory.place = goal
    else:
        memory.place = ended.location if ended is not None and ended.location else None
    memory.say_args = [_param(subtask, "name") or "the person", start,
                       goal if memory.followed and goal else _where(memory)]


COMPANION_MOVED = 1.0
"""How far (m) from where they were found a person must be seen to have come along."""


def look_for_companion(memory: GpsrMemory, *, token: CancelToken | None = None) -> None:
    """After guiding (or following) the person found last: look around with the camera for
    someone who looks like them (:func:`looks_alike`) and has come along: seen more than
    :data:`COMPANION_MOVED` m from where they were found, or near another location than that
    one (a robot that did not have to move, its goal being where they were, needs only to see
    them). Note in ``followed`` whether they came along: what the robot then says
    (:func:`person_followed`) is what it saw, not what it asked."""
    if not memory.found_people:
        memory.followed = False
        return
    guided = memory.found_people[0]
    stayed = memory.place is not None and guided.location is not None \
        and normalise(memory.place) == normalise(guided.location)
    scan = memory.world.scan(token=token)

    def came(q: SeenPerson) -> bool:
        if stayed:
            return True
        moved_to = q.location is not None and guided.location is not None \
            and normalise(q.location) != normalise(guided.location)
        return moved_to or math.dist(q.position[:2], guided.position[:2]) > COMPANION_MOVED
    memory.followed = any(looks_alike(q, guided) and came(q) for q in scan.people)


def looks_alike(seen: SeenPerson, person: SeenPerson) -> bool:
    """True when ``seen`` looks like ``person`` to the camera: the same gender and clothes,
    colour and type (a pose or gesture changes as they walk)."""
    return (normalise(seen.gender), normalise(seen.wearing or "")) \
        == (normalise(person.gender), normalise(person.wearing or ""))


def person_followed(memory: GpsrMemory) -> bool:
    """True when the person followed last stopped where the command said they would go (or,
    after :func:`look_for_companion`, the person guided came along)."""
    return memory.followed


def set_helper_info(memory: GpsrMemory) -> None:
    """Keep the person found last as the helper; queue say_args (shirt colour, object, where)."""
    if not memory.found_people:
        raise GpsrTaskError("set_helper_info: no person has been found")
    memory.helper = memory.found_people[0]
    obj = memory.found_objects[0] if memory.found_objects else None
    memory.say_args = _then_the_rest(memory, [
        memory.helper.shirt_colour, obj.name if obj else _param(memory.subtask, "object"),
        _where(memory)])


def set_say_args_deliver_obj_from(memory: GpsrMemory) -> None:
    """Queue say_args (object, placement, name, beacon) of Deliver Object From."""
    memory.say_args = [_param(memory.subtask, s) or s for s in
                       ("object", "placement", "name", "beacon")]


def helper_response_heard(memory: GpsrMemory) -> bool:
    """True once the request for help has been answered (in any manner)."""
    return memory.frame is not None


def positive_response(memory: GpsrMemory) -> bool:
    """True when the last frame was a yes."""
    frame = memory.frame
    return frame is not None and frame.frame == "yes"


def learn_name_from_frame(memory: GpsrMemory) -> None:
    """Keep the name from the last frame; queue say_args (name)."""
    frame = memory.frame
    name = frame.parameters.get("name") if frame is not None else None
    memory.learned_name = _spelled(memory, name) if name else None
    memory.say_args = [memory.learned_name or "someone"]


def is_report_name(memory: GpsrMemory) -> bool:
    """True when the robot is to report a person's name."""
    return normalise(_param(memory.subtask, "person_attr") or "") == "name"


ATTRIBUTE_FIELDS = {"gender": "gender", "pose": "pose", "gesture": "gesture",
                    "shirt colour": "shirt_colour", "shirt color": "shirt_colour",
                    "clothes": "wearing"}
"""The person attributes a detector reads, and the :class:`SeenPerson` field of each."""


def report_human_attribute(memory: GpsrMemory, attr: Any = None) -> None:
    """Keep the attribute (gender, pose, gesture, shirt colour) of the person found last;
    queue say_args (where, value)."""
    attr = str(attr) if attr is not None else _param(memory.subtask, "person_attr")
    field_name = ATTRIBUTE_FIELDS.get(normalise(attr or ""))
    memory.human_attr = getattr(memory.found_people[0], field_name) \
        if memory.found_people and field_name else None
    memory.say_args = [_where(memory), memory.human_attr]


def human_attr_found(memory: GpsrMemory) -> bool:
    """True when the last report found the attribute."""
    return memory.human_attr is not None


# --- conversation ------------------------------------------------------------------------------
def is_answer_question_gpsr(memory: GpsrMemory) -> bool:
    """True when the robot was told to answer a person's question."""
    return "question" in normalise(_param(memory.subtask, "talk") or "")


def set_answer_gpsr(memory: GpsrMemory) -> None:
    """Queue say_args with what the robot was told to say."""
    talk = _param(memory.subtask, "talk") or ""
    phrase = memory.arena.talk_phrase(talk)
    memory.say_args = [phrase.say() if phrase is not None else talk]


def sa_question_gpsr(memory: GpsrMemory) -> None:
    """Queue say_args with the question just heard."""
    frame = memory.frame
    memory.say_args = [frame.parameters.get("question", frame.raw) if frame else "nothing"]


def answer_question_gpsr(memory: GpsrMemory) -> None:
    """Queue say_args with the answer to the question just heard."""
    frame = memory.frame
    answer = frame.parameters.get("answer") if frame else None
    memory.answer = answer or "I do not know the answer to that"
    memory.say_args = [memory.answer]


# --- tablet ------------------------------------------------------------------------------------
def button_is_pressed(memory: GpsrMemory, *labels: Any) -> bool:
    """True when any of the buttons ``labels`` was pressed since shown."""
    return bool(memory.world.pressed_buttons() & {str(label) for label in labels})


_CHECKS: dict[str, Callable[[GpsrMemory], bool]] = {
    "catobj_found": catobj_found, "found_objcat_extreme": found_objcat_extreme,
    "person_found": person_found, "person_of_interest_found": person_of_interest_found,
    "person_followed": person_followed,
}
"""The success conditions :data:`~sim_robots.tasks.gpsr.frame_plans.SUCCESS` names."""
