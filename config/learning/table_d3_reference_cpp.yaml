# Vehicle Intersection's pCQI (R) and CQI (R) entries of Table D.3, trained with the reference C++
# port's behaviour emulated (reference_bugs: cpp: qtree.py's two tree bugs plus the integer target
# and integer root candidates; research switch, see cqi_learning/trees/cqi.py), to set the
# corrected default beside both reference implementations (results/README.md). Made
# results/table_7_1_full_reference_cpp with:
#   taig-learn reproduce table-7.1 --full --envs vi --config table_d3_reference_cpp \
#       --out-dir results/table_7_1_full_reference_cpp
common:
  visit_decay: 0.999
  split_threshold_decay: 0.9999
  eps_min: 0.05
  reference_bugs: cpp

VehicleIntersection-v0:
  env_settings: {action_set: SetByLight, max_vehicles_on_map: 2}
  pCQI (R): {method: pcqi, alpha: 0.3, split_threshold_max: 0.001, n_splits: 2}
  CQI (R): {method: cqi, alpha: 0.3, split_threshold_max: 0.0001, n_splits: 6}
