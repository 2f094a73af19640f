"""numba kernels of the gymnasium path: act on a batch of observations, learn from a batch of steps.

A vector environment hands over ``n`` transitions per step; :func:`learn_batch` feeds them to the
tree one after another (Algorithm 4 and the Pyeatt Method are sequential online updates), so the
only Python per vector step is the environment itself.
"""
from __future__ import annotations

from numba import njit

from ..envs.kernels import rng_integers, rng_random
from ..trees import _jit  # noqa: F401  (cache locator; before any @njit)
from ..trees.cqi import C_NODES, C_SLOTS, take_tuple
from ..trees.pyeatt import pyeatt_take_tuple
from .loops import _greedy, features_into


@njit(cache=True)
def expand_batch(raw, plan, out):
    """Row by row: ``out[i]`` = the (CQI2-expanded) features of ``raw[i]``."""
    for i in range(raw.shape[0]):
        features_into(raw[i], plan, out[i])


@njit(cache=True)
def act_batch(node_int, node_real, leaf_q, feats, epsilon, agent_rng, out):
    """ε-greedy actions of the tree for every row of ``feats`` into ``out``."""
    n_act = leaf_q.shape[1]
    for i in range(feats.shape[0]):
        if epsilon > 0.0 and rng_random(agent_rng) < epsilon:
            out[i] = rng_integers(agent_rng, 0, n_act)
        else:
            out[i] = _greedy(node_int, node_real, leaf_q, feats[i])


@njit(cache=True)
def learn_batch(method, node_int, node_real, leaf_q, leaf_box, cand_thr, cand_q, cand_v,
                slot_node, cnt, par, hist_s, hist_dq, hist_n, ppar,
                cur, actions, rewards, nxt, terminated, start):
    """Feed transitions ``start..`` of the batch to the tree; returns the index reached.

    Stops early (returning a smaller index) when the tree's arrays are full, so the caller can
    grow them and call again from there.
    """
    i = start
    while i < cur.shape[0]:
        if cnt[C_NODES] + 2 > node_int.shape[0] or cnt[C_SLOTS] + 1 > leaf_q.shape[0]:
            return i
        if method == 0:
            take_tuple(node_int, node_real, leaf_q, leaf_box, cand_thr, cand_q, cand_v, slot_node,
                       cnt, par, cur[i], actions[i], rewards[i], nxt[i], terminated[i])
        else:
            pyeatt_take_tuple(node_int, node_real, leaf_q, hist_s, hist_dq, hist_n, slot_node, cnt,
                              ppar, cur[i], actions[i], rewards[i], nxt[i], terminated[i])
        i += 1
    return i
