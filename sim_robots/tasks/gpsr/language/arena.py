"""The GPSR arena: what a house holds, read from RoboCup@Home arena files and YAML lists.

An arena directory holds the five XML files of the GPSRCmdGen family — ``Locations.xml``,
``Objects.xml``, ``Names.xml``, ``Gestures.xml``, ``Questions.xml`` — and may hold any of the
YAML lists of :data:`LIST_FILES` (talk phrases with their answers, object properties, poses,
genders, person attributes, yes/no words). A list the arena does not hold comes from the
project's ``config/gpsr/``, so an arena of just the five XML files is complete.

XML is read with ``defusedxml``: entity declarations, external references and DTD tricks are
refused rather than expanded. Every problem raises :class:`ArenaError` naming the file and what
is wrong with it; nothing here falls back to a default silently.

Names are kept as written (lower-cased for matching: :func:`normalise`); no vocabulary word
appears in this module.
"""
from __future__ import annotations

import datetime as _dt
import re
import xml.etree.ElementTree as StdET
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import defusedxml
import defusedxml.ElementTree as SafeET

from sim_robots.world.config import SimConfigError, config_dir, load_yaml

XML_FILES = ("Locations.xml", "Objects.xml", "Names.xml", "Gestures.xml", "Questions.xml")
"""The arena files every arena directory holds."""
MAX_FILE_BYTES = 2 * 1024 * 1024
"""Largest arena file read (an arena is a few kilobytes)."""
_WORD_SPLIT = re.compile(r"[^a-z0-9']+")


class ArenaError(ValueError):
    """An arena directory or file is missing, unreadable or malformed (the message says which)."""


def normalise(text: str) -> str:
    """``text`` as the parser reads it: lower case, words of letters, digits and apostrophes,
    single spaces (``"Robot, bring me the Coke!"`` -> ``"robot bring me the coke"``)."""
    lowered = text.lower().replace("\u2019", "'")
    words = (w.strip("'") for w in _WORD_SPLIT.split(lowered))
    return " ".join(w for w in words if w)


@dataclass(frozen=True)
class Location:
    """A piece of furniture or spot in a room; ``beacon``: a person may be found there,
    ``placement``: an object may lie there."""

    name: str
    room: str
    beacon: bool
    placement: bool


@dataclass(frozen=True)
class Category:
    """An object category, where its objects usually are, and its objects' names."""

    name: str
    default_location: str
    room: str
    objects: tuple[str, ...]


@dataclass(frozen=True)
class ArenaObject:
    """One object; ``plural`` is given when the usual English plural would be wrong."""

    name: str
    category: str
    plural: str | None = None


@dataclass(frozen=True)
class Question:
    """A question a person may ask, as written in Questions.xml, and its answer."""

    text: str
    answer: str


@dataclass(frozen=True)
class TalkPhrase:
    """Something the robot may be told to say (``phrase``) and what it says (``answer``)."""

    phrase: str
    answer: str

    def say(self, now: _dt.datetime | None = None) -> str:
        """The answer with its date and time fields filled in for ``now``."""
        now = now or _dt.datetime.now()
        tomorrow = now + _dt.timedelta(days=1)
        return self.answer.format(
            today=f"{now:%A}, {now:%B} {now.day}", tomorrow=f"{tomorrow:%A}, {tomorrow:%B} "
            f"{tomorrow.day}", weekday=f"{now:%A}", day_of_month=_ordinal(now.day),
            time=f"{now:%H:%M}")


def _ordinal(n: int) -> str:
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


@dataclass(frozen=True)
class Arena:
    """Everything the GPSR language front end knows about one house (see the module doc)."""

    directory: Path
    rooms: tuple[str, ...]
    locations: tuple[Location, ...]
    categories: tuple[Category, ...]
    objects: tuple[ArenaObject, ...]
    names: dict[str, frozenset[str]]
    """Each name (as written) and the genders Names.xml lists it under."""
    gestures: tuple[str, ...]
    questions: tuple[Question, ...]
    talk: tuple[TalkPhrase, ...]
    obj_properties: tuple[str, ...]
    poses: dict[str, tuple[str, ...]]
    genders: dict[str, tuple[str, ...]]
    person_attributes: dict[str, tuple[str, ...]]
    yes: tuple[str, ...]
    no: tuple[str, ...]
    sources: dict[str, Path] = field(default_factory=dict)
    """The file each list was read from (arena directory or project default)."""

    def location(self, name: str) -> Location | None:
        """The location called ``name`` (any case), or None."""
        key = normalise(name)
        return next((loc for loc in self.locations if normalise(loc.name) == key), None)

    def talk_phrase(self, phrase: str) -> TalkPhrase | None:
        """The talk phrase ``phrase`` (as a frame reports it), or None."""
        key = normalise(phrase)
        return next((t for t in self.talk if normalise(t.phrase) == key), None)


