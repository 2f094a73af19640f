"""Speech grammars as data: JSGF-style rules the decoder compiles and the recogniser checks.

A :class:`SpeechGrammar` is a set of named rules, each a JSGF expansion (words, ``<rule>``
references, ``<NULL>`` (nothing), ``( a | b )`` groups, ``[ optional ]`` parts and ``+``/``*``
repeats). It is made
by a provider from what the robot knows (the GPSR grammar and arena, the Builder Phrases and
the library's match patterns), never written by hand. Besides its JSGF text it compiles to a
Python regular expression, so the recogniser can check that a decoded sentence is a whole
sentence of the grammar (pocketsphinx returns the best *partial* path when no final state is
reached: "go to the kitchen and").

A grammar with ``open_vocabulary`` true is the open language model (pocketsphinx's en-us
trigram model), the fallback for what the grammars do not cover; it has no rules.

Providers are ``module:function`` strings naming ``function(context: GrammarContext) ->
dict[str, SpeechGrammar]`` (docs/voice.md).
"""
from __future__ import annotations

import importlib
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

OPEN = "open"
"""The name of the open-vocabulary grammar (the open language model)."""
_TOKEN = re.compile(r"<[A-Za-z0-9_.-]+>|[()\[\]|+*]|[^\s()\[\]|+*<>]+")
_WORD = re.compile(r"^[a-z0-9][a-z0-9'_-]*$")


class GrammarError(ValueError):
    """A grammar that cannot be compiled (an unknown rule, a recursion, a bad token)."""


def words_of(text: str) -> list[str]:
    """``text`` as the recogniser's words: lower case, letters, digits and apostrophes."""
    return re.findall(r"[a-z0-9']+", text.lower().replace("-", " "))


def phrase_expansion(phrases: Iterable[str]) -> str:
    """A JSGF alternative of the phrases (each normalised to words; empty ones dropped)."""
    seen = dict.fromkeys(" ".join(words_of(p)) for p in phrases)
    alternatives = [p for p in seen if p]
    if not alternatives:
        raise GrammarError("no phrases")
    return "( " + " | ".join(alternatives) + " )"


@dataclass(frozen=True)
class GrammarContext:
    """What a grammar provider may build from (docs/voice.md)."""

    arena: str = ""
    """The GPSR arena directory (empty: the project's default arena)."""
    library: Any = None
    """The :class:`taig_interfaces_py.LibraryDescription` of the library in use, or None."""
    graph_names: tuple[str, ...] = ()
    """The names of taught graphs ("run <name>")."""
    phrases: str = ""
    """A Builder Phrases YAML file (empty: the defaults)."""


