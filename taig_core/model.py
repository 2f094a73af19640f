"""The graph model: the thesis's node tuple ``<id, type, pid, args, negate>`` and the Graph.

A :class:`Graph` is a flat node list (exactly what is saved to disk) plus an optional halt
condition. The builder methods keep the thesis's names (``add_action``, ``add_if``, ``add_loop``,
``set_halt_condition`` ...). The list is turned into a block structure by
:func:`taig_core.compiler.compile_graph`; that is where unbalanced blocks are rejected.
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from .blocks import NodeType, node_spec


@dataclass(frozen=True)
class Node:
    """One node: ``<id, type, pid, args, negate>`` (thesis Eq. 3.3).

    ``negate`` only has meaning on IF and WHILE nodes (and on a halt condition); it is kept
    False on every other node.
    """

    id: int
    type: NodeType
    pid: str | None = None
    args: tuple[Any, ...] = ()
    negate: bool = False

    def __post_init__(self) -> None:
        try:
            kind = NodeType(self.type)
        except ValueError:
            node_spec(str(self.type))  # raises UnknownNodeType, naming the known types
            raise
        object.__setattr__(self, "type", kind)
        object.__setattr__(self, "args", tuple(self.args))
        spec = node_spec(kind)
        form = spec.form
        if form.takes_primitive and not self.pid:
            raise ValueError(f"a {kind.value} node needs a primitive id")
        if not form.takes_primitive and self.pid is not None:
            raise ValueError(f"a {kind.value} node takes no primitive")
        if not form.carries_args and self.args:
            raise ValueError(f"a {kind.value} node takes no arguments")
        if self.negate and not form.negatable:
            object.__setattr__(self, "negate", False)
        spec.block.check_node(self)

    def describe(self) -> str:
        """A one-line human-readable form, e.g. ``WHILE NOT less ['count', 1]``."""
        head = "" if self.type is NodeType.ACTION else self.type.value.replace("_", " ")
        neg = "NOT " if self.negate else ""
        args = f" {list(self.args)}" if self.args else ""
        text = f"{head} {neg}{self.pid or ''}".strip() if self.pid else head
        return f"{text}{args}".strip()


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

    def compile(self):
        """Compile the node list into blocks (see :func:`taig_core.compiler.compile_graph`)."""
        from .compiler import compile_graph

        return compile_graph(self)

    def copy(self) -> Graph:
        """A shallow copy with its own node list."""
        return Graph(self.name, list(self.nodes), self.halt_condition, self.description)

    def __len__(self) -> int:
        return len(self.nodes)

    def same_structure(self, other: Graph) -> bool:
        """True when both graphs have the same nodes and halt condition (names may differ)."""
        return self.nodes == other.nodes and self.halt_condition == other.halt_condition
