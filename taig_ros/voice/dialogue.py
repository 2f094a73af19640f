"""The dialogue grammar: what the Interactive Manager understands, as a speech grammar.

:func:`dialogue_grammars` is a grammar provider (docs/voice.md). Its ``dialogue`` grammar is
generated from the Builder Phrases' patterns (Table B.1 and ours, :mod:`taig_core.phrases`,
or a YAML override) and the match patterns of the primitives of the library in use (its
``library/description``): each regular expression is expanded into the sentences it matches
(:func:`expand`), its wildcards into rules — ``<graph>`` (the taught graphs' names, for "run
X", "show me X", "i will change X"), ``<command>`` (any primitive's sentence, for "if …",
"while …", "insert … before step n"), ``<number>`` (digits read as number words) and
``<word>`` (a few words of the grammar's own vocabulary, for a primitive's free argument).
"i will teach you to <name>" names a graph not taught yet: its name is heard from ``<word>``s
or, when the words are new, by the open-vocabulary fallback (``open``, also provided), whose
results the node confirms. ``yesno`` answers the confirmation.
"""
from __future__ import annotations

import re
from typing import Any

try:  # Python 3.11+: the parser moved; it is the documented grammar of ``re``'s patterns
    import re._parser as sre_parse  # type: ignore[import-not-found]
except ImportError:  # pragma: no cover - Python 3.10
    import sre_parse  # type: ignore[no-redef]

from taig_core.phrases import BuilderPhrases

from .grammar import OPEN, GrammarContext, SpeechGrammar, words_of

MAX_SENTENCES = 400
"""Most sentences one pattern expands to (the rest of its alternatives are dropped)."""
NUMBERS = ("one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
           "fifteen sixteen seventeen eighteen nineteen twenty").split()
GRAPH_SLOTS = frozenset({"teach_you", "run_ig", "show_graph", "edit_graph"})
"""Builder Phrases whose wildcard is a graph's name."""
_WILD, _DIGITS = "\x00wild\x00", "\x00number\x00"


def expand(pattern: str, limit: int = MAX_SENTENCES) -> list[str]:
    """The sentences a regular expression matches, its wildcards as placeholders (at most
    ``limit``); [] for a pattern that cannot be read."""
    try:
        parsed = sre_parse.parse(pattern, re.IGNORECASE)
    except re.error:
        return []
    return [s.lower() for s in _expand(list(parsed), limit)][:limit]


def _expand(items: list[Any], limit: int) -> list[str]:
    out = [""]
    for op, arg in items:
        options = _options(op, arg, limit)
        out = [a + b for a in out for b in options][:limit]
    return out


def _options(op: Any, arg: Any, limit: int) -> list[str]:
    name = str(op)
    if name == "LITERAL":
        return [chr(arg)]
    if name == "SUBPATTERN":
        return _expand(list(arg[-1]), limit)
    if name == "BRANCH":
        return [s for branch in arg[1] for s in _expand(list(branch), limit)][:limit]
    if name in ("MAX_REPEAT", "MIN_REPEAT"):
        low, high, sub = arg
        body = list(sub)
        if len(body) == 1 and str(body[0][0]) in ("ANY", "NOT_LITERAL", "IN", "CATEGORY"):
            kind = _class(body[0])
            if kind == " ":
                return [" "] if low else ["", " "]
            return [_DIGITS if kind == "digit" else _WILD]
        once = _expand(body, limit)
        counts = range(low, min(high, max(low, 1)) + 1)
        return [s * n for n in counts for s in once][:limit]
    if name == "IN":
        kind = _class((op, arg))
        if kind == "digit":
            return [_DIGITS]
        if kind == " ":
            return [" "]
        literals = [chr(v) for o, v in arg if str(o) == "LITERAL"]
        return literals if literals and len(literals) == len(arg) else [_WILD]
    if name in ("AT",):
        return [""]
    if name in ("ANY", "NOT_LITERAL", "CATEGORY"):
        return [_WILD]
    return [""]


