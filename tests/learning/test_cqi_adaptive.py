"""Adaptive CQI (issue 21 item 4): data-driven candidate thresholds and undoing a split that
stopped paying, both off by default so the thesis's CQI is unchanged."""
import numpy as np
import pytest

from cqi_learning.training import TrainConfig, train
from cqi_learning.trees.cqi import CQIParams, CQITree
from cqi_learning.trees.cqi_adaptive import maintain, split_gain


def test_data_thresholds_put_a_candidate_at_a_visited_value():
    tree = CQITree([0.0, 0.0], [10.0, 10.0], 2, CQIParams(n_splits=3, data_thresholds=16))
    box_only = {c["value"] for c in tree.candidates(0)}
    assert box_only <= {10 / 5 * p for p in range(1, 5)}  # p/(2n_S − 1) of the box before B visits
    rng = np.random.default_rng(0)
    states = rng.uniform(2.0, 3.0, size=(16, 2))  # all in a corner the box fractions miss
    for s in states:
        tree.update(s, 0, 1.0, s, True)
    assert maintain(tree)["placed"] == 1
    cands = tree.candidates(0)
    for m in range(2):
        values = [c["value"] for c in cands if c["feature"] == m]
        assert values == sorted(values)
        assert len(values) == 4  # n_S − 1 box fractions + n_S − 1 quantiles
        visited = [v for v in values if v in set(states[:, m])]
        assert len(visited) == 2  # the two quantiles are values a state had
        assert all(2.0 <= v < 3.0 for v in visited)
        fractions = [v for v in values if v not in visited]
        assert fractions == pytest.approx([10 / 3, 20 / 3])  # and the box's fractions p/n_S stay


def test_a_split_that_stops_paying_is_undone_and_the_leaf_can_split_again():
    tree = CQITree([0.0], [1.0], 2, CQIParams(n_splits=2, undo_below=1e-6,
                                               split_threshold_max=1e9))
    tree.force_split(0, 0)  # at 0.5; both sides then earn the same for the same action
    assert tree.n_nodes == 3
    rng = np.random.default_rng(1)
    for _ in range(1000):
        s = rng.uniform(0, 1, size=1)
        tree.update(s, 0, 1.0, s, True)
    assert split_gain(tree, 0) <= 1e-6
    assert maintain(tree)["undone"] == 1
    assert tree.n_nodes == 1 and tree.leaf_q.shape[1] == 2
    assert tree.act([0.2]) == 0 and tree.q_values([0.9])[0] > 0.9
    # the merged leaf has fresh candidates over the whole box and splits again when it pays
    assert [c["value"] for c in tree.candidates(0)] == [0.5]
    tree.force_split(0, 0)
    assert tree.n_nodes == 3


def test_a_split_that_pays_is_kept():
    tree = CQITree([0.0], [1.0], 2, CQIParams(n_splits=2, undo_below=1e-6,
                                               split_threshold_max=1e9))
    tree.force_split(0, 0)
    rng = np.random.default_rng(2)
    for _ in range(2000):
        s = rng.uniform(0, 1, size=1)
        a = int(rng.integers(2))
        good = 0 if s[0] < 0.5 else 1
        tree.update(s, a, 1.0 if a == good else 0.0, s, True)
    assert split_gain(tree, 0) > 1e-6
    assert maintain(tree)["undone"] == 0 and tree.n_nodes == 3


def test_undo_keeps_deeper_trees_consistent():
    tree = CQITree([0.0, 0.0], [1.0, 1.0], 2, CQIParams(n_splits=2, undo_below=1e-6,
                                                        split_threshold_max=1e9))
    tree.force_split(0, 0)        # x0 < 0.5: nodes 1, 2
    tree.force_split(1, 1)        # left: x1 < 0.5: nodes 3, 4
    tree.force_split(2, 1)        # right: x1 < 0.5: nodes 5, 6
    rng = np.random.default_rng(3)
    for _ in range(4000):
        s = rng.uniform(0, 1, size=2)
        tree.update(s, 0 if s[0] < 0.5 else 1, 1.0, s, True)
    assert maintain(tree)["undone"] == 2  # the two x1 splits never changed the action
    assert tree.n_nodes == 3
    assert tree.act([0.1, 0.9]) == 0 and tree.act([0.9, 0.1]) == 1
    assert sorted(tree.slot_node[: tree.cnt[1]].tolist()) == [1, 2]


def test_defaults_leave_cqi_as_the_thesis_has_it():
    p = CQIParams()
    assert p.data_thresholds == 0 and p.undo_below == 0.0
    tree = CQITree([0.0], [1.0], 2, p)
    assert tree.par.shape == (8,) and not tree.adaptive  # the thesis's kernels' vector
    cfg = dict(env="CartPole-v1", method="cqi", n_splits=4, alpha=0.01, split_threshold_max=0.1,
               steps=3000, num_envs=2, warmup_steps=200, seed=0)
    a = train(TrainConfig(**cfg))
    b = train(TrainConfig(**cfg, data_thresholds=0, undo_below=0.0))
    assert a.tree_size == b.tree_size
    assert np.array_equal(a.learner.node_real[: a.tree_size], b.learner.node_real[: b.tree_size])
    c = train(TrainConfig(**cfg, data_thresholds=32))
    assert c.learner.n_candidates == 2 * a.learner.n_candidates


def test_options_are_refused_where_they_do_not_run():
    with pytest.raises(ValueError, match="gymnasium path"):
        TrainConfig(env="RobotNavigationB-v0", method="cqi2", data_thresholds=32)
    with pytest.raises(ValueError, match="reference_bugs"):
        CQIParams(undo_below=0.1, reference_bugs=True)
    with pytest.raises(ValueError, match="data_thresholds"):
        CQIParams(data_thresholds=2)