# ----------------------------------------------------------------------------- XML files


def _read_xml(path: Path, root_tag: str) -> StdET.Element:
    if not path.is_file():
        raise ArenaError(f"{path}: missing (an arena directory holds {', '.join(XML_FILES)})")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise ArenaError(f"{path}: larger than {MAX_FILE_BYTES} bytes")
    try:
        root = SafeET.parse(str(path), forbid_dtd=True).getroot()
    except defusedxml.DefusedXmlException as exc:
        raise ArenaError(f"{path}: refused unsafe XML ({type(exc).__name__}: {exc})") from exc
    except StdET.ParseError as exc:
        raise ArenaError(f"{path}: not well-formed XML: {exc}") from exc
    except OSError as exc:
        raise ArenaError(f"{path}: cannot read: {exc.strerror}") from exc
    if root.tag != root_tag:
        raise ArenaError(f"{path}: the root element must be <{root_tag}>, got <{root.tag}>")
    return root


def _children(path: Path, parent: StdET.Element, tag: str) -> list[StdET.Element]:
    out = []
    for child in parent:
        if not isinstance(child.tag, str):  # comments and processing instructions
            continue
        if child.tag != tag:
            raise ArenaError(f"{path}: unexpected <{child.tag}> inside <{parent.tag}> "
                             f"(expected <{tag}>)")
        out.append(child)
    return out


def _name(path: Path, element: StdET.Element, attribute: str | None = "name") -> str:
    raw = element.get(attribute) if attribute else element.text
    what = f"attribute {attribute!r}" if attribute else "text"
    if raw is None or not raw.strip():
        raise ArenaError(f"{path}: <{element.tag}> needs a non-empty {what}")
    value = " ".join(raw.split())
    if not normalise(value):
        raise ArenaError(f"{path}: <{element.tag}> {what} {value!r} has no letters or digits")
    return value


def _flag(path: Path, element: StdET.Element, attribute: str) -> bool:
    raw = element.get(attribute, "false").strip().lower()
    if raw not in ("true", "false"):
        raise ArenaError(f"{path}: <{element.tag} name={element.get('name')!r}> {attribute} must "
                         f"be \"true\" or \"false\", got {raw!r}")
    return raw == "true"


def _unique(path: Path, kind: str, values: list[str]) -> None:
    seen: dict[str, str] = {}
    for value in values:
        key = normalise(value)
        if key in seen:
            raise ArenaError(f"{path}: {kind} {value!r} is listed twice")
        seen[key] = value


def _read_locations(directory: Path) -> tuple[tuple[str, ...], tuple[Location, ...]]:
    path = directory / "Locations.xml"
    root = _read_xml(path, "rooms")
    rooms, locations = [], []
    for room_el in _children(path, root, "room"):
        room = _name(path, room_el)
        rooms.append(room)
        for loc in _children(path, room_el, "location"):
            locations.append(Location(_name(path, loc), room, _flag(path, loc, "isBeacon"),
                                      _flag(path, loc, "isPlacement")))
    if not rooms:
        raise ArenaError(f"{path}: no <room> listed")
    _unique(path, "room", rooms)
    _unique(path, "location", [loc.name for loc in locations])
    clash = {normalise(r) for r in rooms} & {normalise(loc.name) for loc in locations}
    if clash:
        raise ArenaError(f"{path}: {sorted(clash)[0]!r} is both a room and a location")
    return tuple(rooms), tuple(locations)


