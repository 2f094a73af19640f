"""What a person looks like, and whether a description fits them: one rule for the robot and
the referee.

A command describes a person by a gesture, a pose, a gender or the clothes they wear ("the
person wearing a red shirt"). The frame carries clothes as ``red shirt``; the graphs that serve
it get :func:`described` (``wearing a red shirt``: the listings' templates then read "a person
wearing a red shirt", "You must be wearing a red shirt"). :func:`fits` tells whether a
description (either form, or a bare colour as the thesis's shirt colour) fits a person's
gender, pose, gesture and clothes; the robot applies it to what its detector reads
(:class:`~sim_robots.tasks.gpsr.world_api.SeenPerson`), the referee to the house's truth.
Why one rule for both: docs/decisions/gpsr-people-and-steps.md.
"""
from __future__ import annotations

import re

from sim_robots.tasks.gpsr.language.arena import normalise

_WEARING = re.compile(r"^wearing (?:an? )?")


def wearing(colour: str | None, kind: str | None) -> str | None:
    """The clothes in words (``red shirt``), or None when none are known."""
    if not colour:
        return None
    return f"{colour} {kind}" if kind else colour


def described(clothes: str) -> str:
    """A frame's clothes (``red shirt``) as the graphs say them: ``wearing a red shirt``."""
    return f"wearing a {clothes}"


def clothes_of(value: str) -> str | None:
    """The clothes a description names (``wearing a red shirt`` -> ``red shirt``), or None when
    it names none."""
    key = normalise(value)
    return _WEARING.sub("", key) if _WEARING.match(key) else None


def fits(value: str | None, *, gender: str, pose: str, gesture: str | None,
         colour: str | None, clothes: str | None) -> bool:
    """True when the description ``value`` fits a person of this gender, pose, gesture and
    clothes (``colour`` and the type ``clothes``); None describes anyone."""
    if value is None:
        return True
    key = normalise(value)
    worn = clothes_of(key)
    on = normalise(wearing(colour, clothes) or "")
    if worn is not None:
        return bool(on) and (worn == on or worn == normalise(colour or ""))
    return key in (normalise(gender), normalise(pose), normalise(gesture or ""),
                   normalise(colour or ""), on) and key != ""
