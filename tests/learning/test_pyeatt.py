"""The Pyeatt Method baseline: history lists, the two-distribution test, splitting."""
from __future__ import annotations

import numpy as np
import pytest

from cqi_learning.trees.cqi import FEAT, LEFT, RIGHT, SLOT, THR
from cqi_learning.trees.pyeatt import PyeattParams, PyeattTree, best_history_split, welch_t


def test_welch_t_matches_the_textbook_formula():
    rng = np.random.default_rng(0)
    x, y = rng.normal(0, 1, 40), rng.normal(0.5, 2, 70)
    expected = (x.mean() - y.mean()) / np.sqrt(x.var(ddof=1) / 40 + y.var(ddof=1) / 70)
    assert welch_t(x, y) == pytest.approx(expected)
    assert welch_t(np.ones(5), np.ones(5)) == 0.0
    assert welch_t(np.ones(5), np.zeros(5)) == np.inf


def test_critical_value_is_the_two_sided_normal_quantile():
    assert PyeattParams(significance=0.05).t_critical == pytest.approx(1.959964, abs=1e-5)
    assert PyeattParams(significance=0.01).t_critical == pytest.approx(2.575829, abs=1e-5)


def test_history_fills_then_is_cleared_and_a_state_dependent_change_splits():
    p = PyeattParams(alpha=0.5, gamma=0.0, history_min=200, min_group=20)
    t = PyeattTree(2, 2, p)
    rng = np.random.default_rng(1)
    split_at = None
    for i in range(200):
        s = rng.uniform(0, 10, 2)
        # action 0 is worth +1 left of x = 3 and -1 right of it: two distributions of changes
        split = t.update(s, 0, 1.0 if s[0] < 3 else -1.0, s, True)
        if i < 199:
            assert not split and t.history_length(0) == i + 1
        else:
            split_at = split
    assert split_at
    assert int(t.node_int[0, FEAT]) == 0
    assert 2.0 < t.node_real[0, THR] < 4.0 or 4.0 < t.node_real[0, THR] < 6.5
    left, right = int(t.node_int[0, LEFT]), int(t.node_int[0, RIGHT])
    assert t.history_length(left) == 0 and t.history_length(right) == 0
    q_parent = t.leaf_q[t.node_int[left, SLOT]]
    assert np.array_equal(q_parent, t.leaf_q[t.node_int[right, SLOT]])


def test_one_distribution_does_not_split_and_the_list_is_cleared():
    p = PyeattParams(alpha=0.1, gamma=0.0, history_min=400, min_group=30, significance=0.01)
    t = PyeattTree(3, 2, p)
    rng = np.random.default_rng(7)
    for _ in range(400):
        s = rng.uniform(0, 1, 3)
        assert not t.update(s, 1, float(rng.normal()), s, True)
    assert t.n_nodes == 1
    assert t.history_length(0) == 0


def test_the_cut_is_at_the_boundary_between_distinct_values_nearest_the_median():
    hist_s = np.zeros((1, 100, 1), dtype=np.float32)
    hist_s[0, :60, 0] = 0.0
    hist_s[0, 60:, 0] = 1.0
    dq = np.zeros((1, 100))
    dq[0, :60] = np.random.default_rng(0).normal(1.0, 0.1, 60)
    dq[0, 60:] = np.random.default_rng(1).normal(-1.0, 0.1, 40)
    f, u, t = best_history_split(hist_s, dq, 0, 100, 10)
    assert f == 0 and u == pytest.approx(0.5) and t > 10
    # a constant dimension has no cut
    hist_s[0, :, 0] = 3.0
    assert best_history_split(hist_s, dq, 0, 100, 10)[0] == -1


def test_pyeatt_trees_grow_big_on_robot_navigation():
    from cqi_learning.training import TrainConfig, evaluate, train

    res = train(TrainConfig(method="pyeatt", env="rn-a", steps=60_000, eps_decay_steps=20_000,
                            alpha=0.5, history_min=1000))
    assert res.tree_size > 15
    ev = evaluate(res, steps=2000)
    assert ev.n_episodes > 0


def test_parameter_validation():
    with pytest.raises(ValueError, match="history_min"):
        PyeattParams(history_min=2)
    with pytest.raises(ValueError, match="min_group"):
        PyeattParams(history_min=100, min_group=80)
    with pytest.raises(ValueError, match="significance"):
        PyeattParams(significance=1.5)
