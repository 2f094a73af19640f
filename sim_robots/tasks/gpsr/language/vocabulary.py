"""The arena's words, by class: every phrase the parser accepts and the value it stands for.

A class (``object``, ``room``, ``beacon``, ``gender``, ...) maps each accepted phrase, as
:func:`~sim_robots.tasks.gpsr.language.arena.normalise` writes it, to an :class:`Entry`: the value a frame
reports (the arena's spelling, lower case; the listed value for genders and poses; the question
text as written) and, for questions, the answer. Objects and categories are accepted in
singular and plural.

Phrases that would make a slot ambiguous are refused with an :class:`ArenaError`: one phrase
meaning two values of a class (two plurals colliding), or one phrase in two classes that a slot
may accept together (:data:`EXCLUSIVE`).
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from .arena import Arena, ArenaError, Category, normalise

_ES_ENDINGS = ("s", "x", "z", "ch", "sh")


def plural(name: str) -> str:
    """The usual English plural of ``name``'s last word (``cup`` -> ``cups``, ``berry`` ->
    ``berries``, ``glass`` -> ``glasses``)."""
    if name.endswith(_ES_ENDINGS):
        return name + "es"
    if name.endswith("y") and len(name) > 1 and name[-2] not in "aeiou":
        return name[:-1] + "ies"
    return name + "s"


def singulars(name: str) -> set[str]:
    """Likely singulars of a name that looks plural (``crackers`` -> ``cracker``)."""
    out: set[str] = set()
    if name.endswith("ies"):
        out |= {name[:-3] + "y", name[:-1]}
    elif name.endswith("es") and name[:-2].endswith(_ES_ENDINGS):
        out |= {name[:-2]}
    elif name.endswith("s") and not name.endswith("ss") and len(name) > 2:
        out.add(name[:-1])
    return out


def _plural_of(name: str) -> str:
    """``name``'s plural, or ``name`` itself when it already looks plural (``crackers``)."""
    return name if singulars(name) and name.endswith("s") and not name.endswith("ss") \
        else plural(name)


@dataclass(frozen=True)
class Entry:
    """What a phrase of a class stands for: the reported ``value`` and any ``extra`` keys."""

    value: str
    extra: dict[str, str] = field(default_factory=dict)


Source = Iterable[tuple[str, Iterable[str], dict[str, str]]]
"""(value, its phrases, extra keys) for each value of a class."""


def _lower(name: str) -> str:
    return " ".join(name.lower().split())


def _objects(arena: Arena) -> Source:
    for obj in arena.objects:
        name = _lower(obj.name)
        yield name, {name, obj.plural or _plural_of(name), *singulars(name)}, {}


def _category_plural(cat: Category) -> str:
    return _lower(cat.plural) if cat.plural else _plural_of(_lower(cat.name))


def _categories(arena: Arena) -> Source:
    for cat in arena.categories:
        name = _lower(cat.name)
        yield name, {name, _category_plural(cat), *singulars(name)}, {}


def _clothes_plurals(arena: Arena) -> dict[str, str]:
    return {f"{_lower(colour)} {_lower(kind)}": f"{_lower(colour)} {_lower(kinds)}"
            for colour in arena.colours for kind, kinds in arena.clothes.items()}


def _clothes(arena: Arena) -> Source:
    for one, many in _clothes_plurals(arena).items():
        yield one, {one, many}, {}


def _locations(flag: str | None) -> Callable[[Arena], Source]:
    def source(arena: Arena) -> Source:
        for loc in arena.locations:
            if flag is None or getattr(loc, flag):
                yield _lower(loc.name), [loc.name], {}
    return source


def _plain(attribute: str) -> Callable[[Arena], Source]:
    def source(arena: Arena) -> Source:
        for item in getattr(arena, attribute):
            yield _lower(item), [item], {}
    return source


