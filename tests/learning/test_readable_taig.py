"""Readable TAIGs (issue 21, item 2): conditions named after the environment's features,
thresholds with the fewest digits that keep every action on a validation set, redundant IFs
merged, and run files that hold the policy's path relative to themselves."""
from __future__ import annotations

import json

import numpy as np

from cqi_learning.envs.gym_adapter import KNOWN_NAMES, make_gym_spec
from cqi_learning.taig_export import (
    SubtaskFeature,
    feature_identifier,
    library_for,
    named_condition_pids,
    readable_tree,
    round_between,
    round_thresholds,
    tree_actions,
    tree_to_graph,
    tree_to_taig,
)
from cqi_learning.taig_run import run_settings, write_run_file
from cqi_learning.training import TreePolicy, make_env_spec
from cqi_learning.trees import DecisionTree
from taig_core import NodeType, graph_to_listing, validate


def test_gymnasium_tasks_use_the_documented_observation_names():
    assert make_gym_spec("CartPole-v1").feature_names == [
        "cart_position", "cart_velocity", "pole_angle", "pole_angular_velocity"]
    assert make_gym_spec("MountainCar-v0").feature_names == ["position", "velocity"]
    assert make_gym_spec("Acrobot-v1").feature_names == [
        "cos_theta1", "sin_theta1", "cos_theta2", "sin_theta2", "theta1_velocity",
        "theta2_velocity"]
    assert KNOWN_NAMES["LunarLander"][0] == [
        "x", "y", "x_velocity", "y_velocity", "angle", "angular_velocity", "left_leg_contact",
        "right_leg_contact"]
    assert make_env_spec("rn-b").feature_names == ["agent_x", "agent_y", "hole_x", "hole_y",
                                                   "past"]


def test_unnamed_features_are_x0_x1():
    assert make_gym_spec("FrozenLake-v1").feature_names == ["x0"]
    assert feature_identifier(None, 3) == "x3" and feature_identifier("", 0) == "x0"


def test_condition_ids_come_from_feature_names_and_stay_unique():
    assert feature_identifier("(pole_angle + pole_angular_velocity)", 4) == \
        "pole_angle_plus_pole_angular_velocity"
    assert feature_identifier("(agent_x == hole_x)", 5) == "agent_x_equals_hole_x"
    assert named_condition_pids(["a b", "a-b", "c"], 4) == [
        "a_b_less_than", "a_minus_b_less_than", "c_less_than", "x3_less_than"]
    assert named_condition_pids(["a b", "a_b"], 2) == ["a_b_0_less_than", "a_b_1_less_than"]


def _tree():
    """if f1 < 0.123456789: (if f0 < -2.7182818: a0 else a1) else (if f0 < 5.55555: a0 else a0)"""
    return DecisionTree([1, 0, -1, -1, 0, -1, -1], [0.123456789, -2.7182818, 0, 0, 5.55555, 0, 0],
                        [1, 2, -1, -1, 5, -1, -1], [4, 3, -1, -1, 6, -1, -1],
                        np.array([[0, 0], [0, 0], [1, 0], [0, 1], [0, 0], [1, 0], [1, 0.5]]),
                        ["speed", "gap"], ["brake", "go"])


def _digits(x: float) -> int:
    return len(f"{x:.17g}".lstrip("-").replace(".", "").lstrip("0").rstrip("0").split("e")[0])


