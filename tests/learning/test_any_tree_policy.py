"""Any tree → policy file → TAIG (issue 21, item 1): a scikit-learn tree over an environment's
observations and a VIPER tree are saved in the CQI family's policy file, which `evaluate`,
`export-tree` and `export-taig` take, and the exported TAIG run by the real `taig run` earns the
tree's return on the same seeds."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from cqi_learning.cli import main
from cqi_learning.envs.gym_adapter import make_gym_spec, rollouts
from cqi_learning.taig_export import run_tree_episode
from cqi_learning.training.policy_file import (
    FORMAT,
    load_policy,
    save_policy,
    sklearn_policy,
    sklearn_policy_document,
    spec_of,
)

BIN = os.path.dirname(sys.executable)
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CARTPOLE_ORACLE = os.path.join(ROOT, "results", "interpretable", "oracles", "CartPole-v1.json")


def cartpole_classifier(leaves: int = 6):
    """A scikit-learn tree fitted to the rule "push towards where the pole falls"."""
    from sklearn.tree import DecisionTreeClassifier

    spec = make_gym_spec("CartPole-v1")
    rng = np.random.default_rng(0)
    states = rollouts(spec, lambda x: int(rng.integers(2)), steps=3000, seed=1, record=True)[4]
    labels = (states[:, 2] + states[:, 3] > 0).astype(int)
    return DecisionTreeClassifier(max_leaf_nodes=leaves, random_state=0).fit(states, labels), \
        spec, states


@pytest.fixture(scope="module")
def sklearn_file(tmp_path_factory):
    clf, spec, states = cartpole_classifier()
    path = tmp_path_factory.mktemp("sk") / "policy.json"
    save_policy(str(path), sklearn_policy_document(clf, "CartPole-v1", seed=0,
                                                   hyper_parameters={"max_leaf_nodes": 6}))
    return path, clf, states


def test_a_sklearn_tree_is_saved_as_a_policy_file_that_acts_as_the_tree(sklearn_file):
    path, clf, states = sklearn_file
    doc = json.loads(path.read_text())
    assert doc["format"] == FORMAT and doc["method"] == "sklearn" and doc["env"] == "CartPole-v1"
    policy, doc = load_policy(str(path))
    assert policy.tree.feature_names[:4] == ["cart_position", "cart_velocity", "pole_angle",
                                             "pole_angular_velocity"]
    assert policy.tree.action_names == ["push_left", "push_right"]
    # float32 observations, as the environment gives them
    obs = states.astype(np.float32).astype(np.float64)
    assert [policy.act(x) for x in obs] == clf.predict(obs).tolist()


def test_evaluate_and_export_tree_take_the_sklearn_policy_file(sklearn_file, tmp_path, capsys):
    path, _, _ = sklearn_file
    assert main(["evaluate", str(path), "--steps", "2000", "--epsilon", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["episodes"] >= 1 and out["avg_reward"] > 100
    assert main(["export-tree", str(path), "-o", str(tmp_path / "t.txt")]) == 0
    assert "pole_angular_velocity" in (tmp_path / "t.txt").read_text()


def test_a_tree_that_does_not_fit_the_environment_is_refused():
    from sklearn.tree import DecisionTreeClassifier

    spec = make_gym_spec("CartPole-v1")
    with pytest.raises(ValueError, match="fitted"):
        sklearn_policy(DecisionTreeClassifier(), spec)
    x = np.random.default_rng(0).normal(size=(50, 3))
    with pytest.raises(ValueError, match="reads 3 features"):
        sklearn_policy(DecisionTreeClassifier().fit(x, x[:, 0] > 0), spec)
    x = np.random.default_rng(0).normal(size=(50, 4))
    with pytest.raises(ValueError, match="not action indices"):
        sklearn_policy(DecisionTreeClassifier().fit(x, (x[:, 0] > 0) * 5), spec)


def _taig_run(command_dir, run_file, yaml_file, seed: int) -> float:
    env = {**os.environ, "PATH": BIN + os.pathsep + os.environ.get("PATH", ""),
           "TAIG_LEARN_RUN": str(run_file), "TAIG_LEARN_SEED": str(seed)}
    proc = subprocess.run([os.path.join(BIN, "taig"), "run", str(yaml_file), "--library",
                           "cqi_learning.taig_run:Library", "--memory",
                           "cqi_learning.taig_run:Memory"], cwd=command_dir, env=env,
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    m = re.search(r"episode return (\S+) in (\d+) steps \(seed (\d+)\)", proc.stdout)
    assert m and int(m.group(3)) == seed, proc.stdout + proc.stderr
    return float(m.group(1))


def _export_and_run(policy_path, out_dir, capsys):
    capsys.readouterr()
    assert main(["export-taig", str(policy_path), "--out-dir", str(out_dir), "--episodes", "5",
                 "--validation-episodes", "4", "--max-steps", "500"]) == 0
    policy, doc = load_policy(str(policy_path))
    env = spec_of(doc).make_gym()
    # seed 2 is one of the validation episodes (rounding keeps its every action), 7 is not
    for seed in (2, 7):
        got = _taig_run(out_dir, out_dir / "learned_taig.run.json", out_dir / "learned_taig.yaml",
                        seed)
        assert got == run_tree_episode(policy, env, seed, max_steps=500)["return"], seed


def test_the_sklearn_trees_taig_earns_its_return_under_taig_run(sklearn_file, tmp_path, capsys):
    path, _, _ = sklearn_file
    _export_and_run(path, tmp_path / "taig", capsys)


@pytest.fixture(scope="module")
def viper_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("viper")
    path = d / "viper.json"
    assert main(["train", "--method", "viper", "--env", "CartPole-v1", "--oracle",
                 CARTPOLE_ORACLE, "--max-leaves", "4", "--viper-iterations", "2",
                 "--eval-steps", "0", "--no-progress", "--out", str(path)]) == 0
    return path


def test_train_method_viper_writes_the_cqi_policy_file(viper_file):
    doc = json.loads(viper_file.read_text())
    assert doc["format"] == FORMAT and doc["method"] == "viper" and doc["seed"] == 0
    assert doc["hyper_parameters"]["max_leaves"] == 4 and doc["leaves"] <= 4
    assert doc["oracle"] == CARTPOLE_ORACLE
    policy, _ = load_policy(str(viper_file))
    assert policy.n_nodes == doc["tree_size"] == 2 * doc["leaves"] - 1


def test_the_viper_trees_taig_earns_its_return_under_taig_run(viper_file, tmp_path, capsys):
    _export_and_run(viper_file, tmp_path / "taig", capsys)


def test_train_method_viper_refuses_what_does_not_apply(tmp_path, capsys):
    out = str(tmp_path / "x.json")
    assert main(["train", "--method", "viper", "--alpha", "0.1", "--out", out]) == 2
    assert "--alpha" in capsys.readouterr().err
    assert main(["train", "--method", "viper", "--env", "rn-b", "--out", out]) == 2
    assert "gymnasium tasks" in capsys.readouterr().err
    bad = tmp_path / "oracle.json"
    bad.write_text("{}")
    assert main(["train", "--method", "viper", "--oracle", str(bad), "--no-progress",
                 "--out", out]) == 1
    assert "not a DQN oracle file" in capsys.readouterr().err
    assert not os.path.exists(out)
