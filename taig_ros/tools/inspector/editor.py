"""The graph editor's server side: palette, open, check and save of the graphs of ``graph_dir``.

The page (``/editor``, ``static/editor.js``) edits a graph as the thesis's flat node list and
asks this module for everything that needs the library or the disk:

- ``GET /api/editor/palette``: the library description's actions and conditions (name,
  description, argument count and names), every registered block kind read from
  :func:`taig_core.blocks.blocks` (so a block added with ``register_block`` appears with no
  editor code), and the graph names of ``graph_dir`` (for ``run_ig``);
- ``GET /api/editor/graph/<name>``: the graph as plain data (:func:`graph_to_dict`) with the
  SHA-256 of the file's bytes as read (``hash``);
- ``POST /api/editor/check``: the core validator's problems and the drawing (the picture
  ``taig render`` draws, through :mod:`.graphs`);
- ``POST /api/editor/save``: ``{name, graph, hash}``. Refused with the reason, nothing
  written, when the graph does not parse (400), the library is not known yet (503), the core's
  :func:`~taig_core.validation.validate` finds problems (422, with them), or the file is not
  the one the page opened (409: changed or deleted on disk since, or, with ``hash: null`` for
  a new graph, a graph of that name exists). Otherwise written atomically by
  :meth:`GraphStore.save <taig_core.store.GraphStore.save>` in the file's own format; the
  answer carries the new hash.

The library is a :class:`~taig_interfaces_py.LibraryDescription` (what a primitive server
publishes on ``library/description``): the live inspector hands over the latest one it heard,
``taig edit`` one read from a file or made from a library class. Validation runs on
:func:`library_from_description`'s stand-ins, which can be checked but never called.

Saves go through the inspector's admission middleware (:mod:`.access`) like every POST: a
request from another origin is refused before it gets here. The hash check and the write run
under one lock, so two pages of this server cannot both save over the same version; a
process outside the server (the interactive manager) writing between the check and the rename
is not detected (the window is the write itself, a few milliseconds).
"""
from __future__ import annotations

import asyncio
import hashlib
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

from aiohttp import web

from taig_core import ActionPrimitive, ConditionalPrimitive, GraphStore, TaigError
from taig_core.blocks import Role, blocks
from taig_core.formats import graph_from_dict, graph_to_dict
from taig_core.library import RunIgPrimitive
from taig_core.validation import nesting_problem, validate
from taig_interfaces_py import LibraryDescription
from taig_ros.tools.inspector.graphs import _draw

MAX_BODY = 1024 * 1024
"""Largest editor request accepted, in bytes."""


def content_hash(data: bytes | None) -> str | None:
    """The SHA-256 (hex) of a file's bytes; None for a file that does not exist."""
    return None if data is None else hashlib.sha256(data).hexdigest()


def _refuse_call(memory: Any, *args: Any) -> None:
    raise TaigError("the editor's library stands in for a description: it cannot run primitives")


class DescribedLibrary:
    """A library built from a :class:`LibraryDescription`, for validation only (its
    primitives have the described kinds and argument counts; calling one raises)."""

    def __init__(self, description: LibraryDescription) -> None:
        self.description = description
        self.run_ig_name = description.run_ig_name
        self._prims: dict[str, Any] = {}
        for d in description.primitives:
            if d.runs_graph:
                prim: Any = RunIgPrimitive(d.pid)
            else:
                cls = ConditionalPrimitive if d.kind == "condition" else ActionPrimitive
                prim = cls(d.pid, _refuse_call, d.name, d.description,
                           min_args=d.parameters.min_args, max_args=d.parameters.max_args)
                prim.param_names = tuple(d.parameters.names)
            self._prims[d.pid] = prim

    def library_name(self) -> str:
        """The described library's name."""
        return self.description.library

    def primitives(self) -> list[Any]:
        """The stand-ins, in the description's order."""
        return list(self._prims.values())

    def get(self, pid: str) -> Any:
        """The stand-in for ``pid``, or None."""
        return self._prims.get(pid)


