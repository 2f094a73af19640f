"""The frame parser: text in, :class:`taig_interfaces_py.Frame` out (thesis section 4.2.2).

The text is normalised (:func:`~sim_robots.tasks.gpsr.language.arena.normalise`), parsed with the frameset's
start rule of the arena's :class:`~sim_robots.tasks.gpsr.language.grammar.CommandGrammar`, and the best
derivation is read slot by slot: a value of the right class goes to ``parameters`` (as the
arena spells it), a wrong or unknown one to ``unexpected``, an empty one to ``missing`` — in the
order of the sentence. Text that no frame of the frameset fits gives the null frame. A chained
command gives a :class:`~sim_robots.tasks.gpsr.language.frames.Sequence` of its steps, pronouns
bound (:func:`~sim_robots.tasks.gpsr.language.frames.bind_steps`).

Two command sets, one frameset for the task: ``gpsr`` reads the thesis forms first; text they
do not read completely is also read in ``robocup`` (the current RoboCup@Home set), and the
reading with fewer errors wins (the thesis one on a tie). So a command of both sets keeps its
thesis frame, and a complete thesis command costs one parse, as before.

Garbage: Lark's Earley forest is a web of cycles, about a thousand objects a sentence, which
only the cyclic collector frees. :meth:`FrameParser.parse` holds the collector off while Lark
parses and then collects the youngest generation, which holds just that forest, so nothing a
parse leaves behind ages into full collections of the whole heap (the p99 this removed:
docs/decisions/gpsr-grammar.md).
"""
from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

from lark import Tree
from lark.exceptions import LarkError

from taig_interfaces_py import Frame

from .arena import Arena, load_arena, normalise
from .frames import FRAMESETS, SEQUENCE, Command, Sequence, bind_steps, check_frameset, null_frame
from .grammar import CommandGrammar
from .location import LOCATION_FRAMESET, location_frame

SERVED_FRAMESETS = (*FRAMESETS, LOCATION_FRAMESET)
"""Every frameset :meth:`FrameParser.parse` answers in: the grammar's and ``location``."""
HEARS_CURRENT, CURRENT_FRAMESET = "gpsr", "robocup"
"""The thesis command frameset also hears the current RoboCup@Home set (see the module doc)."""
MAX_WORDS = 60
"""Longer text is not parsed (a spoken command is a sentence; Earley time grows with length)."""


def _errors(command: Command) -> int:
    return len(command.missing) + len(command.unexpected)


@contextmanager
def _young_garbage() -> Iterator[None]:
    """Hold the cyclic collector off for the block, then collect the youngest generation (the
    parse's forest: see the module doc). A collector that was off stays off. The switch is the
    process's: parses in two threads at once are still correct, the later one may just leave
    its forest to age."""
    if not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()
        gc.collect(0)


class FrameParser:
    """Parse sentences into frames for one arena (see the module doc)."""

    def __init__(self, arena: Arena | None = None, grammar: CommandGrammar | None = None) -> None:
        self.grammar = grammar or CommandGrammar(arena or load_arena())
        self.arena = self.grammar.arena

    @property
    def framesets(self) -> tuple[str, ...]:
        """The framesets this parser knows: the grammar's and ``location``
        (:mod:`~sim_robots.tasks.gpsr.language.location`)."""
        return SERVED_FRAMESETS

    def parse(self, text: str, frameset: str = "gpsr") -> Command:
        """The frame of ``text`` in ``frameset``; a :class:`~.frames.Sequence` of step frames
        for a chained command; the null frame when nothing matches.

        Raises ValueError for an unknown frameset (text is never an error).
        """
        if frameset == LOCATION_FRAMESET:
            return location_frame(self.arena, text)
        check_frameset(frameset)
        words = normalise(text)
        if not words or words.count(" ") >= MAX_WORDS:
            return null_frame(text)
        command = self._parse(frameset, words, text)
        if frameset != HEARS_CURRENT or (command.frame is not None and not command.incomplete):
            return command
        current = self._parse(CURRENT_FRAMESET, words, text)
        if current.frame is None or (command.frame is not None
                                     and _errors(command) <= _errors(current)):
            return command
        return current

    def _parse(self, frameset: str, words: str, text: str) -> Command:
        lark = self.grammar.parser(frameset)
        with _young_garbage():
            try:
                tree = lark.parse(words)
            except LarkError:
                return null_frame(text)
            return self._read(tree, words, text)

    def steps(self, text: str, frameset: str = "gpsr") -> tuple[Frame, ...]:
        """The step frames of ``text``: one for a single command (the null frame when nothing
        matches), each step for a chained one."""
        command = self.parse(text, frameset)
        return command.steps if isinstance(command, Sequence) else (command,)

    def _read(self, tree: Tree, words: str, raw: str) -> Command:
        frame = next(child for child in tree.children if isinstance(child, Tree))
        if frame.data == SEQUENCE:
            steps = [self._read_frame(step, words, raw) for step in frame.children
                     if isinstance(step, Tree)]
            return Sequence(raw, bind_steps(steps))
        return self._read_frame(frame, words, raw)

    def _read_frame(self, frame: Tree, words: str, raw: str) -> Frame:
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
