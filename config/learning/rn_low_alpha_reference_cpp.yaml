# Robot Navigation's Table D.3 entries with α ≤ 0.001 (and Table 8.1's α ≤ 0.001 rows, CQI2 on
# RN-B), trained with the reference C++ port's behaviour emulated (reference_bugs: cpp: the two
# tree bugs of qtree.py plus the integer target and integer root candidates; research switch, see
# cqi_learning/trees/cqi.py). These are the rows the corrected code trains far worse than the
# thesis reports; the question is whether the reference's bugs explain them (results/README.md).
# Made results/rn_low_alpha_reference_cpp with:
#   taig-learn reproduce table-7.1 --full --envs rn-a rn-b --config rn_low_alpha_reference_cpp \
#       --out-dir results/rn_low_alpha_reference_cpp
common:
  visit_decay: 0.999
  split_threshold_decay: 0.9999
  eps_min: 0.05
  fcfs: [sum, equal, difference, greater]
  reference_bugs: "cpp"

RobotNavigationA-v0:
  pCQI (R): {method: pcqi, alpha: 0.001, split_threshold_max: 10000, n_splits: 2}
  pCQI (S): {method: pcqi, alpha: 0.001, split_threshold_max: 100000, n_splits: 2}
  CQI (S): {method: cqi, alpha: 0.001, split_threshold_max: 100000, n_splits: 5}

RobotNavigationB-v0:
  pCQI (R): {method: pcqi, alpha: 0.001, split_threshold_max: 10, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.001, split_threshold_max: 10, n_splits: 6}
  CQI (S): {method: cqi, alpha: 0.001, split_threshold_max: 10, n_splits: 4}
  Table 8.1 90% (R): {method: cqi2, alpha: 0.001, split_threshold_max: 1, n_splits: 2}
  Table 8.1 90% (S): {method: cqi2, alpha: 0.0005, split_threshold_max: 1, n_splits: 9}
  Table 8.1 80%: {method: cqi2, alpha: 0.001, split_threshold_max: 1, n_splits: 9}
