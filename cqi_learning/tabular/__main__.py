"""Chapter 6 on Taxi: ``python -m cqi_learning.tabular [--seeds N] [--json PATH]``.

For each seed: tabular Q-learning, Algorithm 1's mixed groups and Algorithm 2's tree (over all
500 states, as the thesis, and over the 400 reachable ones), then Algorithm 3 with the thesis's
100-step time-out, evaluated on 10 episodes of the real gymnasium Taxi. Prints a summary (the
thesis: 361 nodes, 25 mixed groups, 370 abstract states, 82.2 steps per episode with no
penalties) and optionally writes every figure as JSON.
"""
from __future__ import annotations

import argparse
import json
import platform
import sys
import time

import numpy as np

from cqi_learning.envs.taxi import (
    TAXI_ACTIONS,
    TAXI_CONDITIONS,
    TAXI_ENV_ID,
    make_taxi,
    taxi_decode,
    taxi_feature_matrix,
    taxi_tables,
)
from cqi_learning.tabular import (
    abstract_states,
    check_sufficiency,
    evaluate_policy,
    greedy_actions,
    learn_tree_with_conditions,
    q_learning,
    q_table_to_tree,
)


def run(seeds: int, q_episodes: int, alg3_episodes: int, gamma: float) -> dict:
    """Compute the chapter 6 figures for ``seeds`` seeds; returns a JSON-ready dict."""
    tables = taxi_tables()
    features = taxi_feature_matrix()
    names = [c.name for c in TAXI_CONDITIONS]
    reachable = np.array([s for s in range(500) if taxi_decode(s)[2] != taxi_decode(s)[3]])
    rows = []
    for seed in range(seeds):
        t0 = time.perf_counter()
        q = q_learning(tables, episodes=q_episodes, gamma=gamma, seed=seed).q
        labels = greedy_actions(q)
        suff_all = check_sufficiency(features, labels)
        tree_all = q_table_to_tree(q, features, names)
        suff_reach = check_sufficiency(features[reachable], labels[reachable])
        tree_reach = q_table_to_tree(q, features, names, states=reachable)
        env = make_taxi()
        q_eval = evaluate_policy(env, labels, episodes=10, seed=1000 + seed, max_steps=100)
        tree_eval = evaluate_policy(env, tree_all.predict(features), episodes=10, seed=1000 + seed,
                                    max_steps=100)
        alg3 = learn_tree_with_conditions(tables, features, names, episodes=alg3_episodes,
                                          gamma=gamma, max_steps=100, seed=seed)
        alg3_eval = evaluate_policy(env, alg3.policy(), episodes=10, seed=1000 + seed, max_steps=100)
        example = suff_all.mixed_groups[0] if suff_all.mixed_groups else np.array([], dtype=int)
        rows.append(
            {
                "seed": seed,
                "best_action_counts": np.bincount(labels, minlength=6).tolist(),
                "alg1_mixed_groups_all_states": suff_all.n_mixed_groups,
                "alg1_mixed_states_all_states": int(sum(len(g) for g in suff_all.mixed_groups)),
                "alg1_example_group": [(int(s), TAXI_ACTIONS[labels[s]]) for s in example],
                "alg2_nodes_all_states": tree_all.node_count,
                "alg2_depth_all_states": tree_all.depth,
                "alg2_fidelity_all_states": tree_all.fidelity(features, labels),
                "alg1_mixed_groups_reachable": suff_reach.n_mixed_groups,
                "alg2_nodes_reachable": tree_reach.node_count,
                "q_table_eval": q_eval,
                "alg2_tree_eval": tree_eval,
                "alg3_abstract_states": alg3.abstract.n,
                "alg3_nodes": alg3.tree.node_count if alg3.tree is not None else 1,
                "alg3_tree_updates": alg3.tree_updates,
                "alg3_first_100_mean_length": float(alg3.episode_lengths[:100].mean()),
                "alg3_last_1000_mean_length": float(alg3.episode_lengths[-1000:].mean()),
                "alg3_eval": alg3_eval,
                "seconds": time.perf_counter() - t0,
            }
        )
        env.close()
    return {
        "command": "python -m cqi_learning.tabular " + " ".join(sys.argv[1:]),
        "env_id": TAXI_ENV_ID,
        "abstract_states": abstract_states(features).n,
        "hyper_parameters": {"q_episodes": q_episodes, "alg3_episodes": alg3_episodes, "alpha": 0.1,
                             "gamma": gamma, "epsilon": 0.1, "alg3_timeout": 100},
        "versions": _versions(),
        "runs": rows,
    }


def _versions() -> dict:
    import gymnasium
    import numba
    import sklearn

    return {"python": platform.python_version(), "numpy": np.__version__,
            "gymnasium": gymnasium.__version__, "scikit-learn": sklearn.__version__,
            "numba": numba.__version__}


def _summary(report: dict) -> str:
    runs = report["runs"]

    def stat(key, sub=None):
        vals = np.array([r[key][sub] if sub else r[key] for r in runs], dtype=float)
        return f"{vals.mean():.4g} (min {vals.min():.4g}, max {vals.max():.4g})"

    lines = [
        f"Taxi ({report['env_id']}), {len(runs)} seeds; thesis figures in brackets",
        f"abstract states (condition profiles): {report['abstract_states']} [370]",
        f"Algorithm 1 mixed groups, all 500 states: {stat('alg1_mixed_groups_all_states')} [25]",
        f"Algorithm 2 tree nodes, all 500 states:   {stat('alg2_nodes_all_states')} [361]",
        f"  fidelity to the Q-table policy:          {stat('alg2_fidelity_all_states')}",
        f"  mixed groups / nodes, 400 reachable:     {stat('alg1_mixed_groups_reachable')} / "
        f"{stat('alg2_nodes_reachable')}",
        f"Q-table policy, mean steps (10 episodes):  {stat('q_table_eval', 'mean_length')}",
        f"Algorithm 2 tree, mean steps / solved:     {stat('alg2_tree_eval', 'mean_length')} / "
        f"{stat('alg2_tree_eval', 'solved_fraction')}",
        f"Algorithm 3 tree nodes:                    {stat('alg3_nodes')}",
        f"Algorithm 3 mean steps (eval, cap 100):    {stat('alg3_eval', 'mean_length')} [82.2]",
        f"Algorithm 3 penalties per episode (eval):  {stat('alg3_eval', 'mean_penalties')} [0]",
        f"Algorithm 3 training length first 100 / last 1000 episodes: "
        f"{stat('alg3_first_100_mean_length')} / {stat('alg3_last_1000_mean_length')}",
    ]
    example = runs[0]["alg1_example_group"]
    if example:
        lines.append("example mixed group (seed 0): " + ", ".join(f"{s}:{a}" for s, a in example))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m cqi_learning.tabular", description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="independent runs (default 5)")
    parser.add_argument("--q-episodes", type=int, default=20_000, help="Q-learning episodes (default 20000)")
    parser.add_argument("--alg3-episodes", type=int, default=100_000,
                        help="Algorithm 3 training episodes (default 100000, the thesis's)")
    parser.add_argument("--gamma", type=float, default=0.95, help="discount (default 0.95)")
    parser.add_argument("--json", metavar="PATH", help="also write the figures as JSON")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error("--seeds must be >= 1")
    report = run(args.seeds, args.q_episodes, args.alg3_episodes, args.gamma)
    print(_summary(report))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
