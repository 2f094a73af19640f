"""One numba entry point over the environments' kernels, so training loops stay generic *and* cached.

Numba cannot cache a function that takes other jitted functions as arguments, so instead of
passing an environment's kernels into the training loop, the loop calls :func:`env_reset`,
:func:`env_step` and :func:`env_obs` with an integer ``kind`` and these dispatch to the kernels of
:mod:`cqi_learning.envs.kernels`. Every environment state is carried as a pair of arrays
(``fstate`` float64 for Robot Navigation, ``istate`` int64 for Vehicle Intersection; the unused one
is a dummy) plus a float64 parameter vector ``eparams`` and the kernel generator ``rng``.
"""
from __future__ import annotations

from numba import njit

from ..envs.kernels import (
    robot_nav_obs_a,
    robot_nav_obs_b,
    robot_nav_reset,
    robot_nav_step,
    vi_obs,
    vi_reset,
    vi_step,
)
from ..trees import _jit  # noqa: F401  (cache locator; before any @njit)

ENV_RN_A = 0
ENV_RN_B = 1
ENV_VI = 2


@njit(cache=True)
def env_reset(kind, fstate, istate, eparams, rng):
    """Start a new episode."""
    if kind == ENV_VI:
        vi_reset(istate, eparams, rng)
    else:
        robot_nav_reset(fstate, rng, eparams[0] > 0.5)


@njit(cache=True)
def env_step(kind, fstate, istate, eparams, rng, action):
    """Apply ``action``; returns ``(reward, terminated)``."""
    if kind == ENV_VI:
        return vi_step(istate, eparams, rng, action)
    return robot_nav_step(fstate, action)


@njit(cache=True)
def env_obs(kind, fstate, istate, eparams, out):
    """Write the current observation into ``out``."""
    if kind == ENV_VI:
        vi_obs(istate, eparams, out)
    elif kind == ENV_RN_A:
        robot_nav_obs_a(fstate, out)
    else:
        robot_nav_obs_b(fstate, out)
