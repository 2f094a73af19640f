"""Learned trees in forms other tools use: annotated Graphviz, plain Python, JSON, scikit-learn.

* :func:`leaf_visits` runs a policy in its environment (the evaluation protocol, ε = 0.05) and
  counts the steps each leaf decides; :func:`leaf_notes` turns the counts and each leaf's Q-gap
  (best minus second-best Q, how strongly the leaf prefers its action) into the picture's labels.
* :func:`tree_to_python` writes an importable module of plain ``if``/``else`` source with no
  imports at all: ``act(obs)``, ``predict(X)`` and :class:`TreeClassifier`-like
  ``TreePolicyClassifier`` inside the generated file. CQI2's combined features are written out
  as the expressions they stand for (``(s[0] - s[2]) < 1.5``), so the module needs only the raw
  observation.
* :class:`TreeClassifier` is a scikit-learn-compatible predictor (``fit`` / ``predict`` /
  ``predict_proba`` / ``score``, ``classes_``, ``n_features_in_``, ``get_params``), exact to the
  tree's own ``s[f] < u`` tests. It is not a real ``sklearn.tree.DecisionTreeClassifier``
  built from the arrays: sklearn casts inputs to float32 and tests ``x <= t``, so states near
  a threshold could take the other branch.
"""
from __future__ import annotations

from collections import Counter

import numpy as np

from .trees.decision_tree import DecisionTree
from .trees.fcf import FCF_DIFF, FCF_EQUAL, FCF_GREATER, FCF_SUM

FORMATS = ("svg", "png", "dot", "py", "json", "txt")


# --------------------------------------------------------------------------------------------
# Visit shares and Q-gaps
# --------------------------------------------------------------------------------------------


def leaf_visits(policy, env, steps: int = 10_000, seed: int = 1_000_003,
                epsilon: float = 0.05) -> Counter:
    """Steps of ``steps`` ε-greedy steps of ``policy`` in ``env`` decided by each leaf."""
    if int(steps) != steps or steps < 1:
        raise ValueError(f"steps must be a positive integer, got {steps}")
    rng = np.random.default_rng(seed)
    counts: Counter = Counter()
    obs, _ = env.reset(seed=seed)
    episode = 0
    for _ in range(int(steps)):
        leaf = policy.tree.leaf_of(policy.features(obs))
        counts[leaf] += 1
        a = policy.tree.leaf_action(leaf)
        if rng.random() < epsilon:
            a = int(rng.integers(policy.tree.n_actions))
        obs, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            episode += 1
            obs, _ = env.reset(seed=seed + episode)
    return counts


def leaf_notes(tree: DecisionTree, visits: Counter | None = None) -> dict[int, str]:
    """Per leaf: ``visits 12.3% · Q-gap 0.41`` (the share only when ``visits`` is given)."""
    total = sum(visits.values()) if visits else 0
    notes = {}
    for n in tree.leaves():
        parts = []
        if total:
            parts.append(f"visits {100.0 * visits.get(n, 0) / total:.1f}%")
        parts.append(f"Q-gap {tree.q_gap(n):.3g}")
        notes[n] = " · ".join(parts)
    return notes


def tree_json(tree: DecisionTree, visits: Counter | None = None, extra: dict | None = None) -> dict:
    """The tree's arrays (:meth:`DecisionTree.to_dict`) plus per-leaf action, visit share and
    Q-gap, for other tools."""
    total = sum(visits.values()) if visits else 0
    leaves = [{"node": n, "action": tree.leaf_action(n),
               "action_name": tree.action_name(tree.leaf_action(n)), "q_gap": tree.q_gap(n),
               "visit_share": (visits.get(n, 0) / total) if total else None}
              for n in tree.leaves()]
    return {"format": "cqi_learning.tree", "version": 1, "n_nodes": tree.n_nodes,
            "depth": tree.depth(), **(extra or {}), "tree": tree.to_dict(), "leaves": leaves}


# --------------------------------------------------------------------------------------------
# Plain Python
# --------------------------------------------------------------------------------------------

_COMBINED = {FCF_SUM: "({x} + {y})", FCF_DIFF: "({x} - {y})",
             FCF_EQUAL: "(1.0 if {x} == {y} else 0.0)", FCF_GREATER: "(1.0 if {x} > {y} else 0.0)"}


def _feature_expr(f: int, expander) -> str:
    if expander is None or f < expander.n_real:
        return f"obs[{f}]"
    code, i, j = (int(v) for v in expander.plan[f - expander.n_real])
    return _COMBINED[code].format(x=f"obs[{i}]", y=f"obs[{j}]")


_PY_TAIL = '''

def predict(X):
    """Actions for a sequence of observations."""
    return [act(x) for x in X]


class TreePolicyClassifier:
    """scikit-learn-compatible predictor of this fixed tree (``fit`` only checks the shape)."""

    _estimator_type = "classifier"

    def __init__(self):
        self.classes_ = list(range(len(ACTIONS)))
        self.n_features_in_ = N_FEATURES

    def __sklearn_tags__(self):  # scikit-learn >= 1.6 (Pipeline etc.); imported only when asked
        from sklearn.utils import ClassifierTags, Tags, TargetTags

        return Tags(estimator_type="classifier", target_tags=TargetTags(required=False),
                    classifier_tags=ClassifierTags())

    def __sklearn_is_fitted__(self):  # the tree is learned already
        return True

    def get_params(self, deep=True):
        return {}

    def set_params(self, **params):
        if params:
            raise ValueError(f"this tree has no parameters, got {sorted(params)}")
        return self

    def fit(self, X, y=None):
        for x in X:
            if len(x) != N_FEATURES:
                raise ValueError(f"expected {N_FEATURES} features, got {len(x)}")
        return self

    def predict(self, X):
        return predict(X)

    def predict_proba(self, X):
        return [[1.0 if a == act(x) else 0.0 for a in self.classes_] for x in X]

    def score(self, X, y):
        y = list(y)
        return sum(p == t for p, t in zip(predict(X), y)) / len(y)
'''


