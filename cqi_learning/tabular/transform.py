"""Algorithm 2: turn a Q-table into a decision tree over human-defined boolean conditions.

Row ``r`` of the feature matrix is the condition profile of state ``r`` and its label is the
state's best action; a decision tree is fitted to them. With boolean features, scikit-learn's
CART with ``criterion="entropy"`` chooses the same splits as ID3 (information gain, and a binary
feature can only be split one way), so that is what is used.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from sklearn.tree import DecisionTreeClassifier, export_text

from cqi_learning.tabular.q_learning import greedy_actions

__all__ = ["ConditionTree", "fit_condition_tree", "q_table_to_tree"]


@dataclass
class ConditionTree:
    """A fitted tree over boolean conditions, with the names of the conditions."""

    tree: DecisionTreeClassifier
    condition_names: tuple[str, ...]

    @property
    def node_count(self) -> int:
        """Number of nodes, branches and leaves (the thesis's "size")."""
        return int(self.tree.tree_.node_count)

    @property
    def n_leaves(self) -> int:
        return int(self.tree.get_n_leaves())

    @property
    def depth(self) -> int:
        return int(self.tree.get_depth())

    def predict(self, features: np.ndarray) -> np.ndarray:
        """Action for each row of a boolean feature matrix."""
        return self.tree.predict(np.asarray(features, dtype=np.float64)).astype(np.int64)

    def fidelity(self, features: np.ndarray, labels: np.ndarray) -> float:
        """Fraction of rows whose predicted action equals the label (1.0 = replicates the table)."""
        return float(np.mean(self.predict(features) == np.asarray(labels)))

    def to_text(self, action_names: Sequence[str] | None = None) -> str:
        """The tree as indented text, conditions by name (``<= 0.5`` reads "is false")."""
        text = export_text(self.tree, feature_names=list(self.condition_names), max_depth=1000)
        if action_names is not None:
            for cls in sorted(self.tree.classes_, reverse=True):
                text = text.replace(f"class: {cls}\n", f"class: {action_names[int(cls)]}\n")
        return text


def fit_condition_tree(features: np.ndarray, labels: np.ndarray, condition_names: Sequence[str] | None = None,
                       max_depth: int | None = None, random_state: int = 0) -> ConditionTree:
    """Fit an entropy-criterion (ID3-equivalent) tree to boolean ``features`` and action ``labels``."""
    f = np.asarray(features, dtype=bool)
    y = np.asarray(labels)
    if f.ndim != 2 or y.shape != (f.shape[0],):
        raise ValueError(f"need features [n, n_conditions] and labels [n], got {f.shape} and {y.shape}")
    if max_depth is not None and max_depth < 1:
        raise ValueError(f"max_depth must be >= 1 or None, got {max_depth}")
    names = tuple(condition_names) if condition_names is not None else tuple(f"c{i}" for i in range(f.shape[1]))
    if len(names) != f.shape[1]:
        raise ValueError(f"{len(names)} condition names for {f.shape[1]} conditions")
    clf = DecisionTreeClassifier(criterion="entropy", max_depth=max_depth, random_state=random_state)
    clf.fit(f.astype(np.float64), y)
    return ConditionTree(clf, names)


def q_table_to_tree(q: np.ndarray, features: np.ndarray, condition_names: Sequence[str] | None = None,
                    max_depth: int | None = None, states: Sequence[int] | None = None,
                    random_state: int = 0) -> ConditionTree:
    """Algorithm 2: fit the tree to (condition profile, best action) of every state.

    ``states`` restricts the rows used (e.g. only reachable states); default all rows of ``q``.
    """
    q = np.asarray(q)
    f = np.asarray(features, dtype=bool)
    if q.shape[0] != f.shape[0]:
        raise ValueError(f"q has {q.shape[0]} states but features has {f.shape[0]} rows")
    labels = greedy_actions(q)
    if states is not None:
        idx = np.asarray(states, dtype=np.int64)
        f, labels = f[idx], labels[idx]
    return fit_condition_tree(f, labels, condition_names, max_depth, random_state)
