"""What the robot says, made grammatical: plurals from the arena's data, gesture phrases that
agree with whom the robot addresses, and small agreement fixes of filled templates.

:func:`plural` takes the plural the arena gives (an object's ``plural``), keeps a name that is
already plural (``crackers``, a 2019-style category ``drinks``) or uncountable
(:data:`UNCOUNTABLE`: ``cutlery``, ``milk``), and only then falls back to the usual English
rule of :func:`sim_robots.tasks.gpsr.language.vocabulary.plural`. :func:`addressed` turns a
third-person phrase (``raising their left arm``) into one said to that person (``raising your
left arm``). :func:`spoken` fixes what filling a template can break (``a orange shirt``,
``1 person who are``).

Design: the task side's helper, beside the language front end's ``vocabulary.plural`` (which
the grammar uses to read commands, not to speak).
"""
from __future__ import annotations

import re

from sim_robots.tasks.gpsr.language import vocabulary

UNCOUNTABLE = frozenset({
    "cutlery", "food", "water", "milk", "soap", "cereal", "paprika", "soup", "chocolate",
    "juice", "grape juice", "cleaning stuff", "fruit juice", "tableware", "luggage", "rice",
    "furniture", "information",
})
"""Names the robot never pluralises (mass nouns: "I found 2 cutlery", not "cutleries")."""


def _looks_plural(name: str) -> bool:
    """True for a name whose last word already reads as a plural (``crackers``, ``drinks``)."""
    last = name.split()[-1] if name.split() else name
    return last.endswith("s") and not last.endswith(("ss", "us", "is")) and bool(
        vocabulary.singulars(last))


def plural(name: str, arena=None) -> str:
    """The plural of object or category ``name``: the arena's (an object's ``plural``), the
    name itself when it is already plural or uncountable, else the usual English rule."""
    key = " ".join(name.lower().split())
    if arena is not None:
        given = next((o.plural for o in arena.objects if o.plural and o.name.lower() == key),
                     None)
        if given:
            return given
    if key in UNCOUNTABLE or _looks_plural(key):
        return name
    return vocabulary.plural(name)


def forms(name: str, arena=None) -> set[str]:
    """``name`` and its plurals (this module's and the usual rule's, which the grammar's
    commands may use), lower case: what a command may call it."""
    return {" ".join(n.lower().split()) for n in (name, plural(name, arena),
                                                 vocabulary.plural(name))}


def count_words(n: int, name: str, arena=None) -> str:
    """``n`` of ``name`` in words, the noun agreeing (``1 apple``, ``2 knives``, ``3 people``)."""
    if n == 1:
        return f"{n} {name}"
    if name == "person":
        return f"{n} people"
    return f"{n} {plural(name, arena)}"


_THIRD_TO_SECOND = (
    (re.compile(r"\btheir\b"), "your"), (re.compile(r"\bthemselves\b"), "yourself"),
    (re.compile(r"\bthem\b"), "you"), (re.compile(r"\bthey are\b"), "you are"),
    (re.compile(r"\bthey\b"), "you"),
)


def addressed(phrase: str) -> str:
    """``phrase`` (said of a person) said to that person: ``raising their left arm`` ->
    ``raising your left arm``."""
    for pattern, second in _THIRD_TO_SECOND:
        phrase = pattern.sub(second, phrase)
    return phrase


ADDRESSING = re.compile(r"\b(you must be|you are|are you|you were)\s*$", re.IGNORECASE)
"""Text before a template's ``%s`` that says it to the person addressed."""

_FIXES = (
    (re.compile(r"\b([Aa]) (?=[aeioAEIO]\w)"), r"\1n "),  # a orange shirt -> an orange shirt
    (re.compile(r"\b1 (person|people) who are\b"), r"1 person who is"),
    (re.compile(r"\b1 people\b"), "1 person"),
)


def spoken(text: str) -> str:
    """``text`` with the agreement slips of filled templates fixed (``a orange`` -> ``an
    orange``, ``1 person who are`` -> ``1 person who is``)."""
    for pattern, fixed in _FIXES:
        text = pattern.sub(fixed, text)
    return text
