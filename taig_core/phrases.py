"""Builder Phrases: the Interactive Manager's configurable grammar and replies (Table B.1).

Patterns are regular expressions matched against the *whole* utterance, case-insensitively,
after surrounding space and trailing punctuation are stripped — so "Yes." confirms and "yellow"
does not. Reply templates use ``<name>``-style placeholders as in the thesis; a placeholder filled with
nothing takes one neighbouring space with it, so "I should <cond> <name>?" reads "I should say
'hi'?" when there is no ``<cond>``. Defaults follow Table B.1; where the table's default is empty the reply says what was done instead (as the
dialogue of Figure 5.4 does), and the phrases beyond the thesis (its §9.2 future work) come last.
The words of each block kind belong to its block class (:attr:`taig_core.blocks.Block.words`):
the thesis's blocks use the Table B.1 keys here (``h_if_cond``, ``cond_if`` ...), and a registered
block's keys can be overridden under ``blocks``. Load overrides from YAML with
:meth:`BuilderPhrases.from_yaml`.
"""
from __future__ import annotations

import dataclasses
import os
import re
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from .errors import TaigError
from .safe_yaml import read_yaml_file

_TRAILING = re.compile(r"[\s.!?,;:]+$")


def normalize_utterance(text: str) -> str:
    """Strip surrounding space and trailing punctuation; collapse inner whitespace."""
    return _TRAILING.sub("", " ".join(text.split()))