@dataclass(frozen=True)
class SpeechGrammar:
    """A named grammar: JSGF rules (see the module doc) with ``start`` the public rule."""

    name: str
    rules: Mapping[str, str] = field(default_factory=dict)
    start: str = "s"
    open_vocabulary: bool = False

    def __post_init__(self) -> None:
        if not self.name or not re.match(r"^[A-Za-z0-9_-]+$", self.name):
            raise GrammarError(f"bad grammar name {self.name!r}")
        if not self.open_vocabulary and self.start not in self.rules:
            raise GrammarError(f"grammar {self.name}: no start rule <{self.start}>")

    @classmethod
    def from_phrases(cls, name: str, phrases: Iterable[str]) -> SpeechGrammar:
        """A grammar of exactly these sentences."""
        return cls(name, {"s": phrase_expansion(phrases)})

    @classmethod
    def open(cls) -> SpeechGrammar:
        """The open-vocabulary fallback (the open language model)."""
        return cls(OPEN, {}, open_vocabulary=True)

    # --- compiled forms ---------------------------------------------------------------------
    def jsgf(self) -> str:
        """The grammar as JSGF text (rules sorted, ``start`` public)."""
        if self.open_vocabulary:
            raise GrammarError(f"grammar {self.name} is the open language model, not JSGF")
        lines = ["#JSGF V1.0;", f"grammar {self.name.replace('-', '_')};"]
        for rule in sorted(self.rules):
            public = "public " if rule == self.start else ""
            lines.append(f"{public}<{rule}> = {self.rules[rule]};")
        return "\n".join(lines) + "\n"

    def words(self) -> set[str]:
        """Every word the grammar can say."""
        out: set[str] = set()
        for expansion in self.rules.values():
            for token in _TOKEN.findall(expansion):
                if token[0] not in "<()[]|+*":
                    out.add(token)
        return out

    def check(self) -> None:
        """Raise :class:`GrammarError` for a bad word, an unknown rule or a recursion."""
        if self.open_vocabulary:
            return
        for word in self.words():
            if not _WORD.match(word):
                raise GrammarError(f"grammar {self.name}: bad word {word!r}")
        self._pattern()

    def accepts(self, text: str) -> bool:
        """True when ``text`` (normalised to words) is a whole sentence of the grammar."""
        if self.open_vocabulary:
            return bool(words_of(text))
        return self._pattern().fullmatch(" ".join(words_of(text)) + " ") is not None

    def _pattern(self) -> re.Pattern:
        cached = _PATTERNS.get(self)
        if cached is None:
            cached = _PATTERNS[self] = re.compile(self._regex(self.start, ()))
        return cached

    def _regex(self, rule: str, stack: tuple[str, ...]) -> str:
        if rule in stack:
            raise GrammarError(f"grammar {self.name}: rule <{rule}> is recursive "
                               f"({' -> '.join(stack + (rule,))}); use + or *")
        if rule not in self.rules:
            raise GrammarError(f"grammar {self.name}: unknown rule <{rule}>")
        out: list[str] = []
        for token in _TOKEN.findall(self.rules[rule]):
            if token == "<NULL>":
                out.append("(?:)")
            elif token.startswith("<"):
                out.append("(?:" + self._regex(token[1:-1], stack + (rule,)) + ")")
            elif token == "(":
                out.append("(?:")
            elif token == "[":
                out.append("(?:")
            elif token == "]":
                out.append(")?")
            elif token in ")|+*":
                out.append(token)
            else:
                out.append("(?:" + re.escape(token) + " )")
        return "".join(out)

    def __hash__(self) -> int:
        return hash((self.name, self.start, self.open_vocabulary, tuple(sorted(self.rules.items()))))


_PATTERNS: dict[SpeechGrammar, re.Pattern] = {}


def load_provider(spec: str) -> Any:
    """The function named by ``module:function``; ValueError naming the spec when it is not."""
    module_name, _, function_name = spec.strip().partition(":")
    if not module_name or not function_name:
        raise ValueError(f"grammar provider {spec!r} is not module:function")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ValueError(f"grammar provider {spec!r}: cannot import {module_name}: {exc}") from exc
    function = getattr(module, function_name, None)
    if not callable(function):
        raise ValueError(f"grammar provider {spec!r}: {module_name} has no function "
                         f"{function_name}")
    return function


def load_providers(specs: str, context: GrammarContext | None = None) -> dict[str, SpeechGrammar]:
    """The grammars of the comma-separated providers ``specs``, later ones overriding earlier
    grammars of the same name; each grammar checked."""
    grammars: dict[str, SpeechGrammar] = {}
    for spec in (s for s in specs.split(",") if s.strip()):
        made = load_provider(spec)(context or GrammarContext())
        for name, grammar in dict(made).items():
            if not isinstance(grammar, SpeechGrammar) or grammar.name != name:
                raise ValueError(f"grammar provider {spec!r}: {name!r} is not a SpeechGrammar "
                                 "of that name")
            grammar.check()
            grammars[name] = grammar
    if not grammars:
        raise ValueError(f"grammar providers {specs!r} gave no grammar")
    return grammars
