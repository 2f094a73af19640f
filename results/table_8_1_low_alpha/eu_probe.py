"""After training Table 8.1's 90% (R) row (α 0.001, H_S 1, n_S 2) for one seed: every leaf's best
candidate EU, the path visit product and the split threshold h_S (why the tree stopped growing).

    PYTHONPATH=. nice -n 10 .venv/bin/python results/table_8_1_low_alpha/eu_probe.py 0
"""
import json
import sys

from cqi_learning.training import TrainConfig, train
from cqi_learning.trees.cqi import best_candidate
from cqi_learning.trees.cqi_adaptive import _parents, _path_visits

seed = int(sys.argv[1]) if len(sys.argv) > 1 else 0
res = train(TrainConfig(method="cqi2", env="RobotNavigationB-v0", alpha=0.001,
                        split_threshold_max=1.0, n_splits=2, steps=2_000_000,
                        eps_decay_steps=300_000, seed=seed))
t = res.learner
par = _parents(t)
leaves = []
for n in range(t.n_nodes):
    s = int(t.node_int[n, 3])
    if s >= 0:
        k, eu = best_candidate(t.leaf_q, t.cand_q, t.cand_v, s)
        leaves.append({"node": n, "best_eu": float(eu), "path_visits": _path_visits(t, n, par),
                       "value": float(eu) * _path_visits(t, n, par)})
print(json.dumps({"seed": seed, "nodes": t.n_nodes, "splits": t.n_splits_done,
                  "h_S": t.split_threshold, "leaves": leaves}, indent=1))
