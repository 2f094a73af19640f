"""Random commands from the parser's own grammar, each with the frame it must parse to.

:class:`CommandGenerator` walks the rules of a frameset's Earley grammar (the very rules
:class:`~sim_robots.tasks.gpsr.language.parser.FrameParser` parses with): it picks a frame, then an expansion
of every rule on the way at random, and fills each slot with a phrase of a class the slot
accepts. For an incomplete command it spoils exactly one place: a slot gets a phrase of a class
it does not accept or a made-up word (expected in ``unexpected``), a slot is left empty, or a
phrase the grammar lets the sentence leave out is left out (expected in ``missing``). The
expected frame is built from these choices, not by parsing, so a parse of the text that agrees
with it is evidence that the parser reads the grammar as it was written.

The text reads like the RoboCup@Home command generator's: the rules of :data:`AGREEING` are
not walked but said to agree with their neighbours once the slots are filled — an article
("the", "a"/"an" by the sound of the next word, "some" or none before plurals; none before
names, talk phrases, an empty slot or a left-out phrase), "it"/"them" by the number of the
object before, "him"/"her"/"them" by the gender of the person before. A slot's phrase agrees
with its place: plural after "three", "many" or "count" ("three drinks"), one word before
"person" ("a waving person", "a female person"), no pose as a plural noun ("how many boys").
``_lenient_`` rules (stacked politeness) are never said.

Two command sets: ``gpsr`` (the thesis's) and ``robocup`` (the current RoboCup@Home set). A
``robocup`` command may be a chained one: its expected frame is a
:class:`~sim_robots.tasks.gpsr.language.frames.Sequence` of the steps (the aliased rules on the
way), pronouns bound as the parser binds them. The thesis set's text is what it was before the
current set existed (benchmarks compare against it): it offers no phrase of the current set's
classes as a wrong value and counts only the thesis framesets' words as command words.

Seeded: the same seed, arena and options give the same commands.
"""
from __future__ import annotations

import random
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from lark.grammar import NonTerminal, Rule

from taig_interfaces_py import Frame

from .arena import normalise
from .frames import SEQUENCE, Command, Sequence, bind_steps, check_frameset, frame_to_json
from .grammar import SLOTS, CommandGrammar
from .vocabulary import CURRENT_CLASSES, DIALOGUE_CLASSES, singulars

MAX_DEPTH = 40
"""Below this depth a recursive rule takes a non-recursive expansion."""
RECURSION = 0.25
"""How often a recursive rule (``yes: v_yes+``) takes its recursive expansion."""
_CONSONANTS, _VOWELS = "bdfgklmnprstvz", "aeiou"

AGREEING: dict[str, str] = {"_a": "article", "_it": "it", "_them": "them"}
"""Grammar rules whose words the generator chooses to agree with the slot next to them."""
LENIENT = "_lenient_"
"""Prefix of the rules the parser accepts and the generator never takes."""
PLURAL_CUES = frozenset({"three", "many", "count"})
"""Grammar words after which (within two words) an object, category or gender is plural."""
BARE_CLASSES = frozenset({"name", "talk", "question", "person_attr", "obj_property"})
"""Classes whose phrases take no article (proper names, phrases with their own article)."""
PLACE_CLASSES = frozenset({"room", "location", "beacon", "placement"})
"""Classes whose phrases take "the"."""
OBJECT_SLOTS = frozenset({"object", "objcat", "category"})
PERSON_SLOTS = frozenset({"name", "known_name", "gpg", "gender_pose", "gesture", "gest_pose",
                          "clothes"})
THESIS_FRAMESETS = frozenset({"gpsr", "yesno", "names", "questions"})
"""Framesets whose generated text must stay what it was before the current set existed: they
never offer a phrase of :data:`~.vocabulary.CURRENT_CLASSES` as a wrong value."""
FRAME_WEIGHTS = {SEQUENCE: 12}
"""How much more often than another frame the current set's generator says a chained command
(the official generator's mix is about three chains in five commands)."""
PERSON_NOUNS = frozenset({"person", "persons", "people"})
"""Words before which a slot's phrase is attributive (one word: "a waving person")."""
PRONOUNS = {"male": "him", "female": "her"}
_AN = re.compile(r"^(?:[aeiou]|hour|honest|honou?r|heir)")
_NOT_AN = re.compile(r"^(?:eu|ewe|one\b|once|u[bcdfgklmnprstvz][aeiou])")


