"""``taig-gpsr run`` (in process, headless) and the ``make gpsr`` episode script: one JSON
result per command with its frame, subtask graph, outcome and score; exit 2 naming the bad
file; the episode's exit status; the language package never imports the task package."""
from __future__ import annotations

import json
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

from sim_robots.tasks.gpsr import cli

ROOT = Path(__file__).resolve().parents[2]


def _commands(tmp_path, *lines):
    path = tmp_path / "commands.txt"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return str(path)


def test_run_prints_one_json_result_per_command(tmp_path, capsys):
    commands = _commands(tmp_path, "# a comment", "find a pear in the kitchen", "",
                         "dance on the table")
    status = cli.main(["run", "--scenario", "episode_1", "--commands", commands])
    lines = capsys.readouterr().out.splitlines()
    assert status == 0
    results = [json.loads(line) for line in lines]
    assert [r["command"] for r in results] == ["find a pear in the kitchen",
                                               "dance on the table"]
    found, unknown = results
    assert found["frame"]["frame"] == "findobjcat"
    assert found["frame"]["parameters"] == {"object": "pear", "room": "kitchen"}
    assert (found["subtask_graph"], found["outcome"]) == ("findobjcat", "done")
    assert found["score"]["scored"] and found["score"]["success"], found["score"]
    assert "I found the pear in the kitchen. The task is done." in found["said"]
    assert unknown["frame"]["frame"] is None
    assert (unknown["subtask_graph"], unknown["outcome"]) == ("gpsr_not_served", "not served")
    assert unknown["score"]["scored"] and not unknown["score"]["success"]  # not served: failed
    assert "not understood" in unknown["score"]["why"]


def test_a_stuck_command_is_stopped_and_the_next_is_served(tmp_path, capsys):
    commands = _commands(tmp_path, "guide Robert to the bed", "find a pear in the kitchen")
    # 3 s without a word or a step: long enough for a scan on a loaded machine
    status = cli.main(["run", "--scenario", "episode_2", "--commands", commands,
                       "--stuck-after", "3"])
    results = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert status == 0
    assert [r["outcome"] for r in results] == ["stopped", "done"]
    assert results[0]["subtask_graph"] == "guidenostart"


@pytest.mark.parametrize("flag, value, kind", [
    ("--arena", "no/such/arena", "arena"),
    ("--scenario", "no_such_scenario", "scenario"),
    ("--commands", "no/such/commands.txt", "commands"),
    ("--map", "no/such/map.yaml", "map"),
])
def test_a_bad_file_exits_2_naming_it(tmp_path, capsys, flag, value, kind):
    argv = {"--scenario": "episode_1", "--commands": _commands(tmp_path, "find a pear")}
    argv[flag] = value
    status = cli.main(["run"] + [a for item in argv.items() for a in item])
    err = capsys.readouterr()
    assert status == 2
    assert err.out == ""
    assert f"bad {kind}" in err.err and Path(value).name in err.err, err.err


def test_an_empty_commands_file_and_a_bad_scenario_entry_are_named(tmp_path, capsys):
    empty = _commands(tmp_path, "# nothing", "")
    assert cli.main(["run", "--scenario", "episode_1", "--commands", empty]) == 2
    assert "no command in the file" in capsys.readouterr().err
    latin1 = tmp_path / "latin1.txt"
    latin1.write_bytes("find the caf\xe9 in the kitchen\n".encode("latin-1"))
    assert cli.main(["run", "--scenario", "episode_1", "--commands", str(latin1)]) == 2
    err = capsys.readouterr().err
    assert "bad commands" in err and "latin1.txt" in err
    scenario = tmp_path / "bad.yaml"
    scenario.write_text("taig_gpsr_scenario: 1\npeople:\n  - {name: Nobody, gender: male, "
                        "shirt: red, pose: standing, gesture: none, location: couch}\n"
                        "objects: {}\nabsent: []\n", encoding="utf-8")
    assert cli.main(["run", "--scenario", str(scenario), "--commands",
                     _commands(tmp_path, "find a pear")]) == 2
    err = capsys.readouterr().err
    assert "bad scenario" in err and "bad.yaml" in err and "person 0" in err


def test_the_language_package_and_the_cli_do_not_import_the_task_modules():
    code = ("import sys, sim_robots.tasks.gpsr.cli, sim_robots.tasks.gpsr.language.frame_parser_node; "
            "own = ('sim_robots.tasks.gpsr', 'sim_robots.tasks.gpsr.cli'); "
            "task = [m for m in sys.modules if m.startswith('sim_robots.tasks.gpsr') and m not in own "
            "and not m.startswith('sim_robots.tasks.gpsr.language')]; "
            "print(task); sys.exit(bool(task))")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_episode_script_exits_0_when_every_command_finished(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["gpsr_demo.py", "--out", str(tmp_path), "--generated",
                                      "1", "--stuck-after", "1", "--in-process"])
    with pytest.raises(SystemExit) as exit_:
        runpy.run_path(str(ROOT / "examples" / "gpsr_demo.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert exit_.value.code == 0, out
    assert "outcome: stopped" in out and "all commands finished" in out
    assert out.count("--- command") == 2
    for picture in ("gpsr_map.png", "gpsr_camera.png"):
        assert (tmp_path / picture).stat().st_size > 1000
