# Named hyper-parameter grids for `taig-learn sweep --grid NAME`, on any environment (the
# built-in ones or any gymnasium task). Each grid has the `methods` it is meant for, a
# `description`, and `values`: hyper-parameter (a TrainConfig field, as `train`'s flags name
# them) -> the values to try; the sweep runs every combination, times `--seeds` seeds.
# Without --grid, a built-in environment sweeps `appendix-d` (Tables D.1 / D.2, made in
# cqi_learning/experiments/grid.py, not listed here) and a gymnasium task the first grid below
# whose methods include the method.
gym:
  description: the CQI family on a gymnasium task, learning rate x split threshold H_S x n_S
  methods: [cqi, cqi2]
  values:
    alpha: [0.01, 0.05, 0.1]
    split_threshold_max: [0.1, 1.0, 10.0]
    n_splits: [4, 8]
gym-pcqi:
  description: pCQI on a gymnasium task, learning rate x split threshold H_S
  methods: [pcqi]
  values:
    alpha: [0.01, 0.05, 0.1]
    split_threshold_max: [0.1, 1.0, 10.0]
gym-pyeatt:
  description: the Pyeatt Method on a gymnasium task, learning rate x history list minimum
  methods: [pyeatt]
  values:
    alpha: [0.05, 0.1, 0.3]
    history_min: [500, 1000, 3000]
discount:
  description: the discount and the exploration schedule's floor, at the learner's defaults
  methods: [pcqi, cqi, cqi2, pyeatt]
  values:
    gamma: [0.9, 0.95, 0.99]
    eps_min: [0.01, 0.05]
size:
  description: leaf budget x size penalty (thesis 9.2), at the learner's defaults
  methods: [pcqi, cqi, cqi2]
  values:
    max_leaves: [4, 8, 16, 0]
    size_penalty: [0.0, 0.01, 0.1]
quick:
  description: two grid points, for a first look (and the tests)
  methods: [pcqi, cqi, cqi2]
  values:
    alpha: [0.01, 0.05]
