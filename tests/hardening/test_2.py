"""Issue 19 item 2: ``taig replay`` on damaged recordings: one clear line, exit 2, bounded.

Mutants of a small recording used to end in tracebacks (ZstdError, KeyError, AttributeError on
an ``std_msgs/msg/Empty`` schema, struct.error), print a wrong timeline with exit 0 (chunk CRCs
unchecked), or expand a 192 KB file's chunk to 6 GiB. Each damaged file must give exactly one
line on stderr naming the file and what is wrong, and exit status 2.
"""
from __future__ import annotations

import io
import struct
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mcap")
zstandard = pytest.importorskip("zstandard")

from mcap.writer import CompressionType, IndexType, Writer  # noqa: E402

from taig_interfaces_py import ExecutionEvent, encode  # noqa: E402
from taig_ros.tools.recording.replay import main as replay_main  # noqa: E402

EVENTS = "/ex/executor/events"
REPLY = "/ex/dialogue/reply"


def _cdr(text: str) -> bytes:
    data = text.encode("utf-8") + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(data)) + data


def _events() -> list[str]:
    stamps = iter(range(1, 100))
    one = [ExecutionEvent(run_id="r1", seq=0, kind="graph_started", graph="g", stamp=1.0)]
    for i, pid in enumerate(("say", "nap")):
        one.append(ExecutionEvent(run_id="r1", seq=2 * i + 1, kind="node_started", graph="g",
                                  node_index=i, node_type="ACTION", pid=pid,
                                  stamp=float(next(stamps))))
        one.append(ExecutionEvent(run_id="r1", seq=2 * i + 2, kind="node_finished", graph="g",
                                  node_index=i, node_type="ACTION", pid=pid, result=True,
                                  stamp=float(next(stamps))))
    one.append(ExecutionEvent(run_id="r1", seq=5, kind="graph_finished", graph="g",
                              result="completed", stamp=9.0))
    return [encode(e) for e in one]


def recording(compression=CompressionType.ZSTD, reply_schema="std_msgs/msg/String",
              summary: bool = True) -> bytes:
    out = io.BytesIO()
    options = {} if summary else {
        "index_types": IndexType.NONE, "repeat_channels": False, "repeat_schemas": False,
        "use_statistics": False, "use_summary_offsets": False, "use_chunking": True}
    writer = Writer(out, compression=compression, **options)
    writer.start("ros2", "test")
    string = writer.register_schema("std_msgs/msg/String", "ros2msg", b"string data\n")
    other = string if reply_schema == "std_msgs/msg/String" else writer.register_schema(
        reply_schema, "ros2msg", b"")
    events = writer.register_channel(EVENTS, "cdr", string)
    reply = writer.register_channel(REPLY, "cdr", other)
    for i, text in enumerate(_events()):
        writer.add_message(events, log_time=i + 1, publish_time=i + 1, data=_cdr(text))
    writer.add_message(reply, log_time=20, publish_time=20, data=_cdr("Executed 'say'."))
    writer.finish()
    return out.getvalue()


def _replay(capsys, path: Path) -> tuple[int, str, str]:
    code = replay_main([str(path)])
    out, err = capsys.readouterr()
    return code, out, err


def _assert_refused(capsys, path: Path, *words: str) -> str:
    code, out, err = _replay(capsys, path)
    lines = err.strip().splitlines()
    assert code == 2 and out == "" and len(lines) == 1, (code, out[:300], err[:600])
    assert str(path) in lines[0] and "Traceback" not in err, err
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


def test_a_sound_recording_still_replays(tmp_path, capsys):
    for compression in (CompressionType.ZSTD, CompressionType.LZ4, CompressionType.NONE):
        path = tmp_path / f"ok-{compression.name}.mcap"
        path.write_bytes(recording(compression))
        code, out, err = _replay(capsys, path)
        assert code == 0 and err == "", err
        assert "run r1 of graph 'g'" in out and "outcome: completed" in out and "2 nodes" in out


def _chunk_span(data: bytes) -> tuple[int, int]:
    """(offset, length) of the first chunk record's compressed data."""
    at = data.index(b"\x06", 8)  # opcode CHUNK follows the header record
    while True:
        length = struct.unpack_from("<Q", data, at + 1)[0]
        if data[at] == 0x06:
            break
        at += 9 + length
    body = at + 9
    # start, end, uncompressed size, crc, compression string, records length, records
    comp_len = struct.unpack_from("<I", data, body + 28)[0]
    records = body + 32 + comp_len
    return records + 8, struct.unpack_from("<Q", data, records)[0]


