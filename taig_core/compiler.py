"""Compile a flat node list into a block structure, once, before anything runs.

:func:`compile_nodes` knows nodes and blocks only; :func:`taig_core.model.compile_graph` and
``Graph.compile()`` wrap its result with the graph it came from.

The structure is a tree of blocks (:mod:`taig_core.blocks`): a :class:`Sequence` of steps, each
step a registered block — ``ActionBlock``, ``IfBlock`` (condition, then-branch, optional
else-branch), ``WhileBlock`` (condition, body) or a plug-in kind. The compiler is generic: each
node's registered form says whether it is a leaf, opens a block, splits one (ELSE) or closes one,
and the block's own compile rule accepts or rejects it. Unbalanced or misplaced nodes raise
:class:`~taig_core.errors.GraphStructureError` with the node index and what was expected there.
"""
from __future__ import annotations

from collections.abc import Iterable

from .blocks import (
    ActionBlock,
    Block,
    IfBlock,
    Node,
    Role,
    Sequence,
    WhileBlock,
    expected_step,
    node_spec,
)
from .errors import GraphStructureError

Action = ActionBlock  # the names these classes had before the block registry
Step = Block


def compile_nodes(nodes: Iterable[Node]) -> Sequence:
    """The block tree of a node list (its root sequence), or :class:`GraphStructureError`."""
    root = Sequence()
    # Each frame: (opening node index, open block or None for the root, current sequence).
    stack: list[tuple[int, Block | None, Sequence]] = [(-1, None, root)]
    for index, node in enumerate(nodes):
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
    return root


def _expected(block: Block | None) -> str:
    return expected_step() if block is None else block.expected()


__all__ = ["Action", "ActionBlock", "IfBlock", "Sequence", "Step", "WhileBlock", "compile_nodes"]