def tree_to_python(tree: DecisionTree, expander=None, n_features: int | None = None,
                   header: str = "") -> str:
    """Source of an importable module: ``act(obs) -> int`` as nested ``if``/``else``.

    ``expander`` (CQI2's :class:`~cqi_learning.trees.fcf.StateExpander`) writes combined
    features as expressions over the raw observation; ``n_features`` is the raw observation's
    length (checked by ``TreePolicyClassifier.fit``).
    """
    names = tree.feature_names or []
    actions = [tree.action_name(a) for a in range(tree.n_actions)]
    raw = expander.n_real if expander is not None else (
        n_features if n_features is not None else len(names) or
        int(max(tree.split_features(), default=-1) + 1))
    raw_names = names[:raw] if names else [f"s[{i}]" for i in range(raw)]
    doc = header or "A decision-tree policy exported by taig-learn."
    out = [f'"""{doc}', "",
           "act(obs) returns the action index (ACTIONS names it) for one raw observation;",
           "predict(X) does it for many; TreePolicyClassifier wraps both for scikit-learn.",
           "Plain Python, no imports (scikit-learn's tags only when scikit-learn asks): s[f] < u "
           "goes to the first branch.", '"""', "",
           f"FEATURES = {raw_names!r}", f"ACTIONS = {actions!r}", f"N_FEATURES = {raw}", "", "",
           "def act(obs):", '    """The tree\'s action for one observation (a sequence of '
           f'{raw} numbers)."""']

    def rec(n: int, ind: str) -> None:
        if tree.is_leaf(n):
            a = tree.leaf_action(n)
            out.append(f"{ind}return {a}  # {actions[a]}")
            return
        f = int(tree.feature[n])
        comment = f"  # {tree.feature_name(f)}" if names else ""
        out.append(f"{ind}if {_feature_expr(f, expander)} < {float(tree.threshold[n])!r}:"
                   f"{comment}")
        rec(int(tree.left[n]), ind + "    ")
        out.append(f"{ind}else:")
        rec(int(tree.right[n]), ind + "    ")

    rec(0, "    ")
    return "\n".join(out) + "\n" + _PY_TAIL


# --------------------------------------------------------------------------------------------
# scikit-learn
# --------------------------------------------------------------------------------------------


class TreeClassifier:
    """A scikit-learn-compatible predictor for a learned policy (:class:`TreePolicy`).

    ``predict(X)`` takes raw observations (CQI2's expansion happens inside), returns action
    indices; ``predict_proba`` is one-hot; ``score`` is accuracy against given actions, as a
    scikit-learn classifier's. The tree is fixed: ``fit`` only checks the input's width.
    ``sklearn.base.clone`` works (no constructor parameters besides the policy).
    """

    _estimator_type = "classifier"

    def __init__(self, policy=None):
        self.policy = policy

    def __sklearn_tags__(self):  # scikit-learn >= 1.6 asks estimators for their tags
        from sklearn.utils import ClassifierTags, Tags, TargetTags

        return Tags(estimator_type="classifier", target_tags=TargetTags(required=False),
                    classifier_tags=ClassifierTags())

    def __sklearn_is_fitted__(self) -> bool:  # the tree is learned already
        return self.policy is not None

    def get_params(self, deep: bool = True) -> dict:
        return {"policy": self.policy}

    def set_params(self, **params):
        for k, v in params.items():
            if k != "policy":
                raise ValueError(f"unknown parameter {k!r}; TreeClassifier has 'policy'")
            self.policy = v
        return self

    def _width(self) -> int:
        p = self.policy
        if p.expander is not None:
            return p.expander.n_real
        names = p.tree.feature_names
        return len(names) if names else int(max(p.tree.split_features(), default=-1) + 1)

    @property
    def classes_(self) -> np.ndarray:
        return np.arange(self.policy.tree.n_actions)

    @property
    def n_features_in_(self) -> int:
        return self._width()

    def _check(self, X) -> np.ndarray:
        if self.policy is None:
            raise ValueError("TreeClassifier has no policy")
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] < self._width():
            raise ValueError(f"expected a 2-D array with {self._width()} columns, got shape "
                             f"{X.shape}")
        return X

    def fit(self, X, y=None):
        self._check(X)
        return self

    def predict(self, X) -> np.ndarray:
        X = self._check(X)
        return np.array([self.policy.act(x) for x in X], dtype=np.int64)

    def predict_proba(self, X) -> np.ndarray:
        pred = self.predict(X)
        out = np.zeros((pred.size, self.policy.tree.n_actions))
        out[np.arange(pred.size), pred] = 1.0
        return out

    def score(self, X, y) -> float:
        return float(np.mean(self.predict(X) == np.asarray(y)))
