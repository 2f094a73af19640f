"""Training speed of the tree learners, environment included, against the bare environment.

For every (method, environment) pair this trains with Table D.3's hyper-parameters after a
warm-up run (so JIT compilation and cache loading are not timed) and prints training steps per
second, wall clock and CPU time of this process, next to the environment's own random-action
step rate measured in the same run (the ceiling on this machine). The issue's targets:
CQI on Robot Navigation A >= 100,000 steps/s; CQI2 on Vehicle Intersection (V = 2, 408 features,
n_S = 9) >= 10,000 steps/s.

Gymnasium tasks (``CartPole-v1``, ...) train through ``gymnasium.vector`` with the tree update
in numba; for them the script prints the random-action transition rate of the same vector
environment (8 copies) beside the training rate: their ratio is the share of the time the
environment itself takes.

    .venv/bin/python benchmarks/learning_bench.py [--quick] [--gym-only]
"""
from __future__ import annotations

import argparse
import time

from cqi_learning.experiments.interpretable import CQI_SETUPS, default_envs
from cqi_learning.training import TrainConfig, make_env_spec, random_step_rate, train
from cqi_learning.training.gym_runner import gym_random_step_rate

CASES = [
    # (env, method, hyper-parameters, steps, target steps/s or None)
    ("RobotNavigationA-v0", "cqi", {"alpha": 0.005, "split_threshold_max": 1000, "n_splits": 4},
     2_000_000, 100_000),
    ("RobotNavigationA-v0", "pcqi", {"alpha": 0.001, "split_threshold_max": 10000}, 2_000_000, None),
    ("RobotNavigationA-v0", "cqi2", {"alpha": 0.1, "split_threshold_max": 100000, "n_splits": 9},
     500_000, None),
    ("RobotNavigationA-v0", "pyeatt", {"alpha": 0.9, "history_min": 3000}, 2_000_000, None),
    ("RobotNavigationB-v0", "cqi", {"alpha": 0.001, "split_threshold_max": 10, "n_splits": 6},
     2_000_000, None),
    ("RobotNavigationB-v0", "cqi2", {"alpha": 0.01, "split_threshold_max": 0.1, "n_splits": 8},
     500_000, None),
    ("VehicleIntersection-v0", "cqi", {"alpha": 0.3, "split_threshold_max": 0.0001, "n_splits": 6},
     300_000, None),
    ("VehicleIntersection-v0", "cqi2", {"alpha": 0.1, "split_threshold_max": 0.01, "n_splits": 9},
     200_000, 10_000),
    ("VehicleIntersection-v0", "pyeatt", {"alpha": 0.6, "history_min": 10000}, 300_000, None),
]


def measure(env: str, method: str, hp: dict, steps: int) -> tuple[float, float, int]:
    cfg = TrainConfig(method=method, env=env, steps=2_000, **hp)
    train(cfg)  # warm-up: compile / load the kernels for this signature
    cfg = cfg.with_(steps=steps)
    c0, t0 = time.process_time(), time.perf_counter()
    res = train(cfg, chunk_steps=100_000)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return steps / wall, steps / cpu, res.tree_size


def gym_rates(quick: bool) -> None:
    """Training rate against the bare vector environment's rate, per gymnasium task."""
    print(f"\n{'gymnasium task':16s} {'method':7s} {'steps':>8s} {'tree':>6s} "
          f"{'env random/s':>13s} {'train steps/s':>14s} {'train/env':>10s}")
    for env in default_envs():
        setup = {k: v for k, v in CQI_SETUPS[env].items() if k != "steps"}
        steps = 10_000 if quick else 40_000
        cfg = TrainConfig(env=env, steps=2_000, warmup_steps=1_000, **setup)
        train(cfg)  # warm-up: compile / load the kernels
        spec = make_env_spec(env)
        env_rate, rate = 0.0, 0.0
        for _ in range(3):  # interleaved, best of three: the machine's load drifts
            env_rate = max(env_rate, gym_random_step_rate(spec, steps))
            t0 = time.perf_counter()
            res = train(cfg.with_(steps=steps))
            rate = max(rate, steps / (time.perf_counter() - t0))  # incl. the bounds warm-up
        print(f"{env:16s} {setup['method']:7s} {steps:8,d} {res.tree_size:6d} {env_rate:13,.0f} "
              f"{rate:14,.0f} {rate / env_rate:10.2f}", flush=True)
    print("'env random/s' = random-action transitions per second of the same 8-copy "
          "SyncVectorEnv; 'train/env' near 1 means training runs at the speed of the task "
          "(best of three interleaved runs each).")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="a tenth of the steps")
    ap.add_argument("--gym-only", action="store_true", help="only the gymnasium tasks")
    args = ap.parse_args()
    if args.gym_only:
        gym_rates(args.quick)
        return
    env_rates = {}
    print(f"{'environment':24s} {'method':7s} {'steps':>9s} {'tree':>6s} {'wall steps/s':>13s} "
          f"{'cpu steps/s':>12s} {'env random/s':>13s} {'vs env':>7s} {'target':>8s}")
    for env, method, hp, steps, target in CASES:
        steps = steps // 10 if args.quick else steps
        if env not in env_rates:
            env_rates[env] = random_step_rate(make_env_spec(env), 1_000_000 if not args.quick
                                              else 200_000)
        wall, cpu, size = measure(env, method, hp, steps)
        verdict = "" if target is None else ("ok" if wall >= target else
                                             ("ok (cpu)" if cpu >= target else "MISSED"))
        tgt = "" if target is None else f"{target:,}"
        print(f"{env:24s} {method:7s} {steps:9,d} {size:6d} {wall:13,.0f} {cpu:12,.0f} "
              f"{env_rates[env]:13,.0f} {wall / env_rates[env]:7.3f} {tgt:>8s} {verdict}",
              flush=True)
    print("\n'vs env' = training rate / random-action rate of the same environment kernels; "
          "'cpu' rates use this process's CPU time (the machine may be shared).")
    gym_rates(args.quick)


if __name__ == "__main__":
    main()
