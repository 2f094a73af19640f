"""The Pyeatt Method (PM; Pyeatt & Howe 2001, Pyeatt 2003), the baseline of chapters 7 and 8.

The tree starts as one leaf holding a Q vector. Every update of a leaf is ordinary Q-learning,
``q[a] ← q[a] + α·(target − q[a])``, and the change ``ΔQ = α·(target − q[a])`` is appended, with
the state, to the leaf's *history list*. Once the list holds ``history_min`` entries ("History
List Min." of Table D.2) the leaf is tested, and the list is cleared whether or not it splits:

The test (what "the changes look like two distributions" is made to mean here)
    For every state dimension ``m`` the history is cut at the boundary between distinct values of
    ``s[m]`` closest to the median, giving two groups of ΔQ values (cut value = midpoint between
    the two neighbouring distinct values). For each cut with at least ``min_group`` entries on both
    sides, Welch's two-sample t statistic is computed::

        t_m = (mean_L − mean_R) / sqrt(var_L / n_L + var_R / n_R)      (sample variances, ddof 1)

    The leaf splits on the dimension with the largest ``|t_m|`` if that exceeds the two-sided
    critical value ``z_{1−significance/2}`` (1.96 at the default 5 %); the branch tests
    ``s[m] < cut``. Both children start with the parent's Q vector and empty history lists.

Why this test
    PM's premise is that a leaf whose ΔQ's come from one distribution is consistent (the same
    value applies to all its states) while a leaf covering states of different values sees two
    distributions of changes: updates from the states whose value is above the leaf's estimate push
    up, those from states below push down. A difference in means between the two halves of a cut is
    exactly that signature, and a t-test on the two groups of ΔQ is the test Pyeatt & Howe use for
    it. Welch's version is used because nothing makes the two halves' variances equal, and the
    normal critical value is exact enough because both groups hold at least ``min_group`` (default
    30) entries and the list at least ``history_min`` (thousands in Table D.2). Cutting at the
    median makes both groups as large as the data allows, which gives the test its power. Clearing
    the list after each test keeps the cost of testing at ``O(M·log H)`` per update on average and
    makes every test use only changes made since the leaf's last test.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from statistics import NormalDist

import numpy as np
from numba import njit

from . import _jit  # noqa: F401  (cache locator; before any @njit)
from .flat_tree import C_NODES, C_SLOTS, SLOT, FlatTree, find_leaf, make_branch, td_target

# Layout of the parameter vector.
PP_ALPHA, PP_GAMMA, PP_HMIN, PP_TCRIT, PP_MINGROUP = range(5)


@dataclass(frozen=True)
class PyeattParams:
    """Hyper-parameters of the Pyeatt Method (Table D.2: ``alpha`` and ``history_min``)."""

    alpha: float = 0.1
    gamma: float = 0.8
    history_min: int = 3000
    significance: float = 0.05
    min_group: int = 30
    q_init: float = 0.0

    def __post_init__(self):
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], got {self.alpha}")
        if not 0.0 <= self.gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1], got {self.gamma}")
        if int(self.history_min) != self.history_min or self.history_min < 4:
            raise ValueError(f"history_min must be an integer >= 4, got {self.history_min}")
        if not 0.0 < self.significance < 1.0:
            raise ValueError(f"significance must be in (0, 1), got {self.significance}")
        if int(self.min_group) != self.min_group or not 2 <= self.min_group <= self.history_min // 2:
            raise ValueError(
                f"min_group must be an integer in [2, history_min/2], got {self.min_group}"
            )

    @property
    def t_critical(self) -> float:
        """Two-sided critical value of the test at ``significance``."""
        return NormalDist().inv_cdf(1.0 - self.significance / 2.0)

    def to_dict(self) -> dict:
        return asdict(self)


@njit(cache=True)
def welch_t(x, y):
    """Welch's two-sample t statistic of samples ``x`` and ``y`` (each with >= 2 entries)."""
    nx = x.shape[0]
    ny = y.shape[0]
    mx = x.mean()
    my = y.mean()
    vx = ((x - mx) ** 2).sum() / (nx - 1)
    vy = ((y - my) ** 2).sum() / (ny - 1)
    den = vx / nx + vy / ny
    if den <= 0.0:
        if mx == my:
            return 0.0
        return np.inf if mx > my else -np.inf
    return (mx - my) / np.sqrt(den)


