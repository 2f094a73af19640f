"""Which subtask graph serves a frame of the current RoboCup@Home command set, as data.

The current set (:data:`~sim_robots.tasks.gpsr.language.frames.CURRENT_CONTRACT`) names the
same tasks as the thesis's set in other words ("take the cup from the counter" is Listing
E.10's ``retrieveobjfrom``). :data:`PLANS` maps each current frame kind onto the thesis subtask
graph that does the same, with the graph's parameters taken from the frame; the first
alternative whose needed keys the frame has wins. :data:`OWN_SUBTASKS` lists the few small
graphs of our own where no thesis graph does the task (``config/gpsr/graphs/``, marked in its
MANIFEST), :data:`UNSERVED` the kinds no graph serves yet, with the reason the robot says.

A parameter source is a frame key, several keys (``"object|category"``: the first present), a
literal (``"=answer a question"``), ``@here`` (where the previous step of a chained command went,
or found what it looked for: "go to the kitchen then find a waving person and guide them") or ``@who`` (the person as words, "the
person waving", for a graph that calls people by name). A source that yields nothing leaves the
key out: the graph's own fallback (or the default location of an object) applies.

:func:`plan_of` turns a frame into the frame its graph is served with (``frame`` = the graph's
name), or says why it cannot; thesis frames pass unchanged. :data:`SUCCESS` names, per graph, the
condition primitive that tells, after the graph ran, whether it did what was asked (a chained
command stops at the first step that did not).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from sim_robots.tasks.gpsr.language.frames import CONTRACT, CURRENT_CONTRACT, PERSON_KEYS
from sim_robots.tasks.gpsr.looks import described
from taig_interfaces_py import Frame


@dataclass(frozen=True)
class Alternative:
    """One way to serve a frame kind: the graph, the keys the frame must have, and each of the
    graph's parameters with its source (see the module doc)."""

    graph: str
    needs: tuple[str, ...]
    parameters: tuple[tuple[str, str], ...]


def _alt(graph: str, needs: str = "", **parameters: str) -> Alternative:
    return Alternative(graph, tuple(k for k in needs.split() if k),
                       tuple(parameters.items()))


ATTR = "gesture|pose|gender|clothes"
"""A person given by what they look like (clothes as ``wearing a red shirt``,
:func:`~sim_robots.tasks.gpsr.looks.described`)."""

PLANS: dict[str, tuple[Alternative, ...]] = {
    "go": (_alt("go", "destination", destination="destination"),),
    "find_person": (
        _alt("meet", "name", name="name", beacon="@here", room="room"),
        _alt("find_person_attr", "", room="room|@here", gesture=ATTR),),
    "talk_person": (
        _alt("talk_nameplace", "name", talk="talk", name="name", beacon="room|@here"),
        _alt("talkggpplace", "", room="room|@here", gesture=ATTR, talk="talk")),
    "answer": (
        _alt("talk_nameplace", "name", talk="=answer a question", name="name",
             beacon="@here"),
        _alt("talkggpplace", "", room="@here", gesture=ATTR, talk="=answer a question")),
    "follow_person": (
        _alt("follow", "", name="name|@who", gesture=ATTR, beacon="beacon|room|@here",
             destination="destination"),),
    "guide_person": (
        _alt("guide", "", name="name|@who", gesture=ATTR, beacon="beacon|@here",
             destination="destination"),
        _alt("guidenostart", "name", name="name", destination="destination")),
    "meet_name": (_alt("meet", "name", name="name", beacon="beacon|@here", room="room"),),
    "find_obj": (_alt("findobjcat", "", object="object", category="category",
                      room="room|@here"),),
    "take_obj": (_alt("retrieveobjfrom", "", object="object|category",
                      placement="placement|@here"),),
    "place_obj": (_alt("takeplaceobj", "", object="object|category",
                       destination="destination"),),
    "deliver_me": (_alt("retrieveobj", "", object="object|category"),),
    "deliver_obj": (
        _alt("deliverobjname", "name", object="object|category", name="name", beacon="room"),
        _alt("deliverobjgesture", "", object="object|category", gesture=ATTR,
             room="room")),
    "greet": (
        _alt("talk_nameplace", "name", talk="=hello", name="name", beacon="beacon|room"),
        _alt("talkggpplace", "", room="room|beacon", gesture=ATTR, talk="=hello")),
    "count_obj": (_alt("count_objcat", "", category="category", placement="placement"),),
    "count_people": (_alt("countgp", "", room="room", pose="gesture|pose|clothes"),),
    "tell_person_info": (_alt("ngpperson", "", person_attr="person_attr", beacon="beacon",
                              room="room"),),
    "tell_obj_property": (_alt("findobjcatextreme", "", obj_property="obj_property",
                               category="category|=objects", placement="placement"),),
    "bring_me": (_alt("retrieveobjfrom", "", object="object", placement="placement"),),
    "tell_info_to_person": (_alt("tellinfo", "", person_attr="person_attr", beacon="beacon",
                                 destination="destination"),),
}
"""Each current frame kind: the graphs that serve it, first match wins (module doc)."""

UNSERVED: dict[str, str] = {
    "throw_obj": "no plan of mine throws things away, and this house has no trash bin on its "
                 "map",
}
"""Current frame kinds no graph serves yet, and why (what the robot says)."""

