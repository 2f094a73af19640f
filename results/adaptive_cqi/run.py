"""Adaptive CQI (issue 21 item 4) against CQI and VIPER at matched leaf counts.

For each task and seed: CQI with the settings of ``results/interpretable`` (CQI_SETUPS) plus the
adaptive options, with a leaf budget equal to the leaf count of that seed's CQI tree in
``results/interpretable/comparison.json`` (the budget VIPER was given there), evaluated greedily
on the same 20 episodes. CQI-before and VIPER are read from that file (not re-run).

    PYTHONPATH=. nice -n 10 .venv/bin/python results/adaptive_cqi/run.py CartPole-v1 \
        --seeds 0 1 2 3 4 --data-thresholds 64 --undo-below 0.001 --tag dt64_u1e-3
"""
import argparse
import json
import os
import time

import numpy as np

from cqi_learning.experiments.interpretable import CQI_SETUPS, EVAL_EPISODES, EVAL_SEED
from cqi_learning.training import TrainConfig, evaluate, train

HERE = os.path.dirname(os.path.abspath(__file__))

ap = argparse.ArgumentParser()
ap.add_argument("env")
ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
ap.add_argument("--data-thresholds", type=int, default=0)
ap.add_argument("--undo-below", type=float, default=0.0)
ap.add_argument("--no-budget", action="store_true", help="no leaf budget (report leaves)")
ap.add_argument("--set", nargs="*", default=[], help="KEY=VALUE overrides of the CQI setup")
ap.add_argument("--tag", required=True)
args = ap.parse_args()

with open(os.path.join(HERE, "..", "interpretable", "comparison.json"), encoding="utf-8") as fh:
    summ = {s["env"]: s for s in json.load(fh)["summaries"]}[args.env]
before = {r["seed"]: r for r in summ["runs"]["cqi"]}
viper = {r["seed"]: r for r in summ["runs"]["viper"]}
setup = dict(CQI_SETUPS[args.env])
for kv in args.set:
    k, v = kv.split("=")
    setup[k] = type(setup.get(k, 1.0))(v) if k in setup else float(v)
out = os.path.join(HERE, "runs.jsonl")
for seed in args.seeds:
    budget = 0 if args.no_budget else max(2, int(before[seed]["leaves"]))
    t = time.perf_counter()
    res = train(TrainConfig(env=args.env, seed=seed, **setup, max_leaves=budget,
                            data_thresholds=args.data_thresholds, undo_below=args.undo_below))
    ev = evaluate(res, episodes=EVAL_EPISODES, epsilon=0.0, seed=EVAL_SEED)
    rec = {"env": args.env, "tag": args.tag, "seed": seed, "setup": setup,
           "data_thresholds": args.data_thresholds, "undo_below": args.undo_below,
           "budget": budget, "return": float(ev.mean_return), "leaves": (res.tree_size + 1) // 2,
           "before_return": before[seed]["return"], "before_leaves": before[seed]["leaves"],
           "viper_return": viper[seed]["return"], "viper_leaves": viper[seed]["leaves"],
           "seconds": round(time.perf_counter() - t, 1)}
    with open(out, "a", encoding="utf-8") as fh:
        fh.write(json.dumps(rec) + "\n")
    print(json.dumps(rec), flush=True)
with open(out, encoding="utf-8") as fh:
    rows = [json.loads(x) for x in fh]
rows = [r for r in rows if r["env"] == args.env and r["tag"] == args.tag]
print(args.tag, "return", np.mean([r["return"] for r in rows]), "leaves",
      np.mean([r["leaves"] for r in rows]), "before", np.mean([r["before_return"] for r in rows]),
      "viper", np.mean([r["viper_return"] for r in rows]))
