"""An exported TAIG runs with the one command `taig-learn export-taig` prints: the real `taig run`
CLI in a subprocess, with the adapter library and memory of cqi_learning.taig_run, earns the
tree's return on the same seeds."""
from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys

import pytest

from cqi_learning.cli import main
from cqi_learning.taig_export import run_tree_episode
from cqi_learning.training.policy_file import load_policy, spec_of

BIN = os.path.dirname(sys.executable)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    d = tmp_path_factory.mktemp("taig_run")
    policy = d / "policy.json"
    assert main(["train", "--env", "rn-b", "--method", "cqi2", "--steps", "200000",
                 "--eps-decay-steps", "30000", "--alpha", "0.01", "--H-S", "0.1", "--n-S", "8",
                 "--eval-steps", "0", "--no-progress", "--out", str(policy)]) == 0
    return d, policy


def _printed_command(capsys, out_dir, policy, *extra) -> str:
    capsys.readouterr()
    assert main(["export-taig", str(policy), "--out-dir", str(out_dir), "--episodes", "30",
                 "--max-steps", "200", *extra]) == 0
    lines = capsys.readouterr().out.splitlines()
    i = lines.index(next(line for line in lines if line.startswith("run it")))
    return lines[i + 1].strip()


def _run(command: str, seed: int, epsilon: float = 0.0) -> tuple[float, str]:
    env = {**os.environ, "PATH": BIN + os.pathsep + os.environ.get("PATH", ""),
           "TAIG_LEARN_SEED": str(seed), "TAIG_LEARN_EPSILON": str(epsilon)}
    proc = subprocess.run(["bash", "-c", command], env=env, capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    m = re.search(r"episode return (\S+) in (\d+) steps \(seed (\d+)\)", proc.stdout)
    assert m, proc.stdout + proc.stderr
    assert int(m.group(3)) == seed
    return float(m.group(1)), proc.stdout


@pytest.mark.parametrize("style", ["dimension", "per_dimension"])
def test_taig_run_earns_the_trees_return_on_the_same_seeds(exported, tmp_path, capsys, style):
    d, policy_path = exported
    command = _printed_command(capsys, tmp_path / style, policy_path, "--condition-style", style)
    words = shlex.split(command)
    assert words[0].startswith("TAIG_LEARN_RUN=") and words[1:3] == ["taig", "run"]
    assert "--library" in words and "--memory" in words
    policy, doc = load_policy(str(policy_path))
    env = spec_of(doc).make_gym()
    for seed, eps in ((11, 0.0), (12, 0.0), (13, 0.05)):
        got, stdout = _run(command, seed, eps)
        tree = run_tree_episode(policy, env, seed, max_steps=200, epsilon=eps)
        assert got == tree["return"], (seed, stdout)
        assert "halted" in stdout or "completed" in stdout


def test_the_adapter_says_what_is_missing(tmp_path):
    env = {**os.environ, "PATH": BIN + os.pathsep + os.environ.get("PATH", "")}
    env.pop("TAIG_LEARN_RUN", None)
    graph = tmp_path / "g.yaml"
    graph.write_text("name: g\nnodes: []\n")
    proc = subprocess.run([os.path.join(BIN, "taig"), "run", str(graph), "--library",
                           "cqi_learning.taig_run:Library"], env=env, capture_output=True,
                          text=True, timeout=60, check=False)
    assert proc.returncode == 2 and "TAIG_LEARN_RUN" in proc.stderr
