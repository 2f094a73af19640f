"""The Graph of thesis nodes ``<id, type, pid, args, negate>`` and its compiled form.

A :class:`Graph` is a flat node list (exactly what is saved to disk) plus an optional halt
condition. The builder methods keep the thesis's names (``add_action``, ``add_if``, ``add_loop``,
``set_halt_condition`` ...). :func:`compile_graph` turns the list into a block structure
(:mod:`taig_core.compiler`); that is where unbalanced blocks are rejected. :class:`Node` is
defined with the block registry (:mod:`taig_core.blocks`) whose rules it checks, and is
importable from here as before.
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from .blocks import Node, NodeType
from .blocks import Sequence as BlockSequence
from .compiler import compile_nodes


def _args(args: Iterable[Any] | None) -> tuple[Any, ...]:
    if args is None:
        return ()
    if isinstance(args, (str, bytes)):
        raise TypeError("args must be a list of arguments, not a single string")
    return tuple(args)


@dataclass
class Graph:
    """A Transferable Augmented Instruction Graph: a node list and an optional halt condition."""

    name: str | None = None
    nodes: list[Node] = field(default_factory=list)
    halt_condition: Node | None = None
    description: str = ""

    # --- thesis builder API -------------------------------------------------------------
    def _append(self, type_: NodeType | str, pid: str | None = None, args=None, negate=False) -> Node:
        node = Node(len(self.nodes), type_, pid, _args(args), bool(negate))
        self.nodes.append(node)
        return node

    def add_node(self, type_: NodeType | str, pid: str | None = None,
                 args: Sequence[Any] | None = None, negation: bool = False) -> Node:
        """Append a node of any registered type (e.g. a plug-in block's ``"REPEAT"``)."""
        return self._append(type_, pid, args, negation)

    def add_action(self, pid: str, args: Sequence[Any] | None = None) -> Node:
        """Append an action node running primitive ``pid`` with ``args``."""
        return self._append(NodeType.ACTION, pid, args)

    def add_if(self, pid: str, args: Sequence[Any] | None = None, negation: bool = False) -> Node:
        """Open an IF block on condition ``pid`` (negated when ``negation``)."""
        return self._append(NodeType.IF, pid, args, negation)

    def add_else(self) -> Node:
        """Start the ELSE branch of the innermost open IF."""
        return self._append(NodeType.ELSE)

    def add_end_if(self) -> Node:
        """Close the innermost open IF block."""
        return self._append(NodeType.END_IF)

    def add_loop(self, pid: str, args: Sequence[Any] | None = None, negation: bool = False) -> Node:
        """Open a WHILE block that repeats while ``pid`` (xor ``negation``) holds."""
        return self._append(NodeType.WHILE, pid, args, negation)

    add_while = add_loop

    def add_end_loop(self) -> Node:
        """Close the innermost open WHILE block."""
        return self._append(NodeType.END_WHILE)

    add_end_while = add_end_loop

    def set_halt_condition(
        self, pid: str, args: Sequence[Any] | None = None, negation: bool = False
    ) -> Node:
        """Set the condition checked before every node; when it holds the graph stops at once."""
        self.halt_condition = Node(-1, NodeType.IF, pid, _args(args), bool(negation))
        return self.halt_condition

    def clear_halt_condition(self) -> None:
        """Remove the halt condition."""
        self.halt_condition = None

    # --- editing ------------------------------------------------------------------------
    def renumbered(self) -> Graph:
        """A copy whose node ids are 0..n-1 in list order."""
        nodes = [replace(n, id=i) for i, n in enumerate(self.nodes)]
        return Graph(self.name, nodes, self.halt_condition, self.description)

    def remove_node(self, index: int) -> Node:
        """Remove and return the node at ``index``; ids are renumbered."""
        node = self.nodes.pop(index)
        self.nodes[:] = self.renumbered().nodes
        return node

    def insert_node(self, index: int, node: Node) -> None:
        """Insert ``node`` before position ``index``; ids are renumbered."""
        self.nodes.insert(index, node)
        self.nodes[:] = self.renumbered().nodes

    def compile(self) -> CompiledGraph:
        """Compile the node list into blocks (see :func:`compile_graph`)."""
        return compile_graph(self)

    def copy(self) -> Graph:
        """A shallow copy with its own node list."""
        return Graph(self.name, list(self.nodes), self.halt_condition, self.description)

    def __len__(self) -> int:
        return len(self.nodes)

    def same_structure(self, other: Graph) -> bool:
        """True when both graphs have the same nodes and halt condition (names may differ)."""
        return self.nodes == other.nodes and self.halt_condition == other.halt_condition


@dataclass
class CompiledGraph:
    """A graph's block structure; ``graph`` is the source it was compiled from.

    ``library`` is the library whose functions the blocks are bound to (None until an executor
    prepares it); an executor over another library prepares the graph again rather than run it.
    """

    graph: Graph
    root: BlockSequence
    library: Any = None


def compile_graph(graph: Graph) -> CompiledGraph:
    """Compile ``graph`` into blocks or raise :class:`~taig_core.errors.GraphStructureError`."""
    return CompiledGraph(graph, compile_nodes(graph.nodes))


__all__ = ["CompiledGraph", "Graph", "Node", "NodeType", "compile_graph"]
