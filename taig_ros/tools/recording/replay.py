"""``taig replay FILE.mcap``: the timeline of a recorded run (node, outcome, durations).

::

    taig replay out/<run_id>.mcap            # also: taig-replay out/<run_id>.mcap
    taig replay out/<run_id>.mcap --json     # one JSON object per step
    taig replay out/<run_id>.mcap --serve    # the page, played like a video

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
import dataclasses
import json
import os
import sys
import zlib
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from taig_interfaces_py import ExecutionEvent, ExecutorStatus, WireError, decode, names, unbatch
from taig_ros.transport.plain_text import string_from_cdr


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


MAX_CHUNK_BYTES = 64 * 1024 * 1024
"""Most bytes a chunk may declare uncompressed (the recorder writes chunks of about 1 MiB)."""
MAX_EXPANSION = 100
"""All chunks together may declare at most this many times the file's size (plus one
:data:`MAX_CHUNK_BYTES`): a few KB of zstd can claim gigabytes."""
_RECORDED_STRINGS = tuple("/" + e.name for e in names.ENDPOINTS
                          if e.kind == "topic" and e.ros_type == names.STRING)
"""Topic suffixes the recording holds as std_msgs/String (statuses, events, dialogue, ...)."""


class DamagedRecording(ValueError):
    """A recording that cannot be read: the message names the file and what is wrong."""


def read_timeline(path: str | Path) -> Timeline:
    """The :class:`Timeline` of the recording at ``path``; :class:`DamagedRecording` (one line
    naming the file and the problem) for anything that is not a sound recording.

    The file is read record by record, every CRC checked; a chunk is decompressed only when
    its declared size is plausible (:data:`MAX_CHUNK_BYTES`, :data:`MAX_EXPANSION`) and never
    past that size, so a damaged file cannot take unbounded memory. A message on a channel the
    file never defines, or a project topic recorded with another schema than std_msgs/String
    (or whose bytes are not one), is damage too.
    """
    try:
        return _read_timeline(Path(path))
    except DamagedRecording:
        raise
    except MemoryError:
        raise DamagedRecording(f"{path}: not a readable MCAP recording: it does not fit in "
                               "memory") from None
    except Exception as exc:  # noqa: BLE001 - any damage is one clear line, never a traceback
        raise DamagedRecording(f"{path}: not a readable MCAP recording: "
                               f"{_damage(exc)}") from exc


def _damage(exc: BaseException) -> str:
    """What ``exc``, raised while reading, says about the file, in a few words."""
    from mcap.exceptions import (  # deferred: optional (the inspector extra)
        EndOfFile,
        InvalidMagic,
        RecordLengthLimitExceeded,
    )
    from mcap.stream_reader import CRCValidationError  # deferred: optional (the inspector extra)

    if isinstance(exc, InvalidMagic):
        return "not an MCAP file (its first or last bytes are not the MCAP magic)"
    if isinstance(exc, CRCValidationError):
        return f"a CRC does not match ({type(exc.record).__name__}): the file is damaged"
    if isinstance(exc, (EndOfFile, EOFError)):
        return "it ends in the middle of a record (truncated or damaged)"
    if isinstance(exc, RecordLengthLimitExceeded):
        return "a record declares more bytes than the file holds"
    if isinstance(exc, OSError):
        return exc.strerror or str(exc)
    text = " ".join(str(exc).split())[:200]
    return f"damaged ({type(exc).__name__}{': ' + text if text else ''})"


class _Damage(Exception):
    """A problem found in the file's content (worded for the user)."""


def _read_timeline(path: Path) -> Timeline:
    from mcap.records import (  # deferred: optional (the inspector extra)
        Channel,
        Chunk,
        Footer,
        Message,
        Schema,
    )
    from mcap.stream_reader import StreamReader  # deferred: optional (the inspector extra)

    topics: dict[str, int] = {}
    events: list[ExecutionEvent] = []
    statuses: list[ExecutorStatus] = []
    undecodable = 0
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    footer = None
    with open(path, "rb") as stream:
        size = os.fstat(stream.fileno()).st_size
        budget = MAX_CHUNK_BYTES + MAX_EXPANSION * size
        reader = StreamReader(stream, emit_chunks=True, validate_crcs=True,
                              record_size_limit=size)
        for record in reader.records:
            if isinstance(record, Chunk):
                budget -= record.uncompressed_size
                if budget < 0:
                    raise _fail(path, "its chunks declare more data than a file of its size "
                                      "can hold")
                inner = _chunk_records(path, record)
            else:
                inner = [record]
            for item in inner:
                if isinstance(item, Schema):
                    schemas[item.id] = item
                elif isinstance(item, Footer):
                    footer = item
                elif isinstance(item, Channel):
                    channels[item.id] = item
                elif isinstance(item, Message):
                    text = _string_message(path, item, channels, schemas)
                    topic = channels[item.channel_id].topic
                    topics[topic] = topics.get(topic, 0) + 1
                    if topic.endswith("/" + names.EXECUTOR_EVENTS.name):
                        kind: Any = names.EXECUTOR_EVENTS.payload
                    elif topic.endswith("/" + names.EXECUTOR_STATUS.name):
                        kind = ExecutorStatus
                    else:
                        continue
                    try:
                        message = decode(text, kind)
                    except (WireError, ValueError, RecursionError):
                        undecodable += 1
                        continue
                    (statuses if kind is ExecutorStatus else events).extend(unbatch(message))
        _check_summary(path, stream, size, footer)
    events.sort(key=lambda e: e.seq)
    run_id = events[0].run_id if events else next((s.run_id for s in statuses if s.run_id), None)
    return _timeline(run_id, events, statuses, topics, undecodable)


