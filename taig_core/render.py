"""Pictures of graphs: Graphviz DOT text, and SVG/PNG through the ``dot`` program.

The drawing reads like the thesis's Figures 3.1 and 4.1b: actions are boxes, conditions are
diamonds (negated ones say NOT and are drawn dashed), branches are labelled true/false, loops
draw their back edge, and each IF/WHILE block sits in a cluster so nesting is visible. Each block
draws itself (:meth:`taig_core.blocks.Block.render`) with the small API of :class:`_DotWriter`.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .blocks import Sequence, node_spec
from .errors import TaigError
from .formats import atomic_write_text
from .library import PrimitiveLibraryLike
from .model import Graph, Node, compile_graph


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


class _DotWriter:
    def __init__(self, graph: Graph, library: PrimitiveLibraryLike | None) -> None:
        self.graph = graph
        self.library = library
        self.lines: list[str] = []
        self.edges: list[str] = []
        self.cluster_count = 0

    def label(self, node: Node) -> str:
        text = node.pid or ""
        prim = self.library.get(node.pid) if self.library is not None and node.pid else None
        if prim is not None and prim.human_name and prim.human_name != node.pid:
            text = f"{prim.human_name}\n({node.pid})"
        if node.args:
            args = ", ".join(repr(a) if not isinstance(a, str) else a for a in node.args)
            if len(args) > 40:
                args = args[:37] + "..."
            text += f"\n[{args}]"
        head = node_spec(node.type).form.listing_word  # "" for ACTION: its label is the call
        if head:
            text = ("NOT " if node.negate else "") + text
            text = f"{head} {text}".strip()
        return f"{node.id}: {text}"

    _SHAPES = {"action": ("box", "rounded,filled", "#e8f5e9"),
               "condition": ("diamond", "filled", "#fde9c9"),
               "block": ("hexagon", "filled", "#ede7f6")}

    def emit_node(self, node: Node, shape: str = "action", colour: str | None = None) -> str:
        """Draw ``node`` as an 'action' box, a 'condition' diamond (dashed when negated) or a
        'block' hexagon (a block's own node, e.g. REPEAT); returns its DOT name."""
        if shape not in self._SHAPES:
            raise TaigError(f"unknown DOT node shape {shape!r} (one of {sorted(self._SHAPES)})")
        name = f"n{node.id}"
        dot_shape, style, default = self._SHAPES[shape]
        if node.negate:
            style += ",dashed"
        self.lines.append(f"  {name} [label={_quote(self.label(node))}, shape={dot_shape}, "
                          f"style=\"{style}\", fillcolor=\"{colour or default}\"];")
        return name

    @contextmanager
    def cluster(self, label: str, colour: str) -> Iterator[None]:
        """Draw what is emitted inside the ``with`` in a dashed, labelled cluster."""
        self.cluster_count += 1
        self.lines.append(f"  subgraph cluster_{self.cluster_count} {{ style=dashed; "
                          f"color={_quote(colour)}; label={_quote(label)};")
        yield
        self.lines.append("  }")

    def edge(self, a: str, b: str, label: str = "", extra: str = "") -> None:
        attrs = []
        if label:
            attrs.append(f"label={_quote(label)}")
        if extra:
            attrs.append(extra)
        suffix = f" [{', '.join(attrs)}]" if attrs else ""
        self.edges.append(f"  {a} -> {b}{suffix};")

    def sequence(self, seq: Sequence, entry: list[tuple[str, str]]) -> list[tuple[str, str]]:
        """Emit ``seq``; ``entry`` are (from-node, edge-label) pairs leading into it.

        Returns the dangling exits of the sequence.
        """
        exits = entry
        for step in seq.steps:
            exits = step.render(self, exits)
        return exits

    def enter(self, node: Node, exits: list[tuple[str, str]], shape: str = "action",
              colour: str | None = None) -> str:
        """Emit ``node`` and the edges from ``exits`` into it; returns its DOT name."""
        name = self.emit_node(node, shape, colour)
        for src, lab in exits:
            self.edge(src, name, lab)
        return name

    def write(self) -> str:
        compiled = compile_graph(self.graph)
        title = self.graph.name or "graph"
        self.lines = [
            f"digraph {_quote(title)} {{",
            "  rankdir=TB; compound=true;",
            f"  labelloc=t; label={_quote(title)};",
            '  node [fontname="Helvetica", fontsize=10];',
            '  edge [fontname="Helvetica", fontsize=9];',
            "  start [shape=circle, label=\"START\", style=filled, fillcolor=\"#cccccc\"];",
            "  end [shape=doublecircle, label=\"END\", style=filled, fillcolor=\"#cccccc\"];",
        ]
        halt = self.graph.halt_condition
        if halt is not None:
            text = ("NOT " if halt.negate else "") + (halt.pid or "")
            if halt.args:
                text += f" {list(halt.args)}"
            label = _quote("HALT CONDITION (checked before every node):\n" + text)
            self.lines.append(f"  halt [shape=octagon, style=filled, fillcolor=\"#f8c8c8\", "
                              f"label={label}];")
        exits = self.sequence(compiled.root, [("start", "")])
        for src, lab in exits:
            self.edge(src, "end", lab)
        self.lines.extend(self.edges)
        self.lines.append("}")
        return "\n".join(self.lines) + "\n"


def graph_to_dot(graph: Graph, library: PrimitiveLibraryLike | None = None) -> str:
    """Graphviz DOT text for ``graph`` (primitive names from ``library`` when given)."""
    return _DotWriter(graph, library).write()


def dot_available() -> bool:
    """True when Graphviz's ``dot`` program is on PATH."""
    return shutil.which("dot") is not None


def render_graph(graph: Graph, path: str | os.PathLike,
                 library: PrimitiveLibraryLike | None = None, timeout: float = 30.0) -> Path:
    """Write a picture of ``graph`` to ``path``: .dot, or .svg/.png/.pdf through ``dot``."""
    path = Path(path)
    dot_text = graph_to_dot(graph, library)
    fmt = path.suffix.lower().lstrip(".")
    if fmt in ("dot", "gv"):
        atomic_write_text(path, dot_text)
        return path
    if fmt not in ("svg", "png", "pdf"):
        raise TaigError(f"cannot render to '.{fmt}': use .dot, .svg, .png or .pdf")
    exe = shutil.which("dot")
    if exe is None:
        raise TaigError("Graphviz 'dot' is not installed (apt-get install graphviz); "
                        "render to a .dot file instead")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        proc = subprocess.run([exe, f"-T{fmt}", "-o", str(tmp)], input=dot_text.encode(),
                              capture_output=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired as exc:
        tmp.unlink(missing_ok=True)
        raise TaigError(f"dot took longer than {timeout} s") from exc
    if proc.returncode != 0:
        tmp.unlink(missing_ok=True)
        raise TaigError(f"dot failed: {proc.stderr.decode(errors='replace').strip()}")
    os.replace(tmp, path)
    return path
