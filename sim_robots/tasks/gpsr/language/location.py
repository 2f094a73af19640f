"""The ``location`` frameset: where a person is, read from an answer ("she is at the bed").

Not a grammar frameset: an answer names a map location or a room of the arena anywhere in
its words, so :func:`location_frame` looks for the names (the longest first) instead of
parsing a sentence form. :meth:`~sim_robots.tasks.gpsr.language.parser.FrameParser.parse` serves it beside
the grammar's framesets, so the ``frame_parser`` node answers in it like in any other.

Design: names found in the words, not a grammar of answers: every phrasing would need a form,
and a bare "the bed" is an answer too (docs/decisions/gpsr-grammar.md).
"""
from __future__ import annotations

from taig_interfaces_py import Frame

from .arena import Arena, normalise

LOCATION_FRAMESET = "location"
"""The frameset's name (``begin_frame_listen "location"``)."""


def location_frame(arena: Arena, raw: str) -> Frame:
    """The ``location`` frame of an answer naming a map location (``beacon``) or a room of
    ``arena`` (a location wins over a room); the null frame when it names neither."""
    words = f" {normalise(raw)} "
    rooms = sorted(arena.rooms, key=len, reverse=True)
    room = next((r for r in rooms if f" {normalise(r)} " in words), None)
    places = sorted((loc.name for loc in arena.locations), key=len, reverse=True)
    place = next((p for p in places if f" {normalise(p)} " in words), None)
    if place is not None:
        return Frame(frame="location", raw=raw, parameters={"beacon": place})
    if room is not None:
        return Frame(frame="location", raw=raw, parameters={"room": room})
    return Frame(frame=None, raw=raw)