@dataclass
class BuilderPhrases:
    """Every pattern (``*_re``-style regex strings) and reply template the IM uses."""

    # --- Table B.1: patterns ------------------------------------------------------------
    teach_you: str = r"i will teach you (?:to|how to) (.+)"
    confirm_pos: str = r"y(?:es|eah|ep)?"
    confirm_neg: str = r"no(?:pe)?"
    teaching_done: str = r"done (?:learning|teaching)"
    h_if_cond: str = r"if (?P<neg>(?:not|don'?t) )?(?P<cmd>.+)"
    h_while_cond: str = r"(?:while|loop) (?P<neg>(?:not|don'?t) )?(?P<cmd>.+)"
    h_else: str = r"else"
    h_end_if: str = r"end if"
    h_end_loop: str = r"end (?:loop|while)"
    run_ig: str = r"run (.+)"
    # --- Table B.1: replies -------------------------------------------------------------
    agent_start: str = "Beginning interactive graph runner and builder."
    exec_prim_success: str = "Executed '<desc>'."
    exec_cond_result: str = "<desc>: <result>."
    exec_prim_fail: str = "Could not find or run primitive <prim_id>."
    exec_graph_success: str = "Finished running <name> (<outcome>)."
    exec_graph_fail: str = "Could not find or run graph <prim_id>."
    build_new_graph: str = "I will learn to <name>?"
    yes_learn: str = "Ok, I am ready to learn. What is first?"
    no_learn: str = "Ok."
    unclear_confirm: str = "I don't understand. Please answer yes or no."
    unclear_learn: str = "I don't understand. Please name a primitive to add or tell me I'm done."
    unclear_waiting: str = ("I don't understand '<text>'. Say 'what can you do' to hear what I "
                            "know.")
    confirm_new_primitive: str = "I should <cond> <name>?"
    new_primitive_confirmed_pos: str = "Ok, what's next?"
    new_primitive_confirmed_neg: str = "Ok, what's next?"
    confirm_add_run_graph_name: str = "run the graph <name>"
    new_run_graph_not_exist: str = ("The graph you are requesting I add does not seem to exist. "
                                    "I checked for it at <location>.")
    done_building_graph: str = "I have learned <name>."
    # --- the <cond> of confirm_new_primitive: IF, WHILE, NOT (Table B.1), and the ends ------
    cond_if: str = "start an IF condition with <not> condition"
    cond_while: str = "start a while loop with <not> condition"
    cond_not: str = "negated"
    cond_else: str = "add an ELSE clause to the IF condition"
    cond_end_if: str = "end the IF condition"
    cond_end_loop: str = "end the loop"
    confirm_question: str = "answer '<desc>'"
    # --- beyond the thesis (§9.2) -------------------------------------------------------
    what_can_you_do: str = r"what (?:can you do|do you know(?: how to do)?)"
    what_learned: str = r"what (?:have you|did you) learn(?:ed|t)?"
    show_graph: str = r"(?:show me|describe|read me) (.+)"
    undo: str = r"undo|remove the last step|take that back"
    never_mind: str = r"never ?mind|forget it|cancel learning"
    edit_graph: str = r"i will change (.+)"
    delete_step: str = r"delete step (\d+)"
    insert_step: str = r"insert (?P<cmd>.+) before step (?P<n>\d+)"
    stop: str = r"stop|halt|stop running"
    change_steps: str = (r"(?:in (?P<graph>[^,]+?),? )?change (?:(?:every|each|all(?: the)?) )?"
                         r"(?P<target>.+?) to (?P<value>.+)")
    change_param: str = r"(?:have|has|use|with) (?:the |a |an )?(?P<param>[\w ]+?) (?P<value>.+)"
    abandoned: str = "Ok, I forgot <name> without saving it."
    undone: str = "I removed step <n>: <desc>. What's next?"
    undone_delete: str = "I put back step <n>: <desc>. What's next?"
    undone_change: str = "I changed <steps> of <name> back."
    confirm_change: str = "In <name>, I should change <changes>?"
    change_done: str = "Ok, I changed <steps> of <name>."
    nothing_to_change: str = "<name> has no step that uses <target>."
    cannot_change: str = "I cannot tell how to change <target> to '<value>': <problem>"
    change_which_graph: str = "Which graph should I change? Say 'in <graph>, change ...'."
    change_other_graph: str = "I am changing <name> now, not <other>. Say 'done' first."
    nothing_to_undo: str = "There is nothing to undo yet."
    graph_invalid: str = "I cannot save <name> yet: <problem>"
    editing: str = "I am changing <name>. <steps> What should I change?"
    step_deleted: str = "I deleted step <n>: <desc>."
    step_inserted: str = "I inserted <desc> before step <n>."
    no_such_step: str = "There is no step <n>; <name> has <count> steps."
    stopping: str = "Stopping <name>."
    nothing_running: str = "Nothing is running."
    busy_running: str = "I am busy running <name>. Say 'stop' to stop it."
    bad_name: str = "I cannot use '<name>' as a graph name: <problem>"
    primitive_raised: str = "I tried to <desc>, but it failed: <error>"
    wrong_arguments: str = "I heard <desc>, but '<prim_id>' takes <arity> argument(s), not <count>."
    internal_error: str = "Sorry, something went wrong: <error>"

    blocks: dict[str, str] = field(default_factory=dict)
    """Overrides of registered blocks' words, by their Builder Phrase keys (see module doc)."""
    _compiled: dict[str, re.Pattern] = field(default_factory=dict, init=False, repr=False,
                                             compare=False)

    PATTERNS = (
        "teach_you", "confirm_pos", "confirm_neg", "teaching_done", "h_if_cond", "h_while_cond",
        "h_else", "h_end_if", "h_end_loop", "run_ig", "what_can_you_do", "what_learned",
        "show_graph", "undo", "never_mind", "edit_graph", "delete_step", "insert_step", "stop",
        "change_steps", "change_param",
    )

    def __post_init__(self) -> None:
        for name in self.PATTERNS:
            self._compile(name, getattr(self, name))
        for name, source in self.blocks.items():
            self._compile(name, source)

    def _compile(self, name: str, source: Any) -> re.Pattern:
        try:
            compiled = self._compiled[name] = re.compile(source, re.IGNORECASE)
        except (re.error, TypeError) as exc:
            raise TaigError(f"Builder Phrase {name!r}: invalid regular expression "
                            f"{source!r}: {exc}") from exc
        return compiled

    def match(self, name: str, text: str, default: str | None = None) -> re.Match | None:
        """Match pattern ``name`` against the whole (normalised) utterance; ``default`` is the
        pattern of a block's key that these phrases do not define."""
        compiled = self._compiled.get(name)
        if compiled is None:
            if default is None:
                raise TaigError(f"no Builder Phrase {name!r}")
            compiled = self._compile(name, default)
        return compiled.fullmatch(normalize_utterance(text))

    def text(self, name: str, default: str | None = None) -> str | None:
        """Phrase ``name``: a field, a block override, else ``default``."""
        if name in self.blocks:
            return self.blocks[name]
        value = getattr(self, name, None) if not name.startswith("_") else None
        return value if isinstance(value, str) else default

    def reply(self, phrase: str, **values: Any) -> str:
        """The reply template ``phrase`` with ``<key>`` placeholders filled in."""
        return self.fill(getattr(self, phrase), values)

    @staticmethod
    def fill(text: str, values: dict[str, Any]) -> str:
        """``text`` with ``<key>`` placeholders filled in; an empty value takes one neighbouring
        space with it (the following one, else the one before)."""
        for key, value in values.items():
            value = str(value)
            mark = f"<{key}>"
            if not value:
                text = re.sub(rf"{re.escape(mark)} | {re.escape(mark)}|{re.escape(mark)}", "",
                              text)
            else:
                text = text.replace(mark, value)
        return text

    @classmethod
    def field_names(cls) -> list[str]:
        """Every configurable phrase."""
        return [f.name for f in fields(cls) if not f.name.startswith("_")]

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "<dict>") -> BuilderPhrases:
        """Defaults overridden by ``data``; unknown keys and non-strings are errors."""
        if not isinstance(data, dict):
            raise TaigError(f"{source}: Builder Phrases must be a mapping")
        known = set(cls.field_names())
        unknown = sorted(set(data) - known)
        if unknown:
            raise TaigError(f"{source}: unknown Builder Phrase(s) {unknown}")
        for key, value in data.items():
            if key == "blocks":
                if not isinstance(value, dict) or not all(
                        isinstance(k, str) and isinstance(v, str) for k, v in value.items()):
                    raise TaigError(f"{source}: Builder Phrases 'blocks' must map keys to strings")
            elif not isinstance(value, str):
                raise TaigError(f"{source}: Builder Phrase {key!r} must be a string")
        return cls(**data)

    @classmethod
    def from_yaml(cls, path: str | os.PathLike) -> BuilderPhrases:
        """Defaults overridden by the mapping in a YAML file (key ``builder_phrases`` or top)."""
        path = Path(path)
        try:
            data = read_yaml_file(path) or {}
        except TaigError as exc:
            raise TaigError(f"cannot read Builder Phrases: {exc}") from exc
        if isinstance(data, dict) and "builder_phrases" in data:
            data = data["builder_phrases"] or {}
        return cls.from_dict(data, str(path))

    def replace(self, **changes: str) -> BuilderPhrases:
        """A copy with some phrases changed."""
        return dataclasses.replace(self, **changes)
