"""The frame parser: text in, :class:`taig_interfaces_py.Frame` out (thesis section 4.2.2).

The text is normalised (:func:`~sim_robots.gpsr.arena.normalise`), parsed with the frameset's
start rule of the arena's :class:`~sim_robots.gpsr.grammar.CommandGrammar`, and the best
derivation is read slot by slot: a value of the right class goes to ``parameters`` (as the
arena spells it), a wrong or unknown one to ``unexpected``, an empty one to ``missing`` — in the
order of the sentence. Text that no frame of the frameset fits gives the null frame.
"""
from __future__ import annotations

from lark import Tree
from lark.exceptions import LarkError

from taig_interfaces_py import Frame

from .arena import Arena, load_arena, normalise
from .frames import FRAMESETS, check_frameset, null_frame
from .grammar import CommandGrammar

MAX_WORDS = 60
"""Longer text is not parsed (a spoken command is a sentence; Earley time grows with length)."""


class FrameParser:
    """Parse sentences into frames for one arena (see the module doc)."""

    def __init__(self, arena: Arena | None = None, grammar: CommandGrammar | None = None) -> None:
        self.grammar = grammar or CommandGrammar(arena or load_arena())
        self.arena = self.grammar.arena

    @property
    def framesets(self) -> tuple[str, ...]:
        """The framesets this parser knows."""
        return tuple(FRAMESETS)

    def parse(self, text: str, frameset: str = "gpsr") -> Frame:
        """The frame of ``text`` in ``frameset``; the null frame when nothing matches.

        Raises ValueError for an unknown frameset (text is never an error).
        """
        check_frameset(frameset)
        words = normalise(text)
        if not words or words.count(" ") >= MAX_WORDS:
            return null_frame(text)
        try:
            tree = self.grammar.parser(frameset).parse(words)
        except LarkError:
            return null_frame(text)
        return self._read(tree, words, text)

    def _read(self, tree: Tree, words: str, raw: str) -> Frame:
        frame = next(child for child in tree.children if isinstance(child, Tree))
        parameters: dict[str, str] = {}
        missing: list[str] = []
        unexpected: dict[str, str] = {}
        vocabulary = self.grammar.vocabulary
        for node in frame.iter_subtrees_topdown():
            meaning = self.grammar.slot_rules.get(node.data)
            if meaning is None:
                continue
            if meaning.kind == "missing":
                missing.append(meaning.key)
                continue
            phrase = words[node.meta.start_pos:node.meta.end_pos]
            if meaning.kind == "bad":
                unexpected[meaning.key] = phrase
                continue
            entry = vocabulary.lookup(meaning.cls, phrase)
            parameters[meaning.key] = entry.value
            parameters.update(entry.extra)
        return Frame(frame=str(frame.data), raw=raw, parameters=parameters,
                     incomplete=bool(missing or unexpected), missing=tuple(missing),
                     unexpected=unexpected)
