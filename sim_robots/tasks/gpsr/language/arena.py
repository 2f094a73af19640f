"""The GPSR arena: what a house holds, read from RoboCup@Home arena files and YAML lists.

An arena directory is in one of two formats:

* the 2019 GPSRCmdGen XML: the five files ``Locations.xml``, ``Objects.xml``, ``Names.xml``,
  ``Gestures.xml``, ``Questions.xml``;
* the current competition data layout (RoboCupAtHome/CommandGenerator): the Markdown tables
  ``names/names.md``, ``maps/room_names.md``, ``maps/location_names.md`` (``Number | Name |
  Object Category``, a name ending in ``(p)`` is a placement, every location is a beacon) and
  ``objects/objects.md`` (``# Class plural (singular)`` blocks of ``| object_name |`` rows,
  underscores for spaces). Two optional columns that the official reader ignores carry what
  the simulator needs: a gender after each name and a fourth column Room after each location;
  without them a name has no gender and a location no room (``""``). Gestures and questions
  come from ``gestures.yaml`` and ``questions.yaml`` in the directory or ``config/gpsr/``.

Either may hold any of the YAML lists of :data:`LIST_FILES` (talk phrases with their answers,
object properties, poses, genders, person attributes, clothes, ...). A list the arena does not
hold comes from the project's ``config/gpsr/``, so an arena of just its format's files is
complete.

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
"""The arena files every XML arena directory holds."""
MD_FILES = ("names/names.md", "maps/room_names.md", "maps/location_names.md",
            "objects/objects.md")
"""The arena files every arena directory of the competition data layout holds."""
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
    plural: str | None = None
    """Given when the arena says it (objects.md); else the usual English plural."""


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
    colours: tuple[str, ...] = ()
    """Clothes colours (``clothes.yaml``)."""
    clothes: dict[str, str] = field(default_factory=dict)
    """Each type of clothes and its plural (``t shirt`` -> ``t shirts``; ``clothes.yaml``)."""
    person_info: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """What the current command set asks about a person, and its words (``person_info.yaml``)."""
    layout: str = "xml"
    """The directory's format: ``xml`` (GPSRCmdGen 2019) or ``md`` (competition data)."""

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
        raise ArenaError(f"{path}: not well-formed XML ({exc})") from exc
    except OSError as exc:
        raise ArenaError(f"{path}: cannot read it ({exc.strerror})") from exc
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


# ----------------------------------------------------------------------------- Markdown files

_SEPARATOR = re.compile(r"^[\s|:\-]+$")
_CLASS = re.compile(r"^#\s*Class\s+(\S+)\s*\(\s*(\S+?)\s*\)\s*$")


def _read_text(path: Path) -> str:
    if not path.is_file():
        raise ArenaError(f"{path}: missing (an arena directory of the competition layout holds "
                         f"{', '.join(MD_FILES)})")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise ArenaError(f"{path}: larger than {MAX_FILE_BYTES} bytes")
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ArenaError(f"{path}: cannot read it as UTF-8 text ({exc})") from exc


def _md_rows(text: str) -> list[tuple[int, list[str], bool]]:
    """Each table row of Markdown ``text``: its line number, its cells and whether it is the
    first row (the header) of its table. Separator rows (``|---|``, ``:--:|:--:``) are skipped."""
    rows: list[tuple[int, list[str], bool]] = []
    in_table = False
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if _SEPARATOR.match(stripped) and ("-" in stripped):
            continue
        if not stripped.startswith("|"):
            in_table = False
            continue
        cells = [" ".join(c.split()) for c in stripped.strip("|").split("|")]
        rows.append((number, cells, not in_table))
        in_table = True
    return rows


def _md_cell(path: Path, number: int, value: str, what: str) -> str:
    value = " ".join(value.replace("_", " ").split())
    if not normalise(value):
        raise ArenaError(f"{path}: line {number}: the {what} {value!r} has no letters or digits")
    return value


def _md_unique(path: Path, kind: str, values: list[tuple[int, str]]) -> None:
    seen: set[str] = set()
    for number, value in values:
        key = normalise(value)
        if key in seen:
            raise ArenaError(f"{path}: line {number}: the {kind} {value!r} is listed twice")
        seen.add(key)