def indefinite(word: str) -> str:
    """The indefinite article before ``word``: "an" before a vowel sound ("an apple",
    "an hour"), else "a" ("a fork", "a unit")."""
    return "an" if _AN.match(word) and not _NOT_AN.match(word) else "a"


@dataclass(frozen=True)
class GeneratedCommand:
    """A generated sentence and the frame it must parse to."""

    text: str
    frame: Command

    def to_json(self) -> dict[str, Any]:
        """``{"text": ..., "frame": {...}}`` (a line of ``taig-gpsr generate``)."""
        return {"text": self.text, "frame": frame_to_json(self.frame)}


@dataclass
class _Site:
    """A slot in the derivation (``kind``: how it is filled: ok, wrong, unknown or empty)."""

    slot: str
    kind: str = "ok"


@dataclass
class _Step:
    """The start of a step of a chained command, and the step's frame."""

    frame: str


@dataclass
class _Agree:
    """A word of an :data:`AGREEING` rule (``kind``), chosen once its neighbours are known."""

    kind: str


@dataclass
class _Filled:
    """A filled slot: its ``text`` (empty when left empty), how (``kind``), the class and
    number of its phrase, and the entry it reports."""

    site: _Site
    text: str
    cls: str | None = None
    key: str | None = None
    plural: bool = False


@dataclass
class _Missing:
    """A left-out phrase, reported under ``key``."""

    key: str


@dataclass
class _Droppable:
    """A phrase the sentence may leave out (its ``no_<slot>`` alternative): ``pieces`` unless
    ``dropped``."""

    slot: str
    pieces: list[Any] = field(default_factory=list)
    dropped: bool = False