def _read_objects(directory: Path, rooms: tuple[str, ...], locations: tuple[Location, ...]
                  ) -> tuple[tuple[Category, ...], tuple[ArenaObject, ...]]:
    path = directory / "Objects.xml"
    root = _read_xml(path, "categories")
    room_keys = {normalise(r) for r in rooms}
    location_keys = {normalise(loc.name) for loc in locations}
    categories, objects = [], []
    for cat_el in _children(path, root, "category"):
        name = _name(path, cat_el)
        default = _name(path, cat_el, "defaultLocation")
        room = _name(path, cat_el, "room")
        if normalise(default) not in location_keys:
            raise ArenaError(f"{path}: category {name!r}: defaultLocation {default!r} is not a "
                             f"location of Locations.xml")
        if normalise(room) not in room_keys:
            raise ArenaError(f"{path}: category {name!r}: room {room!r} is not a room of "
                             f"Locations.xml")
        members = []
        for obj_el in _children(path, cat_el, "object"):
            plural = obj_el.get("plural")
            obj = ArenaObject(_name(path, obj_el), name,
                              " ".join(plural.split()) if plural and plural.strip() else None)
            members.append(obj.name)
            objects.append(obj)
        categories.append(Category(name, default, room, tuple(members)))
    if not categories:
        raise ArenaError(f"{path}: no <category> listed")
    _unique(path, "category", [c.name for c in categories])
    _unique(path, "object", [o.name for o in objects])
    clash = {normalise(c.name) for c in categories} & {normalise(o.name) for o in objects}
    if clash:
        raise ArenaError(f"{path}: {sorted(clash)[0]!r} is both a category and an object")
    return tuple(categories), tuple(objects)


def _read_names(directory: Path) -> dict[str, frozenset[str]]:
    path = directory / "Names.xml"
    root = _read_xml(path, "names")
    names: dict[str, set[str]] = {}
    spelling: dict[str, str] = {}
    for el in _children(path, root, "name"):
        name = _name(path, el, None)
        gender = (el.get("gender") or "").strip().lower()
        if not gender:
            raise ArenaError(f"{path}: <name>{name}</name> needs a gender attribute")
        key = normalise(name)
        names.setdefault(spelling.setdefault(key, name), set()).add(gender)
    if not names:
        raise ArenaError(f"{path}: no <name> listed")
    return {name: frozenset(genders) for name, genders in names.items()}


def _read_gestures(directory: Path) -> tuple[str, ...]:
    path = directory / "Gestures.xml"
    root = _read_xml(path, "gestures")
    gestures = [_name(path, el) for el in _children(path, root, "gesture")]
    _unique(path, "gesture", gestures)
    return tuple(gestures)


def _read_questions(directory: Path) -> tuple[Question, ...]:
    path = directory / "Questions.xml"
    root = _read_xml(path, "questions")
    questions = []
    for el in _children(path, root, "question"):
        parts = {child.tag: child for child in el if isinstance(child.tag, str)}
        if set(parts) != {"q", "a"} or len(el) != 2:
            raise ArenaError(f"{path}: each <question> holds exactly one <q> and one <a>")
        questions.append(Question(_name(path, parts["q"], None), _name(path, parts["a"], None)))
    _unique(path, "question", [q.text for q in questions])
    return tuple(questions)


# ----------------------------------------------------------------------------- YAML lists


def _load_yaml(path: Path) -> dict[str, Any]:
    try:
        return load_yaml(path)
    except SimConfigError as exc:
        raise ArenaError(str(exc)) from exc


def _shown(value: Any) -> str:
    """``value`` for an error message: a bounded repr (a big or deep value is abbreviated)."""
    import reprlib

    shown = reprlib.Repr()
    shown.maxlevel, shown.maxlist, shown.maxdict, shown.maxstring = 3, 6, 6, 60
    return shown.repr(value)


def _phrases(path: Path, value: Any, what: str) -> tuple[str, ...]:
    if (not isinstance(value, list) or not value
            or not all(isinstance(v, str) and normalise(v) for v in value)):
        raise ArenaError(f"{path}: {what} must be a non-empty list of phrases, "
                         f"got {_shown(value)}")
    _unique(path, what, value)
    return tuple(" ".join(v.split()) for v in value)


def _field(path: Path, data: dict[str, Any], key: str) -> Any:
    if key not in data:
        hint = " (quote it: YAML reads a bare yes/no as a boolean)" if key in ("yes", "no") else ""
        raise ArenaError(f"{path}: missing key {key!r}{hint}")
    return data[key]


def _word_table(key: str) -> Callable[[Path, dict[str, Any]], dict[str, tuple[str, ...]]]:
    """A reader of ``{key: {value: [phrases]}}`` (poses, genders, person attributes)."""

    def read(path: Path, data: dict[str, Any]) -> dict[str, tuple[str, ...]]:
        table = _field(path, data, key)
        if not isinstance(table, dict) or not table:
            raise ArenaError(f"{path}: {key} must map each value to its phrases")
        out = {}
        for value, phrases in table.items():
            if not isinstance(value, str) or not normalise(value):
                raise ArenaError(f"{path}: {key}: {value!r} is not a value name")
            out[value] = _phrases(path, phrases, f"{key}.{value}")
        _unique(path, f"{key} phrase", [p for ps in out.values() for p in ps])
        return out

    return read


