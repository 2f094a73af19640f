"""VIPER (Bastani, Pu and Solar-Lezama 2018): a decision tree distilled from a neural Q-oracle.

The algorithm, as in the paper's Algorithm 1 ("Q-DAgger"):

1. Roll out the current policy (the oracle at iteration 0, then the last tree, i.e. DAgger with
   β = 1 at the first iteration and 0 after) and label every state visited with the oracle's
   action ``argmax_a Q*(s, a)``.
2. Aggregate those labelled states with all earlier ones.
3. Resample the aggregate with probability proportional to the Q-gap
   ``l(s) = V*(s) − min_a Q*(s, a)`` (``V* = max_a Q*``): the states where a wrong action costs the
   most dominate the training set.
4. Fit scikit-learn's ``DecisionTreeClassifier`` to the resampled set (``max_leaf_nodes``: the
   leaf budget).

After the iterations, the tree with the best mean return on validation roll-outs is returned.
Resampling, as the paper does, rather than passing the Q-gap as ``sample_weight`` (the same
expected loss): it keeps the tree's training-set size (``max_samples``) fixed whatever the
aggregate's size.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..envs.gym_adapter import GymEnvSpec, rollouts
from ..trees.decision_tree import DecisionTree, sklearn_to_decision_tree


def q_gap(q: np.ndarray) -> np.ndarray:
    """VIPER's loss weight per state: ``max_a Q(s, a) − min_a Q(s, a)`` for an ``(n, A)`` array."""
    q = np.asarray(q, dtype=np.float64)
    if q.ndim != 2 or q.shape[1] < 1:
        raise ValueError(f"expected an (n, n_actions) array of Q-values, got shape {q.shape}")
    return q.max(axis=1) - q.min(axis=1)


def resample(weights: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """Indices of ``n`` draws with probability ∝ ``weights`` (uniform if they are all zero)."""
    w = np.asarray(weights, dtype=np.float64)
    if w.size == 0:
        raise ValueError("nothing to resample: the dataset is empty")
    if np.any(w < 0) or not np.all(np.isfinite(w)):
        raise ValueError("weights must be finite and non-negative")
    total = w.sum()
    p = w / total if total > 0 else None
    return rng.choice(w.size, size=int(n), replace=True, p=p)


@dataclass
class VIPERResult:
    """The distilled tree and the record of every iteration."""

    tree: object  # sklearn.tree.DecisionTreeClassifier
    best_iteration: int
    iterations: list[dict] = field(default_factory=list)
    seconds: float = 0.0
    _plain: DecisionTree | None = field(default=None, repr=False)

    @property
    def n_leaves(self) -> int:
        return int(self.tree.get_n_leaves())

    @property
    def n_nodes(self) -> int:
        return int(self.tree.tree_.node_count)

    def act(self, x) -> int:
        """The tree's action in one observation."""
        return self.decision_tree().act(np.asarray(x, float).reshape(-1))

    def decision_tree(self, feature_names=None, action_names=None) -> DecisionTree:
        """The tree as this package's :class:`DecisionTree` (export, TAIG transformation)."""
        if self._plain is None or feature_names or action_names:
            self._plain = sklearn_to_decision_tree(self.tree, feature_names, action_names)
        return self._plain


def viper(spec: GymEnvSpec, oracle, *, max_leaves: int, iterations: int = 10,
          episodes_per_iteration: int = 10, max_samples: int = 20_000,
          validation_episodes: int = 10, seed: int = 0, reweight: bool = True,
          max_episode_steps: int = 0) -> VIPERResult:
    """Distil ``oracle`` (``.q(states) -> (n, A)`` and ``.act(state)``) into a tree of at most
    ``max_leaves`` leaves (see the module docstring)."""
    from sklearn.tree import DecisionTreeClassifier

    if int(max_leaves) < 2:
        raise ValueError(f"max_leaves must be >= 2 (scikit-learn's max_leaf_nodes), got {max_leaves}")
    if int(iterations) < 1 or int(episodes_per_iteration) < 1 or int(max_samples) < 1:
        raise ValueError("iterations, episodes_per_iteration and max_samples must be >= 1")
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    states, labels, weights = [], [], []
    policy_act = oracle.act
    record, best, best_ret = [], None, -np.inf
    for it in range(int(iterations)):
        _, _, _, _, visited = rollouts(spec, policy_act, episodes=episodes_per_iteration,
                                       seed=seed * 1_000_003 + it * 7_919, record=True,
                                       max_episode_steps=max_episode_steps)
        q = oracle.q(visited)
        states.append(visited)
        labels.append(q.argmax(axis=1))
        weights.append(q_gap(q) if reweight else np.ones(len(visited)))
        s, y, w = np.concatenate(states), np.concatenate(labels), np.concatenate(weights)
        idx = resample(w, min(max_samples, len(s)), rng)
        tree = DecisionTreeClassifier(max_leaf_nodes=int(max_leaves),
                                      random_state=int(rng.integers(2**31 - 1)))
        tree.fit(s[idx], y[idx])
        act = sklearn_to_decision_tree(tree).act  # the same splits, without predict()'s overhead
        val = rollouts(spec, act, episodes=validation_episodes,
                       seed=seed * 1_000_003 + 500_009 + it, max_episode_steps=max_episode_steps)[0]
        agreement = float(np.mean(tree.predict(s) == y))
        record.append({"iteration": it, "dataset": int(len(s)), "validation_return":
                       float(val.mean()), "oracle_agreement": agreement,
                       "leaves": int(tree.get_n_leaves())})
        if val.mean() > best_ret:
            best, best_ret, best_it = tree, float(val.mean()), it
        policy_act = act
    return VIPERResult(best, best_it, record, time.perf_counter() - t0)
