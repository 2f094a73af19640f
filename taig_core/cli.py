"""The ``taig`` command: validate, render, convert and run graph files.

    taig validate FILE --library module:Class
    taig render FILE -o out.svg [--library module:Class]
    taig convert FILE -o other.yaml|.json|.listing
    taig run FILE --library module:Class [--memory module:Class] [--graph-dir DIR] [--trace]
    taig NAME ...   (a subcommand another installed package registers, e.g. ``taig replay``)

Subcommands beyond these come from the entry-point group ``taig.commands`` (each entry point a
``main(argv) -> int``), so packages that depend on the core add commands without the core
importing them (ARCHITECTURE.md: the core imports nothing of the other packages).

Exit status: 0 on success, 1 when the graph is invalid or its run did not complete, 2 on bad
usage or unreadable input.
"""
from __future__ import annotations

import argparse
import logging
import sys
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path

from .errors import TaigError, ValidationError
from .events import TraceRecorder
from .executor import Executor
from .formats import load_graph, save_graph
from .lifecycle import Lifecycles, SetupContext
from .loading import instantiate, load_library
from .render import render_graph
from .store import GraphStore
from .validation import nesting_problem, validate

COMMAND_GROUP = "taig.commands"
"""Entry-point group of the subcommands other packages add to ``taig``."""


def _plugin_commands() -> dict[str, EntryPoint]:
    return {ep.name: ep for ep in entry_points(group=COMMAND_GROUP)}


def _parser(plugins: dict[str, EntryPoint] | None = None) -> argparse.ArgumentParser:
    epilog = None
    if plugins:
        epilog = "more commands (from installed packages): " + ", ".join(sorted(plugins))
    parser = argparse.ArgumentParser(prog="taig", description=__doc__.split("\n\n")[0],
                                     epilog=epilog)
    sub = parser.add_subparsers(dest="command", required=True)
    v = sub.add_parser("validate", help="check a graph against a primitive library")
    v.add_argument("file", type=Path)
    v.add_argument("--library", required=True, help="module:Class of the primitive library")
    v.add_argument("--graph-dir", type=Path, help="where nested run_ig graphs live "
                   "(default: the file's directory)")
    r = sub.add_parser("render", help="draw a graph (.dot, .svg, .png, .pdf)")
    r.add_argument("file", type=Path)
    r.add_argument("-o", "--output", type=Path, required=True)
    r.add_argument("--library", help="module:Class, to label nodes with primitive names")
    c = sub.add_parser("convert", help="convert between YAML, JSON and listing formats")
    c.add_argument("file", type=Path)
    c.add_argument("-o", "--output", type=Path, required=True)
    x = sub.add_parser("run", help="run a graph")
    x.add_argument("file", type=Path)
    x.add_argument("--library", required=True, help="module:Class of the primitive library")
    x.add_argument("--memory", help="module:Class of the memory (default: DefaultMemory)")
    x.add_argument("--graph-dir", type=Path, help="where nested run_ig graphs live")
    x.add_argument("--poll-period", type=float, default=0.05)
    x.add_argument("--trace", action="store_true", help="print every execution event")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``taig`` console script."""
    argv = sys.argv[1:] if argv is None else list(argv)
    plugins = _plugin_commands()
    builtin = {"validate", "render", "convert", "run"}
    if argv and argv[0] in plugins and argv[0] not in builtin:
        return int(plugins[argv[0]].load()(argv[1:]))
    args = _parser(plugins).parse_args(argv)
    try:
        graph = load_graph(args.file)
        if args.command == "validate":
            library = load_library(args.library)
            store = GraphStore(args.graph_dir or args.file.parent)
            problems = validate(graph, library, store)
            for problem in problems:
                print(f"{args.file}: {problem.message}", file=sys.stderr)
            if problems:
                print(f"{args.file}: {len(problems)} problem(s)", file=sys.stderr)
                return 1
            print(f"{args.file}: valid for {library.library_name()} ({len(graph.nodes)} nodes)")
            return 0
        if args.command == "render":
            too_deep = nesting_problem(graph)  # drawing recurses once or twice per level
            if too_deep is not None:
                print(f"{args.file}: {too_deep.message}", file=sys.stderr)
                return 1
            library = load_library(args.library) if args.library else None
            out = render_graph(graph, args.output, library)
            print(f"wrote {out}")
            return 0
        if args.command == "convert":
            out = save_graph(args.output, graph)
            print(f"wrote {out}")
            return 0
        library = load_library(args.library)
        memory = instantiate(args.memory) if args.memory else instantiate(
            "taig_core.memory:DefaultMemory")
        trace = TraceRecorder()
        executor = Executor(library, memory, GraphStore(args.graph_dir or args.file.parent),
                            poll_period=args.poll_period, observers=[trace] if args.trace else [])
        try:
            compiled = executor.prepare(graph)
        except ValidationError as exc:
            for problem in exc.problems:
                print(f"{args.file}: {problem.message}", file=sys.stderr)
            return 1
        lifecycles = Lifecycles()  # this command hosts the memory and the library
        lifecycles.setup((memory, library), SetupContext(logger=logging.getLogger("taig"),
                                                         host="taig run"))
        try:
            result = executor.run(compiled)
        finally:
            lifecycles.shutdown()
        if args.trace:
            print(trace.format())
        print(f"{result.graph}: {result.outcome.value} after {result.steps} steps"
              + (f": {result.error}" if result.error else ""))
        return 0 if result.outcome.ok else 1
    except TaigError as exc:
        print(f"taig: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
