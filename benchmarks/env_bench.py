"""Random-action step rate of the cqi_learning environments, three ways, measured in one run.

- ``kernel loop``: the whole loop inside one ``@njit`` function calling the environment kernels
  (how the training loops use them; the ceiling),
- ``kernel from Python``: one Python call of the step and observation kernels per step,
- ``gymnasium``: ``env.step`` of the registered gymnasium environment (``gym.make``, with its
  checker wrappers) and of the unwrapped class.

Episodes reset on termination; actions are uniform random. Usage::

    .venv/bin/python benchmarks/env_bench.py [--steps N]
"""
from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
from numba import njit

import cqi_learning  # noqa: F401  (registers the environments)
from cqi_learning.envs import kernels as k


@njit(cache=True)
def _rn_loop(n, seed, variant_b, random_hole):
    rng = np.zeros(1, np.uint64)
    k.rng_seed(rng, seed)
    s = k.robot_nav_new_state()
    k.robot_nav_reset(s, rng, random_hole)
    out = np.empty(5)
    total = 0.0
    for _ in range(n):
        r, done = k.robot_nav_step(s, k.rng_integers(rng, 0, 3))
        if variant_b:
            k.robot_nav_obs_b(s, out)
        else:
            k.robot_nav_obs_a(s, out)
        total += r
        if done:
            k.robot_nav_reset(s, rng, random_hole)
    return total


@njit(cache=True)
def _vi_loop(n, seed, params):
    rng = np.zeros(1, np.uint64)
    k.rng_seed(rng, seed)
    s = k.vi_new_state(params)
    k.vi_reset(s, params, rng)
    out = np.empty(k.vi_obs_size(params))
    n_actions = k.vi_n_actions(params)
    total = 0.0
    for _ in range(n):
        r, done = k.vi_step(s, params, rng, k.rng_integers(rng, 0, n_actions))
        k.vi_obs(s, params, out)
        total += r
        if done:
            k.vi_reset(s, params, rng)
    return total


def _rate(fn, n: int) -> float:
    t0 = time.perf_counter()
    fn(n)
    return n / (time.perf_counter() - t0)


def _gym_rate(env, n: int) -> float:
    actions = np.random.default_rng(0).integers(0, env.action_space.n, size=n)
    env.reset(seed=0)
    t0 = time.perf_counter()
    for a in actions:
        _, _, term, trunc, _ = env.step(int(a))
        if term or trunc:
            env.reset()
    return n / (time.perf_counter() - t0)


def _py_kernel_rate_rn(n: int, variant_b: bool) -> float:
    rng = k.rng_new(0)
    s = k.robot_nav_new_state()
    k.robot_nav_reset(s, rng, False)
    out = np.empty(5 if variant_b else 4)
    obs = k.robot_nav_obs_b if variant_b else k.robot_nav_obs_a
    actions = np.random.default_rng(0).integers(0, 3, size=n).tolist()
    t0 = time.perf_counter()
    for a in actions:
        _, done = k.robot_nav_step(s, a)
        obs(s, out)
        if done:
            k.robot_nav_reset(s, rng, False)
    return n / (time.perf_counter() - t0)


def _py_kernel_rate_vi(n: int, params: np.ndarray) -> float:
    rng = k.rng_new(0)
    s = k.vi_new_state(params)
    k.vi_reset(s, params, rng)
    out = np.empty(k.vi_obs_size(params))
    actions = np.random.default_rng(0).integers(0, k.vi_n_actions(params), size=n).tolist()
    t0 = time.perf_counter()
    for a in actions:
        _, done = k.vi_step(s, params, rng, a)
        k.vi_obs(s, params, out)
        if done:
            k.vi_reset(s, params, rng)
    return n / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200_000, help="steps per Python-level measurement")
    args = parser.parse_args()
    n_py = args.steps
    n_jit = 20 * n_py

    vi2 = {"action_set": "SetByLight", "max_vehicles_on_map": 2}
    p2, p8 = k.vi_make_params(**vi2), k.vi_make_params()
    cases = [
        ("RobotNavigationA-v0", {}, lambda n: _rn_loop(n, 1, False, False),
         lambda n: _py_kernel_rate_rn(n, False)),
        ("RobotNavigationB-v0", {}, lambda n: _rn_loop(n, 1, True, False),
         lambda n: _py_kernel_rate_rn(n, True)),
        ("VehicleIntersection-v0 (SetByLight, V=2)", vi2,
         lambda n: _vi_loop(n, 1, p2), lambda n: _py_kernel_rate_vi(n, p2)),
        ("VehicleIntersection-v0 (defaults, V=8)", {},
         lambda n: _vi_loop(n, 1, p8), lambda n: _py_kernel_rate_vi(n, p8)),
    ]
    print(f"random-action steps/s ({n_jit:,} steps in the kernel loop, {n_py:,} otherwise)")
    print(f"{'environment':44s} {'kernel loop':>12s} {'kernel/Python':>14s} {'gym.make':>10s} "
          f"{'unwrapped':>10s} {'loop/gym':>9s}")
    for name, kwargs, jit_loop, py_kernel in cases:
        env_id = name.split(" ")[0]
        jit_loop(1000)  # compile or load from the numba cache
        py_kernel(1000)
        wrapped = gym.make(env_id, **kwargs)
        raw = gym.make(env_id, **kwargs).unwrapped
        _gym_rate(wrapped, 1000)
        r_jit = _rate(jit_loop, n_jit)
        r_py = py_kernel(n_py)
        r_gym = _gym_rate(wrapped, n_py)
        r_raw = _gym_rate(raw, n_py)
        print(f"{name:44s} {r_jit:12,.0f} {r_py:14,.0f} {r_gym:10,.0f} {r_raw:10,.0f} "
              f"{r_jit / r_gym:8.0f}x")


if __name__ == "__main__":
    main()
