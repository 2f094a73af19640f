"""The Interactive Manager: builds, runs and edits graphs from dialogue (thesis §5.1.2).

A state machine (Figure 5.1) over four states, driven by :class:`BuilderPhrases`:

* WAITING — "run X" runs a saved graph; "I will teach you to X" asks to learn X; anything else
  is matched against the library's primitives (in library order) and executed.
* CONFIRM_LEARN — yes starts learning, no goes back to WAITING.
* LEARN_WAITING — "done learning" validates and saves the graph (atomically, in ``ig_dir``);
  "if ...", "while ...", "else", "end if", "end loop", "run X" (only if X exists) and primitives
  are queued for confirmation.
* CONFIRM_ADD — yes adds the queued node (or makes the queued bulk change), no drops it.

The words for IF, WHILE and any registered block come from the block classes
(:attr:`taig_core.blocks.Block.words`), so a block added with ``register_block`` can be taught by
voice; the confirmation's ``<cond>`` is the block's words (IF, WHILE, NOT: Table B.1). A graph
name that is not found exactly is matched to the one saved graph whose name is close in words
("run find and remind me of a meeting", Figure 5.4).

Beyond the thesis: "what can you do", "what have you learned", "show me X", "undo" (the last edit,
whatever it was: an edit history), "never mind", "I will change X" with "delete step N" /
"insert <step> before step N", bulk changes (§9.2: "change every say to have the text hi",
"in greet, change rotate to 90 degrees", confirmed first, undoable), and "stop", which halts
a graph started from dialogue even while :meth:`parse_input_text` is busy running it in another
thread. :meth:`parse_input_text` never raises: every problem becomes a reply, and a primitive that
raises is answered with ``exec_prim_fail`` and leaves the state unchanged.

Graphs are run through a :class:`GraphRunner`; the default runs them here with the core executor,
and taig_ros substitutes one that asks an executor node to run them.
"""
from __future__ import annotations

import difflib
import enum
import os
import re
import threading
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

from .blocks import Block, NodeForm, Words, blocks, node_spec
from .cancel import CANCELLED, CancelToken, reset_current, set_current
from .errors import GraphNameError, TaigError
from .executor import Outcome, RunResult
from .library import PrimitiveLibraryLike
from .manager import Manager
from .model import Graph, Node, NodeType
from .phrases import BuilderPhrases, normalize_utterance
from .primitives import Primitive, PrimitiveKind
from .store import normalize_graph_name
from .validation import validate


class IMState(str, enum.Enum):
    """The Interactive Manager's states (Figure 5.1)."""

    WAITING = "WAITING"
    CONFIRM_LEARN = "CONFIRM_LEARN"
    LEARN_WAITING = "LEARN_WAITING"
    CONFIRM_ADD = "CONFIRM_ADD"


class GraphRunner(Protocol):
    """Runs saved graphs for the Interactive Manager.

    A blocking runner (the default :class:`LocalGraphRunner`) runs the graph to its end and
    returns the outcome as the reply. A non-blocking runner (taig_ros's, which asks an executor
    node) starts the run, returns a reply such as "Running X." at once, and reports the outcome
    itself when the run ends; "stop" then reaches it through :meth:`stop`.
    """

    def run(self, name: str) -> str:
        """Run (or start running) graph ``name`` and return the reply to give now."""

    def stop(self) -> bool:
        """Halt the running graph; False when nothing runs."""


@dataclass
class _Change:
    """A bulk change queued for confirmation: graph ``name``'s nodes become ``nodes``."""

    name: str
    old: Graph
    nodes: list[Node]
    steps: str
    saved: bool  # a saved graph changed from WAITING (saved on yes), not the one being built


@dataclass
class _Pending:
    """A node queued for confirmation (the thesis's PT_Q), or a bulk change."""

    node_type: NodeType | None
    pid: str | None = None
    args: tuple[Any, ...] = ()
    negate: bool = False
    cond: str = ""  # the <cond> of confirm_new_primitive
    name: str = ""  # its <name>
    change: _Change | None = None

    @property
    def words(self) -> str:
        return " ".join(w for w in (self.cond, self.name) if w)


