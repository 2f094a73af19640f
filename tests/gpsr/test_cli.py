"""``taig-gpsr``: parse (one sentence or a batch), generate, and its exit statuses."""
from __future__ import annotations

import io
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from sim_robots.tasks.gpsr.cli import main
from tests.gpsr.arenas import TINY, write_arena


def run(capsys, *argv, stdin=None):
    if isinstance(stdin, bytes):
        sys.stdin = io.TextIOWrapper(io.BytesIO(stdin), encoding="utf-8")
    elif stdin is not None:
        sys.stdin = io.StringIO(stdin)
    try:
        code = main(list(argv))
    finally:
        sys.stdin = sys.__stdin__
    out, err = capsys.readouterr()
    return code, out, err


def test_parse_prints_one_frame(capsys):
    code, out, _ = run(capsys, "parse", "find the largest apple in the bed")
    assert code == 0
    assert json.loads(out) == {
        "frame": "findobjcatextreme", "raw": "find the largest apple in the bed",
        "parameters": {"obj_property": "largest", "object": "apple"}, "incomplete": True,
        "missing": [], "unexpected": {"room": "bed"}}


def test_parse_exit_3_when_nothing_matched(capsys):
    code, out, _ = run(capsys, "parse", "--frameset", "yesno", "bring me the orange")
    assert code == 3 and json.loads(out)["frame"] is None


def test_batch_prints_one_line_per_input_line(capsys):
    lines = ["bring me the", "", "hello there", "deliver the fork to robin at the desk", "yes"]
    code, out, _ = run(capsys, "parse", "-", stdin="\n".join(lines) + "\n")
    frames = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and len(frames) == len(lines)
    assert [f["raw"] for f in frames] == lines
    assert [f["frame"] for f in frames] == ["retrieveobj", None, None, "deliverobjname", None]


def test_batch_survives_bytes_that_are_not_utf8(capsys):
    code, out, _ = run(capsys, "parse", "--frameset", "yesno", "-",
                       stdin=b"yes\n\xff\xfe\n\xffno\xfe way\nyeah sure\r\n")
    frames = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and [f["frame"] for f in frames] == ["yes", None, "no", "yes"]


def test_bad_arena_exits_2_naming_the_file(capsys, tmp_path):
    code, _, err = run(capsys, "parse", "--arena", str(tmp_path / "none"), "x")
    assert code == 2 and "not an arena directory" in err
    bad = write_arena(tmp_path / "bad", {**TINY, "Names.xml": "<names><name>Ann</name>"})
    for argv in (["parse", "-"], ["generate", "-n", "1"]):
        code, out, err = run(capsys, argv[0], "--arena", str(bad), *argv[1:], stdin="x\n")
        assert code == 2 and out == "" and "Names.xml" in err


def test_generate_is_seeded_json_lines(capsys, tmp_path):
    arena = str(write_arena(tmp_path / "tiny", TINY))
    code, out, _ = run(capsys, "generate", "--arena", arena, "-n", "5", "--seed", "3",
                       "--incomplete")
    lines = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and len(lines) == 5
    assert all(set(line) == {"text", "frame"} and line["frame"]["incomplete"] for line in lines)
    assert run(capsys, "generate", "--arena", arena, "-n", "5", "--seed", "3",
               "--incomplete")[1] == out
    code, _, err = run(capsys, "generate", "--frameset", "yesno", "--incomplete", "-n", "1")
    assert code == 2 and "no incomplete command" in err


def test_console_script_is_deterministic_across_processes(tmp_path):
    """Generate and parse in processes with different hash seeds: the same commands, and every
    parsed line agrees with its generated frame."""
    script = Path(sys.executable).with_name("taig-gpsr")
    if not script.exists():
        pytest.skip("taig-gpsr is not installed in this environment")

    def run_script(hash_seed, *argv, text=None):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        return subprocess.run([str(script), *argv], input=text, capture_output=True, text=True,
                              env=env, check=True, timeout=120).stdout

    generated = [run_script(seed, "generate", "-n", "60", "--seed", "1", "--incomplete")
                 for seed in ("1", "2")]
    assert generated[0] == generated[1]
    commands = [json.loads(line) for line in generated[0].splitlines()]
    texts = "".join(c["text"] + "\n" for c in commands)
    outputs = [[json.loads(line) for line in run_script(seed, "parse", "-", text=texts).splitlines()]
               for seed in ("1", "2")]
    assert outputs[0] == outputs[1] == [c["frame"] for c in commands]


def test_a_reader_that_stops_reading_ends_the_output_quietly():
    """``taig-gpsr generate -n 5000 | head -1``: no traceback, status 0."""
    script = Path(sys.executable).with_name("taig-gpsr")
    if not script.exists():
        pytest.skip("taig-gpsr is not installed in this environment")
    proc = subprocess.Popen([str(script), "generate", "-n", "5000", "--seed", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert json.loads(proc.stdout.readline())["text"]
    proc.stdout.close()
    _, err = proc.communicate(timeout=120)
    assert (proc.returncode, err) == (0, b"")


def test_parse_help_lists_every_frameset(capsys):
    from sim_robots.tasks.gpsr.language.parser import SERVED_FRAMESETS

    with pytest.raises(SystemExit) as info:
        main(["parse", "--help"])
    out = capsys.readouterr().out
    assert info.value.code == 0
    for frameset in SERVED_FRAMESETS:
        assert re.search(rf"\b{frameset}\b", out), frameset
    assert "location" in SERVED_FRAMESETS and "robocup" in SERVED_FRAMESETS


def test_parse_a_chained_command_and_a_location(capsys):
    code, out, _ = run(capsys, "parse", "meet Mary in the bedroom and answer her question")
    data = json.loads(out)
    assert code == 0 and data["frame"] == "sequence"
    assert [(s["frame"], s["parameters"]) for s in data["steps"]] == [
        ("meet_name", {"name": "mary", "room": "bedroom"}), ("answer", {"name": "mary"})]
    code, out, _ = run(capsys, "parse", "--frameset", "location", "she is by the bed")
    assert code == 0 and json.loads(out)["parameters"] == {"beacon": "bed"}


def test_generate_the_current_set_in_a_markdown_arena(capsys):
    from sim_robots.tasks.gpsr.language.arena import default_lists_dir

    code, out, _ = run(capsys, "generate", "--frameset", "robocup", "--arena",
                       str(default_lists_dir() / "arena_md"), "-n", "20", "--seed", "4")
    lines = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and len(lines) == 20
    assert any(line["frame"]["frame"] == "sequence" for line in lines)
    with pytest.raises(SystemExit) as info:  # location is a parse-only frameset
        main(["generate", "--frameset", "location", "-n", "1"])
    assert info.value.code == 2 and "invalid choice" in capsys.readouterr().err