def test_thresholds_get_the_fewest_digits_that_keep_every_action_on_the_states():
    tree = _tree()
    rng = np.random.default_rng(0)
    states = np.column_stack([rng.uniform(-5, 8, 2000), rng.uniform(-1, 1, 2000)])
    states[:5, 1] = [0.1234, 0.12345, 0.1235, 0.12, 0.13]  # states close to the root's split
    states[:5, 0] = 0.0  # ... on the side where the root's split changes the action
    rounded = round_thresholds(tree, states)
    assert np.array_equal(tree_actions(rounded, states), tree_actions(tree, states))
    assert np.array_equal(tree_actions(tree, states), [tree.act(s) for s in states])
    assert rounded.threshold[0] == 0.1235  # 0.123 would send 0.1234 right
    for n in (0, 1):  # one digit fewer changes an action on some state
        r = rounded.threshold[n]
        shorter = float(f"{r:.{_digits(r) - 1}g}")
        t = rounded.threshold.copy()
        t[n] = shorter
        other = DecisionTree(tree.feature, t, tree.left, tree.right, tree.q)
        assert _digits(r) == 1 or not np.array_equal(tree_actions(other, states),
                                                     tree_actions(tree, states))


def test_the_stage_threshold_stays_between_the_stage_values_and_sides():
    assert round_between(0.5, [0.0, 1.0], 0.0, 1.0) == 0.5
    assert round_between(0.4567, [0.0, 0.45, 1.0], 0.0, 1.0) == 0.5
    assert round_between(0.4567, [0.0, 0.45, 0.47, 1.0], 0.0, 1.0) == 0.46
    assert round_between(0.4567, [0.0, 0.456, 0.458, 1.0], 0.0, 1.0) == 0.457
    assert round_between(0.05, [], 0.0, 0.1) == 0.05  # 0.1 is not strictly between


def test_an_if_whose_branches_do_the_same_is_one_branch():
    tree = _tree()
    lib = library_for(TreePolicy(tree), tree.action_names, "named")
    before = tree_to_graph(tree, lib.action_pids, "g", "named")
    after = tree_to_graph(readable_tree(tree), lib.action_pids, "g", "named")
    ifs = [sum(n.type == NodeType.IF for n in g.nodes) for g in (before, after)]
    assert ifs == [3, 2]
    listing = graph_to_listing(after)
    assert "gap_less_than" in listing and "speed_less_than" in listing
    assert validate(after, lib) == []


def test_stage_trees_are_simplified_once_the_stage_branches_are_gone():
    # past < 0.5: (x < 3: a1 else a1) ... the first stage's tree is one action once split
    feature = [4, 0, -1, -1, 1, -1, -1]
    tree = DecisionTree(feature, [0.5, 3.0, 0, 0, 5.0, 0, 0], [1, 2, -1, -1, 5, -1, -1],
                        [4, 3, -1, -1, 6, -1, -1],
                        np.eye(3)[[0, 0, 1, 1, 0, 2, 0]],
                        ["agent_x", "agent_y", "hole_x", "hole_y", "past"], ["a", "b", "c"])
    spec = make_env_spec("rn-b")
    policy = TreePolicy(tree)
    lib = library_for(policy, spec.action_names, "named")
    f = SubtaskFeature(4, True, 0.5, 0.0, 1.0, 1, 1)
    plain = tree_to_taig(policy, f, lib.action_pids, condition_style="named")
    merged = tree_to_taig(policy, f, lib.action_pids, condition_style="named", simplify=True)
    assert merged.tree_stage1.n_nodes == 1 and plain.tree_stage1.n_nodes == 3
    assert merged.size < plain.size
    assert "past_less_than" in graph_to_listing(merged.graph)


def test_run_files_hold_the_policy_path_relative_to_themselves(tmp_path, monkeypatch):
    (tmp_path / "a" / "out").mkdir(parents=True)
    policy = tmp_path / "a" / "policy.json"
    policy.write_text("{}")
    run = write_run_file(str(tmp_path / "a" / "out" / "g.run.json"), str(policy), "named", 10)
    with open(run, encoding="utf-8") as fh:
        assert json.load(fh)["policy"] == "../policy.json"
    moved = tmp_path / "moved"
    (tmp_path / "a").rename(moved)
    monkeypatch.setenv("TAIG_LEARN_RUN", str(moved / "out" / "g.run.json"))
    monkeypatch.chdir(tmp_path)
    assert run_settings()["policy"] == str(moved / "out" / ".." / "policy.json")
