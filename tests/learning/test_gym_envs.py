"""Any gymnasium task trains with the tree learners: bounds, warm-up, ``module:Attr``, refusals."""
from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest

from cqi_learning.cli import main
from cqi_learning.envs.gym_adapter import WARMUP_MARGIN, make_gym_spec
from cqi_learning.training import TrainConfig, evaluate, make_env_spec, train
from cqi_learning.training.policy_file import evaluate_policy, load_policy, spec_of

# A user's own environments, written to a module on sys.path and named as "module:Attr".
USER_MODULE = textwrap.dedent('''
    import gymnasium as gym
    import numpy as np
    from gymnasium import spaces


    class Corridor(gym.Env):
        """Walk right from 0 to 9 on a line; -1 a step. The velocity feature is unbounded."""

        def __init__(self, length=10):
            self.length = length
            self.observation_space = spaces.Box(np.array([0.0, -np.inf]),
                                                np.array([length - 1.0, np.inf]), dtype=np.float64)
            self.action_space = spaces.Discrete(2, start=-1)  # -1 left, 0 right

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            self.x, self.v = 0.0, 0.0
            return np.array([self.x, self.v]), {}

        def step(self, action):
            assert action in (-1, 0), action
            self.v = -3.0 if action == -1 else 3.0
            self.x = float(np.clip(self.x + (1 if action == 0 else -1), 0, self.length - 1))
            done = self.x >= self.length - 1
            return np.array([self.x, self.v]), -1.0, done, False, {}


    class Cells(Corridor):
        """The same walk with the position as a Discrete observation."""

        def __init__(self, length=10):
            super().__init__(length)
            self.observation_space = spaces.Discrete(length)

        def reset(self, *, seed=None, options=None):
            obs, info = super().reset(seed=seed)
            return int(obs[0]), info

        def step(self, action):
            obs, r, term, trunc, info = super().step(action)
            return int(obs[0]), r, term, trunc, info


    class Grid(Corridor):
        def __init__(self):
            super().__init__(10)
            self.observation_space = spaces.MultiDiscrete([10, 3])


    class Continuous(Corridor):
        def __init__(self):
            super().__init__(10)
            self.action_space = spaces.Box(-1.0, 1.0, (1,))


    class Nested(Corridor):
        def __init__(self):
            super().__init__(10)
            self.observation_space = spaces.Dict({"x": spaces.Discrete(10)})


    def not_an_env():
        return 42
''')


