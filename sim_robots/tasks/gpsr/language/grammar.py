"""The GPSR grammar: the hand-written command forms of ``commands.lark`` plus the arena's words.

:class:`CommandGrammar` appends to the template, for one arena, every slot rule
(:data:`SLOTS`) and every vocabulary class (``v_<class>``), and builds one Lark Earley parser
per frameset (the frameset is its start rule): ``gpsr`` (the thesis commands), ``robocup`` (the
current RoboCup@Home set, whose chained commands are ``sequence`` rules of steps, each step a
rule aliased to its frame: ``rc_go: ... -> go``) and the dialogue ones. The same object serves
the parser
(:mod:`sim_robots.tasks.gpsr.language.parser`) and the generator (:mod:`sim_robots.tasks.gpsr.language.generator`), which
walks the very rules the parser uses.

Design:

* Partial parses are alternatives of the grammar, ranked by rule priorities. Each slot
  ``p_<slot>`` may hold a value of the right class (priority +1), any other phrase or run of
  unknown words (priority -3: reported as unexpected) or nothing (-3: reported as missing); a
  phrase left out of the sentence is a ``no_<slot>`` rule (-3: missing). Lark's Earley parser
  sums the priorities over each derivation and keeps the highest: one error outweighs three
  recognised values, so the reading with fewer errors wins (unless the other recognises four
  more values), and among readings with as many errors the one that recognises more; remaining
  ties go to the earlier alternative, so parsing is deterministic.
* Arena phrases are tokens. :class:`PhraseLexer` joins the words of each phrase of the
  frameset's classes into one token ("side table"), longest phrase first, typed by the set of
  classes the phrase belongs to (``V_LOCATION_PLACEMENT``), so a slot predicts a handful of
  terminals instead of every word of every phrase: that made parsing several times faster.
  A phrase made only of command words (none in the default arena) stays a sequence of literals.
  The cost: a phrase is always read whole, even where a shorter reading would also parse.

Why this design, the ones dropped and what they cost: docs/decisions/gpsr-grammar.md.
"""
from __future__ import annotations

import re
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from lark import Lark, Token
from lark import __version__ as lark_version
from lark.grammar import NonTerminal, Rule
from lark.lexer import Lexer
from lark.parsers.earley import Parser as EarleyParser

from .arena import Arena
from .frames import check_frameset
from .vocabulary import DIALOGUE_CLASSES, Vocabulary

TEMPLATE = Path(__file__).with_name("commands.lark")
"""The hand-written part of the grammar."""
OK_PRIORITY, ERROR_PRIORITY = 1, -3
_LITERAL = re.compile(r'"([^"\\]*)"')
_WORD = re.compile(r"^[a-z0-9']+$")


@dataclass(frozen=True)
class Slot:
    """What slot ``p_<name>`` accepts: ``(vocabulary class, parameter key)`` pairs, the key a
    wrong, unknown or absent value is reported under, and whether those are allowed at all."""

    accepts: tuple[tuple[str, str], ...]
    error_key: str
    bad: bool = True
    missing: bool = True


