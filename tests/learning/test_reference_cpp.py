"""Does the reference C++ port's integer truncation explain the thesis's Robot Navigation
α ≤ 0.001 rows? (``reference_bugs="cpp"``; the answer is recorded in results/README.md.)

At the thesis's scale, 10 trials each (results/rn_low_alpha_reference_cpp): it does for RN-A
CQI (S) (thesis 7.0 nodes, −18.77; the C++ port's rules 10.0 nodes, −18.62; the corrected code
24.2 nodes, −49.69) and for RN-B pCQI (thesis −20.10; C++ −20.23; corrected −24.17); it does not
for RN-B's CQI rows: with n_S 6 (and 4) every root candidate of the ``past`` flag (0…1) is
truncated to 0, so no split separates the two stages, and CQI (R) earns −328.7 where the thesis
has −19.99 and the corrected code −21.05. The tests check both findings on three seeds.
"""
from __future__ import annotations

import numpy as np
import pytest

from cqi_learning.training import TrainConfig, evaluate, make_env_spec, train
from cqi_learning.training.hyperparameters import load_config_file, table_entries
from cqi_learning.trees import CQIParams, CQITree

PAST = 4


def test_the_past_flags_root_candidates_truncate_to_zero_with_six_splits():
    spec = make_env_spec("rn-b")
    tree = CQITree(spec.low, spec.high, spec.n_actions, CQIParams(n_splits=6,
                                                                  reference_bugs="cpp"))
    past = [c["value"] for c in tree.candidates(0) if c["feature"] == PAST]
    assert past == [0.0] * 5
    plain = CQITree(spec.low, spec.high, spec.n_actions, CQIParams(n_splits=6))
    assert [c["value"] for c in plain.candidates(0) if c["feature"] == PAST] == \
        pytest.approx([1 / 6, 2 / 6, 3 / 6, 4 / 6, 5 / 6])


def _rewards(env: str, label: str, config: str, seeds=range(3)) -> tuple[float, float]:
    cfg = table_entries(load_config_file(config), env)[env][label]
    out = []
    sizes = []
    for s in seeds:
        res = train(TrainConfig(**{**cfg, "seed": s}))
        out.append(evaluate(res, steps=50_000, seed=1_000_003 + s).mean_return)
        sizes.append(res.tree_size)
    return float(np.mean(out)), float(np.mean(sizes))


@pytest.mark.slow
@pytest.mark.timeout(1500)
def test_cpp_truncation_gives_rn_a_cqi_s_but_not_rn_b_cqi_r():
    reward, size = _rewards("RobotNavigationA-v0", "CQI (S)", "rn_low_alpha_reference_cpp")
    assert reward > -19.5 and size < 16  # the thesis: −18.766 with 7.0 nodes
    cpp, _ = _rewards("RobotNavigationB-v0", "CQI (R)", "rn_low_alpha_reference_cpp")
    corrected, _ = _rewards("RobotNavigationB-v0", "CQI (R)", "table_d3")
    assert cpp < -100 < -22 < corrected  # the thesis: −19.99