def _table(attribute: str) -> Callable[[Arena], Source]:
    def source(arena: Arena) -> Source:
        for value, phrases in getattr(arena, attribute).items():
            yield value, phrases, {}
    return source


def _talk(arena: Arena) -> Source:
    for talk in arena.talk:
        yield talk.phrase, [talk.phrase], {}


def _questions(arena: Arena) -> Source:
    for question in arena.questions:
        yield question.text, [question.text], {"answer": question.answer}


def _answers(attribute: str) -> Callable[[Arena], Source]:
    def source(arena: Arena) -> Source:
        for phrase in getattr(arena, attribute):
            yield attribute, [phrase], {}
    return source


CLASSES: dict[str, Callable[[Arena], Source]] = {
    "object": _objects,
    "category": _categories,
    "room": _plain("rooms"),
    "location": _locations(None),
    "beacon": _locations("beacon"),
    "placement": _locations("placement"),
    "name": _plain("names"),
    "gesture": _plain("gestures"),
    "pose": _table("poses"),
    "gender": _table("genders"),
    "person_attr": _table("person_attributes"),
    "obj_property": _plain("obj_properties"),
    "talk": _talk,
    "clothes": _clothes,
    "person_info": _table("person_info"),
    "question": _questions,
    "yes": _answers("yes"),
    "no": _answers("no"),
}
"""Every vocabulary class and where its words come from."""

DIALOGUE_CLASSES = frozenset({"question", "yes", "no"})
"""Classes only the dialogue framesets use (never offered as a wrong value in a command)."""
CURRENT_CLASSES = frozenset({"clothes", "person_info"})
"""Classes only the current RoboCup@Home command set uses: the thesis set's generator never
offers them as a wrong value, so its output stays what it was before they existed."""

EXCLUSIVE: tuple[tuple[str, ...], ...] = (
    ("object", "category"),
    ("gesture", "pose", "gender", "clothes"),
    ("room", "location"),
    ("yes", "no"),
)
"""Classes that one slot accepts together, so no phrase may belong to two of them."""


class Vocabulary:
    """The phrases of every class of one arena (see the module doc)."""

    def __init__(self, arena: Arena) -> None:
        self.classes: dict[str, dict[str, Entry]] = {}
        for cls, source in CLASSES.items():
            phrases: dict[str, Entry] = {}
            for value, forms, extra in source(arena):
                for form in forms:
                    phrase = normalise(form)
                    old = phrases.get(phrase)
                    if old is not None and old.value != value:
                        raise ArenaError(f"{arena.directory}: {cls} phrase {phrase!r} means both "
                                         f"{old.value!r} and {value!r}")
                    phrases[phrase] = Entry(value, dict(extra))
            self.classes[cls] = phrases
        self.plural_of: dict[str, dict[str, str]] = {
            "object": {_lower(o.name): normalise(o.plural or _plural_of(_lower(o.name)))
                       for o in arena.objects},
            "category": {_lower(c.name): normalise(_category_plural(c))
                         for c in arena.categories},
            "clothes": {one: normalise(many) for one, many in _clothes_plurals(arena).items()},
        }
        """Each object's and category's plural phrase (``apple`` -> ``apples``; a name that
        is already plural, ``crackers``, is its own plural), for the generator."""
        for group in EXCLUSIVE:
            owner: dict[str, str] = {}
            for cls in group:
                for phrase in self.classes[cls]:
                    if owner.setdefault(phrase, cls) != cls:
                        raise ArenaError(f"{arena.directory}: {phrase!r} is both a "
                                         f"{owner[phrase]} and a {cls}")

    def lookup(self, cls: str, phrase: str) -> Entry | None:
        """The entry of ``phrase`` (normalised) in class ``cls``, or None."""
        return self.classes[cls].get(phrase)

    def words(self) -> set[str]:
        """Every word of every phrase."""
        return {w for phrases in self.classes.values() for p in phrases for w in p.split()}
