"""Compile a flat node list into a block structure, once, before anything runs.

The structure is a tree of blocks (:mod:`taig_core.blocks`): a :class:`Sequence` of steps, each
step a registered block — ``ActionBlock``, ``IfBlock`` (condition, then-branch, optional
else-branch), ``WhileBlock`` (condition, body) or a plug-in kind. The compiler is generic: each
node's registered form says whether it is a leaf, opens a block, splits one (ELSE) or closes one,
and the block's own compile rule accepts or rejects it. Unbalanced or misplaced nodes raise
:class:`~taig_core.errors.GraphStructureError` with the node index and what was expected there.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .blocks import (
    ActionBlock,
    Block,
    IfBlock,
    Role,
    Sequence,
    WhileBlock,
    expected_step,
    node_spec,
)
from .errors import GraphStructureError
from .model import Graph

Action = ActionBlock  # the names these classes had before the block registry
Step = Block


@dataclass
class CompiledGraph:
    """A graph's block structure; ``graph`` is the source it was compiled from.

    ``library`` is the library whose functions the blocks are bound to (None until an executor
    prepares it); an executor over another library prepares the graph again rather than run it.
    """

    graph: Graph
    root: Sequence
    library: Any = None


def compile_graph(graph: Graph) -> CompiledGraph:
    """Compile ``graph`` into blocks or raise :class:`GraphStructureError`."""
    root = Sequence()
    # Each frame: (opening node index, open block or None for the root, current sequence).
    stack: list[tuple[int, Block | None, Sequence]] = [(-1, None, root)]
    for index, node in enumerate(graph.nodes):
        opened, block, current = stack[-1]
        spec = node_spec(node.type)
        role, cls = spec.form.role, spec.block
        if role is Role.LEAF:
            current.steps.append(cls(node))
        elif role is Role.OPEN:
            new = cls(node)
            current.steps.append(new)
            stack.append((index, new, new.open()))
        elif type(block) is not cls:  # a MIDDLE or CLOSE outside its own block
            raise GraphStructureError(index, _expected(block),
                                      f"{node.type.value} without an open {cls.opener().name}")
        elif role is Role.MIDDLE:
            stack[-1] = (opened, block, block.middle(node, index))
        elif role is Role.CLOSE:
            block.close(node, index)
            stack.pop()
        else:  # pragma: no cover - Role is closed and register_block checks every form
            raise GraphStructureError(index, "a known node role", f"{role!r}")
    if len(stack) > 1:
        opened, block, _ = stack[-1]
        raise GraphStructureError(
            None, _expected(block), f"block opened at node {opened} is never closed"
        )
    return CompiledGraph(graph, root)


def _expected(block: Block | None) -> str:
    return expected_step() if block is None else block.expected()


__all__ = ["Action", "ActionBlock", "CompiledGraph", "IfBlock", "Sequence", "Step", "WhileBlock",
           "compile_graph"]
