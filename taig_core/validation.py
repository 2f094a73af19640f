"""Check a graph against a library (and a graph store) before it runs.

:func:`validate` returns every problem, not the first: unbalanced blocks, unknown primitive ids,
an action used as a condition or the reverse, argument counts the primitive cannot take, a halt
condition that is not a condition, nested graphs missing from the store, and arguments beyond
what a message can carry (:mod:`taig_core.limits`: nesting, item counts, string and total
sizes) — so a graph that validates never fails later because one node's call cannot be sent.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .compiler import compile_graph
from .errors import GraphStructureError
from .library import PrimitiveLibraryLike
from .limits import args_problem
from .model import Graph, Node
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


def validate(graph: Graph, library: PrimitiveLibraryLike, store: Any = None) -> list[Problem]:
    """Every reason ``graph`` cannot run with ``library`` (empty when it can)."""
    problems: list[Problem] = []
    try:
        compile_graph(graph)
    except GraphStructureError as exc:
        problems.append(Problem("structure", str(exc), exc.index))
    checks: list[tuple[Node, int | None]] = [(n, i) for i, n in enumerate(graph.nodes)]
    if graph.halt_condition is not None:
        checks.append((graph.halt_condition, None))
    for node, index in checks:
        if not node.type.takes_primitive:
            continue
        where = _where(node, index)
        too_big = args_problem(node.args)
        if too_big is not None:
            problems.append(Problem(
                "limits", f"{where}: arguments {too_big}, beyond what a message can carry",
                index))
        prim = library.get(node.pid)
        if prim is None:
            problems.append(Problem(
                "unknown_pid",
                f"{where}: unknown primitive '{node.pid}' in library {library.library_name()}",
                index))
            continue
        wants = PrimitiveKind.CONDITION if (index is None or node.type.takes_condition) \
            else PrimitiveKind.ACTION
        if prim.kind is not wants:
            problems.append(Problem(
                "wrong_kind",
                f"{where}: '{node.pid}' is {_ARTICLE[prim.kind]} primitive, used as "
                f"{_ARTICLE[wants]}", index))
        if not prim.accepts(len(node.args)):
            problems.append(Problem(
                "arity",
                f"{where}: '{node.pid}' takes {prim.arity_text()} argument(s), given "
                f"{len(node.args)} {list(node.args)!r}",
                index))
        if prim.runs_graph and node.args and store is not None:
            child = node.args[0]
            try:
                exists = store.exists(str(child))
            except Exception as exc:  # noqa: BLE001 - a bad name is a problem to report
                problems.append(Problem("child_graph", f"{where}: graph name {child!r}: {exc}",
                                        index))
                continue
            if not exists:
                problems.append(Problem(
                    "child_graph", f"{where}: nested graph '{child}' is not in the graph store "
                    f"{getattr(store, 'directory', '')}".rstrip(), index))
    return problems

