"""Three-stage TAIGs from CQI on RobotNavigationKeyDoor-v0, over seeds (§9.2, issue 21 item 3).

Per seed: train CQI (200k steps, α 0.05, γ 0.95, n_S 8), export the TAIG with ``taig-learn
export-taig``, and run it greedily with the core executor on 100 other seeds; prints the
training time, the stages found, the TAIG's size, its mean return and how often it reached the
goal. Usage: ``python benchmarks/three_stage_taig.py [SEEDS] [OUT_DIR]`` (default 5, a
temporary directory).
"""
from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
import time

import numpy as np

from cqi_learning.cli import main
from cqi_learning.taig_export import EnvMemory, library_for, run_taig_episode
from cqi_learning.training.policy_file import load_policy, spec_of
from taig_core import load_graph

ENV = "RobotNavigationKeyDoor-v0"


def run(seeds: int, out_dir: str) -> None:
    for seed in range(seeds):
        policy_path = os.path.join(out_dir, f"kd_s{seed}.json")
        t = time.perf_counter()
        with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
            main(["train", "--env", ENV, "--method", "cqi", "--steps", "200000", "--alpha",
                  "0.05", "--gamma", "0.95", "--n-S", "8", "--seed", str(seed), "--eval-steps",
                  "0", "--no-progress", "--out", policy_path])
        seconds = time.perf_counter() - t
        printed = io.StringIO()
        taig_dir = os.path.join(out_dir, f"kd_s{seed}")
        with contextlib.redirect_stdout(printed):
            main(["export-taig", policy_path, "--out-dir", taig_dir, "--episodes", "30",
                  "--max-steps", "100", "--validation-episodes", "10"])
        policy, doc = load_policy(policy_path)
        spec = spec_of(doc)
        env = spec.make_gym()
        graph = load_graph(os.path.join(taig_dir, "learned_taig.yaml"))
        library = library_for(policy, spec.action_names, "named")
        memory = EnvMemory(env, policy, max_steps=100)
        returns, goals = [], 0
        for s in range(1000, 1100):
            out = run_taig_episode(graph, library, memory, s)
            returns.append(out["return"])
            x, y = env.unwrapped._info()["agent_pos"]
            goals += bool(np.hypot(x - 9.0, y - 9.0) < 1.0)
        stages = next((line for line in printed.getvalue().splitlines() if "stages" in line),
                      "no stages found")
        print(f"seed {seed}: train {seconds:.1f} s; {stages}; greedy TAIG return "
              f"{np.mean(returns):.2f}, goal reached {goals}/100", flush=True)


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    if len(sys.argv) > 2:
        os.makedirs(sys.argv[2], exist_ok=True)
        run(n, sys.argv[2])
    else:
        with tempfile.TemporaryDirectory() as d:
            run(n, d)