def library_from_description(description: LibraryDescription) -> DescribedLibrary:
    """The validation-only library of ``description``."""
    return DescribedLibrary(description)


def block_kinds() -> list[dict[str, Any]]:
    """Every registered block kind with its node forms, as the page builds nodes from them."""
    kinds = []
    for cls in blocks():
        forms = [{"name": f.name, "role": f.role.value,
                  "primitive": None if f.primitive is None else f.primitive.value,
                  "negatable": f.negatable, "carries_args": f.carries_args,
                  "listing": f.listing_word} for f in cls.forms]
        doc = (cls.__doc__ or "").replace("``", "").strip().splitlines()
        kinds.append({"kind": cls.kind, "forms": forms, "doc": doc[0] if doc else "",
                      "leaf": forms[0]["role"] == Role.LEAF.value})
    return kinds


def _primitive_json(d: Any) -> dict[str, Any]:
    return {"pid": d.pid, "kind": d.kind, "name": d.name, "description": d.description,
            "min_args": d.parameters.min_args, "max_args": d.parameters.max_args,
            "names": list(d.parameters.names), "runs_graph": d.runs_graph}


class GraphEditor:
    """The editor's operations on ``graph_dir`` against the library ``description()`` gives
    (None while none is known). Thread-safe; call off the event loop."""

    def __init__(self, graph_dir: str | Path,
                 description: Callable[[], LibraryDescription | None],
                 source: str = "") -> None:
        self.store = GraphStore(graph_dir)
        self.description = description
        self.source = source
        """Where the library comes from, in words (shown when none is known yet)."""
        self._lock = threading.Lock()
        self._library: tuple[LibraryDescription, DescribedLibrary] | None = None

    def library(self) -> DescribedLibrary | None:
        """The validation library of the current description (rebuilt when it changes)."""
        description = self.description()
        if description is None:
            return None
        cached = self._library
        if cached is None or cached[0] is not description:
            cached = self._library = (description, library_from_description(description))
        return cached[1]

    def palette(self) -> dict[str, Any]:
        """What the page offers: primitives, block kinds, graph names."""
        description = self.description()
        library = None
        if description is not None:
            library = {"name": description.library, "server": description.server,
                       "run_ig_name": description.run_ig_name,
                       "primitives": [_primitive_json(d) for d in description.primitives]}
        return {"library": library, "source": self.source, "blocks": block_kinds(),
                "graphs": self.store.names(), "graph_dir": str(self.store.directory)}

    def _read(self, name: str) -> tuple[Path, bytes | None]:
        path = self.store.path_for(name)
        try:
            return path, path.read_bytes()
        except FileNotFoundError:
            return path, None

    def open(self, name: str) -> tuple[int, dict[str, Any]]:
        """(status, body): graph ``name`` as data with its file's hash, or why not."""
        try:
            path, data = self._read(name)
            if data is None:
                return 404, {"error": f"no graph named '{name}' in {self.store.directory}"}
            graph = self.store.load(name)
        except TaigError as exc:
            return 400, {"error": str(exc)}
        except OSError as exc:
            return 400, {"error": f"cannot read {name!r}: {exc}"}
        return 200, {"name": name, "file": path.name, "hash": content_hash(data),
                     "graph": graph_to_dict(graph)}

    def _parse(self, body: Any) -> Any:
        """The graph of a request body, or (status, answer) saying why not."""
        if not isinstance(body, dict) or not isinstance(body.get("graph"), dict):
            return 400, {"error": "send a JSON object with the graph under 'graph'"}
        try:
            return graph_from_dict(body["graph"], "the edited graph")
        except TaigError as exc:
            return 400, {"error": str(exc)}

    def check(self, body: Any) -> tuple[int, dict[str, Any]]:
        """(status, body): the validator's problems and the drawing of the graph in ``body``."""
        graph = self._parse(body)
        if isinstance(graph, tuple):
            return graph
        library = self.library()
        answer: dict[str, Any] = {"library": None if library is None else
                                  library.library_name()}
        if library is None:
            answer["problems"] = [{"code": "no_library", "node_index": None,
                                   "message": self._no_library()}]
        else:
            answer["problems"] = _problems(validate(graph, library, self.store))
        too_deep = nesting_problem(graph)
        if too_deep is None:
            try:
                answer["drawing"] = _draw(graph, graph.name or "(new graph)")
            except TaigError as exc:  # unbalanced blocks: nothing to draw
                answer["drawing"] = {"error": str(exc)}
        else:
            answer["drawing"] = {"error": too_deep.message}
        return 200, answer

    def _no_library(self) -> str:
        where = f" ({self.source})" if self.source else ""
        return f"no library description yet{where}: the graph cannot be checked or saved"

    def save(self, body: Any) -> tuple[int, dict[str, Any]]:
        """(status, body): save the graph of ``body`` as ``body['name']`` (see the module
        docstring for the refusals)."""
        graph = self._parse(body)
        if isinstance(graph, tuple):
            return graph
        name = body.get("name")
        if not isinstance(name, str) or not name.strip():
            return 400, {"error": "give the graph a name"}
        base = body.get("hash")
        if base is not None and not isinstance(base, str):
            return 400, {"error": "'hash' must be the opened file's hash, or null for a new graph"}
        library = self.library()
        if library is None:
            return 503, {"error": self._no_library()}
        problems = validate(graph, library, self.store)
        if problems:
            return 422, {"error": f"not saved: {len(problems)} problem(s) with library "
                         f"{library.library_name()}: {problems[0].message}",
                         "problems": _problems(problems)}
        with self._lock:
            try:
                path, data = self._read(name)
            except TaigError as exc:
                return 400, {"error": str(exc)}
            now = content_hash(data)
            if now != base:
                if base is None:
                    why = f"a graph named '{name}' exists already ({path.name}): open it instead"
                elif now is None:
                    why = f"{path.name} was deleted on disk since it was opened"
                else:
                    why = f"{path.name} changed on disk since it was opened: reload it first"
                return 409, {"error": f"not saved: {why}", "hash": now}
            graph.name = path.stem  # the file's name is the graph's (as the store loads it)
            try:
                written = self.store.save(name, graph)
                saved = written.read_bytes()
            except TaigError as exc:
                return 400, {"error": f"not saved: {exc}"}
            except OSError as exc:
                return 500, {"error": f"not saved: {exc}"}
        return 200, {"name": name, "file": written.name, "hash": content_hash(saved),
                     "nodes": len(graph.nodes)}


