"""The flat-array tree layout shared by the CQI family and the Pyeatt Method.

A tree is numpy arrays that numba kernels read and write: ``node_int[n] = (feature, left, right,
leaf_slot)`` with ``feature = -1`` for a leaf, ``node_real[n] = (threshold, visit frequency)``,
and one row per *leaf* in the slot arrays (``leaf_q`` and whatever else a learner keeps per
leaf). :class:`FlatTree` holds what the learners' Python sides share: capacity and growth,
lookup, greedy action and export to a plain :class:`~.decision_tree.DecisionTree`.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from . import _jit  # noqa: F401  (cache locator; before any @njit)
from .decision_tree import DecisionTree

# Column layout of the packed arrays.
FEAT, LEFT, RIGHT, SLOT = 0, 1, 2, 3
THR, VIS = 0, 1
# Layout of the counter vector.
C_NODES, C_SLOTS, C_SPLITS = range(3)


@njit(cache=True)
def find_leaf(node_int, node_real, obs):
    """Index of the leaf node whose region holds ``obs`` (``s[m] < u`` goes left)."""
    n = 0
    while node_int[n, FEAT] >= 0:
        if obs[node_int[n, FEAT]] < node_real[n, THR]:
            n = node_int[n, LEFT]
        else:
            n = node_int[n, RIGHT]
    return n


@njit(inline="always")
def td_target(node_int, node_real, leaf_q, r, obs2, done, gamma):
    """The Q-learning target: ``r`` at the end of an episode, else ``r + γ·max Q(leaf(s'))``."""
    if done:
        return r
    s2 = node_int[find_leaf(node_int, node_real, obs2), SLOT]
    mx = leaf_q[s2, 0]
    for i in range(1, leaf_q.shape[1]):
        if leaf_q[s2, i] > mx:
            mx = leaf_q[s2, i]
    return r + gamma * mx


@njit(inline="always")
def make_branch(node_int, node_real, slot_node, cnt, node, f, u, v_left, v_right):
    """Turn leaf ``node`` into the branch ``s[f] < u`` with two new leaves (visit frequencies
    ``v_left``/``v_right``): the left keeps the node's slot, the right gets a new one.
    Returns ``(left, right, left slot, right slot)``; the caller fills the slots."""
    slot = node_int[node, SLOT]
    left = cnt[C_NODES]
    right = left + 1
    cnt[C_NODES] += 2
    rslot = cnt[C_SLOTS]
    cnt[C_SLOTS] += 1
    cnt[C_SPLITS] += 1
    node_int[node, FEAT] = f
    node_int[node, LEFT] = left
    node_int[node, RIGHT] = right
    node_int[node, SLOT] = -1
    node_real[node, THR] = u
    for c, s, v in ((left, slot, v_left), (right, rslot, v_right)):
        node_int[c, FEAT] = -1
        node_int[c, LEFT] = -1
        node_int[c, RIGHT] = -1
        node_int[c, SLOT] = s
        node_real[c, THR] = 0.0
        node_real[c, VIS] = v
        slot_node[s] = c
    return left, right, slot, rslot


class FlatTree:
    """Common Python side of a flat-array tree learner.

    Subclasses set ``n_features``, ``n_actions``, ``cnt`` and the arrays, implement
    ``_alloc(node_capacity, slot_capacity)`` and list in ``GROWN`` the arrays :meth:`grow` keeps.
    """

    GROWN: tuple[str, ...] = ("node_int", "node_real", "leaf_q", "slot_node")
    n_features: int
    n_actions: int
    cnt: np.ndarray
    node_int: np.ndarray
    node_real: np.ndarray
    leaf_q: np.ndarray

    def _alloc(self, node_cap: int, slot_cap: int) -> None:
        raise NotImplementedError

    # -- storage ----------------------------------------------------------------------------
    @property
    def node_capacity(self) -> int:
        """Rows of the node arrays."""
        return self.node_int.shape[0]

    @property
    def slot_capacity(self) -> int:
        """Rows of the per-leaf arrays."""
        return self.leaf_q.shape[0]

    def has_room(self, splits: int = 1) -> bool:
        """True when ``splits`` more splits fit without growing the arrays."""
        return (self.cnt[C_NODES] + 2 * splits <= self.node_capacity
                and self.cnt[C_SLOTS] + splits <= self.slot_capacity)

    def grow(self, min_splits: int = 1) -> None:
        """Double the capacities (at least enough for ``min_splits`` more splits)."""
        old = {name: getattr(self, name) for name in self.GROWN}
        nodes = max(2 * self.node_capacity, int(self.cnt[C_NODES]) + 2 * min_splits)
        slots = max(2 * self.slot_capacity, int(self.cnt[C_SLOTS]) + min_splits)
        self._alloc(nodes, slots)
        for name, arr in old.items():
            getattr(self, name)[: arr.shape[0]] = arr

    # -- queries ----------------------------------------------------------------------------
    @property
    def n_nodes(self) -> int:
        """Tree size: branch nodes plus leaves."""
        return int(self.cnt[C_NODES])

    def _obs(self, obs) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float64).reshape(-1)
        if obs.size != self.n_features:
            raise ValueError(f"expected an observation of {self.n_features} values, got {obs.size}")
        return obs

    def _action(self, action) -> int:
        if not 0 <= int(action) < self.n_actions:
            raise ValueError(f"action {action} outside [0, {self.n_actions})")
        return int(action)

    def leaf_of(self, obs) -> int:
        """Node index of the leaf that holds ``obs``."""
        return int(find_leaf(self.node_int, self.node_real, self._obs(obs)))

    def q_values(self, obs) -> np.ndarray:
        """Q vector of the leaf that holds ``obs`` (a copy)."""
        return self.leaf_q[self.node_int[self.leaf_of(obs), SLOT]].copy()

    def act(self, obs) -> int:
        """Greedy action (lowest index on ties)."""
        return int(np.argmax(self.q_values(obs)))

    # -- export -----------------------------------------------------------------------------
    def to_decision_tree(self, feature_names=None, action_names=None) -> DecisionTree:
        """The learned policy as a plain :class:`DecisionTree` (greedy action per leaf)."""
        n = self.n_nodes
        q = np.zeros((n, self.n_actions))
        for i in range(n):
            s = self.node_int[i, SLOT]
            if s >= 0:
                q[i] = self.leaf_q[s]
        return DecisionTree(self.node_int[:n, FEAT].copy(), self.node_real[:n, THR].copy(),
                            self.node_int[:n, LEFT].copy(), self.node_int[:n, RIGHT].copy(), q,
                            feature_names=feature_names, action_names=action_names)
