"""Chapter 8: FindSubtaskFeature, SplitTreesForWhile, Algorithm 7 to a real taig_core Graph that
the core executor runs in the environment, and Table 8.1's claims at reduced scale."""
from __future__ import annotations

import numpy as np
import pytest

from cqi_learning.experiments.reproduce import summarize_taig, taig_trial
from cqi_learning.experiments.trials import scaled_budget
from cqi_learning.taig_export import (
    DONE_PID,
    LESS_THAN_PID,
    EnvMemory,
    SubtaskFeature,
    changed_exactly_once,
    library_for,
    run_taig_episode,
    run_tree_episode,
    split_tree_for_while,
    taig_size,
    tree_to_graph,
    tree_to_taig,
)
from cqi_learning.training import TreePolicy, make_env_spec
from cqi_learning.trees import DecisionTree
from taig_core import (
    Executor,
    NodeType,
    graph_from_listing,
    graph_from_yaml,
    graph_to_listing,
    graph_to_yaml,
    validate,
)

PAST = 4  # Robot Navigation B's "past the hole" flag


def hand_tree() -> DecisionTree:
    """if past < 0.5: (if x < 3: a1 else a0) else: (if past < 0.75: a2 else (if y < 5: a1 else a0))"""
    feature = [PAST, 0, -1, -1, PAST, -1, 1, -1, -1]
    threshold = [0.5, 3.0, 0, 0, 0.75, 0, 5.0, 0, 0]
    left = [1, 2, -1, -1, 5, -1, 7, -1, -1]
    right = [4, 3, -1, -1, 6, -1, 8, -1, -1]
    q = np.zeros((9, 3))
    for node, a in ((2, 1), (3, 0), (5, 2), (7, 1), (8, 0)):
        q[node, a] = 1.0
    return DecisionTree(feature, threshold, left, right, q)


def test_changed_exactly_once():
    s = np.array([[0, 1, 5, 0], [0, 2, 5, 0], [1, 3, 5, 1], [1, 4, 5, 0]], dtype=float)
    assert list(changed_exactly_once(s)) == [True, False, False, False]
    assert not changed_exactly_once(s[:1]).any()


def test_split_trees_for_while_removes_every_branch_on_the_stage_dimension():
    tree = hand_tree()
    t1 = split_tree_for_while(tree, PAST, comp=True)
    t2 = split_tree_for_while(tree, PAST, comp=False)
    assert PAST not in t1.split_features() and PAST not in t2.split_features()
    assert t1.n_nodes == 3 and t2.n_nodes == 3
    rng = np.random.default_rng(0)
    for _ in range(100):
        s = np.append(rng.uniform(0, 10, 4), 0.0)
        assert t1.act(s) == tree.act(s)
        s[PAST] = 1.0
        assert t2.act(s) == tree.act(s)
    # routing by the stage values gives the same trees as Algorithm 9's left/right rule here
    assert split_tree_for_while(tree, PAST, True, 0.0).to_dict() == t1.to_dict()
    assert split_tree_for_while(tree, PAST, False, 1.0).to_dict() == t2.to_dict()


def test_algorithm_7_builds_two_while_loops_in_sequence_with_if_else_trees():
    spec = make_env_spec("rn-b")
    policy = TreePolicy(hand_tree())
    feature = SubtaskFeature(PAST, True, 0.5, 0.0, 1.0, 1, 1)
    lib = library_for(policy, spec.action_names)
    taig = tree_to_taig(policy, feature, lib.action_pids)
    g = taig.graph
    assert g.halt_condition.pid == DONE_PID
    whiles = [i for i, n in enumerate(g.nodes) if n.type == NodeType.WHILE]
    assert len(whiles) == 2
    first, second = g.nodes[whiles[0]], g.nodes[whiles[1]]
    assert (first.pid, list(first.args), first.negate) == (LESS_THAN_PID, [PAST, 0.5], False)
    assert (second.pid, second.negate) == (DONE_PID, True)
    # sequence, not nesting: the first loop closes before the second opens
    ends = [i for i, n in enumerate(g.nodes) if n.type == NodeType.END_WHILE]
    assert ends[0] < whiles[1] and ends[1] == len(g.nodes) - 1
    ifs = [n for n in g.nodes if n.type == NodeType.IF]
    assert ifs and all(n.pid == LESS_THAN_PID and n.args[0] != PAST for n in ifs)
    actions = {n.pid for n in g.nodes if n.type == NodeType.ACTION}
    assert actions <= set(lib.action_pids)
    assert validate(g, lib) == []
    assert taig.size == taig_size(g) == 2 + 3 + 3
    # the graph survives the core's file formats
    assert graph_to_yaml(graph_from_yaml(graph_to_yaml(g))) == graph_to_yaml(g)
    assert [n.type for n in graph_from_listing(graph_to_listing(g)).nodes] == [n.type for n in g.nodes]
    # comp = False gives the negated first condition
    neg = tree_to_taig(policy, SubtaskFeature(PAST, False, 0.5, 1.0, 0.0, 1, 1), lib.action_pids)
    assert neg.graph.nodes[0].negate is True


