"""The frame contract between the speech front end and the planner (thesis section 4.2.2).

A frame is :class:`taig_interfaces_py.Frame`: ``frame`` (the command, or None when the text
matched nothing), ``raw``, ``parameters``, ``incomplete``, ``missing`` and ``unexpected``.
:data:`FRAMESETS` lists the frames of each frameset; :data:`CONTRACT` lists, for each frame, its
parameter groups: a group is one parameter that may go under any of its keys (``object`` or
``category``), required unless marked optional. :func:`contract_problems` checks a frame against
it: every required group is present in exactly one of ``parameters``, ``missing`` and
``unexpected``, optional groups at most once, and no other key appears.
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
    "yes": (),
    "no": (),
    "name": (_g("name"),),
    "question": (_g("question"), _g("answer", optional=True)),
}
"""Each frame's parameter groups."""

FRAMESETS: dict[str, tuple[str, ...]] = {
    "gpsr": tuple(f for f in CONTRACT if f not in ("yes", "no", "name", "question")),
    "yesno": ("yes", "no"),
    "names": ("name",),
    "questions": ("question",),
}
"""Each frameset and its frames (the command frameset ``gpsr`` and the dialogue ones)."""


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


def frame_to_json(frame: Frame) -> dict[str, Any]:
    """The frame as the JSON object of the contract (what ``taig-gpsr`` prints)."""
    return to_json(frame)


def contract_problems(frame: Frame) -> list[str]:
    """What is wrong with ``frame`` under :data:`CONTRACT` (empty when it conforms)."""
    if frame.frame is None:
        return []
    groups = CONTRACT.get(frame.frame)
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
