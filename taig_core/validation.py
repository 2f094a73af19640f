"""Check a graph against a library (and a graph store) before it runs.

:func:`validate` returns every problem, not the first: unbalanced blocks, unknown primitive ids,
an action used as a condition or the reverse, argument counts the primitive cannot take, a halt
condition that is not a condition, nested graphs missing from the store, and arguments beyond
what a message can carry (:mod:`taig_core.limits`: nesting, item counts, string and total
sizes) — so a graph that validates never fails later because one node's call cannot be sent —
and blocks nested deeper than :data:`~taig_core.limits.MAX_BLOCK_DEPTH`, which would overflow
the stack when the graph is bound, run or drawn.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .blocks import Role, node_spec
from .errors import GraphStructureError
from .library import PrimitiveLibraryLike
from .limits import MAX_BLOCK_DEPTH, args_problem
from .model import CompiledGraph, Graph, Node, compile_graph
from .primitives import PrimitiveKind


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a graph; ``node_index`` is None for graph-level problems."""

    code: str
    message: str
    node_index: int | None = None

    def __str__(self) -> str:
        return self.message


_ARTICLE = {PrimitiveKind.ACTION: "an action", PrimitiveKind.CONDITION: "a condition"}


def _where(node: Node, index: int | None) -> str:
    return "halt condition" if index is None else f"node {index} ({node.type.value})"


def validate(graph: Graph, library: PrimitiveLibraryLike, store: Any = None, *,
             compiled: CompiledGraph | None = None) -> list[Problem]:
    """Every reason ``graph`` cannot run with ``library`` (empty when it can).

    ``compiled`` is the graph's compiled structure when the caller has it already (an executor
    preparing the graph): its blocks are then known to balance and are not compiled again.
    """
    problems: list[Problem] = []
    if compiled is None:
        try:
            compile_graph(graph)
        except GraphStructureError as exc:
            problems.append(Problem("structure", str(exc), exc.index))
    too_deep = nesting_problem(graph)
    if too_deep is not None:
        problems.append(too_deep)
    checks: list[tuple[Node, int | None]] = list(enumerate(graph.nodes))  # type: ignore[arg-type]
    if graph.halt_condition is not None:
        checks.append((None, graph.halt_condition))  # type: ignore[arg-type]
    forms: dict[Any, Any] = {}  # node type -> its form, looked up once per type
    get = library.get
    for index, node in checks:
        form = forms.get(node.type)
        if form is None:
            form = forms[node.type] = node_spec(node.type).form
        if not form.takes_primitive:
            continue
        too_big = args_problem(node.args)
        if too_big is not None:
            problems.append(Problem(
                "limits", f"{_where(node, index)}: arguments {too_big}, beyond what a message "
                "can carry", index))
        prim = get(node.pid)
        if prim is None:
            problems.append(Problem(
                "unknown_pid", f"{_where(node, index)}: unknown primitive '{node.pid}' in "
                f"library {library.library_name()}", index))
            continue
        wants = PrimitiveKind.CONDITION if (index is None or form.takes_condition) \
            else PrimitiveKind.ACTION
        if prim.kind is not wants:
            problems.append(Problem(
                "wrong_kind",
                f"{_where(node, index)}: '{node.pid}' is {_ARTICLE[prim.kind]} primitive, used "
                f"as {_ARTICLE[wants]}", index))
        if not prim.accepts(len(node.args)):
            problems.append(Problem(
                "arity",
                f"{_where(node, index)}: '{node.pid}' takes {prim.arity_text()} argument(s), "
                f"given {len(node.args)} {list(node.args)!r}",
                index))
        if prim.runs_graph and node.args and store is not None:
            problem = _child_problem(node, index, store)
            if problem is not None:
                problems.append(problem)
    return problems


def nesting_problem(graph: Graph, limit: int = MAX_BLOCK_DEPTH) -> Problem | None:
    """The node where ``graph``'s blocks first nest deeper than ``limit`` levels, or None.

    One pass over the flat node list (no recursion, so any depth is measured); balance is the
    compiler's concern, so a stray closing node only lowers the count.
    """
    depth = 0
    roles: dict[Any, Role] = {}
    for index, node in enumerate(graph.nodes):
        role = roles.get(node.type)
        if role is None:
            role = roles[node.type] = node_spec(node.type).form.role
        if role is Role.OPEN:
            depth += 1
            if depth > limit:
                return Problem("nesting", f"{_where(node, index)}: blocks nested deeper than "
                               f"{limit} levels, too deep to run or draw", index)
        elif role is Role.CLOSE and depth > 0:
            depth -= 1
    return None


def _child_problem(node: Node, index: int | None, store: Any) -> Problem | None:
    """Why the nested graph a ``run_ig`` node names cannot be found in ``store``, or None."""
    child = node.args[0]
    try:
        exists = store.exists(str(child))
    except Exception as exc:  # noqa: BLE001 - a bad name is a problem to report
        return Problem("child_graph", f"{_where(node, index)}: graph name {child!r}: {exc}", index)
    if exists:
        return None
    return Problem("child_graph", f"{_where(node, index)}: nested graph '{child}' is not in the "
                   f"graph store {getattr(store, 'directory', '')}".rstrip(), index)
