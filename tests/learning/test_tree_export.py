"""Trees people can use elsewhere: simplification, Python / JSON / annotated-picture export, the
scikit-learn-compatible predictor, and the size controls (leaf budget, §9.2 size penalty)."""
from __future__ import annotations

import importlib.util
import json
import shutil

import numpy as np
import pytest

from cqi_learning.cli import main
from cqi_learning.training import TrainConfig, TreePolicy, train
from cqi_learning.training.policy_file import load_policy
from cqi_learning.tree_export import TreeClassifier, leaf_notes, tree_to_python
from cqi_learning.trees import CQIParams, CQITree, DecisionTree


def redundant_tree() -> DecisionTree:
    """x0 < 1: (x1 < 2: (x0 < 0.5: a0 | a0) | a0) | (x1 < 3: a1 | a2) — the left subtree always
    takes a0, so it collapses into one leaf."""
    feature = [0, 1, 0, -1, -1, -1, 1, -1, -1]
    threshold = [1, 2, 0.5, 0, 0, 0, 3, 0, 0]
    left = [1, 2, 3, -1, -1, -1, 7, -1, -1]
    right = [6, 5, 4, -1, -1, -1, 8, -1, -1]
    q = np.zeros((9, 3))
    for node, a, v in ((3, 0, 1.0), (4, 0, 3.0), (5, 0, 2.0), (7, 1, 1.0), (8, 2, 1.0)):
        q[node, a] = v
    return DecisionTree(feature, threshold, left, right, q, ["x0", "x1"], ["a", "b", "c"])


def test_simplification_merges_same_action_siblings_bottom_up_and_keeps_the_policy():
    tree = redundant_tree()
    simple = tree.simplified()
    assert tree.n_nodes == 9 and simple.n_nodes == 5
    rng = np.random.default_rng(0)
    for s in rng.uniform(-1, 4, size=(500, 2)):
        assert simple.act(s) == tree.act(s)
    assert simple.to_text().count("if ") == 2
    assert simple.simplified().n_nodes == 5  # nothing left to merge
    # the merged leaf's Q vector is the weighted mean of its leaves
    w = np.zeros(9)
    w[[3, 4, 5]] = (1, 3, 0)
    merged = tree.simplified(w)
    assert merged.q[merged.leaf_of([0.0, 0.0])][0] == pytest.approx((1 * 1 + 3 * 3) / 4)


def test_simplification_folds_same_feature_chains_that_keep_one_action():
    """x < 0.8: (x < -1.3: a | (x < -0.8: a | (x < -0.4: a | b))) | b is x < -0.4: a | b (the
    shape CQI grows on CartPole's pole velocity); thresholds out of order are left alone."""
    feature = [0, 0, -1, 0, -1, 0, -1, -1, -1]
    threshold = [0.8, -1.3, 0, -0.8, 0, -0.4, 0, 0, 0]
    left = [1, 2, -1, 4, -1, 6, -1, -1, -1]
    right = [8, 3, -1, 5, -1, 7, -1, -1, -1]
    q = np.zeros((9, 2))
    for node, a, v in ((2, 0, 1.0), (4, 0, 2.0), (6, 0, 3.0), (7, 1, 1.0), (8, 1, 5.0)):
        q[node, a] = v
    tree = DecisionTree(feature, threshold, left, right, q, ["x"], ["a", "b"])
    simple = tree.simplified()
    assert simple.n_nodes == 3 and simple.threshold[0] == -0.4
    assert simple.q[simple.leaf_of([-2.0])][0] == pytest.approx(2.0)  # mean of the three a's
    xs = np.concatenate([np.linspace(-2, 2, 401), threshold])
    assert all(simple.act([x]) == tree.act([x]) for x in xs)
    # x < 1: a | (x < 0.5: a | b): the inner split never sees x < 1's left side; not folded
    odd = DecisionTree([0, -1, 0, -1, -1], [1, 0, 0.5, 0, 0], [1, -1, 3, -1, -1],
                       [2, -1, 4, -1, -1], np.array([[0, 0], [1, 0], [0, 0], [1, 0], [0, 1]]),
                       ["x"], ["a", "b"])
    assert odd.simplified().n_nodes == 5
    assert all(odd.simplified().act([x]) == odd.act([x]) for x in np.linspace(-1, 2, 301))