def _class(item: Any) -> str:
    """``digit``, `` `` (white space) or ``any`` for a one-character matcher."""
    op, arg = item
    if str(op) == "IN" and len(arg) == 1 and str(arg[0][0]) == "CATEGORY":
        category = str(arg[0][1])
        return "digit" if "DIGIT" in category and "NOT" not in category else (
            " " if "SPACE" in category and "NOT" not in category else "any")
    if str(op) == "CATEGORY":
        return "digit" if "DIGIT" in str(arg) else "any"
    return "any"


def _jsgf(sentence: str, wild: str) -> str:
    """A sentence with placeholders as a JSGF sequence of words and rule references."""
    text = sentence.replace(_WILD, f" {wild} ").replace(_DIGITS, " <number> ")
    out: list[str] = []
    for token in text.split():
        if token.startswith("<"):
            out.append(token)
        else:
            out.extend(words_of(token))
    return " ".join(out)


def _alternatives(sentences: list[str], wild: str) -> list[str]:
    # a lone letter ("y" of "y(?:es)?") is no sentence anyone says to a robot
    return [s for s in dict.fromkeys(_jsgf(s, wild) for s in sentences) if len(s) > 1]


def dialogue_grammar(phrases: BuilderPhrases, library: Any = None,
                     graph_names: tuple[str, ...] = ()) -> SpeechGrammar:
    """The ``dialogue`` grammar (see the module doc)."""
    commands: list[str] = []
    for prim in getattr(library, "primitives", ()) or ():
        if prim.match_pattern:
            commands += _alternatives(expand(prim.match_pattern), "<word> [<word>] [<word>]")
        elif prim.name:
            commands += _alternatives([prim.name], "<word>")
    graphs = [" ".join(words_of(n.replace("_", " "))) for n in graph_names]
    graphs = [g for g in dict.fromkeys(graphs) if g]
    sentences: list[str] = []
    keys = list(BuilderPhrases.PATTERNS) + sorted(phrases.blocks)
    for key in keys:
        source = phrases.blocks.get(key) or getattr(phrases, key, None)
        if not isinstance(source, str):
            continue
        wild = "<graph>" if key in GRAPH_SLOTS else "<command>"
        sentences += _alternatives(expand(source), wild)
    vocabulary = sorted({w for s in sentences + commands + graphs for w in s.split()
                         if not w.startswith("<") and w not in "[]()|"} - {""})
    rules = {
        "s": " | ".join(dict.fromkeys(sentences + commands)),
        "command": " | ".join(dict.fromkeys(commands)) or "<word> [<word>] [<word>]",
        "graph": " | ".join(graphs + ["<word> [<word>] [<word>]"]),
        "number": " | ".join(NUMBERS),
        "word": " | ".join(w for w in vocabulary if re.match(r"^[a-z0-9']+$", w)) or "one",
    }
    return SpeechGrammar("dialogue", rules)


def yesno_grammar(phrases: BuilderPhrases) -> SpeechGrammar:
    """``yesno``: the Builder Phrases' confirmations (``confirm_pos``, ``confirm_neg``)."""
    sentences = expand(phrases.confirm_pos) + expand(phrases.confirm_neg)
    return SpeechGrammar("yesno", {"s": " | ".join(_alternatives(sentences, "<NULL>"))})


def dialogue_grammars(context: GrammarContext) -> dict[str, SpeechGrammar]:
    """The provider: ``dialogue``, ``yesno`` and ``open`` (docs/voice.md)."""
    phrases = BuilderPhrases.from_yaml(context.phrases) if context.phrases else BuilderPhrases()
    return {"dialogue": dialogue_grammar(phrases, context.library, context.graph_names),
            "yesno": yesno_grammar(phrases), OPEN: SpeechGrammar.open()}
