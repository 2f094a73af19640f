"""The table of runs.jsonl: per task and variant, mean ± s.d. over seeds of CQI before (from
results/interpretable), the variant, VIPER at the same leaf budget, and the leaves.

    .venv/bin/python results/adaptive_cqi/table.py
"""
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(HERE, "runs.jsonl"), encoding="utf-8") as fh:
    rows = [json.loads(x) for x in fh]
groups: dict = {}
for r in rows:
    groups.setdefault((r["env"], r["tag"]), {})[r["seed"]] = r  # a re-run seed replaces
print("| task | variant (B, undo_below, steps) | seeds | CQI before | CQI after | VIPER (matched) "
      "| leaves before / after / VIPER | after vs VIPER |")
print("|---|---|---|---|---|---|---|---|")


def ms(v):
    return f"{np.mean(v):.1f} ± {np.std(v, ddof=1) if len(v) > 1 else 0.0:.1f}"


for (env, tag), by_seed in sorted(groups.items()):
    rs = [by_seed[s] for s in sorted(by_seed)]
    after = [r["return"] for r in rs]
    vip = [r["viper_return"] for r in rs]
    before = [r["before_return"] for r in rs]
    lv = (f"{np.mean([r['before_leaves'] for r in rs]):.1f} / "
          f"{np.mean([r['leaves'] for r in rs]):.1f} / {np.mean([r['viper_leaves'] for r in rs]):.1f}")
    ratio = (np.mean(after) - np.mean(vip)) / abs(np.mean(vip))
    steps = rs[0]["setup"]["steps"]
    print(f"| {env} | {tag} ({rs[0]['data_thresholds']}, {rs[0]['undo_below']:g}, {steps:,}) | "
          f"{len(rs)} | {ms(before)} | {ms(after)} | {ms(vip)} | {lv} | {100 * ratio:+.0f}% |")