def _read_talk(path: Path, data: dict[str, Any]) -> tuple[TalkPhrase, ...]:
    items = _field(path, data, "talk")
    if not isinstance(items, list) or not items:
        raise ArenaError(f"{path}: talk must be a non-empty list of {{phrase, answer}}")
    out = []
    for i, item in enumerate(items):
        if (not isinstance(item, dict) or set(item) != {"phrase", "answer"}
                or not all(isinstance(v, str) and v.strip() for v in item.values())):
            raise ArenaError(f"{path}: talk[{i}] must be {{phrase: text, answer: text}}, "
                             f"got {_shown(item)}")
        try:
            TalkPhrase(item["phrase"], item["answer"]).say()
        except (KeyError, IndexError, ValueError) as exc:
            raise ArenaError(f"{path}: talk[{i}] answer has a bad field {exc}") from exc
        out.append(TalkPhrase(" ".join(item["phrase"].split()), item["answer"]))
    _unique(path, "talk phrase", [t.phrase for t in out])
    return tuple(out)


def _read_properties(path: Path, data: dict[str, Any]) -> tuple[str, ...]:
    return _phrases(path, _field(path, data, "obj_properties"), "obj_properties")


def _read_yesno(path: Path, data: dict[str, Any]) -> dict[str, tuple[str, ...]]:
    out = {key: _phrases(path, _field(path, data, key), key) for key in ("yes", "no")}
    _unique(path, "yes/no phrase", [*out["yes"], *out["no"]])
    return out


LIST_FILES: dict[str, Callable[[Path, dict[str, Any]], Any]] = {
    "talk.yaml": _read_talk,
    "obj_properties.yaml": _read_properties,
    "poses.yaml": _word_table("poses"),
    "genders.yaml": _word_table("genders"),
    "person_attributes.yaml": _word_table("person_attributes"),
    "yesno.yaml": _read_yesno,
}
"""Each YAML list and its reader; an arena directory's file of the same name wins."""


def default_lists_dir() -> Path:
    """The project's ``config/gpsr/`` (where the default lists live)."""
    return config_dir() / "gpsr"


def default_arena_dir() -> Path:
    """The project's default arena, ``config/gpsr/arena/``."""
    return default_lists_dir() / "arena"


def load_arena(directory: str | Path | None = None, lists_dir: str | Path | None = None) -> Arena:
    """Read the arena in ``directory`` (default: :func:`default_arena_dir`).

    Lists the arena does not hold come from ``lists_dir`` (default: :func:`default_lists_dir`).
    Raises :class:`ArenaError` naming the file and the problem.
    """
    directory = Path(directory) if directory is not None else default_arena_dir()
    if not directory.is_dir():
        raise ArenaError(f"{directory}: not an arena directory (it does not exist or is a file)")
    lists_dir = Path(lists_dir) if lists_dir is not None else default_lists_dir()
    rooms, locations = _read_locations(directory)
    categories, objects = _read_objects(directory, rooms, locations)
    lists: dict[str, Any] = {}
    sources: dict[str, Path] = {}
    for filename, reader in LIST_FILES.items():
        path = directory / filename
        if not path.is_file():
            path = lists_dir / filename
        if not path.is_file():
            raise ArenaError(f"{directory}: no {filename}, and no default at {path}")
        lists[filename] = reader(path, _load_yaml(path))
        sources[filename] = path
    yesno = lists["yesno.yaml"]
    names = _read_names(directory)
    genders = lists["genders.yaml"]
    for name, listed in names.items():
        unknown = sorted(g for g in listed if g not in genders)
        if unknown:
            raise ArenaError(f"{directory / 'Names.xml'}: <name>{name}</name> has gender "
                             f"{unknown[0]!r}, not one of {', '.join(genders)} (from "
                             f"{sources['genders.yaml']})")
    return Arena(
        directory=directory, rooms=rooms, locations=locations, categories=categories,
        objects=objects, names=names, gestures=_read_gestures(directory),
        questions=_read_questions(directory), talk=lists["talk.yaml"],
        obj_properties=lists["obj_properties.yaml"], poses=lists["poses.yaml"],
        genders=lists["genders.yaml"], person_attributes=lists["person_attributes.yaml"],
        yes=yesno["yes"], no=yesno["no"], sources=sources)