SLOTS: dict[str, Slot] = {
    "object": Slot((("object", "object"),), "object"),
    "objcat": Slot((("object", "object"), ("category", "category")), "object"),
    "category": Slot((("category", "category"),), "category"),
    "room": Slot((("room", "room"),), "room"),
    "placement": Slot((("placement", "placement"),), "placement"),
    "beacon": Slot((("beacon", "beacon"),), "beacon"),
    "obj_dest": Slot((("placement", "destination"),), "destination"),
    "person_dest": Slot((("beacon", "destination"), ("room", "destination")), "destination"),
    "name": Slot((("name", "name"),), "name"),
    "known_name": Slot((("name", "name"),), "name", bad=False, missing=False),
    "gpg": Slot((("gesture", "gesture"), ("pose", "pose"), ("gender", "gender")), "gesture"),
    "gender_pose": Slot((("gender", "gender"), ("pose", "pose")), "gender"),
    "gesture": Slot((("gesture", "gesture"),), "gesture"),
    "obj_property": Slot((("obj_property", "obj_property"),), "obj_property", missing=False),
    "person_attr": Slot((("person_attr", "person_attr"),), "person_attr", missing=False),
    "talk": Slot((("talk", "talk"),), "talk"),
    "question": Slot((("question", "question"),), "question", bad=False, missing=False),
    # the current RoboCup@Home set
    "place_dest": Slot((("location", "destination"), ("room", "destination")), "destination"),
    "loc": Slot((("beacon", "beacon"),), "beacon"),
    "loc_dest": Slot((("beacon", "destination"),), "destination"),
    "room_dest": Slot((("room", "destination"),), "destination"),
    "gest_pose": Slot((("gesture", "gesture"), ("pose", "pose")), "gesture"),
    "clothes": Slot((("clothes", "clothes"),), "clothes"),
    "person_info": Slot((("person_info", "person_attr"),), "person_attr", missing=False),
}
"""Every parameter slot of the grammar."""


@dataclass(frozen=True)
class SlotRule:
    """What a generated rule means: ``kind`` ok (``cls`` holds the value), bad or missing."""

    slot: str
    kind: str
    key: str
    cls: str | None = None


def _phrase_rule(phrase: str) -> str:
    return " ".join(f'"{w}"' for w in phrase.split())


MERGED_CLASSES: dict[str, frozenset[str] | None] = {
    "gpsr": None,
    "yesno": frozenset({"yes", "no"}),
    "names": frozenset({"name"}),
    "questions": frozenset({"question"}),
    "robocup": None,
}
"""The vocabulary classes each frameset's lexer reads as phrases (None: every class but the
dialogue ones)."""


class PhraseLexer(Lexer):
    """Splits normalised text into words and joins each run that spells an arena phrase into
    one token (longest phrase first), typed by the set of classes the phrase belongs to.

    Subclassed per frameset with ``phrases`` (phrase -> terminal name) set; a word that is not
    part of a phrase is a grammar literal or ``WORD``.
    """

    phrases: ClassVar[dict[str, str]] = {}
    longest: ClassVar[int] = 1

    def __init__(self, lexer_conf: Any) -> None:
        self.literals = {t.pattern.value: t.name for t in lexer_conf.terminals
                         if t.pattern.type == "str"}

    def lex(self, text: str) -> Iterator[Token]:  # type: ignore[override]
        words = text.split(" ")
        starts = []
        pos = 0
        for word in words:
            starts.append(pos)
            pos += len(word) + 1
        i = 0
        while i < len(words):
            for n in range(min(self.longest, len(words) - i), 0, -1):
                phrase = " ".join(words[i:i + n])
                kind = self.phrases.get(phrase) if n > 1 or phrase not in self.literals else None
                if kind is not None:
                    break
            else:
                n, phrase = 1, words[i]
                kind = self.literals.get(phrase, "WORD")
            start = starts[i]
            yield Token(kind, phrase, start, 1, start + 1, 1, start + len(phrase) + 1,
                        start + len(phrase))
            i += n


def _match(term: Any, token: Token) -> bool:
    return term.name == token.type or (term.name == "WORD" and token.type.startswith("V_"))


def _tune_earley(lark: Lark) -> None:
    """Two changes to Lark's Earley parser of one grammar, each worth a fifth to a third of
    the parse time (measured with ``benchmarks/gpsr_bench.py``):

    * ``WORD`` also matches phrase tokens (``V_*``). A wrong value is any phrase or unknown word,
      so every slot's bad alternative would otherwise list every phrase terminal, and Earley
      predicts that whole list at every word of every slot. Lark's Earley parser takes its
      terminal matcher as a constructor argument that its front end does not expose.
    * Symbol names become plain ``str``: Lark keeps them as ``Token`` objects, whose ``__eq__``
      is Python code, and its completer compares names for every item of a column. Equality
      and hashes are unchanged (a ``Token`` is equal to, and hashes as, its ``str``).
    """
    earley = getattr(getattr(lark, "parser", None), "parser", None)
    if not isinstance(earley, EarleyParser) or not hasattr(earley, "term_matcher"):
        raise RuntimeError(f"lark {lark_version}: unexpected Earley parser layout; "
                           f"this module supports lark 1.2 to 1.x")
    earley.term_matcher = _match
    symbols = [*earley.TERMINALS, *earley.NON_TERMINALS, *earley.predictions]
    for rule in earley.parser_conf.rules:
        symbols += [rule.origin, *rule.expansion]
    for rules in earley.predictions.values():
        for rule in rules:
            symbols += [rule.origin, *rule.expansion]
    for symbol in symbols:
        symbol.name = str(symbol.name)


