"""The Interactive Manager: builds, runs and edits graphs from dialogue (thesis §5.1.2).

A state machine (Figure 5.1) over four states, driven by :class:`BuilderPhrases`:

* WAITING — "run X" runs a saved graph; "I will teach you to X" asks to learn X; anything else
  is matched against the library's primitives (in library order) and executed.
* CONFIRM_LEARN — yes starts learning, no goes back to WAITING.
* LEARN_WAITING — "done learning" validates and saves the graph (atomically, in ``ig_dir``);
  "if ...", "while ...", "else", "end if", "end loop", "run X" (only if X exists) and primitives
  are queued for confirmation.
* CONFIRM_ADD — yes adds the queued node, no drops it.

Beyond the thesis: "what can you do", "what have you learned", "show me X", "undo", "never mind",
"I will change X" with "delete step N" / "insert <step> before step N", and "stop", which halts
a graph started from dialogue even while :meth:`parse_input_text` is busy running it in another
thread. :meth:`parse_input_text` never raises: every problem becomes a reply, and a primitive that
raises leaves the state unchanged.

Graphs are run through a :class:`GraphRunner`; the default runs them here with the core executor,
and taig_ros substitutes one that asks an executor node to run them.
"""
from __future__ import annotations

import enum
import os
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from .blocks import node_spec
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
class _Pending:
    """A node queued for confirmation (the thesis's PT_Q)."""

    node_type: NodeType
    pid: str | None = None
    args: tuple[Any, ...] = ()
    negate: bool = False
    words: str = ""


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
        common = self._common(text)
        if common is not None:
            return common
        pending = self._understand_step(text)
        if isinstance(pending, str):
            return pending
        self.pt_q = pending
        self.state = IMState.CONFIRM_ADD
        return p.reply("confirm_new_primitive", cond="", name=pending.words.rstrip("?"))

    def _confirm_add(self, text: str) -> str:
        if self.p.match("confirm_pos", text):
            pending = self.pt_q
            self._append(pending)
            self.pt_q = None
            self.state = IMState.LEARN_WAITING
            return self.p.new_primitive_confirmed_pos
        if self.p.match("confirm_neg", text):
            self.pt_q = None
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

    def _start_editing(self, spoken: str) -> str:
        try:
            name = self._graph_name(spoken)
            graph = self.store.load(name)
        except TaigError as exc:
            return self.p.reply("exec_graph_fail", prim_id=spoken) + f" ({exc})"
        self.ig = graph
        self.ig_name = name
        self._editing = True
        self.state = IMState.LEARN_WAITING
        return self.p.reply("editing", name=name, steps=self.describe_graph(graph))

    # --- running ----------------------------------------------------------------------------
    def _run_graph(self, spoken: str) -> str:
        try:
            name = self._graph_name(spoken)
        except GraphNameError as exc:
            return self.p.reply("bad_name", name=spoken, problem=exc)
        if not self.store.exists(name):
            return self.p.reply("exec_graph_fail", prim_id=name)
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
        try:
            value = self._call_primitive(prim, args, desc)
        except Exception as exc:  # noqa: BLE001 - reported to the speaker
            return self.p.reply("primitive_raised", desc=desc, error=f"{type(exc).__name__}: {exc}")
        return self._PRIMITIVE_REPLIES[prim.kind](self.p, desc, value)

    _PRIMITIVE_REPLIES: dict[PrimitiveKind, Callable[[BuilderPhrases, str, Any], str]] = {
        PrimitiveKind.ACTION: lambda p, desc, value: p.reply("exec_prim_success", desc=desc),
        PrimitiveKind.CONDITION: lambda p, desc, value: p.reply(
            "exec_cond_result", desc=desc, result="yes" if value else "no"),
    }

    def _call_primitive(self, prim: Primitive, args: tuple[Any, ...], desc: str) -> Any:
        """Call a primitive said in dialogue, as the executor would: with a cancel token that
        "stop" fires — passed as ``token=`` when the primitive declares it
        (``prim.takes_token``), and current (:func:`~taig_core.cancel.current_token`) for
        primitives that ask for it, such as a remote library's."""
        token = CancelToken()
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
        """The node ``text`` asks for, or the reply explaining why there is none."""
        p = self.p
        for phrase, node_type, words in (("h_while_cond", NodeType.WHILE, "start a while loop"),
                                         ("h_if_cond", NodeType.IF, "start an IF condition")):
            if m := p.match(phrase, text):
                cmd = m.group("cmd")
                prim = self._match_primitive(cmd, PrimitiveKind.CONDITION)
                if prim is None:
                    return (f"I don't know a condition called '{cmd}'. "
                            + p.unclear_learn)
                args = self._parse_args(prim, cmd)
                negate = bool(m.group("neg"))
                desc = prim.describe(args)
                if not prim.accepts(len(args)):
                    return p.reply("wrong_arguments", desc=desc, prim_id=prim.pid,
                                   arity=prim.arity_text(), count=len(args))
                label = "negated condition" if negate else "condition"
                return _Pending(node_type, prim.pid, args, negate, f"{words} with {label} '{desc}'")
        if p.match("h_else", text):
            return _Pending(NodeType.ELSE, words="add an ELSE clause to the IF condition")
        if p.match("h_end_if", text):
            return _Pending(NodeType.END_IF, words="end the IF condition")
        if p.match("h_end_loop", text):
            return _Pending(NodeType.END_WHILE, words="end the loop")
        if m := p.match("run_ig", text):
            try:
                name = self._graph_name(m.group(1))
            except GraphNameError as exc:
                return p.reply("bad_name", name=m.group(1), problem=exc)
            if not self.store.exists(name):
                return p.reply("new_run_graph_not_exist",
                               location=self.store.path_for(name))
            run_pid = self.library.run_ig_name if self.library is not None else "run_ig"
            return _Pending(NodeType.ACTION, run_pid, (name,),
                            words=p.reply("confirm_add_run_graph_name", name=name))
        prim = self._match_primitive(text, PrimitiveKind.ACTION)
        if prim is None:
            return p.unclear_learn
        args = self._parse_args(prim, text)
        desc = prim.describe(args)
        if not prim.accepts(len(args)):
            return p.reply("wrong_arguments", desc=desc, prim_id=prim.pid,
                           arity=prim.arity_text(), count=len(args))
        return _Pending(NodeType.ACTION, prim.pid, args, words=desc)

    @staticmethod
    def _node(pending: _Pending, index: int) -> Node:
        return Node(index, pending.node_type, pending.pid, pending.args, pending.negate)

    def _append(self, pending: _Pending) -> None:
        self.ig.nodes.append(self._node(pending, len(self.ig.nodes)))

    # --- editing ----------------------------------------------------------------------------
    def _undo(self) -> str:
        if not self.ig.nodes:
            return self.p.nothing_to_undo
        n = len(self.ig.nodes)
        node = self.ig.remove_node(n - 1)
        return self.p.reply("undone", n=n, desc=self.describe_node(node))

    def _step_index(self, n: int) -> int | str:
        if not 1 <= n <= len(self.ig.nodes):
            return self.p.reply("no_such_step", n=n, name=self.ig_name, count=len(self.ig.nodes))
        return n - 1

    def _delete_step(self, n: int) -> str:
        index = self._step_index(n)
        if isinstance(index, str):
            return index
        node = self.ig.remove_node(index)
        return self.p.reply("step_deleted", n=n, desc=self.describe_node(node))

    def _insert_step(self, cmd: str, n: int) -> str:
        index = self._step_index(n)
        if isinstance(index, str):
            return index
        pending = self._understand_step(cmd)
        if isinstance(pending, str):
            return pending
        self.ig.insert_node(index, self._node(pending, index))
        return self.p.reply("step_inserted", n=n, desc=pending.words)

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
        return f"It has {len(graph.nodes)} steps: {steps}.{halt}"

    def _show(self, spoken: str) -> str:
        try:
            name = self._graph_name(spoken)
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
