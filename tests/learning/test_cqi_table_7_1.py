"""Table 7.1's orderings at reduced scale (config/learning/reduced_scale.yaml: steps, ε-decay and
history list scaled by 0.1), three fixed seeds per method, evaluated over 10,000 steps; the
Vehicle Intersection ordering at 0.2 × the thesis's steps, five seeds, 50,000 evaluation steps,
with the reference implementation emulated (see that test)."""
from __future__ import annotations

import numpy as np
import pytest

from cqi_learning.experiments.reproduce import trial_configs
from cqi_learning.experiments.sweep import run_trials
from cqi_learning.training.hyperparameters import load_config_file, table_entries

SEEDS = 3


def _run(env: str, labels) -> dict[str, list[dict]]:
    table = table_entries(load_config_file("reduced_scale"), env)[env]
    return {lbl: run_trials(trial_configs(table[lbl], 0.1, SEEDS), backend="serial",
                            eval_steps=10_000) for lbl in labels}


def _mean(rows, key):
    return float(np.mean([r[key] for r in rows]))


@pytest.fixture(scope="module", params=["RobotNavigationA-v0", "RobotNavigationB-v0"])
def robot_navigation(request):
    return request.param, _run(request.param, ["PM", "pCQI (R)", "CQI (R)"])


def test_cqi_trees_are_at_least_ten_times_smaller_than_pyeatts_and_earn_more(robot_navigation):
    env, res = robot_navigation
    pm, cqi = res["PM"], res["CQI (R)"]
    assert _mean(pm, "tree_size") >= 10 * _mean(cqi, "tree_size"), env
    assert _mean(cqi, "avg_reward") > _mean(pm, "avg_reward"), env
    # and trial by trial the CQI tree earns more than every PM tree
    assert min(r["avg_reward"] for r in cqi) > max(r["avg_reward"] for r in pm), env


def test_cqi_earns_at_least_what_pcqi_earns(robot_navigation):
    env, res = robot_navigation
    assert _mean(res["CQI (R)"], "avg_reward") >= _mean(res["pCQI (R)"], "avg_reward"), env


def test_on_vehicle_intersection_cqi2_splits_on_feature_combinations():
    """With the corrected tree (the default) CQI2 (R) does *not* earn the most on Vehicle
    Intersection; the thesis's ordering is the reference implementation's (next test).

    Corrected, thesis scale (10 trials, results/table_7_1_full): pCQI (R) −445.8, CQI (R) −477.9,
    CQI2 (R) −535.0, PM −722.7; at 200,000 steps (5 seeds): −659 / −679 / −732. CQI2's tree
    size (19,613) matches the thesis's (19,346); the thesis's rewards are CQI2 −468, CQI −693 and
    pCQI below −717 (its CQI (S) −716.9 "beats pCQI's best"), about what a random policy earns
    (−713): the thesis's pCQI and CQI hardly learned. The reference implementation
    (AMR-/Conservative-Q-Improvement ``qtree.py`` on AMR-/gym_vehicle_intersection, run here
    for pCQI (R), 1,000,000 steps, 3 seeds) earns −658 / −849 / −626 with 11.7k-12.7k nodes, as
    the thesis does. Its tree bugs (cqi_learning/trees/cqi.py) with its candidate tie order
    and its integer bounds explain it: emulated split for split (results/
    table_7_1_full_reference_bugs, 10 trials), pCQI (R) −663 (12.0k nodes), CQI (R) −704 (21.6k;
    thesis 21.9k, −693), CQI2 (R) −574 (24.6k).

    Checked before that and ruled out (thesis scale): the environment's rules (every reference
    rule, one at a time and all together, 10 seeds: −452 / −484 / −507); a Table D.1 grid (best
    pCQI −323, CQI −396, CQI2 −465); one FCF at a time (difference −375 beats pCQI −402, all
    four −498); the two tree bugs without the tie order and integer bounds (−397 / −441 / −529);
    the reference's ``num_splits`` reading (n_S + 1: −506 / −512 / −524).
    What is asserted here: CQI2 works on the 408-dimensional expanded state and uses the
    combined dimensions."""
    from cqi_learning.training import TrainConfig, train

    res = train(TrainConfig(method="cqi2", env="vi", steps=30_000, eps_decay_steps=6_000,
                            alpha=0.3, split_threshold_max=0.01, n_splits=9))
    assert res.expander.size == 408 and res.learner.n_features == 408
    used = res.policy().tree.split_features()
    assert res.tree_size > 50
    assert any(f >= 12 for f in used)


def test_on_vehicle_intersection_cqi2_without_combinations_is_pcqi():
    """With no FCFs the expanded state is the real one, and CQI2 (n_S = 2) learns exactly what
    pCQI learns from the same seed: same splits, same training returns."""
    from cqi_learning.training import TrainConfig, train

    kw = dict(env="vi", steps=30_000, eps_decay_steps=6_000, alpha=0.3,
              split_threshold_max=0.01, n_splits=2, seed=3)
    pcqi = train(TrainConfig(method="pcqi", **kw))
    bare = train(TrainConfig(method="cqi2", fcfs=(), **kw))
    assert bare.expander.size == 12
    assert bare.tree_size == pcqi.tree_size > 50
    assert np.array_equal(bare.episode_returns, pcqi.episode_returns)


@pytest.mark.slow
@pytest.mark.timeout(900)  # about 2.5 min here; the emulated CQI2 runs at ~5k steps/s
def test_on_vehicle_intersection_cqi2_r_earns_the_most_under_the_reference_implementation():
    """Table 7.1's Vehicle Intersection ordering (CQI2 (R) earns the most) holds with the
    reference implementation's behaviour emulated (``reference_bugs=True``: its two tree bugs,
    candidate tie order and integer bounds; config/learning/table_d3_reference_bugs.yaml), and
    the emulation is what costs pCQI and CQI their reward. Table D.3's (R) hyper-parameters at
    0.2 × the thesis's steps (200,000, ε-decay 40,000), seeds 0-4, 50,000 evaluation steps.
    Measured: emulated pCQI −865, CQI −790, CQI2 −737; corrected pCQI −659, CQI −679."""
    env = "VehicleIntersection-v0"
    table = table_entries(load_config_file("table_d3_reference_bugs"), env)[env]

    def mean_reward(cfg):
        rows = run_trials(trial_configs(cfg, 0.2, 5), backend="serial", eval_steps=50_000)
        assert all(r.get("hp_reference_bugs", False) is cfg.get("reference_bugs", False)
                   for r in rows)
        return _mean(rows, "avg_reward")

    emulated = {lbl: mean_reward(table[lbl]) for lbl in ("pCQI (R)", "CQI (R)", "CQI2 (R)")}
    assert emulated["CQI2 (R)"] > max(emulated["pCQI (R)"], emulated["CQI (R)"]), emulated
    for lbl in ("pCQI (R)", "CQI (R)"):
        corrected = {k: v for k, v in table[lbl].items() if k != "reference_bugs"}
        assert mean_reward(corrected) > emulated[lbl] + 50, lbl
