"""A GPSR episode: who is where in the house, and where the objects lie (a scenario file).

Every object starts at its category's default location (Objects.xml); a scenario moves some
(``objects``: object -> placement) and leaves some out (``absent``), and places the people:
name, gender, the clothes they wear (a colour and a type of the arena's ``clothes.yaml``:
``clothes: red shirt`` or ``clothes: {colour: red, type: shirt}``; the older ``shirt: red`` is
a red shirt; none listed, none seen), pose, gesture and the beacon where they wait, and
whether they answer and help. :func:`load_scenario` checks it all against the arena; every problem raises
:class:`ScenarioError` naming the file and the entry. The same arena and map with another
scenario is another episode. The format is documented at the top of
``config/gpsr/scenarios/episode_1.yaml``.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sim_robots.tasks.gpsr.language.arena import Arena, normalise
from sim_robots.world.config import SimConfigError, config_dir, load_yaml

SCENARIO_VERSION = 1
SHIRT_COLOURS: dict[str, tuple[float, float, float, float]] = {
    "red": (0.8, 0.1, 0.1, 1.0), "blue": (0.1, 0.2, 0.8, 1.0), "green": (0.1, 0.6, 0.2, 1.0),
    "yellow": (0.95, 0.85, 0.1, 1.0), "white": (0.95, 0.95, 0.95, 1.0),
    "black": (0.05, 0.05, 0.05, 1.0), "orange": (1.0, 0.5, 0.0, 1.0),
    "purple": (0.5, 0.1, 0.6, 1.0), "grey": (0.5, 0.5, 0.5, 1.0), "gray": (0.5, 0.5, 0.5, 1.0),
}
"""How clothes colours are drawn (a colour of an arena not listed here: :data:`UNDRAWN`)."""
UNDRAWN = (0.6, 0.55, 0.5, 1.0)
"""How clothes of a colour :data:`SHIRT_COLOURS` does not know, or no clothes, are drawn."""
_PERSON_KEYS = {"name", "gender", "clothes", "shirt", "pose", "gesture", "location", "helpful",
                "answers"}
_OPTIONAL_KEYS = {"clothes", "shirt", "helpful", "answers"}
_TOP_KEYS = {"taig_gpsr_scenario", "people", "objects", "absent"}


class ScenarioError(ValueError):
    """A scenario file that cannot be read or does not fit its arena (the message says which
    entry and why)."""


@dataclass(frozen=True)
class Clothes:
    """What a person wears: a colour and a type of clothes (``red``, ``t shirt``)."""

    colour: str
    type: str

    def __str__(self) -> str:
        return f"{self.colour} {self.type}"

    @property
    def rgba(self) -> tuple[float, float, float, float]:
        """How they are drawn."""
        return SHIRT_COLOURS.get(self.colour, UNDRAWN)


@dataclass(frozen=True)
class Person:
    """One person of the episode (``clothes`` None: none listed)."""

    name: str
    gender: str
    clothes: Clothes | None
    pose: str
    gesture: str | None
    location: str
    helpful: bool = True
    answers: bool = True


@dataclass(frozen=True)
class Scenario:
    """One episode: the people, and where each present object lies."""

    path: Path
    people: tuple[Person, ...]
    object_locations: dict[str, str]
    """Every object present, and the placement it lies on."""


def scenarios_dir() -> Path:
    """``config/gpsr/scenarios/``."""
    return config_dir() / "gpsr" / "scenarios"


def _error(path: Path, entry: str, problem: str) -> ScenarioError:
    return ScenarioError(f"{path}: {entry}: {problem}")


def _one_of(path: Path, entry: str, value: Any, known: list[str], what: str) -> str:
    match = next((k for k in known if isinstance(value, str)
                  and normalise(k) == normalise(value)), None)
    if match is None:
        raise _error(path, entry, f"{what} {value!r} is not one of {', '.join(known)}")
    return match


def _person(path: Path, index: int, value: Any, arena: Arena) -> Person:
    entry = f"person {index}"
    if not isinstance(value, dict):
        raise _error(path, entry, f"expected a mapping, got {value!r}")
    unknown = set(value) - _PERSON_KEYS
    missing = (_PERSON_KEYS - _OPTIONAL_KEYS) - set(value)
    if unknown or missing:
        raise _error(path, entry, f"unknown field(s) {sorted(unknown)}" if unknown
                     else f"missing field(s) {sorted(missing)}")
    name = _one_of(path, entry, value["name"], list(arena.names), "name")
    entry = f"person {name!r}"
    genders = sorted(arena.names[name])
    if not genders:
        raise _error(path, entry, f"{name} has no gender in the arena's names, so a scenario "
                     "cannot give one")
    gender = next((g for g in genders if isinstance(value["gender"], str)
                   and normalise(g) == normalise(value["gender"])), None)
    if gender is None:
        raise _error(path, entry, f"gender {value['gender']!r} is not {name}'s: the arena "
                     f"lists {name} as {' and '.join(genders)}")
    clothes = _clothes(path, entry, value, arena)
    pose = _one_of(path, entry, value["pose"], list(arena.poses), "pose")
    gesture = None if value["gesture"] in (None, "none") else _one_of(
        path, entry, value["gesture"], list(arena.gestures), "gesture")
    beacons = [loc.name for loc in arena.locations if loc.beacon]
    location = _one_of(path, entry, value["location"], beacons, "location (a beacon)")
    flags = {}
    for flag in ("helpful", "answers"):
        flags[flag] = value.get(flag, True)
        if not isinstance(flags[flag], bool):
            raise _error(path, entry, f"{flag} must be true or false, got {flags[flag]!r}")
    return Person(name, gender, clothes, pose, gesture, location, **flags)


def _clothes(path: Path, entry: str, value: dict[str, Any], arena: Arena) -> Clothes | None:
    """The clothes of a person entry (module doc), checked against the arena's colours and
    types of clothes; None when none are listed."""
    if "clothes" in value and "shirt" in value:
        raise _error(path, entry, "give clothes or shirt, not both (shirt: red is clothes: red "
                     "shirt)")
    given = value.get("clothes")
    if "shirt" in value:
        given = {"colour": value["shirt"], "type": "shirt"}
    if given is None:
        return None
    colours, kinds = list(arena.colours), list(arena.clothes)
    if isinstance(given, str):  # "red shirt", "blue t shirt": a colour, then a type
        words = normalise(given)
        colour = next((c for c in colours if words.startswith(normalise(c) + " ")), None)
        if colour is None:
            raise _error(path, entry, f"clothes {given!r} do not start with a colour of the "
                         f"arena ({', '.join(colours)})")
        given = {"colour": colour, "type": words[len(normalise(colour)) + 1:]}
    elif isinstance(given, dict) and "color" in given and "colour" not in given:
        given = {("colour" if k == "color" else k): v for k, v in given.items()}
    if not isinstance(given, dict) or set(given) != {"colour", "type"}:
        raise _error(path, entry, f"clothes must be a colour and a type, as 'red shirt' or "
                     f"{{colour: red, type: shirt}}, got {given!r}")
    return Clothes(_one_of(path, entry, given["colour"], colours, "clothes colour"),
                   _one_of(path, entry, given["type"], kinds, "type of clothes"))

def clothes_in(arena: Arena, text: str) -> Clothes | None:
    """The clothes ``text`` names (``red shirt``, a colour and a type of ``arena``), or
    None when it names none."""
    words = normalise(text)
    for colour in arena.colours:
        for kind in arena.clothes:
            if words == normalise(f"{colour} {kind}"):
                return Clothes(colour, kind)
    return None


def load_scenario(arena: Arena, path: str | Path) -> Scenario:
    """Read the scenario at ``path`` (a file, or a name in :func:`scenarios_dir`) for
    ``arena``."""
    path = Path(path)
    if not path.is_file() and not path.suffix:
        path = scenarios_dir() / f"{path}.yaml"
    try:
        data = load_yaml(path)
    except SimConfigError as exc:
        raise ScenarioError(str(exc)) from exc
    if set(data) != _TOP_KEYS:
        raise _error(path, "top level", f"expected the fields {sorted(_TOP_KEYS)}, got "
                     f"{sorted(data)}")
    if data["taig_gpsr_scenario"] != SCENARIO_VERSION:
        raise _error(path, "taig_gpsr_scenario", f"version {data['taig_gpsr_scenario']!r} is "
                     f"not supported (this reader knows version {SCENARIO_VERSION})")
    if not isinstance(data["people"], list):
        raise _error(path, "people", f"expected a list, got {data['people']!r}")
    people = tuple(_person(path, i, v, arena) for i, v in enumerate(data["people"]))
    names = [p.name for p in people]
    if len(set(names)) != len(names):
        raise _error(path, "people", f"a name is used twice: {names}")
    at: dict[str, str] = {}
    for person in people:
        other = at.setdefault(person.location, person.name)
        if other != person.name:
            raise _error(path, f"person {person.name!r}", f"{person.name} and {other} both "
                         f"stand at the {person.location}, and a beacon has room for one "
                         "person")
    objects = [o.name for o in arena.objects]
    homes = {o: c.default_location for c in arena.categories for o in c.objects}
    placements = [loc.name for loc in arena.locations if loc.placement]
    moved = data["objects"] or {}
    if not isinstance(moved, dict):
        raise _error(path, "objects", f"expected a mapping object -> placement, got {moved!r}")
    for name, where in moved.items():
        entry = f"object {name!r}"
        homes[_one_of(path, entry, name, objects, "object")] = _one_of(
            path, entry, where, placements, "placement")
    absent = data["absent"] or []
    if not isinstance(absent, list):
        raise _error(path, "absent", f"expected a list of objects, got {absent!r}")
    for name in absent:
        homes.pop(_one_of(path, f"absent {name!r}", name, objects, "object"), None)
    return Scenario(path, people, homes)