def test_every_bit_flip_in_the_chunk_is_refused(tmp_path, capsys):
    good = recording()
    start, length = _chunk_span(good)
    path = tmp_path / "flipped.mcap"
    refused = 0
    for i, offset in enumerate(range(start, start + length, max(1, length // 40))):
        damaged = bytearray(good)
        damaged[offset] ^= 1 << (i % 8)
        path.write_bytes(bytes(damaged))
        _assert_refused(capsys, path)
        refused += 1
    assert refused >= 20


def test_damaged_files_give_one_line_and_exit_2(tmp_path, capsys):
    good = recording()
    cases = {
        "not_mcap.mcap": (b"not a recording at all, just text\n" * 3, ("not an MCAP file",)),
        "truncated.mcap": (good[:len(good) // 2], ()),
        "empty.mcap": (b"", ()),
        "empty_schema.mcap": (recording(reply_schema="std_msgs/msg/Empty"),
                              ("std_msgs/msg/Empty", REPLY)),
    }
    unknown = bytearray(recording(CompressionType.NONE))
    channel_field = unknown.index(_cdr("Executed 'say'.")) - 22  # the message's channel id
    struct.pack_into("<H", unknown, channel_field, 78)
    cases["unknown_channel.mcap"] = (bytes(unknown), ())
    for name, (data, words) in cases.items():
        (tmp_path / name).write_bytes(data)
        _assert_refused(capsys, tmp_path / name, *words)


def test_the_serve_path_refuses_a_wrong_schema_before_serving(tmp_path, capsys):
    path = tmp_path / "empty_schema.mcap"
    path.write_bytes(recording(reply_schema="std_msgs/msg/Empty"))
    assert replay_main([str(path), "--serve", "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert "std_msgs/msg/Empty" in err and len(err.strip().splitlines()) == 1


def _bomb(declared: int) -> bytes:
    """A valid MCAP (without a summary section: every reader reads it from the start) whose
    first chunk expands to ``declared`` bytes of zeros."""
    good = recording(CompressionType.NONE, summary=False)
    out = io.BytesIO()
    compressor = zstandard.ZstdCompressor(level=1)
    with compressor.stream_writer(out, size=declared, closefd=False) as writer:
        block = bytes(1 << 20)
        for _ in range(declared // len(block)):
            writer.write(block)
    compressed = out.getvalue()
    chunk = (struct.pack("<QQQI", 0, 0, declared, 0) + struct.pack("<I", 4) + b"zstd"
             + struct.pack("<Q", len(compressed)) + compressed)
    record = b"\x06" + struct.pack("<Q", len(chunk)) + chunk
    header_end = 8 + 9 + struct.unpack_from("<Q", good, 9)[0]
    return good[:header_end] + record + good[header_end:]


def test_a_chunk_that_declares_gigabytes_is_refused_without_expanding_it(tmp_path):
    path = tmp_path / "bomb.mcap"
    path.write_bytes(_bomb(2 << 30))  # 2 GiB of zeros in a few hundred KB
    assert path.stat().st_size < 200_000
    script = ("import resource, sys\n"
              "resource.setrlimit(resource.RLIMIT_AS, (1_500_000_000, 1_500_000_000))\n"
              "from taig_ros.tools.recording.replay import main\n"
              f"sys.exit(main([{str(path)!r}]))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120)
    # (the child's address space is capped below what expanding the chunk would take)
    assert done.returncode == 2, done.stderr[-2000:]
    assert "declares" in done.stderr and str(path) in done.stderr
    assert "Traceback" not in done.stderr


def test_crcs_are_checked(tmp_path, capsys):
    data = bytearray(recording(CompressionType.NONE))
    at = data.index(b'"pid": "nap"') if b'"pid": "nap"' in data else data.index(b"nap")
    data[at:at + 3] = b"zap"  # same length, the CDR and JSON stay valid; only the CRC knows
    path = tmp_path / "crc.mcap"
    path.write_bytes(bytes(data))
    _assert_refused(capsys, path, "CRC")
