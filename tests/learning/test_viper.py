"""VIPER: Q-gap weights, resampling, the DAgger loop, the numpy DQN oracle, ``reproduce interpretable``."""
from __future__ import annotations

import json
import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from cqi_learning.baselines.qnet import Adam, DQNConfig, QNetwork, eval_seed, train_dqn
from cqi_learning.baselines.viper import q_gap, resample, sklearn_to_decision_tree, viper
from cqi_learning.cli import main
from cqi_learning.envs.gym_adapter import GymEnvSpec, rollouts
from cqi_learning.experiments.interpretable import leaves_verdict, oracle_path, verdict


class TwoExits(gym.Env):
    """A line [0, 10] with an exit at each end; start anywhere, -1 a step, step length 1."""

    def __init__(self):
        self.observation_space = spaces.Box(0.0, 10.0, (1,), dtype=np.float64)
        self.action_space = spaces.Discrete(2)  # 0 left, 1 right

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x = float(self.np_random.uniform(0.5, 9.5))
        return np.array([self.x]), {}

    def step(self, action):
        self.x += -1.0 if action == 0 else 1.0
        done = self.x <= 0.0 or self.x >= 10.0
        return np.array([min(max(self.x, 0.0), 10.0)]), -1.0, done, False, {}


def steps_out(x, direction):
    return math.ceil(x) if direction == 0 else math.ceil(10.0 - x)


class ExactOracle:
    """Q*(x, a) of :class:`TwoExits` (γ = 1): one step, then the nearer exit from there."""

    def __init__(self):
        self.act_calls = 0
        self.q_calls = 0

    def _q(self, x):
        out = []
        for a in (0, 1):
            x2 = x - 1 if a == 0 else x + 1
            rest = 0 if x2 <= 0 or x2 >= 10 else min(steps_out(x2, 0), steps_out(x2, 1))
            out.append(-1.0 - rest)
        return out

    def q(self, states):
        self.q_calls += 1
        return np.array([self._q(float(s[0])) for s in np.atleast_2d(states)])

    def act(self, x):
        self.act_calls += 1
        return int(np.argmax(self.q(x)[0]))


@pytest.fixture
def two_exits():
    if "TwoExitsTest-v0" not in gym.registry:
        gym.register("TwoExitsTest-v0", entry_point=TwoExits, max_episode_steps=50)
    return GymEnvSpec("TwoExitsTest-v0", 1, 2, np.array([0.0]), np.array([10.0]), ["x"],
                      ["left", "right"])


def test_q_gap_is_value_minus_the_worst_action():
    q = np.array([[1.0, 3.0, -2.0], [0.5, 0.5, 0.5], [-4.0, -1.0, -3.0]])
    np.testing.assert_allclose(q_gap(q), [5.0, 0.0, 3.0])
    with pytest.raises(ValueError, match=r"\(n, n_actions\)"):
        q_gap(np.zeros(3))


def test_resampling_follows_the_q_gap_and_never_draws_zero_weight_states():
    rng = np.random.default_rng(0)
    w = np.array([0.0, 1.0, 3.0, 0.0])
    idx = resample(w, 40_000, rng)
    counts = np.bincount(idx, minlength=4)
    assert counts[0] == 0 and counts[3] == 0
    assert counts[2] / counts[1] == pytest.approx(3.0, rel=0.05)
    assert np.unique(resample(np.zeros(5), 500, rng)).size == 5  # all zero: uniform
    with pytest.raises(ValueError, match="non-negative"):
        resample(np.array([1.0, -1.0]), 3, rng)


def test_viper_distils_the_exact_oracle_with_dagger_after_the_first_iteration(two_exits):
    oracle = ExactOracle()
    res = viper(two_exits, oracle, max_leaves=2, iterations=4, episodes_per_iteration=30,
                validation_episodes=8, seed=1)
    # DAgger: the oracle acts only in iteration 0's roll-outs; later ones run the last tree,
    # while the oracle still labels (q) every iteration's states
    first = sum(r["dataset"] for r in res.iterations[:1])
    assert oracle.act_calls == first
    assert oracle.q_calls >= 4 + oracle.act_calls
    sizes = [r["dataset"] for r in res.iterations]
    assert sizes == sorted(sizes) and sizes[0] < sizes[-1]  # the dataset aggregates
    # two leaves suffice: split near the middle, left of it go left
    assert res.n_leaves == 2
    thr = res.tree.tree_.threshold[0]
    assert 4.7 <= thr <= 5.3  # between the data points nearest the true boundary, 5
    best = max(r["validation_return"] for r in res.iterations)
    assert res.iterations[res.best_iteration]["validation_return"] == best
    tree_ret = rollouts(two_exits, res.act, episodes=20, seed=9)[0]
    oracle_ret = rollouts(two_exits, ExactOracle().act, episodes=20, seed=9)[0]
    assert np.mean(tree_ret != oracle_ret) <= 0.1  # only starts between data points and 5 differ
    assert tree_ret.mean() >= oracle_ret.mean() - 0.1