@pytest.fixture
def user_module(tmp_path, monkeypatch):
    (tmp_path / "user_envs_for_test.py").write_text(USER_MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    return "user_envs_for_test"


def test_bounds_come_from_the_observation_space_and_names_from_the_table():
    spec = make_gym_spec("MountainCar-v0")
    assert spec.obs_size == 2 and spec.n_actions == 3
    np.testing.assert_allclose(spec.low, [-1.2, -0.07], rtol=1e-6)
    np.testing.assert_allclose(spec.high, [0.6, 0.07], rtol=1e-6)
    assert not spec.unbounded.any()
    assert spec.feature_names == ["position", "velocity"]
    low, high = spec.warmup_bounds(steps=50)  # nothing unbounded: no warm-up, the space's own
    np.testing.assert_array_equal(low, spec.low)
    np.testing.assert_array_equal(high, spec.high)


def test_unbounded_dimensions_take_the_warm_up_range_with_a_margin():
    spec = make_gym_spec("CartPole-v1")
    assert spec.unbounded.tolist() == [False, True, False, True]
    low, high = spec.warmup_bounds(steps=2_000, seed=3)
    np.testing.assert_array_equal(low[[0, 2]], spec.low[[0, 2]])
    assert np.all(np.isfinite(low)) and np.all(np.isfinite(high))
    # random CartPole episodes reach cart speeds of about ±1 and pole speeds of about ±2
    assert low[1] < -0.5 and high[1] > 0.5 and low[3] < -1 and high[3] > 1
    assert high[1] - low[1] < 20 and high[3] - low[3] < 20
    with pytest.raises(ValueError, match="cart_velocity.*are unbounded.*warm-up"):
        spec.warmup_bounds(steps=0)


@pytest.mark.parametrize("method", ["pcqi", "cqi", "cqi2", "pyeatt"])
def test_every_method_trains_on_cartpole_through_the_vector_env(method):
    kw = {"n_splits": 4} if method in ("cqi", "cqi2") else {}
    if method == "pyeatt":
        kw["history_min"] = 500
    cfg = TrainConfig(method=method, env="CartPole-v1", steps=6_000, alpha=0.05,
                      split_threshold_max=0.1, num_envs=4, warmup_steps=500, **kw)
    res = train(cfg)
    assert res.steps_done == 6_000 and not res.interrupted
    assert res.episode_returns.size > 10  # random-ish CartPole episodes are short
    # every training step is one transition: episode lengths add up to at most the steps
    assert res.episode_returns.sum() <= 6_000  # +1 per step
    assert res.tree_size > 1, "the tree never split"
    ev = evaluate(res, episodes=3, epsilon=0.0)
    assert ev.n_episodes == 3 and ev.mean_return >= 8


def test_module_attr_env_trains_with_its_own_action_start_and_warm_up(user_module):
    name = f"{user_module}:Corridor"
    spec = make_env_spec(name)
    assert spec.action_start == -1 and spec.unbounded.tolist() == [False, True]
    cfg = TrainConfig(method="cqi", env=name, steps=4_000, alpha=0.2, n_splits=4,
                      split_threshold_max=0.01, gamma=0.9, num_envs=2, warmup_steps=200,
                      max_episode_steps=50)
    res = train(cfg)
    # velocity is only ever ±3: the warm-up range widened by the margin on each side
    np.testing.assert_allclose([res.spec.low[1], res.spec.high[1]],
                               [-3 - 6 * WARMUP_MARGIN, 3 + 6 * WARMUP_MARGIN])
    ev = evaluate(res, episodes=3, epsilon=0.0)
    assert ev.mean_return == -9.0  # walks straight right: 9 steps


@pytest.mark.parametrize("attr, size, high", [("Cells", 1, [9]), ("Grid", 2, [9, 2])])
def test_discrete_and_multidiscrete_observations_are_integer_features(user_module, attr, size,
                                                                      high):
    spec = make_env_spec(f"{user_module}:{attr}")
    assert spec.obs_size == size and spec.integer_obs
    assert spec.high.tolist() == high and spec.low.tolist() == [0] * size


@pytest.mark.parametrize("attr, message", [
    ("Continuous", "action space Box.*not supported.*Discrete actions"),
    ("Nested", "observation space Dict.*not supported.*Box, Discrete or MultiDiscrete"),
    ("not_an_env", "not a gymnasium environment"),
    ("Missing", "has no attribute 'Missing'"),
])
def test_unsupported_envs_are_refused_with_the_reason(user_module, attr, message):
    with pytest.raises(ValueError, match=message):
        make_env_spec(f"{user_module}:{attr}")


def test_unknown_names_are_refused_before_anything_runs():
    with pytest.raises(ValueError, match="not a built-in.*not a registered gymnasium id"):
        TrainConfig(env="NoSuchTask-v9")
    with pytest.raises(ValueError, match="cannot import module 'no_such_module_xyz'"):
        TrainConfig(env="no_such_module_xyz:Env")
    with pytest.raises(ValueError, match="num_envs must be >= 1"):
        TrainConfig(env="CartPole-v1", num_envs=0)


def test_cli_trains_saves_and_evaluates_a_gymnasium_task(tmp_path, capsys):
    out = tmp_path / "cartpole.json"
    assert main(["train", "--env", "CartPole-v1", "--method", "cqi", "--n-S", "4", "--H-S", "0.1",
                 "--steps", "5000", "--num-envs", "4", "--warmup-steps", "400",
                 "--eval-steps", "600", "--no-progress", "--out", str(out)]) == 0
    assert "trained cqi on CartPole-v1: 5000 steps" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert doc["env"] == "CartPole-v1"
    assert doc["hyper_parameters"]["num_envs"] == 4
    assert doc["hyper_parameters"]["warmup_steps"] == 400
    policy, doc = load_policy(str(out))
    assert policy.tree.feature_names[:2] == ["cart_position", "cart_velocity"]
    ev = evaluate_policy(policy, spec_of(doc), episodes=2, epsilon=0.0)
    assert ev.n_episodes == 2
    assert main(["evaluate", str(out), "--steps", "500", "--json"]) == 0
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env"] == "CartPole-v1"
    assert main(["train", "--env", "NoSuchTask-v9", "--no-progress",
                 "--out", str(tmp_path / "x.json")]) == 1
    assert "not a registered gymnasium id" in capsys.readouterr().err
    # an unusable task is a usage error (exit 2), found before training starts
    assert main(["train", "--env", "Pendulum-v1", "--out", str(tmp_path / "x.json")]) == 2
    err = capsys.readouterr().err  # refused before any progress bar is drawn
    assert "action space Box" in err and "not supported" in err and "%|" not in err
    assert not (tmp_path / "x.json").exists()


def test_the_leaf_budget_holds_on_the_gymnasium_path_too():
    common = dict(method="cqi", env="CartPole-v1", steps=20_000, alpha=0.2, n_splits=4,
                  split_threshold_max=0.01, num_envs=4, warmup_steps=500)
    free = train(TrainConfig(**common))
    capped = train(TrainConfig(**common, max_leaves=3))
    assert (free.tree_size + 1) // 2 > 3  # without the budget it grows past it
    assert (capped.tree_size + 1) // 2 == 3


@pytest.mark.filterwarnings("ignore:builtin type .* has no __module__:DeprecationWarning")
def test_lunar_lander_trains_with_box2d_from_the_learn_extra():
    """LunarLander-v3 (Box2D, from the ``learn`` extra's ``gymnasium[box2d]`` wheels) trains on
    the generic path: its eight features are named, its bounds are its space's, and the tree
    splits."""
    spec = make_gym_spec("LunarLander-v3")
    assert spec.obs_size == 8 and spec.n_actions == 4
    assert spec.feature_names[6:] == ["left_leg_contact", "right_leg_contact"]
    res = train(TrainConfig(method="cqi", env="LunarLander-v3", steps=3_000, alpha=0.2,
                            n_splits=4, split_threshold_max=0.01, num_envs=2, warmup_steps=300))
    np.testing.assert_array_equal(res.spec.low, spec.low)
    assert res.steps_done == 3_000 and res.tree_size > 1