def _read_markdown(directory: Path) -> tuple[tuple[str, ...], tuple[Location, ...],
                                              tuple[Category, ...], tuple[ArenaObject, ...],
                                              dict[str, frozenset[str]]]:
    """Rooms, locations, categories, objects and names of a competition-layout arena."""
    path = directory / MD_FILES[1]
    rooms_in = [(n, _md_cell(path, n, cells[0], "room"))
                for n, cells, header in _md_rows(_read_text(path)) if not header and cells[0]]
    if not rooms_in:
        raise ArenaError(f"{path}: the table lists no room")
    _md_unique(path, "room", rooms_in)
    rooms = tuple(r for _, r in rooms_in)
    room_of = {normalise(r): r for r in rooms}

    path = directory / MD_FILES[3]
    categories_in: list[tuple[int, str, str, list[str]]] = []
    objects: list[ArenaObject] = []
    objects_in: list[tuple[int, str]] = []
    for number, line in enumerate(_read_text(path).splitlines(), 1):
        stripped = line.strip()
        match = _CLASS.match(stripped)
        if match:
            plural = _md_cell(path, number, match.group(1), "category")
            singular = _md_cell(path, number, match.group(2), "category")
            categories_in.append((number, singular, plural, []))
            continue
        if stripped.startswith("#"):
            raise ArenaError(f"{path}: line {number}: the heading {stripped!r} is not of the "
                             f"form '# Class plural (singular)'")
        if not stripped.startswith("|") or _SEPARATOR.match(stripped):
            continue
        cell = stripped.strip("|").split("|")[0].strip()
        if not cell or normalise(cell) == "objectname":
            continue
        if not categories_in:
            raise ArenaError(f"{path}: line {number}: the object {cell!r} comes before any "
                             f"'# Class plural (singular)' heading")
        name = _md_cell(path, number, cell, "object")
        categories_in[-1][3].append(name)
        objects_in.append((number, name))
        objects.append(ArenaObject(name, categories_in[-1][1]))
    if not categories_in:
        raise ArenaError(f"{path}: no '# Class plural (singular)' block is listed")
    _md_unique(path, "category", [(n, s) for n, s, _, _ in categories_in])
    _md_unique(path, "object", objects_in)
    for number, singular, _, members in categories_in:
        if not members:
            raise ArenaError(f"{path}: line {number}: the category {singular!r} lists no object")
    category_keys = {normalise(c[1]) for c in categories_in} | {normalise(c[2])
                                                                  for c in categories_in}
    clash = next(((n, o) for n, o in objects_in if normalise(o) in category_keys), None)
    if clash:
        raise ArenaError(f"{path}: line {clash[0]}: {clash[1]!r} is both a category and an "
                         f"object")
    category_of = {normalise(key): c[1] for c in categories_in for key in (c[1], c[2])}

    path = directory / MD_FILES[2]
    locations: list[Location] = []
    locations_in: list[tuple[int, str]] = []
    storage: dict[str, str] = {}
    for number, cells, header in _md_rows(_read_text(path)):
        if header or len(cells) < 2:
            continue
        raw = cells[1]
        placement = raw.endswith("(p)")
        raw = raw[:-3].strip() if placement else raw
        if not normalise(raw):  # an unused number ("| 4 | - |")
            continue
        name = _md_cell(path, number, raw, "location")
        room = ""
        if len(cells) > 3 and cells[3]:
            room = room_of.get(normalise(cells[3]), "")
            if not room:
                raise ArenaError(f"{path}: line {number}: the room {cells[3]!r} of location "
                                 f"{name!r} is not a room of {MD_FILES[1]}")
        if len(cells) > 2 and cells[2]:
            category = category_of.get(normalise(cells[2]))
            if category is None:
                raise ArenaError(f"{path}: line {number}: the object category {cells[2]!r} of "
                                 f"location {name!r} is not a class of {MD_FILES[3]}")
            storage.setdefault(category, name)
        locations_in.append((number, name))
        locations.append(Location(name, room, True, placement))
    if not locations:
        raise ArenaError(f"{path}: the table lists no location")
    _md_unique(path, "location", locations_in)
    clash = next(((n, loc) for n, loc in locations_in if normalise(loc) in room_of), None)
    if clash:
        raise ArenaError(f"{path}: line {clash[0]}: {clash[1]!r} is both a room and a location")
    room_by_location = {loc.name: loc.room for loc in locations}
    categories = tuple(Category(s, storage.get(s, ""), room_by_location.get(storage.get(s, ""), ""),
                                tuple(members), plural)
                       for _, s, plural, members in categories_in)

    path = directory / MD_FILES[0]
    names: dict[str, set[str]] = {}
    spelling: dict[str, str] = {}
    for number, cells, header in _md_rows(_read_text(path)):
        if header or not cells[0]:
            continue
        name = _md_cell(path, number, cells[0], "name")
        genders = names.setdefault(spelling.setdefault(normalise(name), name), set())
        if len(cells) > 1 and cells[1]:
            genders.add(cells[1].lower())
    if not names:
        raise ArenaError(f"{path}: the table lists no name")
    return (rooms, tuple(locations), categories, tuple(objects),
            {name: frozenset(g) for name, g in names.items()})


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
                raise ArenaError(f"{path}: {value!r} under {key} is not a value name")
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


def _read_clothes(path: Path, data: dict[str, Any]) -> dict[str, Any]:
    colours = _phrases(path, _field(path, data, "colours"), "colours")
    table = _field(path, data, "clothes")
    if not isinstance(table, dict) or not table or not all(
            isinstance(k, str) and normalise(k) and isinstance(v, str) and normalise(v)
            for k, v in table.items()):
        raise ArenaError(f"{path}: clothes must map each type of clothes to its plural, got "
                         f"{table!r}")
    _unique(path, "type of clothes", [*table, *table.values()])
    return {"colours": colours,
            "clothes": {" ".join(k.split()): " ".join(v.split()) for k, v in table.items()}}