class CommandGenerator:
    """Seeded random commands of an arena's grammar (see the module doc)."""

    def __init__(self, grammar: CommandGrammar, seed: int | None = None) -> None:
        self.grammar = grammar
        self.rng = random.Random(seed)
        vocabulary = grammar.vocabulary
        self._classes_of: dict[str, set[str]] = {}
        for cls, phrases in vocabulary.classes.items():
            for phrase in phrases:
                self._classes_of.setdefault(phrase, set()).add(cls)
        self._vocabulary_words = vocabulary.words()
        self._known_words = self._vocabulary_words | grammar.template_words
        self._command_words: dict[str, set[str]] = {}
        self._words: dict[str, str] = {}
        self._wrong: dict[str, list[str]] = {}
        self._genders = {normalise(name): set(genders)
                         for name, genders in grammar.arena.names.items()}
        self._plurals = {p for forms in vocabulary.plural_of.values() for p in forms.values()}
        genders = vocabulary.classes["gender"]
        self._plurals |= {p for p in genders
                          if any(genders.get(s) == genders[p] for s in singulars(p))}

    # --- public -----------------------------------------------------------------------------
    def generate(self, frameset: str = "gpsr", incomplete: bool = False,
                 frame: str | None = None, attempts: int = 50) -> GeneratedCommand:
        """One command of ``frameset`` (of ``frame`` when given); ``incomplete`` spoils one
        place. Raises ValueError when the frameset (or frame) has no such command."""
        check_frameset(frameset)
        rules = self.grammar.rules(frameset)
        frames = self.grammar.commands(frameset)
        self._words = self.grammar.literals(frameset)
        self._frameset = frameset
        self._known_words = self._vocabulary_words | self._command_words_of(frameset)
        if frame is not None and frame not in frames:
            raise ValueError(f"frameset {frameset!r} has no frame {frame!r}")
        for _ in range(attempts):
            if frame is not None:
                name = frame
            elif frameset in THESIS_FRAMESETS:
                name = self.rng.choice(frames)
            else:  # chained commands as often as in the official generator's mix
                name = self.rng.choices(frames, [FRAME_WEIGHTS.get(f, 1) for f in frames])[0]
            pieces = self._choose(frameset, rules, 0, name)
            if incomplete and not self._spoil(pieces):
                continue
            try:
                return self._render(name, pieces)
            except LookupError:  # a slot whose classes have no phrase in this arena
                continue
        what = "incomplete command" if incomplete else "command the arena can fill"
        raise ValueError(f"frameset {frameset!r} has no {what}"
                         + (f" of frame {frame!r}" if frame else ""))

    def generate_many(self, n: int, frameset: str = "gpsr", incomplete: bool = False
                      ) -> list[GeneratedCommand]:
        """``n`` commands (see :meth:`generate`)."""
        return [self.generate(frameset, incomplete) for _ in range(n)]

    def _command_words_of(self, frameset: str) -> set[str]:
        """The grammar words of ``frameset``; for a thesis frameset those of the thesis
        framesets only (what they were before the current set existed, so the output stays
        the same)."""
        if frameset not in self._command_words:
            self._command_words[frameset] = (
                {w for f in sorted(THESIS_FRAMESETS) for w in self.grammar.literals(f).values()}
                if frameset in THESIS_FRAMESETS else self.grammar.template_words)
        return self._command_words[frameset]

    # --- walking the grammar ----------------------------------------------------------------
    def _expand(self, rule: Rule, rules: dict[str, list[Rule]], depth: int,
                target: str | None = None) -> list[Any]:
        pieces: list[Any] = []
        for sym in rule.expansion:
            name = sym.name
            if sym.is_term:
                pieces.append(self._literal(name))
            elif name.startswith("p_"):
                pieces.append(_Site(name[2:]))
            elif name.startswith("v_"):  # a class named directly (yes, no): any of its phrases
                pieces.append(self.rng.choice(sorted(self.grammar.vocabulary.classes[name[2:]])))
            elif name == target:
                pieces.extend(self._choose(name, rules, depth + 1))
            else:
                pieces.extend(self._choose(name, rules, depth + 1, target))
        return pieces

    def _choose(self, name: str, rules: dict[str, list[Rule]], depth: int,
                target: str | None = None) -> list[Any]:
        """The pieces of one expansion of ``name``; on the way to frame ``target``, one that
        leads to it."""
        if name in AGREEING:
            return [_Agree(AGREEING[name])]
        options = [r for r in rules[name]
                   if not any(s.name.startswith(LENIENT) for s in r.expansion)] or rules[name]
        if target is not None:
            options = [r for r in options if self._leads_to(r, target, rules)] or options
        drops = [r for r in options if any(s.name.startswith("no_") for s in r.expansion)]
        keep = [r for r in options if r not in drops] or options
        plain = [r for r in keep if NonTerminal(name) not in r.expansion]
        if plain and (depth > MAX_DEPTH or self.rng.random() > RECURSION):
            keep = plain
        rule = self.rng.choice(keep)
        pieces = self._expand(rule, rules, depth, target)
        if rule.alias:  # a step of a sequence (rc_go: ... -> go)
            pieces.insert(0, _Step(str(rule.alias)))
        if drops:
            slot = next(s.name[3:] for s in drops[0].expansion if s.name.startswith("no_"))
            return [_Droppable(slot, pieces)]
        return pieces

    def _leads_to(self, rule: Rule, target: str, rules: dict[str, list[Rule]],
                  seen: frozenset[str] = frozenset()) -> bool:
        """Whether ``rule`` reaches frame ``target`` through inlined rules."""
        for sym in rule.expansion:
            if sym.name == target:
                return True
            if (not sym.is_term and sym.name.startswith("_") and sym.name not in seen
                    and any(self._leads_to(r, target, rules, seen | {sym.name})
                            for r in rules[sym.name])):
                return True
        return False

    def _literal(self, terminal: str) -> str:
        word = self._words.get(terminal)
        if word is None:
            raise ValueError(f"the generator cannot spell terminal {terminal}")
        return word

    # --- spoiling and filling -----------------------------------------------------------------
    def _spoil(self, pieces: list[Any]) -> bool:
        options: list[tuple[Any, str]] = []
        for item in _walk(pieces):
            if isinstance(item, _Droppable):
                options.append((item, "drop"))
            elif isinstance(item, _Site):
                slot = SLOTS[item.slot]
                if slot.bad:
                    options += [(item, "wrong"), (item, "unknown")]
                if slot.missing:
                    options.append((item, "empty"))
        options = [(item, kind) for item, kind in options
                   if kind != "wrong" or self._wrong_phrases(item.slot)]
        if not options:
            return False
        item, kind = self.rng.choice(options)
        if kind == "drop":
            item.dropped = True
        else:
            item.kind = kind
        return True

    def _wrong_phrases(self, slot: str) -> list[str]:
        """Phrases of classes ``slot`` does not accept, made of no command word."""
        thesis = self._frameset in THESIS_FRAMESETS
        key = f"{slot}/{thesis}"
        if key not in self._wrong:
            accepted = {cls for cls, _key in SLOTS[slot].accepts} | DIALOGUE_CLASSES
            self._wrong[key] = sorted(
                p for p, classes in self._classes_of.items()
                if not classes & accepted
                and not set(p.split()) & self._command_words_of(self._frameset)
                and not (thesis and classes <= CURRENT_CLASSES))
        return self._wrong[key]

    def _unknown_word(self) -> str:
        while True:
            word = "".join(self.rng.choice(_CONSONANTS) + self.rng.choice(_VOWELS)
                           for _ in range(self.rng.randint(2, 3)))
            if word not in self._known_words:
                return word

    def _render(self, name: str, pieces: list[Any]) -> GeneratedCommand:
        flat = list(_flatten(pieces))
        filled: list[Any] = []
        for i, item in enumerate(flat):
            if isinstance(item, _Site):
                after = flat[i + 1] if i + 1 < len(flat) else None
                item = self._fill(item, _words(filled)[-2:], after)
            filled.append(item)
        words: list[str] = []
        steps: list[tuple[str, dict[str, str], list[str], dict[str, str]]] = []
        parameters: dict[str, str] = {}
        missing: list[str] = []
        unexpected: dict[str, str] = {}
        for i, item in enumerate(filled):
            if isinstance(item, _Step):
                parameters, missing, unexpected = {}, [], {}
                steps.append((item.frame, parameters, missing, unexpected))
            elif isinstance(item, str):
                words.append(item)
            elif isinstance(item, _Agree):
                words.append(self._agree(item.kind, filled, i))
            elif isinstance(item, _Missing):
                missing.append(item.key)
            else:
                words.append(item.text)
                slot = SLOTS[item.site.slot]
                if item.site.kind == "empty":
                    missing.append(slot.error_key)
                elif item.site.kind != "ok":
                    unexpected[slot.error_key] = item.text
                else:
                    entry = self.grammar.vocabulary.classes[item.cls][item.text]
                    parameters[item.key] = entry.value
                    parameters.update(entry.extra)
        text = self._dress(" ".join(w for w in words if w))
        if name == SEQUENCE:
            return GeneratedCommand(text, Sequence(text, bind_steps([
                Frame(frame=f, raw=text, parameters=p, incomplete=bool(m or u), missing=tuple(m),
                      unexpected=u) for f, p, m, u in steps])))
        return GeneratedCommand(text, Frame(
            frame=name, raw=text, parameters=parameters,
            incomplete=bool(missing or unexpected), missing=tuple(missing),
            unexpected=unexpected))

    def _fill(self, site: _Site, before: list[str], after: Any) -> _Filled:
        """A phrase for ``site`` that agrees with the words ``before`` and the piece
        ``after`` it (see the module doc)."""
        if site.kind == "empty":
            return _Filled(site, "")
        if site.kind == "wrong":
            phrase = self.rng.choice(self._wrong_phrases(site.slot))
            return _Filled(site, phrase, min(self._classes_of[phrase]),
                           plural=phrase in self._plurals)
        if site.kind == "unknown":
            return _Filled(site, " ".join(self._unknown_word()
                                          for _ in range(self.rng.choice((1, 1, 2)))))
        vocabulary = self.grammar.vocabulary
        usable = [(c, k) for c, k in SLOTS[site.slot].accepts if vocabulary.classes[c]]
        if not usable:
            raise LookupError(site.slot)
        if PLURAL_CUES & set(before) or before == ["are", "wearing"]:
            place = "plural"
        elif isinstance(after, str) and after in PERSON_NOUNS:
            place = "attributive"
        else:
            place = before[-1] if before and before[-1] in ("is", "are") else "plain"
        fitting = [(c, k, ps) for c, k in usable if (ps := self._phrases_at(c, place))] or [
            (c, k, sorted(vocabulary.classes[c])) for c, k in usable]
        cls, key, phrases = self.rng.choice(fitting)
        phrase = self.rng.choice(phrases)
        return _Filled(site, phrase, cls, key, phrase in self._plurals)

    def _phrases_at(self, cls: str, place: str) -> list[str]:
        """The phrases of ``cls`` that read well at ``place`` ("plural"; "attributive": before
        "person"; "is"/"are": after the word; "plain"): maybe none (no pose is a plural noun)."""
        vocabulary = self.grammar.vocabulary
        if cls in vocabulary.plural_of:
            forms = vocabulary.plural_of[cls]
            return sorted(forms.values() if place == "plural" else map(normalise, forms))
        phrases = sorted(vocabulary.classes[cls])
        if cls == "gender":
            values = {normalise(e.value) for e in vocabulary.classes[cls].values()}
            nouns = [p for p in phrases if p in self._plurals]
            return {"plural": nouns, "are": nouns + sorted(values)}.get(place, sorted(values))
        if place == "plural" and cls == "pose":
            return []
        if place == "attributive":
            return [p for p in phrases if " " not in p]
        return phrases

    def _agree(self, kind: str, filled: list[Any], i: int) -> str:
        """The word of the :data:`AGREEING` rule ``kind`` at ``filled[i]``."""
        if kind == "article":
            after = filled[i + 1] if i + 1 < len(filled) else None
            if after == "person":
                return self.rng.choice(("a", "the"))
            if not isinstance(after, _Filled) or not after.text or after.cls in BARE_CLASSES:
                return ""
            if after.cls in PLACE_CLASSES:
                return "the"
            if after.plural:
                return self.rng.choice(("the", "the", "some", ""))
            return self.rng.choice(("the", "the", indefinite(after.text)))
        slots = OBJECT_SLOTS if kind == "it" else PERSON_SLOTS
        before = next((f for f in reversed(filled[:i])
                       if isinstance(f, _Filled) and f.site.slot in slots), None)
        if before is None or before.site.kind != "ok":
            return kind
        if kind == "it":
            return "them" if before.plural else "it"
        if before.cls == "name":
            genders = self._genders.get(before.text, set())
            return PRONOUNS.get(next(iter(genders)), "them") if len(genders) == 1 else "them"
        if before.cls == "gender":
            value = self.grammar.vocabulary.classes["gender"][before.text].value
            return PRONOUNS.get(value, "them")
        return "them"

    def _dress(self, text: str) -> str:
        """Spoken-text variety the parser must see through: capitals and end punctuation."""
        if self.rng.random() < 0.3:
            text = text[:1].upper() + text[1:]
        return text + self.rng.choice(("", "", ".", "?", "!"))


def _walk(pieces: list[Any]) -> Iterator[Any]:
    for item in pieces:
        yield item
        if isinstance(item, _Droppable):
            yield from _walk(item.pieces)


def _flatten(pieces: list[Any]) -> Iterator[Any]:
    """The pieces in sentence order, a left-out phrase as its :class:`_Missing`."""
    for item in pieces:
        if not isinstance(item, _Droppable):
            yield item
        elif item.dropped:
            yield _Missing(SLOTS[item.slot].error_key)
        else:
            yield from _flatten(item.pieces)


def _words(filled: list[Any]) -> list[str]:
    """The words said so far (literals and filled slots)."""
    return [w for f in filled for w in (f if isinstance(f, str) else
                                        f.text if isinstance(f, _Filled) else "").split()]
