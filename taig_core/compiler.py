"""Compile a flat node list into a block structure, once, before anything runs.

The structure is a tree of three block kinds — a :class:`Sequence` of steps, where a step is an
:class:`Action`, an :class:`IfBlock` (condition, then-branch, optional else-branch) or a
:class:`WhileBlock` (condition, body). Unbalanced or misplaced IF/ELSE/END_IF/WHILE/END_WHILE
nodes raise :class:`~taig_core.errors.GraphStructureError` with the node index and what was
expected there.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Union

from .errors import GraphStructureError
from .model import Graph, Node, NodeType


@dataclass
class Action:
    """An action step. ``fn``, ``token_kw`` and ``nested`` are bound by the executor."""

    node: Node
    fn: Any = None
    nested: bool = False
    token_kw: bool = False


@dataclass
class IfBlock:
    """``IF cond`` then-branch ``[ELSE`` else-branch``] END_IF``."""

    node: Node
    then: Sequence
    orelse: Sequence | None = None
    fn: Any = None
    token_kw: bool = False


@dataclass
class WhileBlock:
    """``WHILE cond`` body ``END_WHILE``; ``body.steps`` may be empty (a polling wait)."""

    node: Node
    body: Sequence
    fn: Any = None
    token_kw: bool = False


Step = Union[Action, IfBlock, WhileBlock]


@dataclass
class Sequence:
    """Steps run one after the other."""

    steps: list[Step] = field(default_factory=list)


@dataclass
class CompiledGraph:
    """A graph's block structure; ``graph`` is the source it was compiled from."""

    graph: Graph
    root: Sequence


def compile_graph(graph: Graph) -> CompiledGraph:
    """Compile ``graph`` into blocks or raise :class:`GraphStructureError`."""
    root = Sequence()
    # Each frame: (opening node index, block or None for the root, current sequence).
    stack: list[tuple[int, IfBlock | WhileBlock | None, Sequence]] = [(-1, None, root)]
    for index, node in enumerate(graph.nodes):
        _, block, current = stack[-1]
        kind = node.type
        if kind is NodeType.ACTION:
            current.steps.append(Action(node))
        elif kind is NodeType.IF:
            new = IfBlock(node, Sequence())
            current.steps.append(new)
            stack.append((index, new, new.then))
        elif kind is NodeType.WHILE:
            new_w = WhileBlock(node, Sequence())
            current.steps.append(new_w)
            stack.append((index, new_w, new_w.body))
        elif kind is NodeType.ELSE:
            if not isinstance(block, IfBlock):
                raise GraphStructureError(index, _expected_close(block), "ELSE without an open IF")
            if block.orelse is not None:
                raise GraphStructureError(index, "END_IF", "second ELSE in the same IF")
            block.orelse = Sequence()
            opened = stack.pop()[0]
            stack.append((opened, block, block.orelse))
        elif kind is NodeType.END_IF:
            if not isinstance(block, IfBlock):
                raise GraphStructureError(index, _expected_close(block), "END_IF without an open IF")
            stack.pop()
        elif kind is NodeType.END_WHILE:
            if not isinstance(block, WhileBlock):
                raise GraphStructureError(
                    index, _expected_close(block), "END_WHILE without an open WHILE"
                )
            stack.pop()
        else:  # pragma: no cover - NodeType is closed
            raise GraphStructureError(index, "a known node type", str(kind))
    if len(stack) > 1:
        opened, block, _ = stack[-1]
        raise GraphStructureError(
            None, _expected_close(block), f"block opened at node {opened} is never closed"
        )
    return CompiledGraph(graph, root)


def _expected_close(block: IfBlock | WhileBlock | None) -> str:
    if isinstance(block, IfBlock):
        return "ELSE or END_IF" if block.orelse is None else "END_IF"
    if isinstance(block, WhileBlock):
        return "END_WHILE"
    return "an ACTION, IF or WHILE node"