OWN_SUBTASKS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "go": (("destination",), ("destination",)),
    "meet": (("name", "where"), ("where",)),
    "tellinfo": (("person_attr", "beacon", "destination"), ("beacon", "destination")),
}
"""Our own graphs of this table (``config/gpsr/graphs/``): (say-argument specs, destination
specs), as :data:`~sim_robots.tasks.gpsr.primitives.SUBTASKS` gives them for the thesis's."""

OWN_REQUIRED: dict[str, tuple[tuple[str, ...], ...]] = {
    "go": (("destination",),), "meet": (("name",), ("beacon", "room")),
    "tellinfo": (("person_attr",), ("beacon",), ("destination",)),
}
"""The parameters each of our own graphs needs (one key of each group), as the contract gives
them for the thesis's graphs."""

SUCCESS: dict[str, str] = {
    "findobjcat": "catobj_found", "retrieveobjfrom": "catobj_found",
    "retrieveobj": "catobj_found", "takeplaceobj": "catobj_found",
    "find_person_attr": "person_of_interest_found", "talkggpplace": "person_found",
    "talk_nameplace": "person_found", "meet": "person_found", "guide": "person_followed",
    "guidenostart": "person_followed",
    "follow": "person_followed", "deliverobjname": "person_found",
    "deliverobjgesture": "person_found", "ngpperson": "person_found",
    "findobjcatextreme": "found_objcat_extreme", "tellinfo": "person_found",
}
"""Per graph, the condition primitive that is true when the graph did what was asked (graphs
not listed, counts and going somewhere, succeed when they run to their end)."""


@dataclass
class Chain:
    """A chained command being served step by step (the parent's ``gpsr_sequence`` graph)."""

    raw: str
    steps: tuple[Frame, ...]
    titles: tuple[str, ...]
    """Each step in words (what the robot says it could not do, or will not)."""
    index: int = 0
    """The next step to take."""
    here: str | None = None
    """Where the steps so far went, or found the person or object they looked for
    (``@here``)."""
    stopped: str | None = None
    """Why the rest was dropped, once a step failed."""
    graphs: list[str] = field(default_factory=list)


def _who(frame: Frame) -> str | None:
    """The person of ``frame`` as words ("the person waving"), or None."""
    params = frame.parameters
    if params.get("name"):
        return params["name"]
    value = next((params[k] for k in PERSON_KEYS if params.get(k)), None)
    return None if value is None else f"the person {_attr(value, params)}"


def _attr(value: str, params: dict[str, str]) -> str:
    """A person value as the graphs say it: clothes as ``wearing a red shirt``
    (:func:`~sim_robots.tasks.gpsr.looks.described`), so "a person %s" and "You must be %s"
    read right and the detector's colour and type of clothes are matched."""
    if params.get("clothes") == value:
        return described(value)
    return value


def _source(frame: Frame, spec: str, here: str | None) -> str | None:
    for part in spec.split("|"):
        if part.startswith("="):
            return part[1:]
        if part == "@here":
            value = here
        elif part == "@who":
            value = _who(frame)
        else:
            value = frame.parameters.get(part)
            if value and part == "clothes":
                value = _attr(value, frame.parameters)
        if value:
            return value
    return None


@dataclass(frozen=True)
class Plan:
    """How a frame is served: the frame its graph runs with, or why it cannot be."""

    frame: Frame | None
    problem: str | None = None

    @property
    def graph(self) -> str | None:
        return self.frame.frame if self.frame is not None else None


def plan_of(frame: Frame, here: str | None = None) -> Plan:
    """The frame ``frame`` is served with (its graph's name and parameters), or why it cannot
    be (module doc). A frame of no current kind is its own plan (the thesis set)."""
    kind = frame.frame
    if kind in UNSERVED:
        return Plan(None, UNSERVED[kind])
    alternatives = PLANS.get(kind or "")
    if alternatives is None:
        return Plan(frame)
    problem = None
    for alt in alternatives:
        if all(frame.parameters.get(k) for k in alt.needs):
            params = {key: value for key, spec in alt.parameters
                      if (value := _source(frame, spec, here)) is not None}
            needed = [g.keys for g in CONTRACT.get(alt.graph, ()) if not g.optional]
            needed += OWN_REQUIRED.get(alt.graph, ())
            lacking = [keys[0] for keys in needed if not any(params.get(k) for k in keys)]
            if lacking:
                problem = problem or "I am missing the " + " and the ".join(
                    k.replace("_", " ") for k in lacking)
                continue
            return Plan(Frame(frame=alt.graph, raw=frame.raw, parameters=params,
                              incomplete=frame.incomplete, missing=frame.missing,
                              unexpected=frame.unexpected))
    return Plan(None, problem or f"no plan of mine serves {kind!r} with "
                      f"{', '.join(frame.parameters) or 'nothing'} given")


def place_of(frame: Frame) -> str | None:
    """The place a (served) frame names, for the next step's ``@here``."""
    return next((frame.parameters[k] for k in ("destination", "room", "beacon", "placement")
                 if frame.parameters.get(k)), None)


def table_problems() -> list[str]:
    """What is wrong with the table: a current kind neither planned nor declared unserved, or
    both (the table test checks it is empty)."""
    problems = [f"{k!r} is neither in PLANS nor in UNSERVED" for k in CURRENT_CONTRACT
                if k not in PLANS and k not in UNSERVED]
    problems += [f"{k!r} is in PLANS and UNSERVED" for k in PLANS if k in UNSERVED]
    problems += [f"{k!r} is no frame of the current set" for k in (*PLANS, *UNSERVED)
                 if k not in CURRENT_CONTRACT]
    return problems
