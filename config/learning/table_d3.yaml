# Table D.3 of the thesis: the best hyper-parameters its grid searches (Tables D.1 / D.2) found,
# one entry per row of Table 7.1. (R) = optimised for reward, (S) = for size.
# Held constant in every run (thesis §7.5.1): visit decay 0.999, split-threshold decay 0.9999,
# ε = max(0.05, 1 − step/d); CQI2's feature combinations: sum, equal, difference, greater.
# Steps / γ / d per environment: RN-A 3,000,000 / 0.8 / 400,000; RN-B 2,000,000 / 0.8 / 300,000;
# VI 1,000,000 / 0.9 / 200,000 (VI with SetByLight and max_vehicles_on_map = 2).
#
# Use one entry with:  taig-learn train --config config/learning/table_d3.yaml \
#                                        --entry "RobotNavigationA-v0/CQI (R)"
# (numSplits in the thesis = n_splits here = n_S; pCQI is n_S = 2.)
common:
  visit_decay: 0.999
  split_threshold_decay: 0.9999
  eps_min: 0.05
  fcfs: [sum, equal, difference, greater]

RobotNavigationA-v0:
  PM: {method: pyeatt, alpha: 0.9, history_min: 3000}
  pCQI (R): {method: pcqi, alpha: 0.001, split_threshold_max: 10000, n_splits: 2}
  pCQI (S): {method: pcqi, alpha: 0.001, split_threshold_max: 100000, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.005, split_threshold_max: 1000, n_splits: 4}
  CQI (S): {method: cqi, alpha: 0.001, split_threshold_max: 100000, n_splits: 5}
  CQI2 (R): {method: cqi2, alpha: 0.1, split_threshold_max: 100000, n_splits: 9}
  CQI2 (S): {method: cqi2, alpha: 0.2, split_threshold_max: 1000000000, n_splits: 8}

RobotNavigationB-v0:
  PM: {method: pyeatt, alpha: 0.2, history_min: 8000}
  pCQI (R): {method: pcqi, alpha: 0.001, split_threshold_max: 10, n_splits: 2}
  pCQI (S): {method: pcqi, alpha: 0.001, split_threshold_max: 10, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.001, split_threshold_max: 10, n_splits: 6}
  CQI (S): {method: cqi, alpha: 0.001, split_threshold_max: 10, n_splits: 4}
  CQI2 (R): {method: cqi2, alpha: 0.1, split_threshold_max: 1, n_splits: 7}
  CQI2 (S): {method: cqi2, alpha: 0.01, split_threshold_max: 0.1, n_splits: 8}

VehicleIntersection-v0:
  env_settings: {action_set: SetByLight, max_vehicles_on_map: 2}
  PM: {method: pyeatt, alpha: 0.6, history_min: 10000}
  pCQI (R): {method: pcqi, alpha: 0.3, split_threshold_max: 0.001, n_splits: 2}
  pCQI (S): {method: pcqi, alpha: 0.1, split_threshold_max: 0.001, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.3, split_threshold_max: 0.0001, n_splits: 6}
  # footnote 4: smallest CQI tree whose reward beats the best PM reward
  CQI (S) vs PM: {method: cqi, alpha: 0.2, split_threshold_max: 0.01, n_splits: 4}
  # footnote 5: smallest CQI tree whose reward beats the best pCQI reward
  CQI (S) vs pCQI: {method: cqi, alpha: 0.3, split_threshold_max: 0.001, n_splits: 5}
  CQI2 (R): {method: cqi2, alpha: 0.3, split_threshold_max: 0.0001, n_splits: 2}
  # footnote 6: smallest CQI2 tree whose reward beats the best pCQI reward
  CQI2 (S) vs pCQI: {method: cqi2, alpha: 0.01, split_threshold_max: 0.01, n_splits: 7}
  # footnote 7: smallest CQI2 tree whose reward beats the best CQI reward
  CQI2 (S) vs CQI: {method: cqi2, alpha: 0.1, split_threshold_max: 0.01, n_splits: 9}