@dataclass
class _Edit:
    """One entry of the edit history: the graph as it was before the edit, and the undo reply."""

    nodes: list[Node]
    halt: Node | None
    reply: str
    extra: dict[str, Any] = field(default_factory=dict)


_QUESTION = re.compile(r"(?:when|what|who|whom|whose|where|why|how|which|is|are|am|do|does|did|"
                       r"can|could|will|would|shall|should)\b", re.IGNORECASE)
"""The first word of a question: such a description is answered, not done."""


def _strip_quotes(value: Any) -> Any:
    if isinstance(value, str) and len(value) >= 2 and value[0] == value[-1] and value[0] in "\"'":
        return value[1:-1].strip()
    return value


class LocalGraphRunner:
    """Runs graphs in this process with the manager's library, memory and store."""

    def __init__(self, manager: InteractiveManager) -> None:
        self._manager = manager

    def run(self, name: str) -> str:
        im = self._manager
        result: RunResult = im.run(im.store.load(name))
        return im.describe_result(name, result)

    def stop(self) -> bool:
        return self._manager.cancel()


class InteractiveManager(Manager):
    """A Manager you talk to: ``parse_input_text(text) -> reply``."""

    def __init__(
        self,
        library: PrimitiveLibraryLike | None = None,
        memory: Any = None,
        phrases: BuilderPhrases | None = None,
        ig_dir: str | os.PathLike = ".",
        *,
        runner: GraphRunner | None = None,
        on_saved: Callable[[str, Graph], None] | None = None,
        **manager_options: Any,
    ) -> None:
        super().__init__(library, memory, ig_dir, **manager_options)
        self.p = phrases or BuilderPhrases()
        self.state = IMState.WAITING
        self.ig_name: str | None = None
        self.pt_q: _Pending | None = None
        self.runner: GraphRunner = runner or LocalGraphRunner(self)
        self.on_saved = on_saved
        self._editing = False
        self._edits: list[_Edit] = []  # the graph being built or changed
        self._saved_edits: list[tuple[str, Graph, str]] = []  # saved graphs changed from WAITING
        self._state_lock = threading.RLock()
        self._running_name: str | None = None
        self._direct: tuple[str, CancelToken] | None = None  # a primitive said in dialogue, running
        self._running_lock = threading.Lock()

    # thesis alias
    @property
    def phrases(self) -> BuilderPhrases:
        return self.p

    def start_message(self) -> str:
        """What the agent says when it starts."""
        return self.p.agent_start

    # --- the entry point --------------------------------------------------------------------
    def parse_input_text(self, text: Any) -> str:
        """Handle one utterance and return the reply. Never raises."""
        try:
            if not isinstance(text, str):
                return self.p.reply("unclear_waiting", text=repr(text))
            text = normalize_utterance(text)
            if not text:
                return self._unclear(text)
            if self.p.match("stop", text):
                return self._stop()
            with self._running_lock:
                running = self._running_name
            if running is not None:
                return self.p.reply("busy_running", name=running)
            with self._state_lock:
                handler = {
                    IMState.WAITING: self._waiting,
                    IMState.CONFIRM_LEARN: self._confirm_learn,
                    IMState.LEARN_WAITING: self._learn_waiting,
                    IMState.CONFIRM_ADD: self._confirm_add,
                }[self.state]
                return handler(text)
        except Exception as exc:  # noqa: BLE001 - the dialogue must survive anything
            return self.p.reply("internal_error", error=f"{type(exc).__name__}: {exc}")

    # --- states -----------------------------------------------------------------------------
    def _waiting(self, text: str) -> str:
        p = self.p
        if m := p.match("teach_you", text):
            return self._ask_to_learn(m.group(1))
        if m := p.match("edit_graph", text):
            return self._start_editing(m.group(1))
        if p.match("undo", text):
            return self._undo_saved()
        if (m := p.match("change_steps", text)) and (reply := self._change_steps(m)) is not None:
            return reply
        if m := p.match("run_ig", text):
            return self._run_graph(m.group(1))
        common = self._common(text)
        if common is not None:
            return common
        return self._execute_primitive(text)

    def _confirm_learn(self, text: str) -> str:
        if self.p.match("confirm_pos", text):
            self.create_new_ig(self.ig_name)
            self._editing = False
            self._edits = []
            self.state = IMState.LEARN_WAITING
            return self.p.yes_learn
        if self.p.match("confirm_neg", text):
            self._reset()
            return self.p.no_learn
        return self.p.unclear_confirm

    def _learn_waiting(self, text: str) -> str:
        p = self.p
        if p.match("teaching_done", text):
            return self._finish_learning()
        if p.match("never_mind", text):
            name = self.ig_name
            self._reset()
            return p.reply("abandoned", name=name)
        if p.match("undo", text):
            return self._undo()
        if m := p.match("delete_step", text):
            return self._delete_step(int(m.group(1)))
        if m := p.match("insert_step", text):
            return self._insert_step(m.group("cmd"), int(m.group("n")))
        if (m := p.match("change_steps", text)) and (reply := self._change_steps(m)) is not None:
            return reply
        common = self._common(text)
        if common is not None:
            return common
        pending = self._understand_step(text)
        if isinstance(pending, str):
            return pending
        self.pt_q = pending
        self.state = IMState.CONFIRM_ADD
        return p.reply("confirm_new_primitive", cond=pending.cond, name=pending.name.rstrip("?"))

    def _confirm_add(self, text: str) -> str:
        pending = self.pt_q
        if self.p.match("confirm_pos", text):
            self.pt_q = None
            if pending.change is not None:
                return self._apply_change(pending.change)
            self._append(pending)
            self.state = IMState.LEARN_WAITING
            return self.p.new_primitive_confirmed_pos
        if self.p.match("confirm_neg", text):
            self.pt_q = None
            if pending.change is not None and pending.change.saved:
                self._reset()
                return self.p.no_learn
            self.state = IMState.LEARN_WAITING
            return self.p.new_primitive_confirmed_neg
        return self.p.unclear_confirm

    # --- shared handlers --------------------------------------------------------------------
    def _common(self, text: str) -> str | None:
        """Questions answered in WAITING and while learning."""
        p = self.p
        if p.match("what_can_you_do", text):
            return self.describe_library()
        if p.match("what_learned", text):
            names = self.store.names()
            if not names:
                return "I have not learned any graphs yet."
            return "I know these graphs: " + ", ".join(names) + "."
        if m := p.match("show_graph", text):
            return self._show(m.group(1))
        return None

    def _reset(self) -> None:
        self.state = IMState.WAITING
        self.ig_name = None
        self.pt_q = None
        self._editing = False
        self._edits = []

    _UNCLEAR = {IMState.WAITING: "unclear_waiting", IMState.CONFIRM_LEARN: "unclear_confirm",
                IMState.LEARN_WAITING: "unclear_learn", IMState.CONFIRM_ADD: "unclear_confirm"}

    def _unclear(self, text: str) -> str:
        return self.p.reply(self._UNCLEAR[self.state], text=text)

    def _graph_name(self, spoken: str) -> str:
        return normalize_graph_name(_strip_quotes(spoken.strip()).lower())

    def _ask_to_learn(self, spoken: str) -> str:
        try:
            name = self._graph_name(spoken)
        except GraphNameError as exc:
            return self.p.reply("bad_name", name=spoken, problem=exc)
        self.ig_name = name
        self.state = IMState.CONFIRM_LEARN
        return self.p.reply("build_new_graph", name=spoken.strip())

    def _find_graph(self, spoken: str) -> str | None:
        """The saved graph ``spoken`` names: exactly, else the one name close to it in words
        (speech drops and adds small words); None when there is none. Raises GraphNameError
        for a name that cannot be a graph's."""
        name = self._graph_name(spoken)
        if self.store.exists(name):
            return name
        words = name.split("_")
        scored = sorted(((difflib.SequenceMatcher(None, words, other.split("_")).ratio(), other)
                         for other in self.store.names()), reverse=True)
        if scored and scored[0][0] >= 0.8 and (len(scored) == 1 or scored[0][0] - scored[1][0] >= 0.1):
            return scored[0][1]
        return None

    def _start_editing(self, spoken: str) -> str:
        try:
            name = self._find_graph(spoken) or self._graph_name(spoken)
            graph = self.store.load(name)
        except TaigError as exc:
            return self.p.reply("exec_graph_fail", prim_id=spoken) + f" ({exc})"
        self.ig = graph
        self.ig_name = name
        self._editing = True
        self._edits = []
        self.state = IMState.LEARN_WAITING
        return self.p.reply("editing", name=name, steps=self.describe_graph(graph))

    # --- running ----------------------------------------------------------------------------
    def _run_graph(self, spoken: str) -> str:
        try:
            found = self._find_graph(spoken)
        except GraphNameError as exc:
            return self.p.reply("bad_name", name=spoken, problem=exc)
        if found is None:
            return self.p.reply("exec_graph_fail", prim_id=self._graph_name(spoken))
        name = found
        with self._running_lock:
            if self._running_name is not None:
                return self.p.reply("busy_running", name=self._running_name)
            self._running_name = name
        try:
            return self.runner.run(name)
        except TaigError as exc:
            return self.p.reply("exec_graph_fail", prim_id=name) + f" ({exc})"
        finally:
            with self._running_lock:
                self._running_name = None

    _RESULT_REPLIES: dict[Outcome, Callable[[BuilderPhrases, str, RunResult], str]] = {
        Outcome.COMPLETED: lambda p, name, r: p.reply("exec_graph_success", name=name,
                                                      outcome=r.outcome.value),
        Outcome.HALTED: lambda p, name, r: f"{name} was halted: {r.error}.",
        Outcome.CANCELLED: lambda p, name, r: f"I stopped running {name}.",
        Outcome.FAILED: lambda p, name, r: p.reply("exec_graph_fail", prim_id=name)
        + f" ({r.error})",
        Outcome.REJECTED: lambda p, name, r: p.reply("exec_graph_fail", prim_id=name)
        + f" (refused: {r.error})",
    }
    """The reply for each way a run can end (a table: a new outcome without one is a KeyError)."""

    def describe_result(self, name: str, result: RunResult) -> str:
        """The reply for a finished run."""
        return self._RESULT_REPLIES[result.outcome](self.p, name, result)

    def stop_direct_call(self, message: str = "stopped from dialogue") -> str | None:
        """Fire the cancel token of the primitive a turn is running now (one said in dialogue,
        such as "sleep 60"); the "Stopping ..." reply, or None when no such call runs.

        Thread-safe: a node that hears "stop" while the turn waits for its primitive calls this
        from the thread that heard it, as the turn cannot take the utterance before it ends.
        """
        with self._running_lock:
            direct = self._direct
        if direct is not None and direct[1].cancel(CANCELLED, message):
            return self.p.reply("stopping", name=direct[0])
        return None

    def _stop(self) -> str:
        stopping = self.stop_direct_call()
        if stopping is not None:
            return stopping
        with self._running_lock:
            name = self._running_name
        if self.runner.stop():
            return self.p.reply("stopping", name=name or "the graph")
        return self.p.nothing_running

    def _execute_primitive(self, text: str) -> str:
        prim = self._match_primitive(text, None)
        if prim is None:
            return self._unclear(text)
        args = self._parse_args(prim, text)
        desc = prim.describe(args)
        if not prim.accepts(len(args)):
            return self.p.reply("wrong_arguments", desc=desc, prim_id=prim.pid,
                                arity=prim.arity_text(), count=len(args))
        if prim.runs_graph:
            return self._run_graph(str(args[0])) if args else self.p.unclear_waiting
        token = CancelToken()
        try:
            value = self._call_primitive(prim, args, desc, token)
        except Exception as exc:  # noqa: BLE001 - reported to the speaker
            error = f"{type(exc).__name__}: {exc}"
            raised = self.p.reply("primitive_raised", desc=desc, error=error)
            if token.cancelled:  # stopped on request ("stop"): it ran, and did not fail by itself
                return raised
            return self.p.reply("exec_prim_fail", prim_id=prim.pid, desc=desc, error=error) + \
                " " + raised
        return self._PRIMITIVE_REPLIES[prim.kind](self.p, desc, value)

    _PRIMITIVE_REPLIES: dict[PrimitiveKind, Callable[[BuilderPhrases, str, Any], str]] = {
        PrimitiveKind.ACTION: lambda p, desc, value: p.reply("exec_prim_success", desc=desc),
        PrimitiveKind.CONDITION: lambda p, desc, value: p.reply(
            "exec_cond_result", desc=desc, result="yes" if value else "no"),
    }

    def _call_primitive(self, prim: Primitive, args: tuple[Any, ...], desc: str,
                        token: CancelToken) -> Any:
        """Call a primitive said in dialogue, as the executor would: with a cancel token that
        "stop" fires — passed as ``token=`` when the primitive declares it
        (``prim.takes_token``), and current (:func:`~taig_core.cancel.current_token`) for
        primitives that ask for it, such as a remote library's."""
        with self._running_lock:
            self._direct = (desc, token)
        current = set_current(token)
        try:
            if prim.takes_token:
                return prim.fn(self.memory, *args, token=token)
            return prim.fn(self.memory, *args)
        finally:
            reset_current(current)
            with self._running_lock:
                self._direct = None

    # --- understanding steps ----------------------------------------------------------------
    def _match_primitive(self, text: str, kind: PrimitiveKind | None) -> Primitive | None:
        if self.library is None:
            return None
        for prim in self.library.primitives():
            if kind is not None and prim.kind is not kind:
                continue
            try:
                if prim.matches(text):
                    return prim
            except Exception:  # noqa: BLE001 - a broken match function just does not match
                continue
        return None

    @staticmethod
    def _parse_args(prim: Primitive, text: str) -> tuple[Any, ...]:
        return tuple(_strip_quotes(a) for a in prim.parse_args(text))

    def _understand_step(self, text: str) -> _Pending | str:
        """The node ``text`` asks for, or the reply explaining why there is none: the blocks'
        own words first (registration order), then "run X", then the action primitives."""
        p = self.p
        for block in blocks():
            if block.words is None:
                continue
            for form in block.forms:
                words = block.words_for(form.name)
                if m := p.match(words.said, text, words.pattern):
                    return self._block_step(block, form, words, m)
        if m := p.match("run_ig", text):
            try:
                name = self._find_graph(m.group(1))
            except GraphNameError as exc:
                return p.reply("bad_name", name=m.group(1), problem=exc)
            if name is None:
                return p.reply("new_run_graph_not_exist",
                               location=self.store.path_for(self._graph_name(m.group(1))))
            run_pid = self.library.run_ig_name if self.library is not None else "run_ig"
            return _Pending(NodeType.ACTION, run_pid, (name,),
                            name=p.reply("confirm_add_run_graph_name", name=name))
        prim = self._match_primitive(text, PrimitiveKind.ACTION)
        if prim is None:
            return p.unclear_learn
        args = self._parse_args(prim, text)
        desc = prim.describe(args)
        if not prim.accepts(len(args)):
            return p.reply("wrong_arguments", desc=desc, prim_id=prim.pid,
                           arity=prim.arity_text(), count=len(args))
        return _Pending(NodeType.ACTION, prim.pid, args, name=self._step_words(desc))

    def _step_words(self, desc: str) -> str:
        """An action's description as the <name> of a confirmation: a question ("when is my
        meeting?") is not something to do, so it becomes "answer '...'"."""
        desc = desc.strip()
        if desc.endswith("?") or _QUESTION.match(desc):
            return self.p.reply("confirm_question", desc=desc.rstrip("?").strip())
        return desc

    def _block_step(self, block: type[Block], form: NodeForm, words: Words,
                    m: re.Match) -> _Pending | str:
        """The node of ``form`` said as ``m``: its primitive (group ``cmd``), negation (``neg``)
        and arguments, with the block's words for the confirmation."""
        p = self.p
        groups = m.groupdict()
        negate = form.negatable and bool(groups.get("neg"))
        pid, args, what = None, (), ""
        if form.takes_primitive:
            cmd = (groups.get("cmd") or "").strip()
            prim = self._match_primitive(cmd, form.primitive)
            if prim is None:
                kind = "a condition" if form.takes_condition else "an action"
                return f"I don't know {kind} called '{cmd}'. " + p.unclear_learn
            args = self._parse_args(prim, cmd)
            what = prim.describe(args)
            if not prim.accepts(len(args)):
                return p.reply("wrong_arguments", desc=what, prim_id=prim.pid,
                               arity=prim.arity_text(), count=len(args))
            pid = prim.pid
        elif form.carries_args:
            args = block.args_from_words(form.name, m)
        node_type = NodeType(form.name)
        try:
            node = Node(0, node_type, pid, args, negate)
        except (ValueError, TaigError) as exc:
            return f"I cannot add that: {exc}. " + p.unclear_learn
        template = p.text(words.confirm, words.confirm_words)
        if template is None:  # the block's own description stands for the confirmation
            return _Pending(node_type, pid, node.args, negate, cond=block.describe(node, what))
        cond = p.fill(template, {"not": p.cond_not if negate else "",
                                 "args": " ".join(str(a) for a in node.args)})
        return _Pending(node_type, pid, node.args, negate, cond=cond,
                        name=f"'{what}'" if form.takes_primitive else "")

    @staticmethod
    def _node(pending: _Pending, index: int) -> Node:
        return Node(index, pending.node_type, pending.pid, pending.args, pending.negate)

    def _append(self, pending: _Pending) -> None:
        node = self._node(pending, len(self.ig.nodes))
        self._record(self.p.reply("undone", n=len(self.ig.nodes) + 1, desc=self.describe_node(node)))
        self.ig.nodes.append(node)

    # --- editing ----------------------------------------------------------------------------
    def _record(self, reply: str) -> None:
        """Remember the graph as it is now, before an edit; ``reply`` is what undo will say."""
        self._edits.append(_Edit(list(self.ig.nodes), self.ig.halt_condition, reply))

    def _undo(self) -> str:
        if not self._edits:
            return self.p.nothing_to_undo
        edit = self._edits.pop()
        self.ig.nodes[:] = edit.nodes
        self.ig.halt_condition = edit.halt
        return edit.reply

    def _undo_saved(self) -> str:
        """Undo, in WAITING: put back the saved graph a bulk change changed last."""
        if not self._saved_edits:
            return self.p.nothing_to_undo
        name, old, reply = self._saved_edits.pop()
        self.store.save(name, old)
        if self.on_saved is not None:
            self.on_saved(name, old)
        return reply

    def _step_index(self, n: int) -> int | str:
        if not 1 <= n <= len(self.ig.nodes):
            return self.p.reply("no_such_step", n=n, name=self.ig_name, count=len(self.ig.nodes))
        return n - 1

    def _delete_step(self, n: int) -> str:
        index = self._step_index(n)
        if isinstance(index, str):
            return index
        desc = self.describe_node(self.ig.nodes[index])
        self._record(self.p.reply("undone_delete", n=n, desc=desc))
        self.ig.remove_node(index)
        return self.p.reply("step_deleted", n=n, desc=desc)

    def _insert_step(self, cmd: str, n: int) -> str:
        index = self._step_index(n)
        if isinstance(index, str):
            return index
        pending = self._understand_step(cmd)
        if isinstance(pending, str):
            return pending
        node = self._node(pending, index)
        self._record(self.p.reply("undone", n=n, desc=self.describe_node(node)))
        self.ig.insert_node(index, node)
        return self.p.reply("step_inserted", n=n, desc=pending.words)

    # --- bulk changes (§9.2) ----------------------------------------------------------------
    def _change_steps(self, m: re.Match) -> str | None:
        """"[in G,] change [every] <primitive> to <value>": ask to give every step of G that
        uses the primitive the new arguments. None when <primitive> names no primitive, so the
        utterance is understood as usual."""
        p = self.p
        target, value = m.group("target").strip(), m.group("value").strip()
        spoken_graph = m.groupdict().get("graph")
        if self.state is IMState.LEARN_WAITING:
            graph, name, saved = self.ig, self.ig_name, False
            if spoken_graph:
                try:
                    other = self._find_graph(spoken_graph) or self._graph_name(spoken_graph)
                except GraphNameError as exc:
                    return p.reply("bad_name", name=spoken_graph, problem=exc)
                if other != name:
                    return p.reply("change_other_graph", name=name, other=other)
        else:
            if not spoken_graph:
                return None if self._primitive_named(target, None) is None else \
                    p.change_which_graph
            try:
                name = self._find_graph(spoken_graph)
            except GraphNameError as exc:
                return p.reply("bad_name", name=spoken_graph, problem=exc)
            if name is None:
                return p.reply("exec_graph_fail", prim_id=self._graph_name(spoken_graph))
            graph, saved = self.store.load(name), True
        prim = self._primitive_named(target, graph)
        if prim is None:
            return None
        indices = [i for i, n in enumerate(graph.nodes) if n.pid == prim.pid]
        if not indices:
            return p.reply("nothing_to_change", name=name, target=target)
        new_args = self._new_args(prim, target, value, graph.nodes[indices[0]].args)
        if isinstance(new_args, str):
            return p.reply("cannot_change", target=target, value=value, problem=new_args)
        nodes, changes = list(graph.nodes), []
        for i in indices:
            old = graph.nodes[i]
            try:
                new = replace(old, args=new_args)
            except (ValueError, TaigError) as exc:
                return p.reply("cannot_change", target=target, value=value, problem=exc)
            if new.args != old.args:
                nodes[i] = new
                changes.append(f"step {i + 1} from {self.describe_node(old)} to "
                               f"{self.describe_node(new)}")
        if not changes:
            return p.reply("nothing_to_change", name=name, target=f"{target} in another way")
        steps = f"{len(changes)} step" + ("s" if len(changes) != 1 else "")
        self.pt_q = _Pending(None, change=_Change(name, graph.copy(), nodes, steps, saved))
        if saved:  # while it is confirmed, the graph being changed is the one shown
            self.ig, self.ig_name = graph, name
        self.state = IMState.CONFIRM_ADD
        return p.reply("confirm_change", name=name, changes="; ".join(changes))

    def _primitive_named(self, target: str, graph: Graph | None) -> Primitive | None:
        """The primitive ``target`` names: its id or human name (a plural too), else one that
        the graph uses and whose matchFn accepts ``target``."""
        if self.library is None:
            return None
        words = " ".join(target.lower().replace("_", " ").split())
        words = re.sub(r"^(?:the|a|an) ", "", words)
        used = {n.pid for n in graph.nodes} if graph is not None else set()
        prims = sorted(self.library.primitives(), key=lambda q: q.pid not in used)
        for prim in prims:
            names = {prim.pid.lower().replace("_", " "), prim.human_name.lower()}
            if words in names or words.removesuffix("s") in names or \
                    words.removesuffix("es") in names:
                return prim
        for prim in prims:
            if prim.pid in used:
                try:
                    if prim.matches(target):
                        return prim
                except Exception:  # noqa: BLE001 - a broken match function just does not match
                    continue
        return None

    def _new_args(self, prim: Primitive, target: str, value: str,
                  old: tuple[Any, ...]) -> tuple[Any, ...] | str:
        """The arguments ``value`` gives ``prim``: "have the <parameter> <value>" sets one
        argument; otherwise the primitive's own words ("rotate" + "90 degrees"); the reason
        as a string when neither works."""
        if m := self.p.match("change_param", value):
            param = m.group("param").strip().lower().replace(" ", "_")
            names = list(prim.param_names)
            if param in names:
                index = names.index(param)
            elif len(old) == 1 or prim.max_args == 1:
                index = 0
            else:
                return (f"'{prim.pid}' has no parameter called '{m.group('param')}' "
                        f"(it takes {', '.join(names) or 'no named parameters'})")
            args = list(old) + [""] * (index + 1 - len(old))
            args[index] = _strip_quotes(m.group("value").strip())
            return tuple(args)
        for said in (f"{target} {value}", f"{prim.pid.replace('_', ' ')} {value}",
                     f"{prim.human_name} {value}", value):
            try:
                if prim.matches(said):
                    args = self._parse_args(prim, said)
                    if prim.accepts(len(args)):
                        return args
            except Exception:  # noqa: BLE001 - a broken match function just does not match
                continue
        if prim.accepts(1) and not prim.accepts(0) and len(old) <= 1:
            return (_strip_quotes(value),)
        return f"'{prim.pid}' does not take '{value}' (say it as you would add the step)"

    def _apply_change(self, change: _Change) -> str:
        p = self.p
        undo = p.reply("undone_change", steps=change.steps, name=change.name)
        if not change.saved:
            self._record(undo)
            self.ig.nodes[:] = change.nodes
            self.state = IMState.LEARN_WAITING
            return p.reply("change_done", steps=change.steps, name=change.name)
        self._reset()
        graph = change.old.copy()
        graph.nodes[:] = change.nodes
        problems = validate(graph, self.library, self.store) if self.library is not None else []
        if problems:
            return p.reply("graph_invalid", name=change.name, problem=problems[0].message)
        self.store.save(change.name, graph)
        if self.on_saved is not None:
            self.on_saved(change.name, graph)
        self._saved_edits.append((change.name, change.old, undo))
        return p.reply("change_done", steps=change.steps, name=change.name)

    def _finish_learning(self) -> str:
        graph, name = self.ig, self.ig_name
        graph.name = name
        problems = validate(graph, self.library, self.store) if self.library is not None else []
        if problems:
            return self.p.reply("graph_invalid", name=name, problem=problems[0].message)
        self.store.save(name, graph)
        if self.on_saved is not None:
            self.on_saved(name, graph)
        self._reset()
        return self.p.reply("done_building_graph", name=name)

    # --- words ------------------------------------------------------------------------------
    def describe_node(self, node: Node) -> str:
        """A node in words, using the library's descriptions where it can (the wording of each
        node type is its block's: :meth:`taig_core.blocks.Block.describe`)."""
        desc = ""
        if node.pid is not None:
            prim = self.library.get(node.pid) if self.library is not None else None
            if prim is not None and prim.runs_graph:
                desc = f"run the graph {node.args[0]}" if node.args else "run the queued graph"
            elif prim is not None:
                desc = prim.describe(node.args)
            else:
                desc = node.pid + (f" {list(node.args)}" if node.args else "")
        return node_spec(node.type).block.describe(node, desc)

    def describe_graph(self, graph: Graph) -> str:
        """The whole graph read back as numbered steps."""
        if not graph.nodes:
            return "It has no steps yet."
        steps = "; ".join(f"step {i + 1}: {self.describe_node(n)}" for i, n in enumerate(graph.nodes))
        halt = ""
        if graph.halt_condition is not None:
            halt = f" It stops as soon as {self.describe_node(graph.halt_condition)}."
        end = "" if steps[-1:] in ".?!" else "."
        return f"It has {len(graph.nodes)} steps: {steps}{end}{halt}"

    def _show(self, spoken: str) -> str:
        try:
            name = self._find_graph(spoken) or self._graph_name(spoken)
            graph = self.store.load(name)
        except TaigError as exc:
            return f"I cannot show '{spoken}': {exc}"
        return f"{name}: {self.describe_graph(graph)}"

    def describe_library(self) -> str:
        """The primitives the agent knows, with names and descriptions."""
        if self.library is None:
            return "I have no primitive library."
        actions, conditions = [], []
        for prim in self.library.primitives():
            entry = f"{prim.human_name} ({prim.human_description})" if prim.human_description \
                else prim.human_name
            {PrimitiveKind.ACTION: actions, PrimitiveKind.CONDITION: conditions}[prim.kind].append(
                entry)
        text = "I can: " + "; ".join(actions) + "."
        if conditions:
            text += " I can check: " + "; ".join(conditions) + "."
        return text
