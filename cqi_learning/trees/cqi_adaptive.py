"""Adaptive CQI (beyond the thesis, §9.2): data-driven split thresholds and undoing splits.

Two options of :class:`~.cqi.CQIParams`, off by default (the thesis's CQI is unchanged):

* ``data_thresholds = B``: a leaf's candidate thresholds also come from the states it visited.
  Each leaf slot keeps the last ``B`` states that reached it (:func:`.cqi.observe_batch`, called
  before each update); once the leaf has seen ``B`` since it became this leaf, :func:`maintain`
  re-places its candidates: per dimension the ``n_S − 1`` box fractions ``p/n_S`` and the
  ``n_S − 1`` quantiles ``q/n_S`` of the values seen (order statistics, so every such candidate
  is a value a visited state had), sorted; the candidates' statistics start again from the
  leaf's Q vector. Why: the box fractions of a wide box (CartPole's bounds are twice its
  termination limits, its velocities' come from random warm-up) miss where the states are; the
  visited states put candidates where the policy has to decide.
* ``undo_below = u``: a branch whose two children are leaves, each seen at least
  ``max(B, 200)`` times since the split, is merged back into one leaf when its split value now
  (path visit product × ``Σ_side v_side·(max Q_side − Q_side[a*])``, ``a*`` the greedy action of
  the merged Q) is at most ``u``. The merged leaf takes the visit-weighted Q, the union of the
  boxes and fresh candidates, so it can split again on a better candidate; under a leaf budget
  this frees a leaf for a split that pays. Why: CQI chooses splits on noisy early estimates and
  never revisits them (seed 3 of CartPole stayed at 33.6 for 70k steps).

Both run between kernel calls (Python and small numba helpers); the per-step kernels are the
thesis's, with ``par[P_NS] = 2n_S − 1`` in the data-driven mode so that they see ``2(n_S − 1)``
candidates per dimension. Why it lives here and what was dropped: docs/decisions/adaptive-cqi.md;
what it does to CartPole and MountainCar: results/adaptive_cqi/README.md.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from . import _jit  # noqa: F401  (cache locator; before any @njit)
from .cqi import MX_L, MX_R, P_NS, V_L, V_R, init_slot
from .flat_tree import C_NODES, C_SLOTS, FEAT, LEFT, RIGHT, SLOT, THR, VIS

MIN_AGE = 200  # visits each child needs since the split before the split may be undone


@njit(cache=True)
def place_data_candidates(leaf_box, cand_thr, cand_q, cand_v, leaf_q, obs_buf, slot, n_s):
    """Candidates of ``slot``: per dimension the box fractions ``p/n_S`` and the quantiles
    ``q/n_S`` of the buffered values (order statistics), sorted; statistics from the leaf's Q."""
    per = 2 * (n_s - 1)
    n_feat = leaf_box.shape[2]
    n_act = leaf_q.shape[1]
    b = obs_buf.shape[1]
    mx = leaf_q[slot, 0]
    for a in range(1, n_act):
        if leaf_q[slot, a] > mx:
            mx = leaf_q[slot, a]
    vals = np.empty(per)
    for m in range(n_feat):
        lo = leaf_box[slot, 0, m]
        hi = leaf_box[slot, 1, m]
        col = np.sort(obs_buf[slot, :, m])
        for p in range(n_s - 1):
            vals[p] = (p + 1) / n_s * (hi - lo) + lo
            vals[n_s - 1 + p] = col[min(b - 1, (p + 1) * b // n_s)]
        vals.sort()
        for j in range(per):
            k = m * per + j
            cand_thr[slot, k] = vals[j]
            cand_v[slot, V_L, k] = 0.5
            cand_v[slot, V_R, k] = 0.5
            cand_v[slot, MX_L, k] = mx
            cand_v[slot, MX_R, k] = mx
            for a in range(n_act):
                cand_q[slot, 0, a, k] = leaf_q[slot, a]
                cand_q[slot, 1, a, k] = leaf_q[slot, a]


def split_gain(tree, node: int) -> float:
    """Current value of branch ``node``'s split (both children leaves): the path's visit product
    to ``node`` × ``Σ_side v_side·(max Q_side − Q_side[a*])`` with ``a*`` the merged Q's greedy action."""
    left, right = int(tree.node_int[node, LEFT]), int(tree.node_int[node, RIGHT])
    vl, vr = tree.node_real[left, VIS], tree.node_real[right, VIS]
    ql = tree.leaf_q[tree.node_int[left, SLOT]]
    qr = tree.leaf_q[tree.node_int[right, SLOT]]
    merged = (vl * ql + vr * qr) / max(vl + vr, 1e-300)
    a = int(np.argmax(merged))
    eu = (ql.max() - ql[a]) * vl + (qr.max() - qr[a]) * vr
    return float(_path_visits(tree, node) * eu)


def _parents(tree) -> dict[int, int]:
    n = tree.n_nodes
    out = {}
    for i in range(n):
        if tree.node_int[i, FEAT] >= 0:
            out[int(tree.node_int[i, LEFT])] = i
            out[int(tree.node_int[i, RIGHT])] = i
    return out


def _path_visits(tree, node: int, parents: dict[int, int] | None = None) -> float:
    parents = _parents(tree) if parents is None else parents
    prod, n = float(tree.node_real[node, VIS]), node
    while n in parents:
        n = parents[n]
        prod *= float(tree.node_real[n, VIS])
    return prod


def merge_split(tree, node: int) -> None:
    """Undo branch ``node``'s split (both children leaves): it becomes a leaf again with the
    visit-weighted Q, the union of the children's boxes and fresh candidates; the arrays are
    compacted (the children's nodes and the right child's slot are removed)."""
    left, right = int(tree.node_int[node, LEFT]), int(tree.node_int[node, RIGHT])
    sl, sr = int(tree.node_int[left, SLOT]), int(tree.node_int[right, SLOT])
    if sl < 0 or sr < 0:
        raise ValueError(f"node {node}'s children are not both leaves")
    f = int(tree.node_int[node, FEAT])
    vl, vr = tree.node_real[left, VIS], tree.node_real[right, VIS]
    q = (vl * tree.leaf_q[sl] + vr * tree.leaf_q[sr]) / max(vl + vr, 1e-300)
    tree.leaf_box[sl, 1, f] = tree.leaf_box[sr, 1, f]
    tree.node_int[node] = (-1, -1, -1, sl)
    tree.node_real[node, THR] = 0.0
    tree.slot_node[sl] = node
    init_slot(tree.leaf_box, tree.cand_thr, tree.cand_q, tree.cand_v, tree.leaf_q, sl,
              int(tree.par[P_NS]), q)
    tree.obs_n[sl] = 0
    tree.obs_owner[sl] = node
    tree.obs_placed[sl] = 0
    # Slot sr: move the last slot into it.
    last = int(tree.cnt[C_SLOTS]) - 1
    if sr != last:
        for name in ("leaf_q", "leaf_box", "cand_thr", "cand_q", "cand_v", "slot_node", "obs_buf",
                     "obs_n", "obs_owner", "obs_placed"):
            arr = getattr(tree, name)
            arr[sr] = arr[last]
        tree.node_int[tree.slot_node[sr], SLOT] = sr
    tree.cnt[C_SLOTS] -= 1
    # Nodes left and right: renumber the others in order (the root stays 0).
    n = tree.n_nodes
    keep = np.array([i for i in range(n) if i not in (left, right)], dtype=np.int64)
    new = np.full(n, -1, dtype=np.int64)
    new[keep] = np.arange(keep.size)
    tree.node_int[: keep.size] = tree.node_int[keep]
    tree.node_real[: keep.size] = tree.node_real[keep]
    for col in (LEFT, RIGHT):
        c = tree.node_int[: keep.size, col]
        c[c >= 0] = new[c[c >= 0]]
    s = int(tree.cnt[C_SLOTS])
    tree.slot_node[:s] = new[tree.slot_node[:s]]
    owners = tree.obs_owner[:s]
    tree.obs_owner[:s] = np.where(owners >= 0, new[np.maximum(owners, 0)], -1)
    tree.node_int[keep.size: n] = -1
    tree.node_real[keep.size: n] = 0.0
    tree.cnt[C_NODES] = keep.size


def maintain(tree) -> dict:
    """Place data-driven candidates where due and undo the splits that stopped paying;
    ``{"placed": leaves, "undone": splits}``."""
    p = tree.params
    placed = undone = 0
    s_count = int(tree.cnt[C_SLOTS])
    if p.data_thresholds:
        b = p.data_thresholds
        for s in range(s_count):
            # once per leaf: when it has seen B states since it became this leaf
            if (tree.obs_n[s] >= b and tree.obs_owner[s] == tree.slot_node[s]
                    and not tree.obs_placed[s]):
                place_data_candidates(tree.leaf_box, tree.cand_thr, tree.cand_q, tree.cand_v,
                                      tree.leaf_q, tree.obs_buf, s, p.n_splits)
                tree.obs_placed[s] = 1
                placed += 1
    if p.undo_below:
        age = max(p.data_thresholds, MIN_AGE)
        while True:
            parents = _parents(tree)
            worst, worst_gain = -1, np.inf
            for node in range(tree.n_nodes):
                if tree.node_int[node, FEAT] < 0:
                    continue
                left, right = int(tree.node_int[node, LEFT]), int(tree.node_int[node, RIGHT])
                sl, sr = int(tree.node_int[left, SLOT]), int(tree.node_int[right, SLOT])
                if sl < 0 or sr < 0:
                    continue
                if (tree.obs_owner[sl] != left or tree.obs_owner[sr] != right
                        or tree.obs_n[sl] < age or tree.obs_n[sr] < age):
                    continue
                vl, vr = tree.node_real[left, VIS], tree.node_real[right, VIS]
                ql, qr = tree.leaf_q[sl], tree.leaf_q[sr]
                merged = (vl * ql + vr * qr) / max(vl + vr, 1e-300)
                a = int(np.argmax(merged))
                gain = _path_visits(tree, node, parents) * (
                    (ql.max() - ql[a]) * vl + (qr.max() - qr[a]) * vr)
                if gain <= p.undo_below and gain < worst_gain:
                    worst, worst_gain = node, gain
            if worst < 0:
                break
            merge_split(tree, worst)
            undone += 1
    return {"placed": placed, "undone": undone}

