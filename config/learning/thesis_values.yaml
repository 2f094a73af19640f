# The thesis's published figures, for `taig-learn reproduce` to print beside the measured ones.
# Table 7.1: size / reward as [average, standard deviation]; null where the copy of the thesis in
# this project (a text extraction, /work/shared/seed) has the cell illegible. What the text says
# about illegible cells is in `bounds` (e.g. footnote 5: CQI (S) vs pCQI, −716.942, "surpasses the
# highest reward the pCQI method can achieve at any size", so pCQI's best is below it).
table_7_1:
  RobotNavigationA-v0:
    PM: {size: [1917.8, 9.10], reward: [-48.714, 51.58]}
    pCQI (R): {size: [null, 1.40], reward: [null, null]}
    pCQI (S): {size: [null, 0.00], reward: [-18.906, 0.18]}
    CQI (R): {size: [null, null], reward: [-18.753, null]}
    CQI (S): {size: [7.0, 0.00], reward: [-18.766, 0.30]}
    CQI2 (R): {size: [47.8, 2.86], reward: [-21.077, 2.98]}
    CQI2 (S): {size: [31.6, 0.97], reward: [-37.681, 45.87]}
  RobotNavigationB-v0:
    PM: {size: [493.8, 3.79], reward: [-61.29, 45.97]}
    pCQI (R): {size: [null, 3.79], reward: [null, null]}
    pCQI (S): {size: [null, 3.79], reward: [-20.10, 0.31]}
    CQI (R): {size: [null, 4.34], reward: [-19.99, 0.31]}
    CQI (S): {size: [18.6, 3.98], reward: [-20.10, 0.52]}
    CQI2 (R): {size: [181.8, 46.27], reward: [-22.82, null]}
    CQI2 (S): {size: [148.8, 35.60], reward: [-23.85, 5.27]}
  VehicleIntersection-v0:
    PM: {size: [null, 0.00], reward: [null, null]}
    pCQI (R): {size: [null, null], reward: [null, null]}
    pCQI (S): {size: [null, null], reward: [null, null]}
    CQI (R): {size: [21941.6, 587.88], reward: [-693.113, 135.30]}
    CQI (S) vs PM: {size: [5179.8, 459.83], reward: [-738.748, 59.47]}
    CQI (S) vs pCQI: {size: [11897.2, 519.44], reward: [-716.942, 86.56]}
    CQI2 (R): {size: [19345.6, 1083.62], reward: [-468.268, 46.39]}
    CQI2 (S) vs pCQI: {size: [1708.8, 164.68], reward: [-710.316, 117.69]}
    CQI2 (S) vs CQI: {size: [3491.4, 248.56], reward: [-641.918, 117.90]}
bounds:
  # footnote 4: CQI (S) vs PM is the smallest CQI tree surpassing PM's best reward
  - {env: VehicleIntersection-v0, label: PM, reward_below: -738.748}
  # footnote 5: CQI (S) vs pCQI surpasses pCQI's best reward
  - {env: VehicleIntersection-v0, label: pCQI (R), reward_below: -716.942}
  - {env: VehicleIntersection-v0, label: pCQI (S), reward_below: -716.942}

# Table 8.1 (Robot Navigation B, CQI2), per row of config/learning/table_8_1.yaml.
table_8_1:
  - {alpha: 0.01, split_threshold_max: 0.1, n_splits: 8, transform_pct: 100, size: [148.8, 35.60],
     reward: [-23.85, 5.27], t1_size: [146.6, 35.01], t2_size: [141.8, 35.27],
     taig_size: [290.0, 71.74], taig_reward: [-23.43, 5.04]}
  - {alpha: 0.001, split_threshold_max: 1, n_splits: 2, transform_pct: 90, size: [58.8, 8.51],
     reward: [-19.83, 1.02], t1_size: [58.0, 8.12], t2_size: [48.4, 11.93],
     taig_size: [108.4, 16.13], taig_reward: [-20.16, 0.95]}
  - {alpha: 0.0005, split_threshold_max: 1, n_splits: 9, transform_pct: 90, size: [55.4, 6.91],
     reward: [-28.65, 14.25], t1_size: [55.0, 7.55], t2_size: [52.3, 11.66],
     taig_size: [80.0, 18.68], taig_reward: [-28.98, 14.64]}
  - {alpha: 0.001, split_threshold_max: 1, n_splits: 9, transform_pct: 80, size: [42.3, 15.71],
     reward: [-22.48, 5.47], t1_size: [42.0, 15.41], t2_size: [38.3, 14.89],
     taig_size: [82.3, 28.39], taig_reward: [-22.72, 4.94]}
