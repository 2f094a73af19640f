"""The frame contract between the speech front end and the planner (thesis section 4.2.2).

A frame is :class:`taig_interfaces_py.Frame`: ``frame`` (the command, or None when the text
matched nothing), ``raw``, ``parameters``, ``incomplete``, ``missing`` and ``unexpected``.
:data:`FRAMESETS` lists the frames of each frameset; :data:`CONTRACTS` lists, for each frame, its
parameter groups (:data:`CONTRACT` the thesis and dialogue ones, :data:`CURRENT_CONTRACT` the
current set's): a group is one parameter that may go under any of its keys (``object`` or
``category``), required unless marked optional. :func:`contract_problems` checks a frame against
it: every required group is present in exactly one of ``parameters``, ``missing`` and
``unexpected``, optional groups at most once, and no other key appears.

Two command sets: the thesis's (frameset ``gpsr``) and the current RoboCup@Home one (frameset
``robocup``; the ``gpsr`` frameset hears it too). A single command is one Frame, as always. A
chained command ("take a cup from the counter and deliver it to Robin in the bedroom") is a
:class:`Sequence`: ``frame`` is ``"sequence"`` and ``steps`` the step frames in order, each a
Frame of :data:`CONTRACTS`. Pronouns bind by :func:`bind_steps`: a step whose frame has an
object (person) group and names none takes the object (person) parameters of the nearest
earlier step that has them ("it", "them", or nothing at all: "meet Mary and answer a question").
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from taig_interfaces_py import Frame
from taig_interfaces_py.schema import to_json


@dataclass(frozen=True)
class Group:
    """One parameter of a frame: the keys it may be reported under; ``optional`` when the
    sentence may leave it out without the frame being incomplete."""

    keys: tuple[str, ...]
    optional: bool = False


def _g(*keys: str, optional: bool = False) -> Group:
    return Group(keys, optional)


OBJCAT = _g("object", "category")
GPG = _g("gesture", "pose", "gender")
PERSON_KEYS = ("name", "gesture", "pose", "gender", "clothes")
"""The keys that say who a person is (what a pronoun "them" stands for)."""
OBJECT_KEYS = ("object", "category")
"""The keys that say what an object is (what a pronoun "it" stands for)."""
PERSON = _g(*PERSON_KEYS)

CONTRACT: dict[str, tuple[Group, ...]] = {
    "findobjcat": (OBJCAT, _g("room")),
    "findobjcatextreme": (_g("obj_property"), OBJCAT, _g("placement", "room")),
    "findthreecatextreme": (_g("obj_property"), _g("placement"), _g("category", optional=True)),
    "find_threecat": (_g("category"), _g("room")),
    "count_objcat": (OBJCAT, _g("placement")),
    "nameperson": (_g("beacon", "room"),),
    "ngpperson": (_g("person_attr"), _g("beacon", "room")),
    "countgp": (_g("room"), _g("gender", "pose")),
    "find_person_attr": (_g("room"), GPG),
    "talk_nameplace": (_g("talk"), _g("name"), _g("beacon")),
    "talkggpplace": (_g("room"), GPG, _g("talk")),
    "retrieveobj": (_g("object"),),
    "retrieveobjfrom": (_g("object"), _g("placement")),
    "deliverobjfrom": (_g("placement"), _g("object"), _g("name"), _g("beacon")),
    "deliverobjname": (_g("object"), _g("name"), _g("beacon")),
    "deliverobjgesture": (_g("object"), _g("gesture"), _g("room")),
    "placeobj": (_g("destination"),),
    "takeplaceobj": (_g("object"), _g("destination"), _g("placement", optional=True)),
    "guide": (_g("name"), _g("beacon"), _g("destination")),
    "guidenothing": (_g("name"),),
    "guidenostart": (_g("name"), _g("destination")),
    "guidenoend": (_g("name"), _g("beacon")),
    "follow": (_g("name"), _g("beacon"), _g("destination", optional=True)),
    # dialogue
    "yes": (),
    "no": (),
    "name": (_g("name"),),
    "question": (_g("question"), _g("answer", optional=True)),
}
"""Each frame's parameter groups: the thesis set and the dialogue frames."""

CURRENT_CONTRACT: dict[str, tuple[Group, ...]] = {
    "go": (_g("destination"),),
    "find_person": (PERSON, _g("room", optional=True)),
    "talk_person": (_g("talk"), PERSON, _g("room", optional=True)),
    "answer": (PERSON,),
    "follow_person": (PERSON, _g("beacon", "room", optional=True),
                      _g("destination", optional=True)),
    "guide_person": (PERSON, _g("beacon", optional=True), _g("destination")),
    "meet_name": (_g("name"), _g("beacon", "room", optional=True)),
    "find_obj": (OBJCAT, _g("room", optional=True)),
    "take_obj": (OBJCAT, _g("placement", optional=True)),
    "place_obj": (OBJCAT, _g("destination")),
    "throw_obj": (OBJCAT,),
    "deliver_me": (OBJCAT,),
    "deliver_obj": (OBJCAT, PERSON, _g("room")),
    "greet": (PERSON, _g("room", "beacon")),
    "count_obj": (_g("category"), _g("placement")),
    "count_people": (_g("gesture", "pose", "clothes"), _g("room")),
    "tell_person_info": (_g("person_attr"), _g("beacon", "room")),
    "tell_obj_property": (_g("obj_property"), _g("category", optional=True), _g("placement")),
    "bring_me": (_g("object"), _g("placement")),
    "tell_info_to_person": (_g("person_attr"), _g("beacon"), _g("destination")),
}
"""Each frame's parameter groups in the current RoboCup@Home set (steps of a sequence and
single commands); kept apart from :data:`CONTRACT` so code that serves the thesis frames can
still list them alone."""
CONTRACTS: dict[str, tuple[Group, ...]] = {**CONTRACT, **CURRENT_CONTRACT}
"""Every frame's parameter groups (what :func:`contract_problems` checks)."""