def test_the_sklearn_tree_becomes_a_decision_tree_with_the_same_actions():
    from sklearn.tree import DecisionTreeClassifier

    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, (600, 3)).astype(np.float32).astype(np.float64)
    y = (x[:, 0] > 0.2).astype(int) + (x[:, 2] > -0.5).astype(int)
    tree = DecisionTreeClassifier(max_leaf_nodes=6, random_state=0).fit(x, y)
    plain = sklearn_to_decision_tree(tree, ["a", "b", "c"], ["l", "m", "r"])
    # and float32 values at and next to every threshold (sklearn compares float32(x) <= t)
    t32 = tree.tree_.threshold[tree.tree_.feature >= 0].astype(np.float32)
    near = np.concatenate([t32, np.nextafter(t32, np.float32(-2)), np.nextafter(t32, np.float32(2))])
    probes = np.vstack([x, np.tile(near.astype(np.float64)[:, None], 3)])
    np.testing.assert_array_equal([plain.act(p) for p in probes], tree.predict(probes))


def test_qnetwork_gradients_match_finite_differences():
    net = QNetwork(3, 2, low=[-1, -1, -1], high=[1, 1, 1], hidden=(5, 4), seed=2)
    rng = np.random.default_rng(1)
    x, a, y = rng.normal(size=(7, 3)), rng.integers(0, 2, 7), rng.normal(size=7) * 0.3
    grads, _ = net.gradients(x, a, y)
    for k in (0, 3, 4):
        w = net.weights[k]
        i = np.unravel_index(1 % w.size, w.shape)
        old = w[i]
        w[i] = old + 1e-6
        up = net.gradients(x, a, y)[1]
        w[i] = old - 1e-6
        down = net.gradients(x, a, y)[1]
        w[i] = old
        assert grads[k][i] == pytest.approx((up - down) / 2e-6, rel=1e-4, abs=1e-8)


def test_adam_descends_a_quadratic():
    p = [np.array([3.0, -2.0])]
    opt = Adam(p, lr=0.1)
    for _ in range(300):
        opt.step([2 * p[0]])
    np.testing.assert_allclose(p[0], [0.0, 0.0], atol=1e-2)


def test_dqn_learns_the_two_exits_task(two_exits):
    cfg = DQNConfig(steps=3_000, lr=3e-3, gamma=0.99, batch=32, buffer=3_000,
                    learning_starts=200, train_freq=1, gradient_steps=1, target_update=100,
                    exploration_fraction=0.3, final_eps=0.05, hidden=(16, 16),
                    eval_every=1_000, eval_episodes=5)
    res = train_dqn(two_exits, cfg, seed=0)
    dqn = rollouts(two_exits, res.net.act, episodes=20, seed=3)[0].mean()
    best = rollouts(two_exits, ExactOracle().act, episodes=20, seed=3)[0].mean()
    rng = np.random.default_rng(0)
    rand = rollouts(two_exits, lambda x: rng.integers(2), episodes=20, seed=3)[0].mean()
    assert dqn >= best - 0.5 and dqn > rand + 3
    # the weights kept are the best periodic evaluation's, and they still earn its return
    assert res.best_step % 1_000 == 0 and res.best_step > 0
    again = rollouts(two_exits, res.net.act, episodes=cfg.eval_episodes,
                     seed=eval_seed(0, res.best_step))[0].mean()
    assert again == res.best_eval_return
    doc = json.loads(json.dumps(res.net.to_dict()))
    again = QNetwork.from_dict(doc)
    np.testing.assert_allclose(again.q([[2.0], [7.0]]), res.net.q([[2.0], [7.0]]))


