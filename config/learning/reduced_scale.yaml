# Hyper-parameters for the reduced-scale reproduction of Table 7.1 (the default of
# `taig-learn reproduce table-7.1`, and the proof tests in tests/learning/test_cqi_table_7_1.py).
#
# Reduced scale = every number of steps times 0.1: training steps (RN-A 300,000, RN-B 200,000,
# VI 100,000), ε-decay length d (40,000 / 30,000 / 20,000) and the Pyeatt Method's history list
# minimum; 3 trials; 10,000 evaluation steps at ε = 0.05. Constants as in Table D.3's file.
#
# Where the values come from:
#  * PM and the (S) rows: Table D.3 (history_min is scaled by 0.1 when the run is scaled).
#  * (R) rows marked "re-tuned": Table D.3's value was tuned for ten times more steps and does
#    poorly here, so the row holds the best mean reward of a small grid search at this scale
#    (2 seeds per point, the same protocol), inside Table D.1's bounds:
#      RN-A pCQI: α ∈ Table D.1 1-2-5 grid, H_S powers of ten (taig-learn sweep --env rn-a
#                 --method pcqi --seeds 2 --scale 0.1): α 0.3, H_S 1 → 68 nodes, −26.6
#                 (Table D.3's α 0.001, H_S 10^4 → 7 nodes, −122).
#      RN-B pCQI: same sweep on rn-b: α 0.001, H_S 0.1 → 30 nodes, −20.1 (D.3: 17 nodes, −128).
#      RN-B CQI:  α ∈ {0.0005, 0.001, 0.002, 0.005}, H_S ∈ {0.1, 1, 10}, n_S ∈ {3..7}:
#                 α 0.005, H_S 1, n_S 3 → 9 nodes, −18.7 (D.3's α 0.001, H_S 10, n_S 6 → 7, −22.2).
#      VI (all three): α ∈ {0.1, 0.3}, H_S ∈ {10^-4 .. 10^-1}, n_S ∈ {2, 5, 9} (CQI2) / {4, 6}
#                 (CQI) / 2 (pCQI).
#    For comparison, re-tuning PM the same way (α ∈ {0.2, 0.5, 0.9} × history ∈ {100..500} on
#    RN-A; α ∈ {0.1..0.8} × history ∈ {500..3000} on RN-B) gives RN-A α 0.2 / 200 → 1318 nodes,
#    −21.7 and RN-B α 0.8 / 3000 → 72 nodes, −171.
common:
  visit_decay: 0.999
  split_threshold_decay: 0.9999
  eps_min: 0.05
  fcfs: [sum, equal, difference, greater]

RobotNavigationA-v0:
  PM: {method: pyeatt, alpha: 0.9, history_min: 3000}
  pCQI (R): {method: pcqi, alpha: 0.3, split_threshold_max: 1, n_splits: 2}  # re-tuned
  pCQI (S): {method: pcqi, alpha: 0.001, split_threshold_max: 100000, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.005, split_threshold_max: 1000, n_splits: 4}
  CQI (S): {method: cqi, alpha: 0.001, split_threshold_max: 100000, n_splits: 5}
  CQI2 (R): {method: cqi2, alpha: 0.1, split_threshold_max: 100000, n_splits: 9}
  CQI2 (S): {method: cqi2, alpha: 0.2, split_threshold_max: 1000000000, n_splits: 8}

RobotNavigationB-v0:
  PM: {method: pyeatt, alpha: 0.2, history_min: 8000}
  pCQI (R): {method: pcqi, alpha: 0.001, split_threshold_max: 0.1, n_splits: 2}  # re-tuned
  pCQI (S): {method: pcqi, alpha: 0.001, split_threshold_max: 10, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.005, split_threshold_max: 1, n_splits: 3}  # re-tuned
  CQI (S): {method: cqi, alpha: 0.001, split_threshold_max: 10, n_splits: 4}
  CQI2 (R): {method: cqi2, alpha: 0.1, split_threshold_max: 1, n_splits: 7}
  CQI2 (S): {method: cqi2, alpha: 0.01, split_threshold_max: 0.1, n_splits: 8}

VehicleIntersection-v0:
  env_settings: {action_set: SetByLight, max_vehicles_on_map: 2}
  PM: {method: pyeatt, alpha: 0.6, history_min: 10000}
  pCQI (R): {method: pcqi, alpha: 0.3, split_threshold_max: 0.01, n_splits: 2}  # re-tuned
  pCQI (S): {method: pcqi, alpha: 0.1, split_threshold_max: 0.001, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.3, split_threshold_max: 0.01, n_splits: 4}  # re-tuned
  CQI (S) vs PM: {method: cqi, alpha: 0.2, split_threshold_max: 0.01, n_splits: 4}
  CQI (S) vs pCQI: {method: cqi, alpha: 0.3, split_threshold_max: 0.001, n_splits: 5}
  CQI2 (R): {method: cqi2, alpha: 0.3, split_threshold_max: 0.01, n_splits: 9}  # re-tuned
  CQI2 (S) vs pCQI: {method: cqi2, alpha: 0.01, split_threshold_max: 0.01, n_splits: 7}
  CQI2 (S) vs CQI: {method: cqi2, alpha: 0.1, split_threshold_max: 0.01, n_splits: 9}