FRAMESETS: dict[str, tuple[str, ...]] = {
    "gpsr": tuple(f for f in CONTRACT if f not in ("yes", "no", "name", "question")),
    "robocup": tuple(CURRENT_CONTRACT),
    "yesno": ("yes", "no"),
    "names": ("name",),
    "questions": ("question",),
}
"""Each frameset and its frames: the thesis commands (``gpsr``, which also hears the current
set), the current RoboCup@Home commands and sequence steps (``robocup``), the dialogue ones."""
SEQUENCE = "sequence"
"""The ``frame`` of a chained command (:class:`Sequence`)."""


@dataclass(frozen=True)
class Sequence:
    """A chained command: the step frames in order (see the module doc). It answers ``frame``,
    ``raw``, ``incomplete``, ``missing`` and ``unexpected`` like a Frame (a step's missing and
    unexpected keys, in order), so code that only reads a frame's name sees ``"sequence"``."""

    raw: str
    steps: tuple[Frame, ...]
    frame: str = SEQUENCE

    @property
    def parameters(self) -> dict[str, str]:
        """None of its own: the steps hold them."""
        return {}

    @property
    def incomplete(self) -> bool:
        return any(step.incomplete for step in self.steps)

    @property
    def missing(self) -> tuple[str, ...]:
        return tuple(k for step in self.steps for k in step.missing)

    @property
    def unexpected(self) -> dict[str, str]:
        return {k: v for step in self.steps for k, v in step.unexpected.items()}


Command = Frame | Sequence
"""What the parser makes of a command: one frame, or a sequence of them."""


def _pronoun_group(frame: str | None, keys: tuple[str, ...]) -> Group | None:
    """The group of ``frame`` a pronoun of ``keys`` (object or person) may fill, or None."""
    return next((g for g in CONTRACTS.get(frame or "", ()) if set(g.keys) <= set(keys)), None)


def bind_steps(steps: list[Frame]) -> tuple[Frame, ...]:
    """The steps with pronouns bound (see the module doc): a step whose frame takes an object
    (person) and names none gets the object (person) keys of the nearest earlier step naming
    one; what that step lacked (missing or unexpected), this one lists as missing, and with no
    earlier step to take it from the group is missing."""
    out: list[Frame] = []
    for step in steps:
        parameters, missing = dict(step.parameters), list(step.missing)
        reported = {*step.parameters, *step.missing, *step.unexpected}
        for keys in (OBJECT_KEYS, PERSON_KEYS):
            group = _pronoun_group(step.frame, keys)
            if group is None or reported & set(group.keys):
                continue
            earlier = next((e for e in reversed(out)
                            if {*e.parameters, *e.missing, *e.unexpected} & set(keys)), None)
            taken = [k for k in group.keys if earlier is not None and k in earlier.parameters]
            if taken:
                parameters.update({k: earlier.parameters[k] for k in taken})
            elif not group.optional:
                missing.append(group.keys[0])
        out.append(Frame(frame=step.frame, raw=step.raw, parameters=parameters,
                         incomplete=bool(missing or step.unexpected), missing=tuple(missing),
                         unexpected=dict(step.unexpected)))
    return tuple(out)


def frameset_problem(name: object) -> str | None:
    """Why ``name`` is not a frameset, or None when it is one."""
    if name in FRAMESETS:
        return None
    return f"unknown frameset {name!r} (known: {', '.join(FRAMESETS)})"


def check_frameset(name: str) -> None:
    """Raise ValueError (:func:`frameset_problem`) unless ``name`` is a frameset."""
    problem = frameset_problem(name)
    if problem:
        raise ValueError(problem)


def null_frame(raw: str) -> Frame:
    """The frame of text that matched nothing."""
    return Frame(frame=None, raw=raw)


def frame_to_json(frame: Command) -> dict[str, Any]:
    """The frame as the JSON object of the contract (what ``taig-gpsr`` prints); a sequence
    is ``{"frame": "sequence", "raw": ..., "steps": [frame, ...]}``."""
    if isinstance(frame, Sequence):
        return {"frame": SEQUENCE, "raw": frame.raw,
                "steps": [to_json(step) for step in frame.steps]}
    return to_json(frame)


def contract_problems(frame: Command) -> list[str]:
    """What is wrong with ``frame`` (each step of a sequence) under :data:`CONTRACT` (empty
    when it conforms)."""
    if isinstance(frame, Sequence):
        if len(frame.steps) < 2:
            return [f"a sequence has at least two steps, got {len(frame.steps)}"]
        return [f"step {i + 1}: {p}" for i, step in enumerate(frame.steps)
                for p in contract_problems(step)]
    if frame.frame is None:
        return []
    groups = CONTRACTS.get(frame.frame)
    if groups is None:
        return [f"unknown frame {frame.frame!r}"]
    reported = [*frame.parameters, *frame.missing, *frame.unexpected]
    problems = []
    for group in groups:
        n = sum(reported.count(k) for k in group.keys)
        if n > 1 or (n == 0 and not group.optional):
            problems.append(f"{frame.frame}: expected {'at most' if group.optional else 'exactly'}"
                            f" one of {'/'.join(group.keys)}, got {n}")
    known = {k for g in groups for k in g.keys}
    problems += [f"{frame.frame}: key {k!r} is not a parameter of this frame"
                 for k in reported if k not in known]
    return problems