def _problems(problems: list[Any]) -> list[dict[str, Any]]:
    return [{"code": p.code, "message": p.message, "node_index": p.node_index}
            for p in problems]


def mount(app: web.Application, editor: GraphEditor, page: Path,
          headers: dict[str, str]) -> None:
    """Add the editor's page (``/editor``) and its API routes to ``app``."""

    async def run(fn: Callable[..., tuple[int, dict[str, Any]]], *args: Any) -> web.Response:
        status, body = await asyncio.get_running_loop().run_in_executor(None, fn, *args)
        return web.json_response(body, status=status, headers={"Cache-Control": "no-store"})

    async def body_of(request: web.Request) -> Any:
        if request.content_length is not None and request.content_length > MAX_BODY:
            return None
        try:
            return await request.json()
        except ValueError:
            return None

    async def editor_page(request: web.Request) -> web.FileResponse:
        return web.FileResponse(page, headers=headers)

    async def palette(request: web.Request) -> web.Response:
        return await run(lambda: (200, editor.palette()))

    async def open_graph(request: web.Request) -> web.Response:
        return await run(editor.open, request.match_info["name"])

    async def check(request: web.Request) -> web.Response:
        return await run(editor.check, await body_of(request))

    async def save(request: web.Request) -> web.Response:
        return await run(editor.save, await body_of(request))

    app.add_routes([
        web.get("/editor", editor_page),
        web.get("/api/editor/palette", palette),
        web.get("/api/editor/graph/{name}", open_graph),
        web.post("/api/editor/check", check),
        web.post("/api/editor/save", save),
    ])
