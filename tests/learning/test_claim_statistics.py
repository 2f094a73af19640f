"""Honest statistics (issue 21, item 5): a measured ordering is ✓ only when Welch's t-test holds
it at 95% confidence, ≈ when the difference is within noise, ✗ when it is reversed
significantly; the claims block prints the test and the p-value beside each mark."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import ttest_ind

from cqi_learning.experiments.claims import (
    CLAIMS_7_1,
    claims_block_7_1,
    claims_block_8_1,
    ordering_test,
    welch_p,
)

RN_B = "RobotNavigationB-v0"


def samples(mean, sd, n=10, seed=0):
    return np.random.default_rng(seed).normal(mean, sd, n)


def test_a_clear_difference_the_claimed_way_is_a_tick():
    a, b = samples(-20, 1, seed=1), samples(-30, 1, seed=2)
    t = ordering_test(a, b, ">")
    assert t.mark == "✓" and t.p < 1e-6
    assert t.p == pytest.approx(ttest_ind(a, b, equal_var=False).pvalue)
    assert ordering_test(b, a, "<=").mark == "✓"


def test_a_difference_within_noise_is_approximately_equal():
    # the means say a > b, but with 3 trials of this spread the difference is noise
    a, b = np.array([-15.0, -25.0, -20.0]), np.array([-24.0, -18.0, -22.0])
    assert a.mean() > b.mean()
    t = ordering_test(a, b, ">")
    assert t.mark == "≈" and t.p > 0.05 and "Welch t p = " in t.text()


def test_a_significant_reversal_is_a_cross():
    a, b = samples(-30, 1, seed=3), samples(-20, 1, seed=4)
    assert ordering_test(a, b, ">").mark == "✗"
    # "≥ 10× smaller": 120 against 0.1 × 200 = 20 is significantly not smaller
    assert ordering_test(samples(120, 5), samples(200, 5, seed=5), "<=", 0.1).mark == "✗"


def test_degenerate_samples():
    assert welch_p([1.0, 1.0], [2.0, 2.0]) == 0.0 and welch_p([1, 1], [1, 1]) == 1.0
    assert ordering_test([1.0], [0.0, 0.1], ">").mark == "?"


def _summary(label, sizes, rewards):
    return {"env": RN_B, "label": label, "size_mean": float(np.mean(sizes)),
            "reward_mean": float(np.mean(rewards)), "size_values": list(sizes),
            "reward_values": list(rewards)}


def test_the_claims_block_prints_the_test_and_p_value_beside_each_mark():
    rows = [_summary("PM", samples(400, 20, seed=6), samples(-60, 3, seed=7)),
            _summary("CQI (R)", samples(20, 2, seed=8), samples(-25, 1, seed=9)),
            # CQI2 (R) earns about what PM does: "earns more than PM" is within noise
            _summary("CQI2 (R)", samples(30, 3, seed=10), [-58.0, -64.0, -55.0, -62.0])]
    block = claims_block_7_1(rows)
    assert "Welch" in block and "95% confidence" in block
    by_text = {ln.split("RN-B: ")[1].split(" — ")[0]: ln for ln in block.splitlines()
               if "RN-B: " in ln}
    cqi_vs_pm = by_text["CQI (R) earns more than the Pyeatt Method and pCQI (R)"]
    # pCQI (R) was not run, so the claim is not fully decided; its PM half is ✓ with its p
    assert "✓ CQI (R) reward" in cqi_vs_pm and "Welch t p = " in cqi_vs_pm
    line = by_text["CQI2 (R) earns more than the Pyeatt Method"]
    assert line.split("|")[1].split()[0] == "≈" and "Welch t p = " in line
    assert by_text[next(c.text for c in CLAIMS_7_1 if "10×" in c.text)].split("|")[1].split()[0] \
        == "✓"


def test_table_8_1_ordering_is_tested_on_the_trials_taig_rewards():
    rows = [{"alpha": a, "split_threshold_max": 1, "n_splits": 2, "transform_pct": 100,
             "stage_feature_pct": 100, "reward_mean": -25, "reward_std": 1,
             "taig_reward_mean": float(np.mean(v)), "taig_reward_values": list(v)}
            for a, v in ((0.01, samples(-25, 1)), (0.001, samples(-30, 1, seed=11)),
                         (0.001, samples(-20, 1, seed=12)))]
    line = claims_block_8_1(rows).splitlines()[-1]
    assert "90% group" in line and line.split("|")[1].split()[0] == "✗"
    assert "Welch t p = " in line
