"""``taig replay FILE.mcap``: the timeline of a recorded run (node, outcome, durations).

::

    taig replay out/<run_id>.mcap            # also: taig-replay out/<run_id>.mcap
    taig replay out/<run_id>.mcap --json     # one JSON object per step
    taig replay out/<run_id>.mcap --serve --graph-dir config/graphs   # the page, time slider

How ``taig replay`` reaches this module: ``taig_core`` imports nothing of ROS or of the other
packages (ARCHITECTURE.md), so its CLI cannot import this. It looks subcommands it does not
know up in the entry-point group ``taig.commands`` (``importlib.metadata``); this package
registers ``replay`` there (setup.py). The core names only the group, never a package, and a
package that is not installed simply adds no subcommand. Dropped: a hard-coded
``import taig_ros`` inside the core's CLI (an arrow the architecture forbids, even if lazy),
and a separate ``taig-replay`` only (kept as well, for users who look for it by that name).

The arrow between recording and the inspector points one way, from here to the inspector:
``--serve`` shows the inspector's own page over a recording
(:mod:`taig_ros.tools.inspector.replay_server`), and the inspector needs nothing of this CLI.
The writer, :class:`~taig_ros.nodes.recorder.RunRecorder`, is a node component below both
(the executor and the inspector attach it).

The file is read with the ``mcap`` reader and the ``mcap-ros2-support`` decoder; an event's
JSON envelope is decoded with :mod:`taig_interfaces_py`, strictly, and a message that does not
decode is counted and reported, not guessed at.
"""
from __future__ import annotations

import argparse
import asyncio
import json
import sys
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from taig_interfaces_py import ExecutionEvent, ExecutorStatus, WireError, decode, names, unbatch


@dataclass
class Step:
    """One node of the recorded run: when it started (s after the run's first event), its
    graph, nesting depth, node id, type and pid, how long it took and its result."""

    start: float
    graph: str
    depth: int
    node_index: int | None
    node_type: str | None
    pid: str | None
    args: list[Any]
    duration: float | None = None
    result: Any = None


@dataclass
class Timeline:
    """A recorded run: its steps in order, its outcome and the messages per topic."""

    run_id: str | None
    graph: str | None
    steps: list[Step]
    outcome: str | None
    error: str | None
    duration: float | None
    topics: dict[str, int]
    undecodable: int

    def node_sequence(self) -> list[tuple[str, int | None, str | None]]:
        """``(graph, node_index, pid)`` of every node that started, in order."""
        return [(s.graph, s.node_index, s.pid) for s in self.steps]


def read_timeline(path: str | Path) -> Timeline:
    """The :class:`Timeline` of the recording at ``path``."""
    from mcap.exceptions import McapError  # deferred: optional (the inspector extra)
    from mcap.reader import make_reader  # deferred: optional (the inspector extra)
    from mcap_ros2.decoder import DecoderFactory  # deferred: optional (the inspector extra)

    topics: dict[str, int] = {}
    events: list[ExecutionEvent] = []
    statuses: list[ExecutorStatus] = []
    undecodable = 0
    try:
        with open(path, "rb") as stream:
            reader = make_reader(stream, decoder_factories=[DecoderFactory()])
            for _schema, channel, _message, ros_msg in reader.iter_decoded_messages():
                topic = channel.topic
                topics[topic] = topics.get(topic, 0) + 1
                if topic.endswith("/" + names.EXECUTOR_EVENTS.name):
                    kind: Any = names.EXECUTOR_EVENTS.payload
                elif topic.endswith("/" + names.EXECUTOR_STATUS.name):
                    kind = ExecutorStatus
                else:
                    continue
                try:
                    message = decode(ros_msg.data, kind)
                except WireError:
                    undecodable += 1
                    continue
                (statuses if kind is ExecutorStatus else events).extend(unbatch(message))
    except (McapError, OSError, ValueError) as exc:
        raise ValueError(f"{path}: not a readable MCAP recording: {exc}") from exc
    events.sort(key=lambda e: e.seq)
    run_id = events[0].run_id if events else next((s.run_id for s in statuses if s.run_id), None)
    return _timeline(run_id, events, statuses, topics, undecodable)


