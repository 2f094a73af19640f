"""Algorithm 3: learn a decision tree over pre-specified conditions, in real time.

States with the same condition profile form one abstract state; Q-learning runs on the abstract
states, but every exploiting action comes from a decision tree fitted (entropy criterion, i.e.
ID3 on boolean features) to the abstract states' condition profiles and best actions. The tree is
refitted whenever an update changes the best action of the updated row, and is the policy that
training returns.

The environment steps and Q updates run in a numba kernel over the transition tables; the kernel
hands control back to Python whenever a refit is due. The tree's action for every abstract state
is cached after each refit, so exploiting is a table look-up that returns exactly what
``tree.predict`` would. Two refits are skipped without changing what the algorithm does:

- A tree is only *used* when an action is chosen, so the kernel refits once before the next step
  after any number of best-action changes (the trees in between would never be consulted; fitting
  is deterministic).
- With unlimited depth no refit is needed during training at all: distinct abstract states have
  distinct condition profiles, so a fully grown entropy tree has pure leaves and predicts exactly
  each row's best action. From the first best-action change on, exploiting with the tree is
  exploiting with ``argmax Q``, and the tree is fitted once at the end. (Before that change the
  tree is line 12's single random leaf.) The test suite checks both shortcuts against a run
  whose depth limit is too large to bind.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit

from cqi_learning.envs.kernels import rng_integers, rng_random, rng_seed
from cqi_learning.tabular.q_learning import _sample_cdf
from cqi_learning.tabular.transform import ConditionTree, fit_condition_tree

__all__ = ["AbstractStates", "PrespecifiedResult", "abstract_states", "learn_tree_with_conditions"]


@dataclass(frozen=True)
class AbstractStates:
    """Lines 5-10 of Algorithm 3: profiles ``F`` (one row per abstract state), the map ``M``
    from literal to abstract state, and one representative literal state per abstract state."""

    profiles: np.ndarray
    mapping: np.ndarray
    representatives: np.ndarray

    @property
    def n(self) -> int:
        return int(self.profiles.shape[0])


def abstract_states(features: np.ndarray) -> AbstractStates:
    """Group literal states by condition profile (abstract states numbered by first occurrence)."""
    f = np.asarray(features, dtype=bool)
    if f.ndim != 2:
        raise ValueError(f"features must be [n_states, n_conditions], got shape {f.shape}")
    index: dict[bytes, int] = {}
    mapping = np.empty(f.shape[0], dtype=np.int64)
    reps: list[int] = []
    for s in range(f.shape[0]):
        key = f[s].tobytes()
        if key not in index:
            index[key] = len(reps)
            reps.append(s)
        mapping[s] = index[key]
    reps_arr = np.array(reps, dtype=np.int64)
    return AbstractStates(f[reps_arr].copy(), mapping, reps_arr)


@dataclass
class PrespecifiedResult:
    """The learned tree, the abstract Q-table and the training curve of Algorithm 3.

    ``tree_updates`` counts the updates that changed a row's best action (each one replaces T in
    Algorithm 3); ``fits`` counts the scikit-learn fits actually run (fewer, see the module
    docstring). ``tree`` is None only if no best action ever changed (T is still line 12's leaf,
    whose action ``tree_actions`` holds).
    """

    tree: ConditionTree | None
    tree_actions: np.ndarray
    q: np.ndarray
    abstract: AbstractStates
    episode_returns: np.ndarray
    episode_lengths: np.ndarray
    tree_updates: int
    fits: int

    def policy(self) -> np.ndarray:
        """Action of the final tree for every literal state."""
        return self.tree_actions[self.abstract.mapping]


# Cursor layout: episode, step within episode, literal state, episode in progress, labels changed
# since the last fit, tree known to equal the Q-table's best actions, number of best-action changes.
_C_EP, _C_T, _C_S, _C_ACTIVE, _C_DIRTY, _C_EXACT, _C_UPDATES = 0, 1, 2, 3, 4, 5, 6


@njit(cache=True)
def _run_until_refit(q, tree_actions, mapping, nxt, rew, term, cdf, rng, cursor, returns, lengths,
                     episodes, alpha, gamma, epsilon, max_steps, unlimited):
    """Advance training; return True when the tree must be refitted before the next step."""
    n_actions = q.shape[1]
    while cursor[_C_EP] < episodes:
        if cursor[_C_DIRTY] and not unlimited:
            return True
        ep = cursor[_C_EP]
        if cursor[_C_ACTIVE] == 0:
            cursor[_C_S] = _sample_cdf(cdf, rng_random(rng))
            cursor[_C_T] = 0
            cursor[_C_ACTIVE] = 1
            returns[ep] = 0.0
        s = cursor[_C_S]
        sc = mapping[s]
        old_best = 0
        for b in range(1, n_actions):
            if q[sc, b] > q[sc, old_best]:
                old_best = b
        if rng_random(rng) < epsilon:
            a = rng_integers(rng, 0, n_actions)
        elif cursor[_C_EXACT]:
            a = old_best
        else:
            a = tree_actions[sc]
        s2 = nxt[s, a]
        r = rew[s, a]
        done = term[s, a]
        target = r
        if not done:
            sc2 = mapping[s2]
            m = q[sc2, 0]
            for b in range(1, n_actions):
                if q[sc2, b] > m:
                    m = q[sc2, b]
            target += gamma * m
        q[sc, a] += alpha * (target - q[sc, a])
        new_best = 0
        for b in range(1, n_actions):
            if q[sc, b] > q[sc, new_best]:
                new_best = b
        returns[ep] += r
        cursor[_C_T] += 1
        cursor[_C_S] = s2
        if done or cursor[_C_T] >= max_steps:
            lengths[ep] = cursor[_C_T]
            cursor[_C_ACTIVE] = 0
            cursor[_C_EP] += 1
        if new_best != old_best:
            cursor[_C_DIRTY] = 1
            cursor[_C_UPDATES] += 1
            if unlimited:
                cursor[_C_EXACT] = 1
    return False


def learn_tree_with_conditions(
    tables,
    features: np.ndarray,
    condition_names: Sequence[str] | None = None,
    episodes: int = 100_000,
    alpha: float = 0.1,
    gamma: float = 0.95,
    epsilon: float = 0.1,
    max_steps: int = 100,
    max_depth: int | None = None,
    seed: int = 0,
) -> PrespecifiedResult:
    """Run Algorithm 3 on a deterministic transition model (e.g. ``taxi_tables()``).

    ``features[s]`` is the condition profile of literal state ``s``; ``max_steps`` is the
    episode time-out (100 in the thesis); ``max_depth`` limits the tree (``None`` = unlimited).
    """
    if episodes < 1 or max_steps < 1:
        raise ValueError("episodes and max_steps must be positive")
    if not (0.0 < alpha <= 1.0 and 0.0 <= gamma <= 1.0 and 0.0 <= epsilon <= 1.0):
        raise ValueError("need 0 < alpha <= 1, 0 <= gamma <= 1 and 0 <= epsilon <= 1")
    n_states, n_actions = tables.next_state.shape
    f = np.asarray(features, dtype=bool)
    if f.shape[0] != n_states:
        raise ValueError(f"features has {f.shape[0]} rows for {n_states} states")
    abstract = abstract_states(f)
    q = np.zeros((abstract.n, n_actions), dtype=np.float64)
    rng = np.zeros(1, np.uint64)
    rng_seed(rng, int(seed) % (1 << 63))
    # Line 12: a single leaf with a random action.
    tree_actions = np.full(abstract.n, rng_integers(rng, 0, n_actions), dtype=np.int64)
    cdf = np.cumsum(tables.initial)
    cdf /= cdf[-1]
    returns = np.zeros(episodes, dtype=np.float64)
    lengths = np.zeros(episodes, dtype=np.int64)
    cursor = np.zeros(7, dtype=np.int64)
    term = tables.terminated.astype(np.bool_)
    unlimited = max_depth is None
    fits = 0
    tree = None
    while _run_until_refit(q, tree_actions, abstract.mapping, tables.next_state, tables.reward, term,
                           cdf, rng, cursor, returns, lengths, int(episodes), float(alpha),
                           float(gamma), float(epsilon), int(max_steps), unlimited):
        tree = fit_condition_tree(abstract.profiles, np.argmax(q, axis=1), condition_names, max_depth)
        tree_actions[:] = tree.predict(abstract.profiles)
        cursor[_C_DIRTY] = 0
        fits += 1
    if cursor[_C_DIRTY]:
        tree = fit_condition_tree(abstract.profiles, np.argmax(q, axis=1), condition_names, max_depth)
        tree_actions[:] = tree.predict(abstract.profiles)
        fits += 1
    return PrespecifiedResult(tree, tree_actions, q, abstract, returns, lengths, int(cursor[_C_UPDATES]), fits)
