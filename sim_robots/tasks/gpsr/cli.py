"""``taig-gpsr``: parse GPSR commands into frames, or generate commands, from the command line.

::

    taig-gpsr parse --arena DIR [--frameset F] TEXT   # one JSON frame (a sequence: its steps)
    taig-gpsr parse --arena DIR -                # one sentence per stdin line, one frame per line
    taig-gpsr generate --arena DIR -n N --seed S [--incomplete] [--frameset F]

Framesets: ``gpsr`` (the thesis commands; also hears the current RoboCup@Home set),
``robocup`` (the current set, chained commands included), ``yesno``, ``names``, ``questions``,
and for ``parse`` also ``location``. The arena directory is in either format (the 2019 XML or
the competition Markdown layout: :mod:`sim_robots.tasks.gpsr.language.arena`).
    taig-gpsr run --arena DIR --scenario FILE --commands FILE   # sim_robots.tasks.gpsr.run_cli

Exit status: 0 when a frame (complete or incomplete) was found — always 0 in batch mode, which
prints a line for every input line, null frames included; 3 when a single TEXT matched nothing;
2 for a bad arena (the message names the file) or bad arguments.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Iterator, Sequence
from typing import Any

from sim_robots.tasks.gpsr.language.arena import ArenaError, default_arena_dir, load_arena
from sim_robots.tasks.gpsr.language.frames import FRAMESETS, frame_to_json
from sim_robots.tasks.gpsr.language.generator import CommandGenerator
from sim_robots.tasks.gpsr.language.parser import SERVED_FRAMESETS, FrameParser

EXIT_OK, EXIT_BAD_INPUT, EXIT_NO_FRAME = 0, 2, 3


def _dump(value: object) -> str:
    return json.dumps(value, ensure_ascii=False, separators=(",", ":"))


def _lines(stream: Any) -> Iterator[str]:
    """The lines of ``stream`` without their ends; bytes that are not UTF-8 are replaced, so
    every input line still gets its output line."""
    binary = getattr(stream, "buffer", None)
    for line in binary if binary is not None else stream:
        text = line.decode("utf-8", "replace") if isinstance(line, bytes) else line
        yield text.rstrip("\r\n")


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="taig-gpsr", description="Parse GPSR commands into frames, or generate commands "
        "with the frames they parse to (thesis section 4.2.2).",
        epilog="Exit status: 0 a frame was found (always, in batch mode); 3 no frame matched; "
        "2 bad arena or arguments.")
    sub = ap.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--arena", default=None, metavar="DIR",
                        help=f"arena directory, XML or competition layout (default: "
                        f"{default_arena_dir()})")
    parse = sub.add_parser("parse", parents=[common], help="print the frame of TEXT")
    parse.add_argument("--frameset", default="gpsr", choices=list(SERVED_FRAMESETS),
                       help="the frames to match (default: gpsr, the commands of both sets; "
                       "robocup: the current RoboCup@Home set; location: where a person is)")
    parse.add_argument("text", metavar="TEXT", help="the sentence, or - to read lines from stdin")
    generate = sub.add_parser("generate", parents=[common],
                              help="print random commands with their frames, as JSON lines")
    generate.add_argument("--frameset", default="gpsr", choices=list(FRAMESETS),
                          help="the commands to make (default: gpsr, the thesis set; robocup: "
                          "the current RoboCup@Home set, chained commands included)")
    generate.add_argument("-n", type=int, default=10, help="how many (default 10)")
    generate.add_argument("--seed", type=int, default=None, help="random seed")
    generate.add_argument("--incomplete", action="store_true",
                          help="each command has one missing or unexpected parameter")
    sub.add_parser("run", add_help=False, help="serve commands on the simulated robot in the "
                   "house, one JSON result per command (taig-gpsr run --help)")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``taig-gpsr``; returns the exit status. A reader that stops reading
    (``taig-gpsr generate -n 1000 | head``) ends the output quietly, with status 0."""
    try:
        return _main(argv)
    except BrokenPipeError:
        # the interpreter's last flush of stdout would fail again: point it at nothing
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK


def _main(argv: Sequence[str] | None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["run"]:  # the task package, imported only here: gpsr never depends on it
        # deferred: start-up time (the simulator only for run)
        from sim_robots.tasks.gpsr.run_cli import main as run_main
        return run_main(argv[1:])
    args = _parser().parse_args(argv)
    try:
        parser = FrameParser(load_arena(args.arena))
    except ArenaError as exc:
        print(f"taig-gpsr: bad arena: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.command == "generate":
        if args.n < 0:
            print("taig-gpsr: -n must be >= 0", file=sys.stderr)
            return EXIT_BAD_INPUT
        generator = CommandGenerator(parser.grammar, seed=args.seed)
        try:
            for _ in range(args.n):
                command = generator.generate(args.frameset, incomplete=args.incomplete)
                print(_dump(command.to_json()), flush=False)
        except ValueError as exc:
            print(f"taig-gpsr: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
        return EXIT_OK
    if args.text == "-":
        for line in _lines(sys.stdin):
            print(_dump(frame_to_json(parser.parse(line, args.frameset))), flush=True)
        return EXIT_OK
    frame = parser.parse(args.text, args.frameset)
    print(_dump(frame_to_json(frame)))
    return EXIT_OK if frame.frame is not None else EXIT_NO_FRAME


if __name__ == "__main__":
    sys.exit(main())
