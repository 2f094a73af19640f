"""Speech grammars of the GPSR framesets, compiled from the parser's own Earley grammar.

:func:`gpsr_grammars` is the speech recogniser's grammar provider for GPSR
(``speech_recognizer -p grammars:=sim_robots.tasks.gpsr.language.speech_grammar:gpsr_grammars``,
docs/voice.md). Each frameset's Lark rules (:class:`~.grammar.CommandGrammar`, with the arena's
vocabulary appended) become JSGF rules one for one: literal terminals become their word, the
lexer's phrase terminals the phrases they stand for, an empty expansion ``<NULL>``, and a
left-recursive rule (``yes: v_yes+`` compiles to one) ``base (rest)*``. Left out: the
alternatives that read a wrong value (``_bad``: any word) and, unless ``lenient``, the
``_lenient_`` rules the parser forgives but nobody is expected to say. Slots may still be left
empty (``p_<slot>__none``, ``no_<slot>``): an incomplete command is heard as said, and the
frame parser reports what is missing. ``gpsr`` also hears the current RoboCup@Home set, as the
parser does (:data:`~.parser.HEARS_CURRENT`). ``location`` is not a grammar frameset (names are
found anywhere in an answer): its speech grammar is a short answer around the arena's rooms and
map locations. So a new arena word is heard once it is in the arena, with no code change.
"""
from __future__ import annotations

import re
from typing import Any

from lark.grammar import NonTerminal, Terminal

from taig_ros.voice import OPEN, GrammarContext, SpeechGrammar, phrase_expansion, words_of

from .arena import load_arena
from .frames import FRAMESETS
from .grammar import CommandGrammar
from .location import LOCATION_FRAMESET
from .parser import CURRENT_FRAMESET, HEARS_CURRENT

_SKIPPED_TERMINALS = frozenset({"WORD", "NOTHING"})


def _name(rule: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", rule)


def frameset_grammar(grammar: CommandGrammar, frameset: str, lenient: bool = False,
                     name: str | None = None) -> SpeechGrammar:
    """The speech grammar of ``frameset`` (see the module doc); ``name`` defaults to it."""
    return _compile(grammar, [frameset], lenient, name or frameset)


def _compile(grammar: CommandGrammar, framesets: list[str], lenient: bool,
             name: str) -> SpeechGrammar:
    rules: dict[str, str] = {}
    starts: list[str] = []
    for frameset in framesets:
        prefix = f"{frameset}__"
        literals = grammar.literals(frameset)
        _, phrase_table = grammar.grammar_text(frameset)
        phrases: dict[str, list[str]] = {}
        for phrase, terminal in phrase_table.items():
            phrases.setdefault(terminal, []).append(phrase)
        lark_rules = grammar.rules(frameset)
        keep = _reachable(lark_rules, frameset, lenient)
        for origin in keep:
            alternatives: list[str] = []
            recursive: list[str] = []
            for rule in lark_rules[origin]:
                tokens = _tokens(rule.expansion, literals, phrases, keep, prefix)
                if tokens is None:
                    continue
                head = rule.expansion[0] if rule.expansion else None
                if isinstance(head, NonTerminal) and head.name == origin:
                    recursive.append(" ".join(tokens[1:]) or "<NULL>")
                else:
                    alternatives.append(" ".join(tokens) or "<NULL>")
            body = " | ".join(dict.fromkeys(alternatives)) or "<VOID>"
            if recursive:
                body = f"( {body} ) ( {' | '.join(dict.fromkeys(recursive))} )*"
            rules[prefix + _name(origin)] = body
        starts.append(f"<{prefix}{_name(frameset)}>")
    rules["s"] = " | ".join(starts)
    return SpeechGrammar(name, _prune(rules))


def _reachable(rules: dict[str, list[Any]], start: str, lenient: bool) -> list[str]:
    """The rules ``start`` reaches, skipping ``_lenient_`` ones unless ``lenient``."""
    seen: list[str] = []
    todo = [start]
    while todo:
        name = todo.pop()
        if name in seen or name not in rules:
            continue
        seen.append(name)
        for rule in rules[name]:
            for sym in rule.expansion:
                if isinstance(sym, NonTerminal) and (lenient or "_lenient_" not in sym.name):
                    todo.append(sym.name)
    return seen


def _tokens(expansion: list[Any], literals: dict[str, str], phrases: dict[str, list[str]],
            keep: list[str], prefix: str) -> list[str] | None:
    """One Lark expansion as JSGF tokens; None when it reads any word or a left-out rule."""
    out: list[str] = []
    for sym in expansion:
        if isinstance(sym, NonTerminal):
            if sym.name not in keep:
                return None
            out.append(f"<{prefix}{_name(sym.name)}>")
        elif isinstance(sym, Terminal):
            if sym.name in _SKIPPED_TERMINALS:
                return None
            if sym.name in literals:
                out.append(literals[sym.name])
            elif sym.name in phrases:
                out.append(phrase_expansion(phrases[sym.name]))
            else:
                return None
    return out


def _prune(rules: dict[str, str]) -> dict[str, str]:
    """Drop alternatives that can say nothing (``<VOID>``: a rule left with no expansion) until
    none is left, so the JSGF has no rule without a sentence."""
    while True:
        void = {name for name, body in rules.items() if body == "<VOID>"}
        if not void:
            return rules
        for name in void:
            del rules[name]
        pattern = re.compile(r"<(" + "|".join(re.escape(v) for v in void) + r")>")
        for name, body in list(rules.items()):
            alternatives = _split_top(body)
            kept = [a for a in alternatives if not pattern.search(a)]
            rules[name] = " | ".join(kept) if kept else "<VOID>"


def _split_top(body: str) -> list[str]:
    """The top-level ``|`` alternatives of a JSGF expansion."""
    out, depth, current = [], 0, []
    for char in body:
        if char in "([":
            depth += 1
        elif char in ")]":
            depth -= 1
        if char == "|" and depth == 0:
            out.append("".join(current).strip())
            current = []
        else:
            current.append(char)
    out.append("".join(current).strip())
    return out


def location_grammar(grammar: CommandGrammar) -> SpeechGrammar:
    """``location``: an answer naming a room or a map location of the arena ("she is at the
    bed", "in the kitchen", "the bed")."""
    arena = grammar.arena
    names = [r for r in arena.rooms] + [loc.name for loc in arena.locations]
    return SpeechGrammar(LOCATION_FRAMESET, {
        "s": "[ (he | she | they | it) (is | are) ] [ (at | in | on | by | near) ] "
             "[ the ] <place> [ please ]",
        "place": phrase_expansion(names),
    })


def gpsr_grammars(context: GrammarContext) -> dict[str, SpeechGrammar]:
    """The grammar provider: every frameset the frame parser serves, of ``context.arena``,
    and the open-vocabulary fallback (docs/voice.md)."""
    grammar = CommandGrammar(load_arena(context.arena or None))
    out: dict[str, SpeechGrammar] = {}
    for frameset in FRAMESETS:
        heard = [frameset, CURRENT_FRAMESET] if frameset == HEARS_CURRENT else [frameset]
        out[frameset] = _compile(grammar, heard, False, frameset)
    out[LOCATION_FRAMESET] = location_grammar(grammar)
    out[OPEN] = SpeechGrammar.open()
    return out


def arena_words(context: GrammarContext) -> set[str]:
    """Every word of the arena's vocabulary, as the recogniser spells it (for reports)."""
    grammar = CommandGrammar(load_arena(context.arena or None))
    return {w for phrases in grammar.vocabulary.classes.values() for p in phrases
            for w in words_of(p)}
