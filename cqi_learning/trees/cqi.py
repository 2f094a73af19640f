"""Conservative Q-Improvement: pCQI (Algorithm 4), CQI (Algorithm 5) and, on expanded states, CQI2.

The tree lives in flat numpy arrays so that whole training episodes run inside numba kernels:

* node arrays (one row per node): ``node_int[n] = (feature, left, right, leaf_slot)`` with
  ``feature = -1`` for a leaf, ``node_real[n] = (threshold, visit_frequency)``;
* leaf-slot arrays (one row per *leaf*; a splitting leaf hands its slot to its left child):
  the leaf's Q row, its box (the part of the state space it covers), and its candidate splits:
  thresholds ``cand_thr[slot, k]``, the hypothetical children's Q vectors
  ``cand_q[slot, side, :, k]`` (side 0 = left, ``s[m] < u``; side 1 = right) and
  ``cand_v[slot, :, k] = (left visits, right visits, max left Q, max right Q)`` (candidate index
  last, so the per-step pass over the candidates streams through memory).

The rules, with ``d`` the visit decay, ``α`` the learning rate, ``a*`` the leaf's greedy action:

* candidates: ``n_S − 1`` per dimension ``m`` at ``u_p = p/n_S·(m_U − m_L) + m_L`` for
  ``p = 1 … n_S − 1``, where ``[m_L, m_U]`` is the leaf's box in dimension ``m`` (the observation
  space's bounds at the root; a child's box is its parent's cut at the split value). Candidate
  ``k`` splits dimension ``k // (n_S − 1)``. pCQI is CQI with ``n_S = 2`` (one midpoint split).
* visit frequencies: on every update each node on the root-to-leaf path gets
  ``v ← d·v + (1 − d)``; the sibling of each path node gets ``v ← d·v`` (only the sibling itself,
  as in the reference code). Candidates alike: both hypothetical children decay, the one on the
  state's side gets ``+ (1 − d)``.
* Q update at the leaf: ``q[a] ← (1 − α)·q[a] + α·target`` with ``target = r`` at the end of an
  episode and ``r + γ·max_a' Q(leaf(s'), a')`` otherwise; the same update is applied to every
  candidate child on the side that holds the state.
* split value of a candidate: ``EU = (max Lq − Lq[a*])·Lv + (max Rq − Rq[a*])·Rv``; the leaf's
  split value is the product of the visit frequencies from the root to the leaf (both included)
  times the best candidate's EU.
* threshold: if the split value exceeds ``h_S`` the leaf is split and ``h_S ← H_S``; otherwise
  ``h_S ← D·h_S``.
* a split turns the leaf into a branch on the chosen candidate's dimension *and value*; the new
  leaves take the candidate's children's Q vectors and visit frequencies, and get fresh
  candidates over their own boxes whose children start with the new leaf's Q vector and visit
  frequencies 0.5 / 0.5.

Two bugs of the reference implementation (``cqi_cpp/src/wrapper/qtree.py`` in
AMR-/Conservative-Q-Improvement; its C++ port has the same two) are avoided on purpose and covered
by regression tests. In the reference, with ``u`` the chosen candidate's value in dimension ``f``:

1. *Branch at the box midpoint.* The leaf becomes a branch testing ``(high[f] + low[f]) / 2``
   instead of ``u``, so the tree tests another value than the one whose children's Q vectors and
   visits were measured and handed to the new leaves. With correct bounds and ``n_S = 2`` (pCQI)
   ``u`` is that midpoint and the bug does nothing; with ``n_S > 2`` or corrupted bounds it does.
2. *Shared, narrowed-in-place bounds.* The split is started with the observation space's own
   ``low``/``high`` arrays, and every branch on the way down to the leaf writes into them:
   ``high[f'] = threshold`` where the state goes left, ``low[f'] = threshold`` where it goes right.
   Nothing restores them, so after a split they hold, per dimension, the last threshold any
   descent wrote: the current path's dimensions are set from it, the others keep what earlier
   paths left (``low[f] > high[f]`` happens). They enter each later split twice: bug 1's midpoint,
   and the new candidates of the split dimension, ``low[f] + p/n_S·(u − low[f])`` for the left
   child and ``u + p/n_S·(high[f] − u)`` for the right (``p = 1 … n_S − 1``); the other dimensions'
   candidates are inherited from the parent (which equals recomputing them over correct boxes).
   A stale bound thus puts candidates outside the leaf's region (one side is never visited) or in
   decreasing order. Only the root's candidates come from the clean bounds.

Here each leaf owns a copy of its box, the bounds the tree was built from are never written and
the branch uses the candidate's value.

Research switch, off by default (``CQIParams.reference_bugs``; not a recommended mode): emulates
bug 1 (``"midpoint"``), bug 2 (``"bounds"``) or both (``True``) exactly as described above, to
test whether the thesis's figures reflect them. The shared bounds then live at the end of the
parameter vector (``par[P_BOX:]``, see :attr:`CQITree.shared_bounds`), ``leaf_box`` still holds
each leaf's true region, and the per-step update runs a kernel that does not assume a
dimension's candidates to be increasing (CPU steps/s: VI CQI n_S = 6 about 0.55×, VI CQI2
n_S = 9 about 0.2× the default). Two more traits of the reference come with it, because under
the bugs they decide which splits happen:

* *tie order*: the reference keeps a leaf's candidates in a list, and a split gives each child
  the parent's candidates of the other dimensions in order, followed by the split dimension's
  new ones; the first best candidate of that list wins a tie (ties are common: every candidate
  whose states all fall on one side has the same value). Each candidate's place in that list is
  kept in ``cand_v[slot, RANK, k]``, a column that exists only in this mode;
* *integer bounds*: bug 2 writes into the observation space's own arrays, which keep their
  dtype; Vehicle Intersection's reference space is ``dtype=int``, so the written thresholds are
  truncated (bit ``INTEGER_BOUNDS``, set when the tree is given integer ``low``/``high``; the
  training runner does that for environments whose observations are integers).

``reference_bugs="cpp"`` adds what the reference's C++ port (``cqi_cpp/src``, which the
published ``cqi-rl`` package shipped) does besides: ``QTreeLeaf::update`` and
``LeafSplit::update`` take the Q-learning target as ``int target``, and the root's candidate
values are stored in an ``int``; both truncate towards zero (bits ``BUG_INT_TARGET``,
``BUG_INT_ROOT_CANDIDATES``). On Robot Navigation B with ``n_S = 6`` the ``past`` flag's root
candidates (1/6 … 5/6) all become 0, a split no state falls left of. What that does to the
thesis's Robot Navigation α ≤ 0.001 rows is recorded in results/README.md.

Size control, beyond the thesis (``CQIParams.max_leaves`` / ``size_penalty``, off by default;
they extend the parameter vector like the emulation, so the default kernels are unchanged): a
leaf budget, and the size-regularised split value §9.2 proposes, ``Π visits · EU − 2λ``.

With all of reference_bugs=True the tree learned from a transition sequence is the reference's
``qtree.py`` tree, split for split (checked against the reference code for 100,000 Vehicle Intersection
steps, float and integer bounds). The default kernels are unchanged; what the emulation does
to the Table 7.1 figures is in tests/learning/test_cqi_table_7_1.py.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from numba import njit

from . import _jit  # noqa: F401  (cache locator; before any @njit)
from .flat_tree import (  # noqa: F401  (the layout names are importable from here too)
    C_NODES,
    C_SLOTS,
    C_SPLITS,
    FEAT,
    LEFT,
    RIGHT,
    SLOT,
    THR,
    VIS,
    FlatTree,
    find_leaf,
    make_branch,
    td_target,
)

# Columns of the per-candidate statistics: children's visit frequencies and Q maxima; with the
# reference-bug emulation only, a fifth column holds the candidate's place in the reference's
# candidate list (its tie order, module docstring).
V_L, V_R, MX_L, MX_R, RANK = range(5)
# Layout of the parameter vector.
P_ALPHA, P_GAMMA, P_DECAY, P_HMAX, P_HDECAY, P_H, P_NS, P_QINIT = range(8)
# With a leaf budget, a size penalty or the reference-bug emulation the vector goes on: the bug
# bits, the leaf budget (0: none) and the size penalty λ, then (emulation of bug 2 only) the
# shared bounds the reference narrows in place (low, then high). The default vector stops at
# P_QINIT, and ``par.shape[0] > P_BUGS`` is how the kernels tell the modes apart.
P_BUGS, P_MAX_LEAVES, P_SIZE_PENALTY, P_BOX = 8, 9, 10, 11
BUG_MIDPOINT, BUG_BOUNDS = 1, 2
# Set with BUG_BOUNDS when the tree was given integer bounds: the reference writes thresholds into
# the observation space's own arrays, which keep their dtype, so an integer space truncates them.
INTEGER_BOUNDS = 4
# The reference C++ port (what the published ``cqi-rl`` package shipped) passes the Q-learning
# target as ``int target`` to ``QTreeLeaf::update`` and ``LeafSplit::update`` and stores the
# root's candidate values in an ``int``: both truncate towards zero.
BUG_INT_TARGET, BUG_INT_ROOT_CANDIDATES = 8, 16
REFERENCE_BUGS = {False: 0, "midpoint": BUG_MIDPOINT, "bounds": BUG_BOUNDS,
                  True: BUG_MIDPOINT | BUG_BOUNDS,
                  "cpp": BUG_MIDPOINT | BUG_BOUNDS | BUG_INT_TARGET | BUG_INT_ROOT_CANDIDATES}


@dataclass(frozen=True)
class CQIParams:
    """Hyper-parameters of pCQI / CQI / CQI2 (names follow the thesis).

    ``n_splits`` is the thesis's ``n_S`` ("numSplits"): ``n_S − 1`` candidate splits per dimension.
    The visit decay and split-threshold decay default to the thesis's constants (§7.5.1).

    ``reference_bugs`` is a research switch, off by default and not a recommended mode: ``True``
    emulates both bugs of the reference implementation (module docstring), ``"midpoint"`` only
    bug 1, ``"bounds"`` only bug 2, ``"cpp"`` both plus the C++ port's integer truncation of the
    Q-learning target and of the root's candidate values. It exists to test whether the thesis's
    figures reflect them.

    Size control (beyond the thesis; off by default):

    * ``max_leaves`` — a leaf budget: once the tree has that many leaves it stops splitting and
      only its Q values keep learning (0: no budget).
    * ``size_penalty`` — λ of the size-regularised split value the thesis proposes as future work
      (§9.2, "a regularization term which allows the tree size to directly affect the policy's
      perceived reward"). With the objective ``J(T) = V(T) − λ·|T|`` a split, which adds two
      nodes, is worth its estimated gain less ``2λ``: the split value becomes
      ``Π visits · EU − 2λ``. Its unit is the split value's (visit-weighted Q gain), so unlike
      ``H_S``, which decays towards 0, it bounds growth however long the training runs.

    Adaptive CQI (beyond the thesis, §9.2; off by default, see :mod:`.cqi_adaptive`). Both act
    between updates, from :meth:`CQITree.observe` and :func:`.cqi_adaptive.maintain`, which the
    gymnasium training loop calls when either is on; the kernels are the thesis's.

    * ``data_thresholds`` — B: each leaf keeps the last B states it saw; once it has seen B, half
      of its candidates per dimension are the fractions ``p/n_S`` of its box and the other half
      the ``q/n_S`` quantiles of the values it saw (order statistics: values a visited state
      had). Each leaf then has ``2(n_S − 1)`` candidates per dimension (until it has seen B
      states: the box fractions ``p/(2n_S − 1)``). 0: off.
    * ``undo_below`` — a branch whose two children are leaves, each visited at least
      ``max(B, 200)`` times since the split, is merged back into one leaf when the split's current
      value (the path's visit product times ``Σ_side v_side·(max Q_side − Q_side[a*])``, ``a*`` the
      greedy action of the visit-weighted merged Q) is at most ``undo_below``; the leaf gets fresh
      candidates and may split again, elsewhere. 0: off.
    """

    alpha: float = 0.01
    gamma: float = 0.8
    split_threshold_max: float = 1.0
    n_splits: int = 2
    visit_decay: float = 0.999
    split_threshold_decay: float = 0.9999
    q_init: float = 0.0
    reference_bugs: bool | str = False
    max_leaves: int = 0
    size_penalty: float = 0.0
    data_thresholds: int = 0
    undo_below: float = 0.0

    def __post_init__(self):
        if int(self.data_thresholds) != self.data_thresholds or not (
                self.data_thresholds == 0 or self.data_thresholds >= 4):
            raise ValueError(f"data_thresholds must be 0 (off) or an integer >= 4 (states a leaf "
                             f"sees before its data-driven candidates), got {self.data_thresholds}")
        if not (self.undo_below >= 0.0 and np.isfinite(self.undo_below)):
            raise ValueError(f"undo_below must be a finite number >= 0, got {self.undo_below}")
        if (self.data_thresholds or self.undo_below) and self.reference_bugs:
            raise ValueError("data_thresholds and undo_below do not combine with reference_bugs")
        if not isinstance(self.reference_bugs, (bool, str)) or self.reference_bugs not in REFERENCE_BUGS:
            raise ValueError(f"reference_bugs must be False, True, 'midpoint', 'bounds' or 'cpp', "
                             f"got {self.reference_bugs!r}")
        if int(self.max_leaves) != self.max_leaves or self.max_leaves < 0 or self.max_leaves == 1:
            raise ValueError(f"max_leaves must be 0 (no budget) or an integer >= 2, "
                             f"got {self.max_leaves}")
        if not (self.size_penalty >= 0.0 and np.isfinite(self.size_penalty)):
            raise ValueError(f"size_penalty must be a finite number >= 0, got {self.size_penalty}")
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], got {self.alpha}")
        if not 0.0 <= self.gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1], got {self.gamma}")
        if not self.split_threshold_max > 0.0:
            raise ValueError(f"split_threshold_max (H_S) must be > 0, got {self.split_threshold_max}")
        if int(self.n_splits) != self.n_splits or self.n_splits < 2:
            raise ValueError(f"n_splits (n_S) must be an integer >= 2, got {self.n_splits}")
        if not 0.0 < self.visit_decay < 1.0:
            raise ValueError(f"visit_decay must be in (0, 1), got {self.visit_decay}")
        if not 0.0 < self.split_threshold_decay <= 1.0:
            raise ValueError(
                f"split_threshold_decay must be in (0, 1], got {self.split_threshold_decay}"
            )

    def to_dict(self) -> dict:
        """Plain-dict form (for results files)."""
        return asdict(self)


# --------------------------------------------------------------------------------------------
# numba kernels (all state passed explicitly; ``T`` below is the tuple of tree arrays)
# --------------------------------------------------------------------------------------------


@njit(cache=True)
def argmax_row(row):
    """First index of the maximum (ties go to the lowest action)."""
    best = 0
    bv = row[0]
    for i in range(1, row.shape[0]):
        if row[i] > bv:
            bv = row[i]
            best = i
    return best


@njit(cache=True)
def init_slot(leaf_box, cand_thr, cand_q, cand_v, leaf_q, slot, n_s, qvec):
    """Set a leaf slot's Q row and build its candidates over the slot's box."""
    n_feat = leaf_box.shape[2]
    per = n_s - 1
    n_act = qvec.shape[0]
    mx = qvec[0]
    for a in range(n_act):
        leaf_q[slot, a] = qvec[a]
        if qvec[a] > mx:
            mx = qvec[a]
    for m in range(n_feat):
        lo = leaf_box[slot, 0, m]
        hi = leaf_box[slot, 1, m]
        for p in range(per):
            k = m * per + p
            cand_thr[slot, k] = (p + 1) / n_s * (hi - lo) + lo
            cand_v[slot, V_L, k] = 0.5
            cand_v[slot, V_R, k] = 0.5
            cand_v[slot, MX_L, k] = mx
            cand_v[slot, MX_R, k] = mx
            for a in range(n_act):
                cand_q[slot, 0, a, k] = qvec[a]
                cand_q[slot, 1, a, k] = qvec[a]


@njit(inline="always")
def _visit_path_and_update_leaf(node_int, node_real, leaf_q, par, obs, a, target):
    """Visit frequencies along the path to the leaf of ``obs`` (siblings decay) and the leaf's
    Q update; ``(leaf node, product of the path's visit frequencies, leaf slot, greedy action)``."""
    d = par[P_DECAY]
    alpha = par[P_ALPHA]
    n = 0
    prod = 1.0
    while True:
        node_real[n, VIS] = node_real[n, VIS] * d + (1.0 - d)
        prod *= node_real[n, VIS]
        f = node_int[n, FEAT]
        if f < 0:
            break
        if obs[f] < node_real[n, THR]:
            c = node_int[n, LEFT]
            o = node_int[n, RIGHT]
        else:
            c = node_int[n, RIGHT]
            o = node_int[n, LEFT]
        node_real[o, VIS] *= d
        n = c
    slot = node_int[n, SLOT]
    leaf_q[slot, a] = (1.0 - alpha) * leaf_q[slot, a] + alpha * target
    return n, prod, slot, argmax_row(leaf_q[slot])


@njit(inline="always")
def _update_candidate(cand_q, cand_v, slot, k, side, a, a_star, keep, at, d):
    """Candidate ``k`` sees a visit on ``side`` (0 left, 1 right): both children's visit
    frequencies decay, the visited one gains ``1 − d`` and its ``Q[a]`` is updated (with its cached
    maximum kept exact); returns the candidate's EU."""
    vl = cand_v[slot, V_L, k] * d
    vr = cand_v[slot, V_R, k] * d
    if side == 0:
        vl += 1.0 - d
    else:
        vr += 1.0 - d
    cand_v[slot, V_L, k] = vl
    cand_v[slot, V_R, k] = vr
    old = cand_q[slot, side, a, k]
    new = keep * old + at
    cand_q[slot, side, a, k] = new
    col = MX_L + side
    mx = cand_v[slot, col, k]
    if new >= mx:
        cand_v[slot, col, k] = new
    elif old >= mx:
        mx = cand_q[slot, side, 0, k]
        for b in range(1, cand_q.shape[2]):
            if cand_q[slot, side, b, k] > mx:
                mx = cand_q[slot, side, b, k]
        cand_v[slot, col, k] = mx
    return ((cand_v[slot, MX_L, k] - cand_q[slot, 0, a_star, k]) * vl
            + (cand_v[slot, MX_R, k] - cand_q[slot, 1, a_star, k]) * vr)


@njit(cache=True)
def update_visits_and_q(node_int, node_real, leaf_q, cand_thr, cand_q, cand_v, par, obs, a, target):
    """Visit-frequency bookkeeping along the path, the Q updates of the leaf and its candidates,
    and (in the same pass over the candidates) the search for the best candidate.

    Returns ``(leaf_node, product of visit frequencies root..leaf, best candidate, its EU)``.
    Each candidate caches the maximum of each child's Q vector (columns ``MX_L``/``MX_R``), kept
    exact: raised when an updated entry exceeds it, recomputed when the maximal entry decreased.
    """
    n, prod, slot, a_star = _visit_path_and_update_leaf(node_int, node_real, leaf_q, par, obs, a,
                                                        target)
    d = par[P_DECAY]
    keep = 1.0 - par[P_ALPHA]
    at = par[P_ALPHA] * target
    per = int(par[P_NS]) - 1
    n_feat = cand_thr.shape[1] // per
    best_k = 0
    best = -1.0
    for m in range(n_feat):
        x = obs[m]
        k0 = m * per
        # Thresholds grow with p, so the state is right of the first `n_right` candidates of m.
        n_right = 0
        while n_right < per and not x < cand_thr[slot, k0 + n_right]:
            n_right += 1
        for k in range(k0, k0 + n_right):
            eu = _update_candidate(cand_q, cand_v, slot, k, 1, a, a_star, keep, at, d)
            if eu > best:
                best = eu
                best_k = k
        for k in range(k0 + n_right, k0 + per):
            eu = _update_candidate(cand_q, cand_v, slot, k, 0, a, a_star, keep, at, d)
            if eu > best:
                best = eu
                best_k = k
    return n, prod, best_k, best


@njit(cache=True)
def update_visits_and_q_any_order(node_int, node_real, leaf_q, cand_thr, cand_q, cand_v, par, obs,
                                  a, target):
    """:func:`update_visits_and_q` for the reference-bug emulation only, where a dimension's
    candidate thresholds may decrease or coincide (inverted shared bounds): each candidate tests
    its own side. Same updates, cached maxima and return value."""
    n, prod, slot, a_star = _visit_path_and_update_leaf(node_int, node_real, leaf_q, par, obs, a,
                                                        target)
    d = par[P_DECAY]
    keep = 1.0 - par[P_ALPHA]
    at = par[P_ALPHA] * target
    per = int(par[P_NS]) - 1
    best_k = 0
    best = -1.0
    best_rank = 0.0
    for k in range(cand_thr.shape[1]):
        side = 0 if obs[k // per] < cand_thr[slot, k] else 1
        eu = _update_candidate(cand_q, cand_v, slot, k, side, a, a_star, keep, at, d)
        rank = cand_v[slot, RANK, k]
        if eu > best or (eu == best and rank < best_rank):
            best = eu
            best_k = k
            best_rank = rank
    return n, prod, best_k, best


@njit(cache=True)
def narrow_shared_bounds(node_int, node_real, par, obs):
    """Bug 2 of the reference (emulation only): on the way down to the leaf that holds ``obs``,
    write each branch's threshold into the shared bounds, ``high[f]`` when going left and
    ``low[f]`` when going right; nothing restores them afterwards."""
    n_feat = (par.shape[0] - P_BOX) // 2
    integer = int(par[P_BUGS]) & INTEGER_BOUNDS
    n = 0
    while node_int[n, FEAT] >= 0:
        f = node_int[n, FEAT]
        u = node_real[n, THR]
        w = np.trunc(u) if integer else u
        if obs[f] < u:
            par[P_BOX + n_feat + f] = w
            n = node_int[n, LEFT]
        else:
            par[P_BOX + f] = w
            n = node_int[n, RIGHT]
    return n


@njit(cache=True)
def candidate_eu(cand_q, cand_v, slot, k, a_star):
    """``EU = (max Lq − Lq[a*])·Lv + (max Rq − Rq[a*])·Rv`` of candidate ``k``, from the Q vectors."""
    total = 0.0
    n_act = cand_q.shape[2]
    for side in range(2):
        mx = cand_q[slot, side, 0, k]
        for a in range(1, n_act):
            if cand_q[slot, side, a, k] > mx:
                mx = cand_q[slot, side, a, k]
        total += (mx - cand_q[slot, side, a_star, k]) * cand_v[slot, V_L + side, k]
    return total


@njit(cache=True)
def best_candidate(leaf_q, cand_q, cand_v, slot):
    """``(k, EU)`` of the best candidate split of a leaf slot (first one on ties)."""
    a_star = argmax_row(leaf_q[slot])
    best_k = 0
    best = -1.0
    for k in range(cand_q.shape[3]):
        eu = candidate_eu(cand_q, cand_v, slot, k, a_star)
        if eu > best:
            best = eu
            best_k = k
    return best_k, best


@njit(cache=True)
def split_leaf(node_int, node_real, leaf_q, leaf_box, cand_thr, cand_q, cand_v, slot_node, cnt,
               par, node, k):
    """SplitNode (Algorithm 5): leaf ``node`` becomes a branch on candidate ``k``'s dimension and value."""
    n_s = int(par[P_NS])
    per = n_s - 1
    slot = node_int[node, SLOT]
    f = k // per
    u = cand_thr[slot, k]
    n_act = leaf_q.shape[1]
    q_left = np.empty(n_act)
    q_right = np.empty(n_act)
    for a in range(n_act):
        q_left[a] = cand_q[slot, 0, a, k]
        q_right[a] = cand_q[slot, 1, a, k]
    v_left = cand_v[slot, V_L, k]
    v_right = cand_v[slot, V_R, k]
    # Reference-bug emulation (research switch, module docstring); the default has bugs == 0.
    bugs = int(par[P_BUGS]) if par.shape[0] > P_BUGS else 0
    t = u  # the branch's threshold
    lo = hi = 0.0
    parent_thr = cand_thr[slot]
    if bugs:
        n_feat = leaf_box.shape[2]
        if bugs & BUG_BOUNDS:  # the shared bounds, as narrow_shared_bounds left them
            lo = par[P_BOX + f]
            hi = par[P_BOX + n_feat + f]
        else:  # the leaf's own box
            lo = leaf_box[slot, 0, f]
            hi = leaf_box[slot, 1, f]
        if bugs & BUG_MIDPOINT:
            t = (lo + hi) / 2.0
        parent_thr = cand_thr[slot].copy()

    _, _, slot, rslot = make_branch(node_int, node_real, slot_node, cnt, node, f, t, v_left,
                                    v_right)
    # Boxes: the right child copies the parent's box (before the left child overwrites the slot).
    for m in range(leaf_box.shape[2]):
        leaf_box[rslot, 0, m] = leaf_box[slot, 0, m]
        leaf_box[rslot, 1, m] = leaf_box[slot, 1, m]
    leaf_box[slot, 1, f] = t
    leaf_box[rslot, 0, f] = t

    init_slot(leaf_box, cand_thr, cand_q, cand_v, leaf_q, slot, n_s, q_left)
    init_slot(leaf_box, cand_thr, cand_q, cand_v, leaf_q, rslot, n_s, q_right)
    if bugs:
        # The reference's candidate values: the other dimensions keep the parent's, dimension f
        # gets n_S − 1 values between the bound and the candidate's value u (not the threshold t).
        # Its candidate list keeps the other dimensions' candidates in order and appends
        # dimension f's new ones, so they come last on ties.
        last = cand_v[slot, RANK, 0]
        for kk in range(cand_thr.shape[1]):
            cand_thr[slot, kk] = parent_thr[kk]
            cand_thr[rslot, kk] = parent_thr[kk]
            cand_v[rslot, RANK, kk] = cand_v[slot, RANK, kk]
            if cand_v[slot, RANK, kk] > last:
                last = cand_v[slot, RANK, kk]
        for p in range(per):
            cand_thr[slot, f * per + p] = (p + 1) / n_s * (u - lo) + lo
            cand_thr[rslot, f * per + p] = (p + 1) / n_s * (hi - u) + u
            cand_v[slot, RANK, f * per + p] = last + 1 + p
            cand_v[rslot, RANK, f * per + p] = last + 1 + p


@njit(cache=True)
def take_tuple(node_int, node_real, leaf_q, leaf_box, cand_thr, cand_q, cand_v, slot_node, cnt,
               par, obs, a, r, obs2, done):
    """One step of Algorithm 4 after acting: update, then split or decay ``h_S``. True if it split."""
    target = td_target(node_int, node_real, leaf_q, r, obs2, done, par[P_GAMMA])
    extended = par.shape[0] > P_BUGS  # leaf budget, size penalty or reference-bug emulation
    bugs = int(par[P_BUGS]) if extended else 0
    emulate = bugs != 0  # the reference-bug emulation (research switch)
    if bugs & BUG_INT_TARGET:
        target = np.trunc(target)
    if emulate:
        leaf, prod, k, eu = update_visits_and_q_any_order(node_int, node_real, leaf_q, cand_thr,
                                                          cand_q, cand_v, par, obs, a, target)
    else:
        leaf, prod, k, eu = update_visits_and_q(node_int, node_real, leaf_q, cand_thr, cand_q,
                                                cand_v, par, obs, a, target)
    value = prod * eu
    if extended:
        if par[P_MAX_LEAVES] > 0 and cnt[C_SLOTS] >= par[P_MAX_LEAVES]:
            value = -np.inf  # the leaf budget is spent
        else:
            value -= 2.0 * par[P_SIZE_PENALTY]
    if value > par[P_H]:
        if bugs & BUG_BOUNDS:
            narrow_shared_bounds(node_int, node_real, par, obs)
        split_leaf(node_int, node_real, leaf_q, leaf_box, cand_thr, cand_q, cand_v, slot_node, cnt,
                   par, leaf, k)
        par[P_H] = par[P_HMAX]
        return True
    par[P_H] *= par[P_HDECAY]
    return False


@njit(cache=True)
def observe_batch(node_int, node_real, obs_buf, obs_n, obs_owner, obs_placed, states):
    """Append each state to the ring buffer of its leaf's slot; a slot whose leaf changed (it
    split, or was merged) starts its buffer again."""
    b = obs_buf.shape[1]
    for i in range(states.shape[0]):
        n = find_leaf(node_int, node_real, states[i])
        s = node_int[n, SLOT]
        if obs_owner[s] != n:
            obs_owner[s] = n
            obs_n[s] = 0
            obs_placed[s] = 0
        if b > 0:
            obs_buf[s, obs_n[s] % b] = states[i]
        obs_n[s] += 1


# --------------------------------------------------------------------------------------------
# Python-facing tree
# --------------------------------------------------------------------------------------------


class CQITree(FlatTree):
    """A CQI decision-tree Q-function over a bounded ``n_features``-dimensional observation.

    ``low``/``high`` are copied: the tree never writes into the arrays it was given (see the
    module docstring, bug 2). For CQI2, pass the *expanded* bounds and feed expanded states.
    """

    GROWN = ("node_int", "node_real", "leaf_q", "leaf_box", "cand_thr", "cand_q", "cand_v",
             "slot_node", "obs_buf", "obs_n", "obs_owner", "obs_placed")

    def __init__(self, low, high, n_actions: int, params: CQIParams | None = None,
                 capacity: int = 64):
        integer = (np.issubdtype(np.asarray(low).dtype, np.integer)
                   and np.issubdtype(np.asarray(high).dtype, np.integer))
        low = np.array(low, dtype=np.float64, copy=True).reshape(-1)
        high = np.array(high, dtype=np.float64, copy=True).reshape(-1)
        if low.shape != high.shape or low.size == 0:
            raise ValueError(f"low and high must be equal-length vectors, got {low.shape}, {high.shape}")
        if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
            raise ValueError("CQI needs finite bounds for every dimension of the observation space")
        if np.any(high < low):
            raise ValueError("every upper bound must be >= its lower bound")
        if int(n_actions) < 1:
            raise ValueError(f"n_actions must be >= 1, got {n_actions}")
        self.params = params if params is not None else CQIParams()
        self.low = low
        self.high = high
        self.n_features = low.size
        self.n_actions = int(n_actions)
        p = self.params
        # Data-driven thresholds double the candidates per dimension; the kernels read their
        # number from par[P_NS] (per = n_s − 1), so that entry is 2n_S − 1 in that mode.
        n_s_kernel = 2 * p.n_splits - 1 if p.data_thresholds else p.n_splits
        self.n_candidates = self.n_features * (n_s_kernel - 1)
        self.par = np.array([p.alpha, p.gamma, p.visit_decay, p.split_threshold_max,
                             p.split_threshold_decay, p.split_threshold_max, n_s_kernel, p.q_init])
        bits = REFERENCE_BUGS[p.reference_bugs]
        if integer and bits & BUG_BOUNDS:
            bits |= INTEGER_BOUNDS
        if bits or p.max_leaves or p.size_penalty:
            self.par = np.concatenate([self.par, [bits, p.max_leaves, p.size_penalty]])
        if bits:  # research switch: the shared bounds (module docstring)
            self.par = np.concatenate([self.par, self.low, self.high])
        self.cnt = np.zeros(3, dtype=np.int64)
        cap = max(4, int(capacity))
        self._alloc(cap, cap // 2 + 1)
        self.cnt[C_NODES] = 1
        self.cnt[C_SLOTS] = 1
        self.node_int[0] = (-1, -1, -1, 0)
        self.node_real[0] = (0.0, 1.0)
        self.leaf_box[0, 0] = self.low
        self.leaf_box[0, 1] = self.high
        self.slot_node[0] = 0
        init_slot(self.leaf_box, self.cand_thr, self.cand_q, self.cand_v, self.leaf_q, 0,
                  n_s_kernel, np.full(self.n_actions, p.q_init))
        if p.reference_bugs:
            self.cand_v[0, RANK] = np.arange(self.n_candidates)
        if bits & BUG_INT_ROOT_CANDIDATES:
            self.cand_thr[0] = np.trunc(self.cand_thr[0])

    # -- storage ----------------------------------------------------------------------------
    def _alloc(self, node_cap: int, slot_cap: int) -> None:
        m, k, a = self.n_features, self.n_candidates, self.n_actions
        self.node_int = np.full((node_cap, 4), -1, dtype=np.int64)
        self.node_real = np.zeros((node_cap, 2))
        self.leaf_q = np.zeros((slot_cap, a))
        self.leaf_box = np.zeros((slot_cap, 2, m))
        self.cand_thr = np.zeros((slot_cap, k))
        self.cand_q = np.zeros((slot_cap, 2, a, k))
        self.cand_v = np.zeros((slot_cap, 5 if self.params.reference_bugs else 4, k))
        self.slot_node = np.full(slot_cap, -1, dtype=np.int64)
        # Adaptive CQI only (params.data_thresholds / undo_below): the last B states each leaf
        # saw, how many it has seen since it became this leaf, and the node they were seen at.
        b = self.params.data_thresholds if self.params.data_thresholds else 0
        self.obs_buf = np.zeros((slot_cap, b, m))
        self.obs_n = np.zeros(slot_cap, dtype=np.int64)
        self.obs_owner = np.full(slot_cap, -1, dtype=np.int64)
        self.obs_placed = np.zeros(slot_cap, dtype=np.int64)

    @property
    def adaptive(self) -> bool:
        """True when data-driven thresholds or undoing splits is on (:meth:`observe`/:meth:`maintain`)."""
        return bool(self.params.data_thresholds or self.params.undo_below)

    def observe(self, states) -> None:
        """Record states (rows) in the buffers of the leaves that hold them (adaptive CQI only;
        :func:`.cqi_adaptive.maintain` then uses them)."""
        states = np.asarray(states, dtype=np.float64).reshape(-1, self.n_features)
        observe_batch(self.node_int, self.node_real, self.obs_buf, self.obs_n, self.obs_owner,
                      self.obs_placed, states)

    def arrays(self) -> tuple:
        """The arrays in the order the kernels take them."""
        return (self.node_int, self.node_real, self.leaf_q, self.leaf_box, self.cand_thr,
                self.cand_q, self.cand_v, self.slot_node, self.cnt, self.par)

    # -- queries ------------------------------------------------------------------------------
    @property
    def n_splits_done(self) -> int:
        return int(self.cnt[C_SPLITS])

    @property
    def split_threshold(self) -> float:
        """The current (decayed) threshold ``h_S``."""
        return float(self.par[P_H])

    def split_value(self, obs) -> float:
        """The current split value of the leaf that holds ``obs`` (product of path visits × best EU)."""
        obs = self._obs(obs)
        n = 0
        prod = self.node_real[0, VIS]
        while self.node_int[n, FEAT] >= 0:
            f = self.node_int[n, FEAT]
            n = self.node_int[n, LEFT] if obs[f] < self.node_real[n, THR] else self.node_int[n, RIGHT]
            prod *= self.node_real[n, VIS]
        _, eu = best_candidate(self.leaf_q, self.cand_q, self.cand_v, self.node_int[n, SLOT])
        return float(prod * eu)

    def candidates(self, leaf: int) -> list[dict]:
        """Candidate splits of a leaf node, for inspection and tests."""
        slot = int(self.node_int[leaf, SLOT])
        if slot < 0:
            raise ValueError(f"node {leaf} is not a leaf")
        per = int(self.par[P_NS]) - 1
        a_star = int(np.argmax(self.leaf_q[slot]))
        return [
            {
                "feature": k // per,
                "value": float(self.cand_thr[slot, k]),
                "left_q": self.cand_q[slot, 0, :, k].copy(),
                "right_q": self.cand_q[slot, 1, :, k].copy(),
                "left_v": float(self.cand_v[slot, V_L, k]),
                "right_v": float(self.cand_v[slot, V_R, k]),
                "eu": float(candidate_eu(self.cand_q, self.cand_v, slot, k, a_star)),
            }
            for k in range(self.n_candidates)
        ]

    def leaf_box_of(self, leaf: int) -> tuple[np.ndarray, np.ndarray]:
        """``(low, high)`` of the region a leaf covers (copies)."""
        slot = int(self.node_int[leaf, SLOT])
        if slot < 0:
            raise ValueError(f"node {leaf} is not a leaf")
        return self.leaf_box[slot, 0].copy(), self.leaf_box[slot, 1].copy()

    # -- learning -----------------------------------------------------------------------------
    def update(self, obs, action: int, reward: float, next_obs, done: bool) -> bool:
        """One Algorithm-4 update from a transition; returns True if the tree split."""
        if not self.has_room():
            self.grow()
        if self.adaptive:
            self.observe(obs)
        return bool(take_tuple(*self.arrays(), self._obs(obs), self._action(action), float(reward),
                               self._obs(next_obs), bool(done)))

    def force_split(self, leaf: int, candidate: int) -> None:
        """Split ``leaf`` on candidate index ``candidate`` right away (for tests and tooling)."""
        if self.node_int[leaf, SLOT] < 0:
            raise ValueError(f"node {leaf} is not a leaf")
        if not 0 <= candidate < self.n_candidates:
            raise ValueError(f"candidate {candidate} outside [0, {self.n_candidates})")
        if not self.has_room():
            self.grow()
        if self.par.shape[0] > P_BUGS and int(self.par[P_BUGS]) & BUG_BOUNDS:
            self._narrow_shared_bounds_to(leaf)
        split_leaf(*self.arrays()[:10], leaf, candidate)

    def _narrow_shared_bounds_to(self, leaf: int) -> None:
        """:func:`narrow_shared_bounds` along the path to ``leaf`` (emulation only)."""
        path, n = [], leaf
        parent = {int(c): (i, side) for i in range(self.n_nodes) if self.node_int[i, FEAT] >= 0
                  for side, c in ((1, self.node_int[i, LEFT]), (0, self.node_int[i, RIGHT]))}
        while n in parent:
            n, went_left = parent[n]
            path.append((n, went_left))
        for n, went_left in reversed(path):
            f = int(self.node_int[n, FEAT])
            if went_left:
                self.par[P_BOX + self.n_features + f] = self.node_real[n, THR]
            else:
                self.par[P_BOX + f] = self.node_real[n, THR]

    @property
    def shared_bounds(self) -> tuple[np.ndarray, np.ndarray] | None:
        """With ``reference_bugs`` including bug 2: the ``(low, high)`` the reference would have
        left in its observation space by now (copies); ``None`` otherwise."""
        if self.par.shape[0] <= P_BUGS or not int(self.par[P_BUGS]) & BUG_BOUNDS:
            return None
        m = self.n_features
        return self.par[P_BOX:P_BOX + m].copy(), self.par[P_BOX + m:P_BOX + 2 * m].copy()

    # -- export -------------------------------------------------------------------------------
    def state_dict(self) -> dict:
        """Everything needed to rebuild the tree, as JSON-friendly lists."""
        n, s = self.n_nodes, int(self.cnt[C_SLOTS])
        return {
            "kind": "cqi",
            "params": self.params.to_dict(),
            "low": self.low.tolist(),
            "high": self.high.tolist(),
            "n_actions": self.n_actions,
            "cnt": self.cnt.tolist(),
            "par": self.par.tolist(),
            "node_int": self.node_int[:n].tolist(),
            "node_real": self.node_real[:n].tolist(),
            "leaf_q": self.leaf_q[:s].tolist(),
            "leaf_box": self.leaf_box[:s].tolist(),
            "cand_thr": self.cand_thr[:s].tolist(),
            "cand_q": self.cand_q[:s].tolist(),
            "cand_v": self.cand_v[:s].tolist(),
            "slot_node": self.slot_node[:s].tolist(),
        }

    @classmethod
    def from_state_dict(cls, data: dict) -> CQITree:
        """Inverse of :meth:`state_dict`."""
        if data.get("kind") != "cqi":
            raise ValueError(f"not a CQI tree state (kind={data.get('kind')!r})")
        tree = cls(data["low"], data["high"], data["n_actions"], CQIParams(**data["params"]),
                   capacity=max(4, len(data["node_int"]) + 2))
        tree.cnt[:] = data["cnt"]
        tree.par[:] = data["par"]
        for name in ("node_int", "node_real", "leaf_q", "leaf_box", "cand_thr", "cand_q", "cand_v",
                     "slot_node"):
            src = np.asarray(data[name], dtype=getattr(tree, name).dtype)
            getattr(tree, name)[: src.shape[0]] = src
        return tree
