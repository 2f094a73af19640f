"""Tabular Q-learning (thesis section 6.2.2) on a deterministic transition model, and evaluation
of a tabular policy in the real gymnasium environment.

Learning runs in a numba kernel over :class:`~cqi_learning.envs.taxi.TaxiTables` (the arrays read
out of gymnasium's Taxi), so tens of thousands of episodes take a second or two. Random numbers
come from the SplitMix64 generator of :mod:`cqi_learning.envs.kernels`, so a seed fixes the run.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from cqi_learning.envs.kernels import rng_integers, rng_random, rng_seed

__all__ = ["QLearningResult", "evaluate_policy", "greedy_actions", "q_learning"]


@dataclass(frozen=True)
class QLearningResult:
    """A learned Q-table with the return and length of every training episode."""

    q: np.ndarray
    episode_returns: np.ndarray
    episode_lengths: np.ndarray


@njit(cache=True)
def _sample_cdf(cdf, u):
    lo = 0
    hi = cdf.shape[0] - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if u < cdf[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True)
def _q_learning_kernel(q, nxt, rew, term, cdf, episodes, alpha, gamma, epsilon, max_steps, seed,
                       returns, lengths):
    rng = np.zeros(1, np.uint64)
    rng_seed(rng, seed)
    n_actions = q.shape[1]
    for ep in range(episodes):
        s = _sample_cdf(cdf, rng_random(rng))
        total = 0.0
        t = 0
        while t < max_steps:
            if rng_random(rng) < epsilon:
                a = rng_integers(rng, 0, n_actions)
            else:
                a = 0
                best = q[s, 0]
                for b in range(1, n_actions):
                    if q[s, b] > best:
                        best = q[s, b]
                        a = b
            s2 = nxt[s, a]
            r = rew[s, a]
            done = term[s, a]
            target = r
            if not done:
                m = q[s2, 0]
                for b in range(1, n_actions):
                    if q[s2, b] > m:
                        m = q[s2, b]
                target += gamma * m
            q[s, a] += alpha * (target - q[s, a])
            total += r
            t += 1
            s = s2
            if done:
                break
        returns[ep] = total
        lengths[ep] = t


def q_learning(
    tables,
    episodes: int = 20_000,
    alpha: float = 0.1,
    gamma: float = 0.95,
    epsilon: float = 0.1,
    max_steps: int = 200,
    seed: int = 0,
) -> QLearningResult:
    """Standard one-step Q-learning with epsilon-greedy exploration (ties go to the lowest action).

    ``tables`` has ``next_state``, ``reward``, ``terminated`` (``[n_states, n_actions]``) and
    ``initial`` (start distribution), e.g. :func:`cqi_learning.envs.taxi.taxi_tables`.
    """
    if episodes < 1 or max_steps < 1:
        raise ValueError("episodes and max_steps must be positive")
    if not (0.0 < alpha <= 1.0 and 0.0 <= gamma <= 1.0 and 0.0 <= epsilon <= 1.0):
        raise ValueError("need 0 < alpha <= 1, 0 <= gamma <= 1 and 0 <= epsilon <= 1")
    n_states, n_actions = tables.next_state.shape
    q = np.zeros((n_states, n_actions), dtype=np.float64)
    returns = np.zeros(episodes, dtype=np.float64)
    lengths = np.zeros(episodes, dtype=np.int64)
    cdf = np.cumsum(tables.initial)
    cdf /= cdf[-1]
    _q_learning_kernel(q, tables.next_state, tables.reward, tables.terminated.astype(np.bool_), cdf,
                       int(episodes), float(alpha), float(gamma), float(epsilon), int(max_steps),
                       int(seed) % (1 << 63), returns, lengths)
    return QLearningResult(q, returns, lengths)


def greedy_actions(q: np.ndarray) -> np.ndarray:
    """The best action of every state (Algorithm 2's label vector L); ties go to the lowest."""
    return np.argmax(q, axis=1)


def evaluate_policy(env, policy, episodes: int = 10, seed: int = 0, max_steps: int = 100) -> dict:
    """Run a deterministic tabular policy in a gymnasium environment with integer states.

    ``policy`` is an array ``action[state]`` or a callable ``state -> action``. Returns the mean
    return, the mean episode length, the fraction of episodes that terminated (solved) within
    ``max_steps``, and the number of penalised steps (reward -10 in Taxi) per episode.
    """
    act = policy.__getitem__ if isinstance(policy, np.ndarray) else policy
    returns, lengths, solved, penalties = [], [], 0, []
    for ep in range(episodes):
        s, _ = env.reset(seed=seed + ep)
        total, pen, t, done = 0.0, 0, 0, False
        while t < max_steps and not done:
            s, r, terminated, truncated, _ = env.step(int(act(int(s))))
            total += r
            pen += int(r <= -10)
            t += 1
            done = terminated or truncated
            solved += int(terminated)
        returns.append(total)
        lengths.append(t)
        penalties.append(pen)
    return {
        "mean_return": float(np.mean(returns)),
        "mean_length": float(np.mean(lengths)),
        "solved_fraction": solved / episodes,
        "mean_penalties": float(np.mean(penalties)),
        "episodes": episodes,
    }
