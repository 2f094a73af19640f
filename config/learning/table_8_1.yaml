# Table 8.1 of the thesis: CQI2 on Robot Navigation B, the best TAIG result per
# %-successful-transformation group. Training as in Table 7.1 for RN-B (2,000,000 steps,
# γ = 0.8, d = 300,000), 10 trials per row, 50,000 evaluation steps before and after.
env: RobotNavigationB-v0
method: cqi2
rows:
  - {label: "100%", alpha: 0.01, split_threshold_max: 0.1, n_splits: 8}
  - {label: "90% (R)", alpha: 0.001, split_threshold_max: 1, n_splits: 2}
  - {label: "90% (S)", alpha: 0.0005, split_threshold_max: 1, n_splits: 9}
  - {label: "80%", alpha: 0.001, split_threshold_max: 1, n_splits: 9}
