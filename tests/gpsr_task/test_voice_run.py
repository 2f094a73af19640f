"""GPSR by voice (issue 22, item 4): the speakers' answer to "Did you say ...?", the voice nodes
of the launch file, and ``taig-gpsr run --voice`` serving a spoken command end to end."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest
import yaml

from sim_robots.tasks.gpsr import cli
from sim_robots.tasks.gpsr.voice import confirmation_answer, voice_node_specs
from sim_robots.world import voices

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("robot, last, answer", [
    ("Did you say find a pear in the kitchen?", "Find a pear in the kitchen.", "yes"),
    ("Did you say find a bear in the kitchen?", "find a pear in the kitchen", "no"),
    ("Please say it again.", "find a pear in the kitchen", "find a pear in the kitchen"),
    ("I am going to the kitchen", "find a pear in the kitchen", None),
    ("Did you say yes?", None, None),
])
def test_a_speaker_confirms_only_what_they_said(robot, last, answer):
    assert confirmation_answer(robot, last) == answer


def test_the_launch_files_voice_nodes_are_the_ones_the_episode_starts():
    data = yaml.safe_load((ROOT / "config" / "launch" / "gpsr.launch.yaml").read_text())
    launched = {body["exec"]: body for entity in data["launch"] for kind, body in entity.items()
                if kind == "node" and body.get("if") == "$(var voice)"}
    specs = {spec.name: spec for spec in voice_node_specs("/pepper", "arena", snr_db=10.0)}
    assert set(launched) == set(specs) == {"room_microphone", "speech_recognizer"}
    for name, spec in specs.items():
        params = {p["name"] for p in launched[name]["param"]}
        assert set(spec.parameters) - {"seed", "robot_voice", "robot_speech_topic",
                                       "clean", "snr_db"} <= params, name
    sim = next(body for entity in data["launch"] for kind, body in entity.items()
               if kind == "node" and body["exec"] == "gpsr_sim")
    assert {"name": "voice", "value": "$(var voice)"} in sim["param"]
    assert voice_node_specs("/pepper", "a", snr_db=None)[0].parameters["clean"] is True


def _voice_ready() -> str | None:
    if not voices.flite_available():
        return "flite is not installed (make system-deps)"
    for module in ("pocketsphinx", "sim_robots.tasks.gpsr.language.speech_grammar"):
        try:
            if importlib.util.find_spec(module) is None:
                return f"{module} is not available (the voice extra, the ear branch)"
        except ModuleNotFoundError:
            return f"{module} is not available"
    return None


@pytest.mark.skipif(_voice_ready() is not None, reason=str(_voice_ready()))
def test_run_voice_serves_a_spoken_command_end_to_end(tmp_path, capsys):
    commands = tmp_path / "commands.txt"
    commands.write_text("find a pear in the kitchen\n", encoding="utf-8")
    status = cli.main(["run", "--voice", "--snr", "clean", "--scenario", "episode_1",
                       "--commands", str(commands)])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    result = json.loads(captured.out.splitlines()[-1])
    assert result["frame"]["frame"] == "findobjcat"
    assert (result["subtask_graph"], result["outcome"]) == ("findobjcat", "done")
    assert result["score"]["success"], result["score"]
    heard = [line for line in captured.err.splitlines() if line.startswith("heard operator:")]
    assert heard and "'find a pear in the kitchen'" in heard[0], captured.err
    assert "by voice (clean)" in captured.err


def test_run_refuses_a_bad_snr(tmp_path, capsys):
    commands = tmp_path / "commands.txt"
    commands.write_text("find a pear in the kitchen\n", encoding="utf-8")
    assert cli.main(["run", "--voice", "--snr", "loud", "--scenario", "episode_1",
                     "--commands", str(commands)]) == 2
    assert "--snr must be a number of dB or 'clean'" in capsys.readouterr().err
