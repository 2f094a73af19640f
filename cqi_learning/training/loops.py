"""The numba loops: training chunks, greedy roll-outs and random roll-outs over the env kernels.

Everything here is ``@njit(cache=True)``; the environment is reached through
:mod:`.dispatch` so that one compiled loop serves every environment.
"""
from __future__ import annotations

from numba import njit

from ..envs.kernels import rng_integers, rng_random
from ..trees import _jit  # noqa: F401  (cache locator; before any @njit)
from ..trees.cqi import C_NODES, C_SLOTS, SLOT, find_leaf, take_tuple
from ..trees.fcf import expand_into
from ..trees.pyeatt import pyeatt_take_tuple
from .dispatch import env_obs, env_reset, env_step

# --------------------------------------------------------------------------------------------
# numba loops
# --------------------------------------------------------------------------------------------
# loop-state vector
L_STEP, L_RET, L_LEN, L_RESET, L_LOGGED = range(5)
# schedule vector
S_EPS_MIN, S_EPS_D, S_MAX_LEN = range(3)


@njit(cache=True)
def features_into(raw, plan, out):
    """The learner's features of observation ``raw``: CQI2's expansion, else a copy."""
    if plan.shape[0] > 0:
        expand_into(raw, plan, out)
    else:
        for i in range(raw.shape[0]):
            out[i] = raw[i]


@njit(cache=True)
def _observe(kind, fstate, istate, eparams, raw, plan, out):
    env_obs(kind, fstate, istate, eparams, raw)
    features_into(raw, plan, out)


@njit(cache=True)
def _greedy(node_int, node_real, leaf_q, obs):
    leaf = find_leaf(node_int, node_real, obs)
    slot = node_int[leaf, SLOT]
    best = 0
    bv = leaf_q[slot, 0]
    for a in range(1, leaf_q.shape[1]):
        if leaf_q[slot, a] > bv:
            bv = leaf_q[slot, a]
            best = a
    return best


@njit(cache=True)
def train_chunk(method, kind, fstate, istate, eparams, env_rng, agent_rng,
                node_int, node_real, leaf_q, leaf_box, cand_thr, cand_q, cand_v, slot_node, cnt,
                par, hist_s, hist_dq, hist_n, ppar,
                plan, raw, cur, nxt, loop, sched, log_ret, log_size, log_step, n_steps):
    """Run up to ``n_steps`` training steps; stops early when the tree or the log is full.

    Returns the number of steps taken. Episodes continue across calls (``loop`` holds the state).
    """
    n_act = leaf_q.shape[1]
    done_steps = 0
    while done_steps < n_steps:
        if cnt[C_NODES] + 2 > node_int.shape[0] or cnt[C_SLOTS] + 1 > leaf_q.shape[0]:
            break
        if int(loop[L_LOGGED]) >= log_ret.shape[0]:
            break
        if loop[L_RESET] > 0.5:
            env_reset(kind, fstate, istate, eparams, env_rng)
            _observe(kind, fstate, istate, eparams, raw, plan, cur)
            loop[L_RET] = 0.0
            loop[L_LEN] = 0.0
            loop[L_RESET] = 0.0
        eps = max(sched[S_EPS_MIN], 1.0 - loop[L_STEP] / sched[S_EPS_D])
        if rng_random(agent_rng) < eps:
            a = rng_integers(agent_rng, 0, n_act)
        else:
            a = _greedy(node_int, node_real, leaf_q, cur)
        r, terminated = env_step(kind, fstate, istate, eparams, env_rng, a)
        _observe(kind, fstate, istate, eparams, raw, plan, nxt)
        loop[L_LEN] += 1.0
        loop[L_RET] += r
        truncated = sched[S_MAX_LEN] > 0 and loop[L_LEN] >= sched[S_MAX_LEN]
        if method == 0:
            take_tuple(node_int, node_real, leaf_q, leaf_box, cand_thr, cand_q, cand_v, slot_node,
                       cnt, par, cur, a, r, nxt, terminated)
        else:
            pyeatt_take_tuple(node_int, node_real, leaf_q, hist_s, hist_dq, hist_n, slot_node, cnt,
                              ppar, cur, a, r, nxt, terminated)
        loop[L_STEP] += 1.0
        done_steps += 1
        if terminated or truncated:
            i = int(loop[L_LOGGED])
            log_ret[i] = loop[L_RET]
            log_size[i] = cnt[C_NODES]
            log_step[i] = loop[L_STEP]
            loop[L_LOGGED] = i + 1
            loop[L_RESET] = 1.0
        else:
            for j in range(cur.shape[0]):
                cur[j] = nxt[j]
    return done_steps


@njit(cache=True)
def greedy_rollouts(kind, fstate, istate, eparams, env_rng, agent_rng, epsilon, node_int,
                    node_real, leaf_q, plan, raw, cur, n_steps, max_episodes, max_len, out_ret,
                    out_len):
    """Run the tree policy (ε-greedy, no learning) for ``n_steps`` steps or ``max_episodes`` episodes.

    Writes complete episodes' returns and lengths into ``out_ret``/``out_len``; returns
    ``(n_complete, partial_return, partial_length)`` for the episode cut off by the step budget.
    """
    n_done = 0
    steps = 0
    ret = 0.0
    length = 0
    env_reset(kind, fstate, istate, eparams, env_rng)
    _observe(kind, fstate, istate, eparams, raw, plan, cur)
    n_act = leaf_q.shape[1]
    while steps < n_steps and n_done < max_episodes and n_done < out_ret.shape[0]:
        if epsilon > 0.0 and rng_random(agent_rng) < epsilon:
            a = rng_integers(agent_rng, 0, n_act)
        else:
            a = _greedy(node_int, node_real, leaf_q, cur)
        r, terminated = env_step(kind, fstate, istate, eparams, env_rng, a)
        _observe(kind, fstate, istate, eparams, raw, plan, cur)
        ret += r
        length += 1
        steps += 1
        if terminated or (max_len > 0 and length >= max_len):
            out_ret[n_done] = ret
            out_len[n_done] = length
            n_done += 1
            ret = 0.0
            length = 0
            if steps < n_steps and n_done < max_episodes:
                env_reset(kind, fstate, istate, eparams, env_rng)
                _observe(kind, fstate, istate, eparams, raw, plan, cur)
    return n_done, ret, length


@njit(cache=True)
def random_rollout_steps(kind, fstate, istate, eparams, env_rng, agent_rng, n_actions, raw,
                         n_steps):
    """Step the environment with uniformly random actions (the speed ceiling); returns episodes."""
    episodes = 0
    env_reset(kind, fstate, istate, eparams, env_rng)
    for _ in range(n_steps):
        a = rng_integers(agent_rng, 0, n_actions)
        r, terminated = env_step(kind, fstate, istate, eparams, env_rng, a)
        env_obs(kind, fstate, istate, eparams, raw)
        if terminated:
            episodes += 1
            env_reset(kind, fstate, istate, eparams, env_rng)
    return episodes