@pytest.fixture(scope="module")
def table_8_1_trials():
    """Table 8.1's first row (α = 0.01, H_S = 0.1, n_S = 8 on Robot Navigation B) at reduced
    scale: ten trials, each evaluated on 40 episodes (at most 200 steps), tree and TAIG on the
    same seeds."""
    base = {"method": "cqi2", "env": "rn-b", "alpha": 0.01, "split_threshold_max": 0.1,
            "n_splits": 8, **scaled_budget("rn-b", 0.1)}
    return [taig_trial({**base, "seed": s}, eval_episodes=40, observe_episodes=40, max_steps=200)
            for s in range(10)]


def test_table_8_1_transformation_happens_in_at_least_90_percent_of_trials(table_8_1_trials):
    summary = summarize_taig(table_8_1_trials)
    assert summary["transform_pct"] >= 90.0
    for r in table_8_1_trials:
        if r["transformed"]:
            assert r["taig_size"] >= r["t1_size"] and r["t1_size"] <= r["size"]
            assert r["t2_size"] <= r["size"]


def test_table_8_1_taig_return_is_within_one_std_of_its_tree(table_8_1_trials):
    done = [r for r in table_8_1_trials if r["transformed"]]
    assert done
    for r in done:
        assert abs(r["taig_reward"] - r["reward"]) <= np.std(r["tree_returns"]) + 1e-9
    tree = np.array([r["reward"] for r in done])
    taig = np.array([r["taig_reward"] for r in done])
    assert abs(taig.mean() - tree.mean()) <= tree.std() + 1e-9


def test_executed_graph_earns_the_same_returns_as_the_tree_on_the_same_seeds(table_8_1_trials):
    done = [r for r in table_8_1_trials if r["transformed"]]
    same = sum(r["same_return_episodes"] for r in done)
    total = sum(len(r["taig_returns"]) for r in done)
    # identical whenever the stage flag changes at most once in the episode; nearly always
    assert same >= 0.95 * total


def test_same_returns_episode_by_episode_greedy_and_with_both_condition_styles(table_8_1_trials):
    from cqi_learning.training import TrainConfig, train

    r = next(r for r in table_8_1_trials if r["transformed"])
    res = train(TrainConfig(method="cqi2", env="rn-b", alpha=0.01, split_threshold_max=0.1,
                            n_splits=8, seed=r["seed"], **scaled_budget("rn-b", 0.1)))
    policy = res.policy()
    assert policy.n_nodes == r["size"]
    env = res.spec.make_gym()
    feature = SubtaskFeature(**r["feature"])
    for style in ("dimension", "per_dimension"):
        lib = library_for(policy, res.spec.action_names, style)
        taig = tree_to_taig(policy, feature, lib.action_pids, condition_style=style)
        assert validate(taig.graph, lib) == []
        mem = EnvMemory(env, policy, max_steps=300)
        ex = Executor(lib, mem)
        for seed in range(15):
            tree_ep = run_tree_episode(policy, env, 777 + seed, max_steps=300)
            if int((np.diff(tree_ep["states"][:, r["dimension"]]) != 0).sum()) > 1:
                continue  # the stage flag went back: the two-loop TAIG may act differently
            graph_ep = run_taig_episode(taig.graph, lib, mem, 777 + seed, ex)
            assert graph_ep["return"] == tree_ep["return"]
            assert graph_ep["steps"] == tree_ep["steps"]
    # the single-loop TAIG of §8.1 is the tree itself, always
    lib = library_for(policy, res.spec.action_names)
    single = tree_to_graph(policy.tree, lib.action_pids)
    mem = EnvMemory(env, policy, max_steps=300, epsilon=0.05)
    ex = Executor(lib, mem)
    for seed in range(10):
        a = run_tree_episode(policy, env, 900 + seed, max_steps=300, epsilon=0.05)
        b = run_taig_episode(single, lib, mem, 900 + seed, ex)
        assert a["return"] == b["return"]
