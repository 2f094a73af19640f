"""The graphs the inspector draws: read from ``graph_dir`` and drawn by ``taig render``'s code.

:class:`GraphCatalog` answers the page's ``/api/graph/<name>`` with the graph's SVG (Graphviz,
through :func:`taig_core.render.render_graph`; DOT node ``n<id>`` is the SVG ``<title>`` the page
highlights by node id), its halt condition in words, and the graphs it runs with ``run_ig``
(the page draws those on demand: nested graphs are expandable). Drawings are cached by file
modification time. Without Graphviz, the answer carries the DOT text and says why, and the page
lists the nodes instead of a picture.
"""
from __future__ import annotations

import tempfile
import threading
from pathlib import Path
from typing import Any

from taig_core import Graph, GraphNotFoundError, GraphStore, TaigError
from taig_core.blocks import Role, node_spec
from taig_core.formats import graph_from_yaml
from taig_core.render import dot_available, graph_to_dot, render_graph

RUN_IG = "run_ig"


def _words(node: Any) -> str:
    text = ("NOT " if node.negate else "") + (node.pid or "")
    return text + (f" {list(node.args)}" if node.args else "")


class GraphCatalog:
    """Graphs of ``graph_dir`` as the page needs them (thread-safe; call off the event loop)."""

    def __init__(self, graph_dir: str | Path) -> None:
        self.store = GraphStore(graph_dir)
        self._cache: dict[str, tuple[float, dict[str, Any]]] = {}
        self._lock = threading.Lock()

    def names(self) -> list[str]:
        """The stored graphs' names."""
        return self.store.names()

    def describe(self, name: str) -> dict[str, Any]:
        """``{name, svg | dot + problem, halt, nested, nodes}`` of graph ``name``;
        :class:`TaigError` (GraphNotFoundError, a bad name or file) when it cannot be read."""
        path = self.store.path_for(name)
        mtime = path.stat().st_mtime if path.is_file() else -1.0
        with self._lock:
            cached = self._cache.get(name)
        if cached is not None and cached[0] == mtime:
            return cached[1]
        info = _draw(self.store.load(name), name)
        with self._lock:
            self._cache[name] = (mtime, info)
        return info

    def describe_or_error(self, name: str) -> tuple[int, dict[str, Any]]:
        """(HTTP status, body): the description, or 404/400 with the reason."""
        try:
            return 200, self.describe(name)
        except TaigError as exc:
            return (404 if isinstance(exc, GraphNotFoundError) else 400), {"name": name,
                                                                          "error": str(exc)}
        except (OSError, ValueError) as exc:
            return 400, {"name": name, "error": f"{type(exc).__name__}: {exc}"}


def _closer(node_type: Any) -> str | None:
    """The node type that closes the block ``node_type`` opens (None: it opens none), from the
    block registry, so a registered block kind is closed like IF and WHILE."""
    spec = node_spec(node_type)
    if spec.form.role is not Role.OPEN:
        return None
    return next(f.name for f in spec.block.forms if f.role is Role.CLOSE)


def _closes(node_type: Any) -> bool:
    return node_spec(node_type).form.role is Role.CLOSE


def describe_teaching(text: str) -> dict[str, Any]:
    """The drawing of a graph being taught (graph YAML, maybe with blocks still open: they are
    closed for the drawing, and ``open_blocks`` says how many)."""
    try:
        graph = graph_from_yaml(text, "dialogue/teaching")
    except TaigError as exc:
        return {"name": None, "error": str(exc), "nodes": [], "nested": []}
    drawn = graph.copy()
    drawn.nodes = list(graph.nodes)
    open_blocks: list[str] = []
    for node in graph.nodes:
        closer = _closer(node.type)
        if closer is not None:
            open_blocks.append(closer)
        elif _closes(node.type) and open_blocks:
            open_blocks.pop()
    for closer in reversed(open_blocks):
        drawn.add_node(closer)
    name = graph.name or "(being taught)"
    try:
        info = _draw(drawn, name)
    except TaigError as exc:
        info = {"name": name, "error": str(exc), "nodes": [], "nested": []}
    info["open_blocks"] = len(open_blocks)
    info["taught_nodes"] = len(graph.nodes)
    return info


def _draw(graph: Graph, name: str) -> dict[str, Any]:
    """What the page needs of ``graph``: nodes, nested graphs, halt condition, drawing."""
    nodes = [{"id": n.id, "type": n.type.value, "pid": n.pid, "args": list(n.args),
              "negate": n.negate} for n in graph.nodes]
    nested = []
    for node in graph.nodes:
        if node.pid == RUN_IG and node.args and isinstance(node.args[0], str) and \
                node.args[0] not in nested:
            nested.append(node.args[0])
    info: dict[str, Any] = {
        "name": name, "nodes": nodes, "nested": nested,
        "runs_queued": any(n.pid == RUN_IG and not n.args for n in graph.nodes),
        "halt": None if graph.halt_condition is None else _words(graph.halt_condition)}
    if dot_available():
        with tempfile.TemporaryDirectory(prefix="taig-inspector-") as tmp:
            out = render_graph(graph, Path(tmp) / "graph.svg")
            info["svg"] = out.read_text(encoding="utf-8")
    else:
        info["dot"] = graph_to_dot(graph)
        info["problem"] = "Graphviz 'dot' is not installed: showing the node list"
    return info
