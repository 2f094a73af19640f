"""Random commands from the parser's own grammar, each with the frame it must parse to.

:class:`CommandGenerator` walks the rules of a frameset's Earley grammar (the very rules
:class:`~sim_robots.gpsr.parser.FrameParser` parses with): it picks a frame, then an expansion
of every rule on the way at random, and fills each slot with a phrase of a class the slot
accepts. For an incomplete command it spoils exactly one place: a slot gets a phrase of a class
it does not accept or a made-up word (expected in ``unexpected``), a slot is left empty, or a
phrase the grammar lets the sentence leave out is left out (expected in ``missing``). The
expected frame is built from these choices, not by parsing, so a parse of the text that agrees
with it is evidence that the parser reads the grammar as it was written.

Seeded: the same seed, arena and options give the same commands.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Any

from lark.grammar import NonTerminal, Rule

from taig_interfaces_py import Frame

from .frames import check_frameset, frame_to_json
from .grammar import SLOTS, CommandGrammar
from .vocabulary import DIALOGUE_CLASSES

MAX_DEPTH = 40
"""Below this depth a recursive rule takes a non-recursive expansion."""
RECURSION = 0.25
"""How often a recursive rule (``yes: v_yes+``) takes its recursive expansion."""
_CONSONANTS, _VOWELS = "bdfgklmnprstvz", "aeiou"


@dataclass(frozen=True)
class GeneratedCommand:
    """A generated sentence and the frame it must parse to."""

    text: str
    frame: Frame

    def to_json(self) -> dict[str, Any]:
        """``{"text": ..., "frame": {...}}`` (a line of ``taig-gpsr generate``)."""
        return {"text": self.text, "frame": frame_to_json(self.frame)}


@dataclass
class _Site:
    """A slot in the derivation (``kind``: how it is filled: ok, wrong, unknown or empty)."""

    slot: str
    kind: str = "ok"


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
        self._known_words = vocabulary.words() | grammar.template_words
        self._words: dict[str, str] = {}
        self._wrong: dict[str, list[str]] = {}

    # --- public -----------------------------------------------------------------------------
    def generate(self, frameset: str = "gpsr", incomplete: bool = False,
                 frame: str | None = None, attempts: int = 50) -> GeneratedCommand:
        """One command of ``frameset`` (of ``frame`` when given); ``incomplete`` spoils one
        place. Raises ValueError when the frameset (or frame) has no such command."""
        check_frameset(frameset)
        rules = self.grammar.rules(frameset)
        frames = self.grammar.frames(frameset)
        self._words = self.grammar.literals(frameset)
        if frame is not None and frame not in frames:
            raise ValueError(f"frameset {frameset!r} has no frame {frame!r}")
        for _ in range(attempts):
            name = frame or self.rng.choice(frames)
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
        options = rules[name]
        if target is not None:
            options = [r for r in options if self._leads_to(r, target, rules)] or options
        drops = [r for r in options if any(s.name.startswith("no_") for s in r.expansion)]
        keep = [r for r in options if r not in drops] or options
        plain = [r for r in keep if NonTerminal(name) not in r.expansion]
        if plain and (depth > MAX_DEPTH or self.rng.random() > RECURSION):
            keep = plain
        pieces = self._expand(self.rng.choice(keep), rules, depth, target)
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
        if slot not in self._wrong:
            accepted = {cls for cls, _key in SLOTS[slot].accepts} | DIALOGUE_CLASSES
            self._wrong[slot] = sorted(
                p for p, classes in self._classes_of.items()
                if not classes & accepted and not set(p.split()) & self.grammar.template_words)
        return self._wrong[slot]

    def _unknown_word(self) -> str:
        while True:
            word = "".join(self.rng.choice(_CONSONANTS) + self.rng.choice(_VOWELS)
                           for _ in range(self.rng.randint(2, 3)))
            if word not in self._known_words:
                return word

    def _render(self, name: str, pieces: list[Any]) -> GeneratedCommand:
        words: list[str] = []
        parameters: dict[str, str] = {}
        missing: list[str] = []
        unexpected: dict[str, str] = {}
        vocabulary = self.grammar.vocabulary

        def emit(items: list[Any]) -> None:
            for item in items:
                if isinstance(item, str):
                    words.append(item)
                elif isinstance(item, _Droppable):
                    if item.dropped:
                        missing.append(SLOTS[item.slot].error_key)
                    else:
                        emit(item.pieces)
                else:
                    slot = SLOTS[item.slot]
                    if item.kind == "empty":
                        missing.append(slot.error_key)
                    elif item.kind == "wrong":
                        phrase = self.rng.choice(self._wrong_phrases(item.slot))
                        words.append(phrase)
                        unexpected[slot.error_key] = phrase
                    elif item.kind == "unknown":
                        phrase = " ".join(self._unknown_word()
                                          for _ in range(self.rng.choice((1, 1, 2))))
                        words.append(phrase)
                        unexpected[slot.error_key] = phrase
                    else:
                        usable = [(c, k) for c, k in slot.accepts if vocabulary.classes[c]]
                        if not usable:
                            raise LookupError(item.slot)
                        cls, key = self.rng.choice(usable)
                        phrase = self.rng.choice(sorted(vocabulary.classes[cls]))
                        entry = vocabulary.classes[cls][phrase]
                        words.append(phrase)
                        parameters[key] = entry.value
                        parameters.update(entry.extra)

        emit(pieces)
        text = self._dress(" ".join(words))
        return GeneratedCommand(text, Frame(
            frame=name, raw=text, parameters=parameters,
            incomplete=bool(missing or unexpected), missing=tuple(missing),
            unexpected=unexpected))

    def _dress(self, text: str) -> str:
        """Spoken-text variety the parser must see through: capitals and end punctuation."""
        if self.rng.random() < 0.3:
            text = text[:1].upper() + text[1:]
        return text + self.rng.choice(("", "", ".", "?", "!"))


def _walk(pieces: list[Any]):
    for item in pieces:
        yield item
        if isinstance(item, _Droppable):
            yield from _walk(item.pieces)
