"""``taig edit``: the inspector's graph editor on a graph directory, with no robot running.

::

    taig edit --graph-dir config/graphs --library-description pepper.json [--port 8080]
    taig edit --graph-dir config/graphs --library module:Class [--write-description out.json]

The library is a description file (the wire envelope of the :class:`LibraryDescription` a
primitive server publishes on ``library/description``; ``--write-description`` writes one from
``--library``), or a library class, described as a primitive server would (its primitives are
never called). The editor page is served at ``http://127.0.0.1:<port>/editor`` with the
inspector's admission checks (:mod:`.access`); the live view beside it has no executor, and its
Run button says so. Loopback only: no token. Stops on Ctrl-C.
"""
from __future__ import annotations

import argparse
import asyncio
import dataclasses
import sys
from collections import deque
from pathlib import Path
from typing import Any

from taig_core import TaigError
from taig_core.loading import load_library
from taig_interfaces_py import LibraryDescription, WireError, decode, encode
from taig_ros.tools.inspector.server import InspectorServer, serve_until_stopped
from taig_ros.transport.library_description import describe_library


class OfflineNode:
    """Stands in for the inspector's ROS node: a graph directory and a library description;
    the controls refuse (there is no robot)."""

    executor_ns = manager_ns = "(none: taig edit)"
    camera_rate = 0.0

    def __init__(self, graph_dir: str | Path, description: LibraryDescription,
                 source: str) -> None:
        self.graph_dir = str(graph_dir)
        self.library_description = description
        self.library_source = source
        self.items: deque[Any] = deque()

    def run_graph(self, graph: str) -> str:
        raise ValueError("taig edit runs no robot: start the inspector on a fleet to run graphs")

    def call_halt(self, which: str) -> None:
        raise ValueError("taig edit runs no robot")

    def say(self, text: str) -> None:
        raise ValueError("taig edit runs no robot")


def read_description(path: str | Path) -> LibraryDescription:
    """The library description in file ``path`` (a wire envelope); ValueError saying why not."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc}") from exc
    try:
        return decode(text, LibraryDescription)
    except WireError as exc:
        raise ValueError(f"{path} is not a library description: {exc.reason}") from exc


def describe(spec: str) -> LibraryDescription:
    """The description of library class ``spec`` (``module:Class``), as a server would send."""
    described = describe_library(load_library(spec), None, "taig edit", "taig-edit")
    return dataclasses.replace(described, memory="")  # no memory: the editor runs nothing


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="taig edit", description=__doc__.split("\n\n")[0])
    p.add_argument("--graph-dir", type=Path, required=True, help="the graphs to edit")
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--library-description", type=Path,
                       help="a library description file (JSON, as library/description carries)")
    which.add_argument("--library", help="module:Class of a primitive library to describe")
    p.add_argument("--write-description", type=Path,
                   help="write the library's description to this file and exit")
    p.add_argument("--host", default="127.0.0.1", help="a loopback address (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8080, help="0 takes any free port")
    return p


async def serve(server: InspectorServer, host: str, port: int) -> None:
    """Serve ``server`` until cancelled (Ctrl-C)."""
    await serve_until_stopped(
        server.app, server.access, host, port,
        lambda url: f"inspector: serving {url}editor (graph editor on {server.node.graph_dir}, "
                    f"library {server.node.library_description.library})")


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``taig edit`` (0 on Ctrl-C, 2 on bad usage or input)."""
    args = _parser().parse_args(argv)
    try:
        if args.library:
            description, source = describe(args.library), f"library class {args.library}"
        else:
            description = read_description(args.library_description)
            source = f"description file {args.library_description}"
    except (ValueError, TaigError, ImportError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.write_description:
        args.write_description.write_text(encode(description) + "\n", encoding="utf-8")
        print(f"wrote {args.write_description} ({len(description.primitives)} primitives)")
        return 0
    server = InspectorServer(OfflineNode(args.graph_dir, description, source))
    try:
        asyncio.run(serve(server, args.host, args.port))
    except KeyboardInterrupt:
        return 0
    except (OSError, ValueError) as exc:
        print(f"error: cannot serve on {args.host}:{args.port}: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