LIST_FILES: dict[str, Callable[[Path, dict[str, Any]], Any]] = {
    "talk.yaml": _read_talk,
    "obj_properties.yaml": _read_properties,
    "poses.yaml": _word_table("poses"),
    "genders.yaml": _word_table("genders"),
    "person_attributes.yaml": _word_table("person_attributes"),
    "yesno.yaml": _read_yesno,
    "clothes.yaml": _read_clothes,
    "person_info.yaml": _word_table("person_info"),
}
"""Each YAML list and its reader; an arena directory's file of the same name wins."""


def default_lists_dir() -> Path:
    """The project's ``config/gpsr/`` (where the default lists live)."""
    return config_dir() / "gpsr"


def default_arena_dir() -> Path:
    """The project's default arena, ``config/gpsr/arena/``."""
    return default_lists_dir() / "arena"


def _read_gesture_list(path: Path, data: dict[str, Any]) -> tuple[str, ...]:
    return _phrases(path, _field(path, data, "gestures"), "gestures")


def _read_question_list(path: Path, data: dict[str, Any]) -> tuple[Question, ...]:
    items = _field(path, data, "questions")
    if not isinstance(items, list) or not items:
        raise ArenaError(f"{path}: questions must be a non-empty list of {{q, a}}")
    out = []
    for i, item in enumerate(items):
        if (not isinstance(item, dict) or set(item) != {"q", "a"}
                or not all(isinstance(v, str) and normalise(v) for v in item.values())):
            raise ArenaError(f"{path}: questions[{i}] must be {{q: text, a: text}}, got {item!r}")
        out.append(Question(" ".join(item["q"].split()), " ".join(item["a"].split())))
    _unique(path, "question", [q.text for q in out])
    return tuple(out)


MD_LIST_FILES: dict[str, Callable[[Path, dict[str, Any]], Any]] = {
    "gestures.yaml": _read_gesture_list,
    "questions.yaml": _read_question_list,
}
"""The YAML lists a competition-layout arena reads for what its Markdown files do not hold."""


def _list_path(directory: Path, lists_dir: Path, filename: str) -> Path:
    path = directory / filename
    if not path.is_file():
        path = lists_dir / filename
    if not path.is_file():
        raise ArenaError(f"{directory}: the arena has no {filename} and there is no default at "
                         f"{path}")
    return path


def load_arena(directory: str | Path | None = None, lists_dir: str | Path | None = None) -> Arena:
    """Read the arena in ``directory`` (default: :func:`default_arena_dir`), in either format
    (the XML one when ``Locations.xml`` is there, else the competition layout).

    Lists the arena does not hold come from ``lists_dir`` (default: :func:`default_lists_dir`).
    Raises :class:`ArenaError` naming the file and the problem.
    """
    directory = Path(directory) if directory is not None else default_arena_dir()
    if not directory.is_dir():
        raise ArenaError(f"{directory}: not an arena directory (it does not exist or is a file)")
    lists_dir = Path(lists_dir) if lists_dir is not None else default_lists_dir()
    md = not (directory / "Locations.xml").exists() and (directory / MD_FILES[2]).exists()
    if md:
        rooms, locations, categories, objects, names = _read_markdown(directory)
    else:
        rooms, locations = _read_locations(directory)
        categories, objects = _read_objects(directory, rooms, locations)
    lists: dict[str, Any] = {}
    sources: dict[str, Path] = {}
    readers = {**LIST_FILES, **(MD_LIST_FILES if md else {})}
    for filename, reader in readers.items():
        path = _list_path(directory, lists_dir, filename)
        lists[filename] = reader(path, _load_yaml(path))
        sources[filename] = path
    yesno = lists["yesno.yaml"]
    genders = lists["genders.yaml"]
    names_file = directory / (MD_FILES[0] if md else "Names.xml")
    if not md:
        names = _read_names(directory)
    for name, listed in names.items():
        unknown = sorted(g for g in listed if g not in genders)
        if unknown:
            who = f"the name {name!r}" if md else f"<name>{name}</name>"
            raise ArenaError(f"{names_file}: {who} has gender {unknown[0]!r}, not one of "
                             f"{', '.join(genders)} (from {sources['genders.yaml']})")
    if md:
        gestures, questions = lists["gestures.yaml"], lists["questions.yaml"]
    else:
        gestures, questions = _read_gestures(directory), _read_questions(directory)
    clothes = lists["clothes.yaml"]
    return Arena(
        directory=directory, rooms=rooms, locations=locations, categories=categories,
        objects=objects, names=names, gestures=gestures,
        questions=questions, talk=lists["talk.yaml"],
        obj_properties=lists["obj_properties.yaml"], poses=lists["poses.yaml"],
        genders=lists["genders.yaml"], person_attributes=lists["person_attributes.yaml"],
        yes=yesno["yes"], no=yesno["no"], sources=sources, colours=clothes["colours"],
        clothes=clothes["clothes"], person_info=lists["person_info.yaml"],
        layout="md" if md else "xml")