def test_the_leaves_verdict_finds_the_smallest_viper_tree_that_holds_cqis_return():
    def summary(cqi_return, cqi_leaves, fixed):
        return {"cqi": {"return": {"mean": cqi_return}, "leaves": {"mean": cqi_leaves}},
                "fixed_budgets": {str(b): {"return": {"mean": r}} for b, r in fixed.items()}}

    text = leaves_verdict(summary(130.0, 12.0, {2: 205.0, 4: 496.0, 8: 450.0}))
    assert text.startswith("at fewer leaves: VIPER wins") and "with 2 leaves" in text
    text = leaves_verdict(summary(300.0, 3.0, {2: 205.0, 4: 496.0, 8: 450.0}))
    assert text.startswith("at fewer leaves: CQI wins") and "with 4 leaves" in text
    assert leaves_verdict(summary(300.0, 4.0, {2: 205.0, 4: 496.0})).startswith(
        "at fewer leaves: tie")
    assert leaves_verdict(summary(-400.0, 19.4, {2: -500.0, 4: -500.0})).startswith(
        "no VIPER tree of 2/4 leaves reaches CQI's return")


def test_verdict_needs_more_than_two_standard_errors():
    assert verdict([10, 11, 12], [10.5, 11.5, 11]).startswith("tie")
    assert verdict([100, 101, 99], [10, 11, 12]).startswith("CQI earns more")
    assert verdict([1, 2, 3], [50, 52, 51]).startswith("VIPER earns more")


def test_reproduce_interpretable_prints_both_methods_with_sizes_and_wall_times(tmp_path, capsys):
    """A reduced run: CartPole, 2 seeds, a tiny untrained oracle saved where the run looks."""
    out = tmp_path / "interp"
    net = QNetwork(4, 2, low=[-4.8, -3, -0.42, -3.5], high=[4.8, 3, 0.42, 3.5], hidden=(8,),
                   seed=0)
    path = oracle_path(str(out), "CartPole-v1")
    (out / "oracles").mkdir(parents=True)
    with open(path, "w") as fh:
        json.dump({"env": "CartPole-v1", "seed": 0, "eval_return_mean": 9.0,
                   "eval_return_sd": 1.0, "dqn": {"config": {"hidden": [8]}, "seconds": 0.0},
                   "net": net.to_dict()}, fh)
    assert main(["reproduce", "interpretable", "--envs", "CartPole-v1", "--trials", "2",
                 "--scale", "0.05", "--out-dir", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "CartPole-v1      CQI" in text and "CartPole-v1      VIPER" in text
    assert "verdict:" in text and "Made by: taig-learn reproduce interpretable" in text
    assert "at fewer leaves: " in text or "no VIPER tree of 2/4/8 leaves" in text
    assert "VIPER at fixed budgets: 2 leaves" in text
    doc = json.loads((out / "comparison.json").read_text())
    s = doc["summaries"][0]
    for run_c, run_v in zip(s["runs"]["cqi"], s["runs"]["viper"]):
        assert run_v["budget"] == max(2, run_c["leaves"])  # matched leaf budgets
        assert run_v["leaves"] <= run_v["budget"] and run_c["seconds"] > 0
    assert set(s["fixed_budgets"]) == {"2", "4", "8"}
    assert all(b["leaves"]["mean"] <= int(k) for k, b in s["fixed_budgets"].items())
    # a second run with the same settings reuses the run file instead of training again
    before = (out / "runs" / "CartPole-v1.json").read_text()
    assert main(["reproduce", "interpretable", "--envs", "CartPole-v1", "--trials", "2",
                 "--scale", "0.05", "--out-dir", str(out)]) == 0
    assert "reusing" in capsys.readouterr().err
    assert (out / "runs" / "CartPole-v1.json").read_text() == before
    assert main(["reproduce", "interpretable", "--envs", "Pong-v5", "--out-dir",
                 str(out), "--quiet"]) == 1
    assert "no CQI setup for 'Pong-v5'" in capsys.readouterr().err


@pytest.mark.parametrize("results, args", [
    ("interpretable", []),
    ("interpretable_lunarlander", ["--envs", "LunarLander-v3", "--scale", "0.5"]),
])
def test_the_committed_comparison_is_what_its_run_files_print(tmp_path, capsys, results, args):
    """The committed table and verdicts are the ones the committed per-task run files give: the
    command in comparison.txt, re-run on a copy, reuses every run file and prints the same text."""
    import shutil
    from pathlib import Path

    committed = Path(__file__).resolve().parents[2] / "results" / results
    copy = tmp_path / results
    shutil.copytree(committed, copy)
    assert main(["reproduce", "interpretable", "--trials", "5", *args, "--out-dir", str(copy),
                 "--quiet"]) == 0
    printed = capsys.readouterr().out
    expected = (committed / "comparison.txt").read_text().replace(f"results/{results}", str(copy))
    assert expected.strip() in printed
    assert "verdict: " in printed
