"""Targeted probes of Table 8.1's α ≤ 0.001 divergence (item 5): one row, a few seeds, one
change at a time. Writes one JSON line per trial to probe.jsonl beside this file.

    PYTHONPATH=. nice -n 10 .venv/bin/python results/table_8_1_low_alpha/probe.py
"""
import json
import os
import sys
import time

from cqi_learning.experiments.reproduce import taig_trial

ROW = {"method": "cqi2", "env": "RobotNavigationB-v0", "alpha": 0.001,
       "split_threshold_max": 1.0, "n_splits": 2, "steps": 2_000_000, "eps_decay_steps": 300_000}
VARIANTS = {
    "baseline": {},
    "H_S decay 0.9997": {"split_threshold_decay": 0.9997},
    "alpha 0.01": {"alpha": 0.01},
    "4M steps": {"steps": 4_000_000},
}
SEEDS = {"baseline": [], "H_S decay 0.9997": [0, 1, 2], "alpha 0.01": [0, 1],
         "4M steps": [0, 1]}

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "probe.jsonl")
only = sys.argv[1:] or list(VARIANTS)
for name in only:
    for seed in SEEDS[name]:
        t0 = time.perf_counter()
        r = taig_trial({**ROW, **VARIANTS[name], "seed": seed}, eval_episodes=100)
        rec = {"variant": name, "seed": seed, "size": r["size"], "reward": round(r["reward"], 2),
               "dimension": r.get("dimension"), "seconds": round(time.perf_counter() - t0, 1),
               **{k: v for k, v in VARIANTS[name].items()}}
        with open(out, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(rec) + "\n")
        print(rec, flush=True)