def _check_summary(path: Path, stream: Any, size: int, footer: Any) -> None:
    """Damage when the summary section (the copy of the schemas and channels a seeking reader
    uses, ``--serve``) does not match the footer's CRC."""
    if footer is None or not footer.summary_crc or not footer.summary_start:
        return
    end = size - 8 - 4  # the summary runs up to the footer's CRC field, then the magic
    if not 0 < footer.summary_start < end:
        raise _fail(path, "the footer points at a summary outside the file")
    stream.seek(footer.summary_start)
    if zlib.crc32(stream.read(end - footer.summary_start)) != footer.summary_crc:
        raise _fail(path, "the summary section's CRC does not match: the file is damaged")


def _fail(path: Path, problem: str) -> DamagedRecording:
    return DamagedRecording(f"{path}: not a readable MCAP recording: {problem}")


def _chunk_records(path: Path, chunk: Any) -> list[Any]:
    """The records inside ``chunk``, decompressed at most to its declared size, CRC checked."""
    from mcap.stream_reader import breakup_chunk  # deferred: optional (the inspector extra)

    declared = chunk.uncompressed_size
    if declared > MAX_CHUNK_BYTES:
        raise _fail(path, f"a chunk declares {declared} bytes uncompressed (more than the "
                          f"{MAX_CHUNK_BYTES} a recording's chunk may hold)")
    if chunk.compression == "zstd":
        import zstandard  # deferred: optional, only for zstd chunks

        data = b""
        with zstandard.ZstdDecompressor().stream_reader(chunk.data) as source:
            while len(data) <= declared and (part := source.read(declared + 1 - len(data))):
                data += part
    elif chunk.compression == "lz4":
        import lz4.frame  # deferred: optional, only for lz4 chunks

        data = lz4.frame.LZ4FrameDecompressor().decompress(chunk.data, max_length=declared + 1)
    elif chunk.compression == "":
        data = chunk.data
    else:
        raise _fail(path, f"a chunk is compressed with {chunk.compression[:40]!r}, which this "
                          "reader does not know")
    if len(data) != declared:
        raise _fail(path, f"a chunk holds {'more than ' if len(data) > declared else ''}"
                          f"{len(data)} bytes, but declares {declared}")
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise _fail(path, "a chunk's CRC does not match its data: the file is damaged")
    return breakup_chunk(dataclasses.replace(chunk, compression="", data=data))


def _string_message(path: Path, message: Any, channels: dict[int, Any],
                    schemas: dict[int, Any]) -> str | None:
    """The text of ``message`` when its topic is one of the project's String topics (None for
    other topics); damage when its channel is unknown, its schema another, or its bytes are not
    a std_msgs/String."""

    channel = channels.get(message.channel_id)
    if channel is None:
        raise _fail(path, f"a message is on channel {message.channel_id}, which the file "
                          "never defines")
    if not channel.topic.endswith(_RECORDED_STRINGS):
        return None
    schema = schemas.get(channel.schema_id)
    recorded = schema.name if schema is not None else "no schema"
    if recorded != names.STRING or channel.message_encoding != "cdr":
        raise _fail(path, f"topic {channel.topic[:100]!r} is recorded as {recorded[:100]!r} "
                          f"({channel.message_encoding[:20]}), not {names.STRING} (cdr)")
    try:
        return string_from_cdr(message.data, errors="strict")
    except ValueError as exc:  # UnicodeDecodeError too
        raise _fail(path, f"a message on {channel.topic[:100]!r} is not a serialized "
                          f"{names.STRING}: {exc}") from None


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
                        help="open the inspector page on the recording: play, pause, step, speed "
                        "and a time slider")
    parser.add_argument("--graph-dir", type=Path, default=None,
                        help="where the graph files are, to draw a recording that holds none "
                        "(recordings store the graphs they ran)")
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
        except Exception as exc:  # noqa: BLE001 - reading the file for the page: one line
            print(f"taig replay: {args.file}: cannot show it: {_damage(exc)}", file=sys.stderr)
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