@njit(cache=True)
def best_history_split(hist_s, hist_dq, slot, count, min_group):
    """The test of the module docstring: ``(dimension, cut value, |t|)``, dimension −1 if no cut."""
    n_feat = hist_s.shape[2]
    dq = hist_dq[slot, :count]
    best_f = -1
    best_u = 0.0
    best_t = -1.0
    half = count // 2
    for m in range(n_feat):
        vals = hist_s[slot, :count, m].astype(np.float64)
        order = np.argsort(vals, kind="mergesort")
        sv = vals[order]
        # the boundary b (sv[b-1] < sv[b]) closest to the median
        b = -1
        for off in range(count):
            lo = half - off
            hi = half + off
            if 1 <= lo < count and sv[lo - 1] < sv[lo]:
                b = lo
                break
            if 1 <= hi < count and sv[hi - 1] < sv[hi]:
                b = hi
                break
        if b < 0 or b < min_group or count - b < min_group:
            continue
        sdq = dq[order]
        t = abs(welch_t(sdq[:b], sdq[b:]))
        if t > best_t:
            best_t = t
            best_f = m
            best_u = 0.5 * (sv[b - 1] + sv[b])
    return best_f, best_u, best_t


@njit(cache=True)
def pyeatt_split_leaf(node_int, node_real, leaf_q, hist_n, slot_node, cnt, node, f, u):
    """Turn leaf ``node`` into a branch ``s[f] < u``; both children copy its Q vector."""
    _, _, slot, rslot = make_branch(node_int, node_real, slot_node, cnt, node, f, u, 0.0, 0.0)
    for a in range(leaf_q.shape[1]):
        leaf_q[rslot, a] = leaf_q[slot, a]
    hist_n[slot] = 0
    hist_n[rslot] = 0


@njit(cache=True)
def pyeatt_take_tuple(node_int, node_real, leaf_q, hist_s, hist_dq, hist_n, slot_node, cnt, ppar,
                      obs, a, r, obs2, done):
    """One PM update; True if the leaf split."""
    target = td_target(node_int, node_real, leaf_q, r, obs2, done, ppar[PP_GAMMA])
    leaf = find_leaf(node_int, node_real, obs)
    slot = node_int[leaf, SLOT]
    dq = ppar[PP_ALPHA] * (target - leaf_q[slot, a])
    leaf_q[slot, a] += dq
    i = hist_n[slot]
    for m in range(obs.shape[0]):
        hist_s[slot, i, m] = obs[m]
    hist_dq[slot, i] = dq
    hist_n[slot] = i + 1
    if i + 1 < int(ppar[PP_HMIN]):
        return False
    f, u, t = best_history_split(hist_s, hist_dq, slot, i + 1, int(ppar[PP_MINGROUP]))
    hist_n[slot] = 0
    if f >= 0 and t > ppar[PP_TCRIT]:
        pyeatt_split_leaf(node_int, node_real, leaf_q, hist_n, slot_node, cnt, leaf, f, u)
        return True
    return False


class PyeattTree(FlatTree):
    """A PM decision-tree Q-function; same node layout as :class:`~.cqi.CQITree`."""

    GROWN = ("node_int", "node_real", "leaf_q", "hist_s", "hist_dq", "hist_n", "slot_node")

    def __init__(self, n_features: int, n_actions: int, params: PyeattParams | None = None,
                 capacity: int = 16):
        if int(n_features) < 1 or int(n_actions) < 1:
            raise ValueError("n_features and n_actions must be >= 1")
        self.params = params if params is not None else PyeattParams()
        self.n_features = int(n_features)
        self.n_actions = int(n_actions)
        p = self.params
        self.ppar = np.array([p.alpha, p.gamma, p.history_min, p.t_critical, p.min_group])
        self.cnt = np.zeros(3, dtype=np.int64)
        cap = max(4, int(capacity))
        self._alloc(cap, cap // 2 + 1)
        self.cnt[C_NODES] = 1
        self.cnt[C_SLOTS] = 1
        self.node_int[0] = (-1, -1, -1, 0)
        self.leaf_q[0] = p.q_init
        self.slot_node[0] = 0

    def _alloc(self, node_cap: int, slot_cap: int) -> None:
        h = self.params.history_min
        self.node_int = np.full((node_cap, 4), -1, dtype=np.int64)
        self.node_real = np.zeros((node_cap, 2))
        self.leaf_q = np.zeros((slot_cap, self.n_actions))
        self.hist_s = np.zeros((slot_cap, h, self.n_features), dtype=np.float32)
        self.hist_dq = np.zeros((slot_cap, h))
        self.hist_n = np.zeros(slot_cap, dtype=np.int64)
        self.slot_node = np.full(slot_cap, -1, dtype=np.int64)

    def arrays(self) -> tuple:
        return (self.node_int, self.node_real, self.leaf_q, self.hist_s, self.hist_dq, self.hist_n,
                self.slot_node, self.cnt, self.ppar)

    def history_length(self, leaf: int) -> int:
        slot = int(self.node_int[leaf, SLOT])
        if slot < 0:
            raise ValueError(f"node {leaf} is not a leaf")
        return int(self.hist_n[slot])

    def update(self, obs, action: int, reward: float, next_obs, done: bool) -> bool:
        """One PM update from a transition; returns True if the tree split."""
        if not self.has_room():
            self.grow()
        return bool(pyeatt_take_tuple(*self.arrays(), self._obs(obs), self._action(action),
                                      float(reward), self._obs(next_obs), bool(done)))