class CommandGrammar:
    """The grammar and Earley parsers of one arena (see the module doc)."""

    def __init__(self, arena: Arena) -> None:
        self.arena = arena
        self.vocabulary = Vocabulary(arena)
        self.template = TEMPLATE.read_text(encoding="utf-8")
        self.template_words = frozenset(_LITERAL.findall(self.template))
        bad = sorted(w for w in self.template_words if not _WORD.match(w))
        if bad:
            raise ValueError(f"{TEMPLATE}: literals must be single normalised words: {bad}")
        self.slot_rules: dict[str, SlotRule] = {}
        self._slot_text = self._slots()
        self._parsers: dict[str, Lark] = {}
        self._lexers: dict[str, type[PhraseLexer]] = {}
        self._lock = threading.Lock()

    # --- building ---------------------------------------------------------------------------
    def _slots(self) -> str:
        used = set(re.findall(r"\b(p|no)_([a-z_]+)\b", self.template))
        lines = []
        for prefix, name in sorted(used):
            if name not in SLOTS:
                raise ValueError(f"{TEMPLATE}: unknown slot {prefix}_{name}")
            slot = SLOTS[name]
            if prefix == "no":
                if not slot.missing:
                    raise ValueError(f"{TEMPLATE}: slot {name} may not be left out")
                lines.append(f"no_{name}.{ERROR_PRIORITY}:")
                self.slot_rules[f"no_{name}"] = SlotRule(name, "missing", slot.error_key)
                continue
            alternatives = []
            for cls, key in slot.accepts:
                rule = f"p_{name}__{cls}"
                alternatives.append(rule)
                lines.append(f"{rule}.{OK_PRIORITY}: v_{cls}")
                self.slot_rules[rule] = SlotRule(name, "ok", key, cls)
            if slot.bad:
                rule = f"p_{name}__bad"
                alternatives.append(rule)
                lines.append(f"{rule}.{ERROR_PRIORITY}: _bad")
                self.slot_rules[rule] = SlotRule(name, "bad", slot.error_key)
            if slot.missing:
                rule = f"p_{name}__none"
                alternatives.append(rule)
                lines.append(f"{rule}.{ERROR_PRIORITY}:")
                self.slot_rules[rule] = SlotRule(name, "missing", slot.error_key)
            lines.append(f"p_{name}: " + " | ".join(alternatives))
        return "\n".join(lines)

    def _merged(self, frameset: str) -> dict[str, frozenset[str]]:
        """Each phrase the frameset's lexer joins into one token, and its classes."""
        chosen = MERGED_CLASSES[frameset]
        out: dict[str, set[str]] = {}
        for cls, phrases in self.vocabulary.classes.items():
            if (cls in DIALOGUE_CLASSES) if chosen is None else (cls not in chosen):
                continue
            for phrase in phrases:
                if not set(phrase.split()) <= self.template_words:
                    out.setdefault(phrase, set()).add(cls)
        return {p: frozenset(c) for p, c in out.items()}

    def grammar_text(self, frameset: str) -> tuple[str, dict[str, str]]:
        """The full grammar of ``frameset`` and its lexer's phrase table."""
        merged = self._merged(frameset)
        terminal = {sig: "V_" + "_".join(sorted(sig)).upper() for sig in set(merged.values())}
        lines = ["// ------------------------------------------------- generated from the arena",
                 self._slot_text]
        for cls, phrases in self.vocabulary.classes.items():
            alternatives = sorted(name for sig, name in terminal.items() if cls in sig)
            alternatives += [_phrase_rule(p) for p in sorted(phrases) if p not in merged]
            lines.append(f"v_{cls}: " + (" | ".join(alternatives) or "NOTHING"))
        lines.append("_bad: _bad WORD | WORD")
        lines.append("%declare WORD NOTHING " + " ".join(sorted(terminal.values())))
        text = self.template + "\n" + "\n".join(lines) + "\n"
        return text, {phrase: terminal[sig] for phrase, sig in merged.items()}

    def parser(self, frameset: str) -> Lark:
        """The Earley parser of ``frameset`` (built on first use)."""
        with self._lock:
            lark = self._parsers.get(frameset)
            if lark is None:
                check_frameset(frameset)
                text, phrases = self.grammar_text(frameset)
                lexer = type(f"PhraseLexer_{frameset}", (PhraseLexer,), {
                    "phrases": phrases,
                    "longest": max((p.count(" ") + 1 for p in phrases), default=1)})
                lark = Lark(text, parser="earley", lexer=lexer, start=frameset,
                            ambiguity="resolve", propagate_positions=True)
                _tune_earley(lark)
                self._parsers[frameset] = lark
                self._lexers[frameset] = lexer
            return lark

    def tokens(self, words: str, frameset: str = "gpsr") -> list[Token]:
        """The tokens the parser of ``frameset`` reads from normalised ``words`` (words and
        arena phrases; for diagnostics and the benchmark's peer)."""
        lark = self.parser(frameset)
        return list(self._lexers[frameset](lark.lexer_conf).lex(words))

    # --- reading the rules (for the generator) ---------------------------------------------
    def rules(self, frameset: str) -> dict[str, list[Rule]]:
        """Each rule name of ``frameset``'s grammar and its expansions, in grammar order."""
        out: dict[str, list[Rule]] = {}
        for rule in self.parser(frameset).rules:
            out.setdefault(rule.origin.name, []).append(rule)
        return out

    def literals(self, frameset: str) -> dict[str, str]:
        """Each terminal name of a literal word of ``frameset``'s grammar and the word."""
        return {t.name: t.pattern.value for t in self.parser(frameset).terminals
                if t.pattern.type == "str"}

    def commands(self, frameset: str) -> list[str]:
        """The commands of ``frameset`` the generator chooses from, in grammar order: the
        named rules its start rule reaches through inlined (``_``) rules only, never through a
        ``_lenient_`` one. ``sequence`` is one of them in ``robocup``."""
        rules = self.rules(frameset)
        out: list[str] = []
        seen: set[str] = set()

        def visit(name: str) -> None:
            for rule in rules[name]:
                for sym in rule.expansion:
                    if (not isinstance(sym, NonTerminal) or sym.name in seen
                            or sym.name.startswith("_lenient_")):
                        continue
                    seen.add(sym.name)
                    if sym.name.startswith("_"):
                        visit(sym.name)
                    else:
                        out.append(sym.name)

        visit(frameset)
        return out

    def frames(self, frameset: str) -> list[str]:
        """The frames ``frameset`` yields, in grammar order: its :meth:`commands`, with each
        ``sequence`` replaced by the frames of its steps (the aliases of the step rules)."""
        rules = self.rules(frameset)
        out: list[str] = []

        def add(name: str) -> None:
            if name not in out:
                out.append(name)

        def steps(name: str, seen: set[str]) -> None:
            for rule in rules[name]:
                if rule.alias:
                    add(str(rule.alias))
                    continue
                for sym in rule.expansion:
                    if (isinstance(sym, NonTerminal) and sym.name not in seen
                            and not sym.name.startswith("_lenient_")):
                        seen.add(sym.name)
                        steps(sym.name, seen)

        for name in self.commands(frameset):
            if name == "sequence":
                steps(name, {name})
            else:
                add(name)
        return out