def test_simplified_learned_trees_act_as_the_learned_ones(cqi2_policy):
    policy, _ = load_policy(str(cqi2_policy))
    tree = policy.tree
    simple = tree.simplified()
    assert simple.n_nodes <= tree.n_nodes
    rng = np.random.default_rng(5)
    n_feat = int(max(tree.split_features()) + 1)
    lo = tree.threshold[tree.feature >= 0].min() - 1
    hi = tree.threshold[tree.feature >= 0].max() + 1
    for s in rng.uniform(lo, hi, size=(3000, n_feat)):
        assert simple.act(s) == tree.act(s)


def test_q_gap_is_best_minus_second_best():
    tree = redundant_tree()
    assert tree.q_gap(4) == 3.0 and tree.q_gap(7) == 1.0
    with pytest.raises(ValueError, match="branch"):
        tree.q_gap(0)
    notes = leaf_notes(tree, {3: 1, 4: 3})
    assert notes[4] == "visits 75.0% · Q-gap 3" and notes[8] == "visits 0.0% · Q-gap 1"


def _import(path):
    spec = importlib.util.spec_from_file_location("exported_tree", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def cqi2_policy(tmp_path_factory):
    out = tmp_path_factory.mktemp("export") / "policy.json"
    assert main(["train", "--env", "rn-b", "--method", "cqi2", "--steps", "40000",
                 "--eps-decay-steps", "10000", "--alpha", "0.05", "--H-S", "0.2", "--n-S", "4",
                 "--eval-steps", "0", "--no-progress", "--out", str(out)]) == 0
    return out


def test_python_export_is_importable_and_acts_as_the_tree_on_raw_observations(cqi2_policy,
                                                                              tmp_path):
    policy, _ = load_policy(str(cqi2_policy))
    assert policy.tree.split_features() - set(range(5)), "want combined (CQI2) features in use"
    path = tmp_path / "tree_policy.py"
    assert main(["export-tree", str(cqi2_policy), "-o", str(path)]) == 0
    source = path.read_text()
    assert "import" not in source.split('"""')[2]  # plain Python: no imports
    mod = _import(path)
    rng = np.random.default_rng(1)
    obs = np.column_stack([rng.uniform(0, 10, 400), rng.uniform(0, 10, 400),
                           rng.integers(0, 11, 400), rng.integers(0, 11, 400),
                           rng.integers(0, 2, 400)]).astype(float)
    assert [mod.act(list(o)) for o in obs] == [policy.act(o) for o in obs]
    clf = mod.TreePolicyClassifier().fit(obs)
    assert clf.predict(obs) == mod.predict(obs) and clf.n_features_in_ == 5
    from sklearn.base import clone, is_classifier
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import FunctionTransformer

    # the exported class also works where scikit-learn checks tags and fittedness
    assert is_classifier(clf) and clone(clf).predict(obs[:5]) == mod.predict(obs[:5])
    assert make_pipeline(FunctionTransformer(), clf).score(obs, mod.predict(obs)) == 1.0
    assert mod.ACTIONS[0] == "move_toward_goal"


def test_scikit_learn_compatible_predictor(cqi2_policy):
    from sklearn.base import clone
    from sklearn.metrics import accuracy_score

    policy, _ = load_policy(str(cqi2_policy))
    clf = TreeClassifier(policy).fit(np.zeros((1, 5)))
    rng = np.random.default_rng(2)
    X = rng.uniform(0, 10, size=(200, 5))
    pred = clf.predict(X)
    assert pred.tolist() == [policy.act(x) for x in X]
    assert accuracy_score(pred, clone(clf).predict(X)) == 1.0 and clf.score(X, pred) == 1.0
    proba = clf.predict_proba(X)
    assert proba.shape == (200, 3) and (proba.argmax(axis=1) == pred).all()
    assert list(clf.classes_) == [0, 1, 2] and clf.n_features_in_ == 5
    with pytest.raises(ValueError, match="5 columns"):
        clf.predict(np.zeros((3, 4)))
    from sklearn.base import is_classifier
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import FunctionTransformer

    assert is_classifier(clf)
    assert make_pipeline(FunctionTransformer(), TreeClassifier(policy)).score(X, pred) == 1.0


def test_json_and_annotated_picture(cqi2_policy, tmp_path, capsys):
    out = tmp_path / "tree.json"
    assert main(["export-tree", str(cqi2_policy), "-o", str(out), "--visit-steps", "3000",
                 "--simplify"]) == 0
    doc = json.loads(out.read_text())
    shares = [leaf["visit_share"] for leaf in doc["leaves"]]
    assert sum(shares) == pytest.approx(1.0) and doc["simplified"] is True
    assert all(leaf["q_gap"] >= 0 for leaf in doc["leaves"])
    assert DecisionTree.from_dict(doc["tree"]).n_nodes == doc["n_nodes"]
    policy, _ = load_policy(str(cqi2_policy))
    assert main(["export-tree", str(cqi2_policy), "-o", str(out), "--visit-steps", "0",
                 "--no-simplify"]) == 0
    raw = json.loads(out.read_text())
    assert raw["simplified"] is False and raw["n_nodes"] == policy.n_nodes >= doc["n_nodes"]
    assert all(leaf["visit_share"] is None for leaf in raw["leaves"])
    dot = tmp_path / "tree.txt"
    assert main(["export-tree", str(cqi2_policy), "-o", str(dot), "--format", "dot",
                 "--visit-steps", "500"]) == 0
    text = dot.read_text()
    assert text.startswith("digraph") and "visits " in text and "Q-gap " in text
    if shutil.which("dot"):
        assert main(["export-tree", str(cqi2_policy), "-o", str(tmp_path / "t.svg"),
                     "--visit-steps", "500"]) == 0
        assert "Q&#45;gap" in (tmp_path / "t.svg").read_text()  # dot escapes "-"
    capsys.readouterr()
    assert main(["export-tree", str(cqi2_policy), "-o", str(tmp_path / "t.pdf")]) == 1
    assert "--format" in capsys.readouterr().err


def test_python_source_of_a_plain_tree_names_features_and_actions():
    source = tree_to_python(redundant_tree())
    assert "if obs[0] < 1.0:  # x0" in source and "return 2  # c" in source


def test_leaf_budget_caps_the_tree_and_the_size_penalty_shrinks_it():
    kw = dict(method="cqi", env="rn-b", steps=60_000, eps_decay_steps=15_000, alpha=0.05,
              split_threshold_max=0.1, n_splits=4)
    free = train(TrainConfig(**kw))
    capped = train(TrainConfig(**kw, max_leaves=3))
    assert free.tree_size > 5
    assert capped.tree_size == 5 and capped.learner.n_splits_done == 2
    assert capped.config.hyper_parameters()["max_leaves"] == 3
    penalised = train(TrainConfig(**kw, size_penalty=0.05))
    assert penalised.tree_size < free.tree_size
    with pytest.raises(ValueError, match="max_leaves"):
        CQIParams(max_leaves=1)
    with pytest.raises(ValueError, match="size_penalty"):
        CQIParams(size_penalty=-1.0)
    with pytest.raises(ValueError, match="Pyeatt"):
        TrainConfig(method="pyeatt", max_leaves=4)


def test_cpp_reference_bugs_truncate_the_target_and_the_root_candidates():
    t = CQITree([0.0, 0.0], [10.0, 1.0], 2, CQIParams(alpha=0.5, n_splits=6,
                                                      reference_bugs="cpp"))
    # root candidates p/6 · (high − low) + low, stored in an int: dimension 1 (0..1) all 0
    assert [c["value"] for c in t.candidates(0)] == [1, 3, 5, 6, 8, 0, 0, 0, 0, 0]
    t.update([1.0, 0.0], 0, 0.7, [1.0, 0.0], True)  # target 0.7 truncated to 0
    assert t.q_values([1.0, 0.0])[0] == 0.0
    t.update([1.0, 0.0], 0, -1.9, [1.0, 0.0], True)  # −1.9 → −1
    assert t.q_values([1.0, 0.0])[0] == pytest.approx(-0.5)
    plain = CQITree([0.0, 0.0], [10.0, 1.0], 2, CQIParams(alpha=0.5, n_splits=6))
    plain.update([1.0, 0.0], 0, 0.7, [1.0, 0.0], True)
    assert plain.q_values([1.0, 0.0])[0] == pytest.approx(0.35)
    assert TreePolicy  # the policy type the exports take