def _timeline(run_id: str | None, events: list[ExecutionEvent], statuses: list[ExecutorStatus],
              topics: dict[str, int], undecodable: int) -> Timeline:
    t0 = events[0].stamp if events else 0.0
    steps: list[Step] = []
    open_steps: dict[tuple[int, int | None], Step] = {}
    graph = outcome = error = None
    duration = None
    for event in events:
        key = (event.depth, event.node_index)
        if event.kind == "graph_started" and event.depth == 0:
            graph = event.graph
        elif event.kind == "node_started":
            step = Step(event.stamp - t0, event.graph, event.depth, event.node_index,
                        event.node_type, event.pid, list(event.args))
            steps.append(step)
            open_steps[key] = step
        elif event.kind == "node_finished" and key in open_steps:
            step = open_steps.pop(key)
            step.duration = event.stamp - t0 - step.start
            step.result = event.result
        elif event.kind == "graph_finished" and event.depth == 0:
            outcome = str(event.result) if event.result is not None else None
            duration = event.stamp - t0
            error = event.message or None
    ending = next((s for s in reversed(statuses) if s.last_run_id == run_id), None)
    if ending is not None:
        outcome = ending.last_outcome or outcome
        error = ending.last_error or error
        graph = graph or ending.last_graph
    return Timeline(run_id, graph, steps, outcome, error, duration, topics, undecodable)


def format_timeline(timeline: Timeline) -> str:
    """The timeline as text: a header, one line per node, the outcome, the topic counts."""
    lines = [f"run {timeline.run_id} of graph {timeline.graph!r}"]
    lines.append(f"{'t (s)':>9}  {'took (s)':>9}  node")
    for s in timeline.steps:
        took = f"{s.duration:9.4f}" if s.duration is not None else f"{'-':>9}"
        args = f" {s.args}" if s.args else ""
        result = f" -> {s.result!r}" if s.result is not None else ""
        lines.append(f"{s.start:9.4f}  {took}  {'  ' * s.depth}[{s.graph}] #{s.node_index} "
                     f"{s.node_type} {s.pid}{args}{result}")
    total = f" in {timeline.duration:.4f} s" if timeline.duration is not None else ""
    lines.append(f"outcome: {timeline.outcome}{total}, {len(timeline.steps)} nodes"
                 + (f": {timeline.error}" if timeline.error else ""))
    lines.append("messages: " + ", ".join(f"{t} {n}" for t, n in sorted(timeline.topics.items())))
    if timeline.undecodable:
        lines.append(f"warning: {timeline.undecodable} status/event messages did not decode")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``taig replay`` and ``taig-replay``: 0 printed, 2 unreadable file."""
    parser = argparse.ArgumentParser(
        prog="taig replay", description="Print the timeline of a run recorded as MCAP: each "
        "node with its start time and duration, and the run's outcome.")
    parser.add_argument("file", type=Path, help="an MCAP file recorded by the inspector")
    parser.add_argument("--json", action="store_true", help="print one JSON object per step")
    parser.add_argument("--serve", action="store_true",
                        help="open the inspector page on the recording, with a time slider")
    parser.add_argument("--graph-dir", type=Path, default=Path("graphs"),
                        help="where the recorded run's graph files are (for the drawing)")
    parser.add_argument("--port", type=int, default=8080, help="port of the page (--serve)")
    args = parser.parse_args(argv)
    try:
        timeline = read_timeline(args.file)
    except ValueError as exc:
        print(f"taig replay: {exc}", file=sys.stderr)
        return 2
    if args.serve:
        # deferred: aiohttp (the inspector's page) only with --serve
        from taig_ros.tools.inspector.replay_server import serve

        print(format_timeline(timeline))
        try:
            asyncio.run(serve(args.file, args.graph_dir, "127.0.0.1", args.port))
        except KeyboardInterrupt:
            return 0
        except OSError as exc:
            print(f"taig replay: cannot serve on port {args.port}: {exc}", file=sys.stderr)
            return 2
        return 0
    try:
        if args.json:
            for step in timeline.steps:
                print(json.dumps(asdict(step)))
        else:
            print(format_timeline(timeline))
    except BrokenPipeError:  # `taig replay FILE | head`: the reader has all it wanted
        sys.stderr.close()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
