#!/bin/sh
# Every method on the three classic-control tasks, one seed each (run from the repository root).
# Settings: CQI_SETUPS's α and H_S per task for the CQI family, the defaults for Pyeatt.
set -e
out=results/gym_methods
for spec in "CartPole-v1 0.01 0.1 100000" "MountainCar-v0 0.2 0.1 200000" "Acrobot-v1 0.2 1 100000"; do
  set -- $spec
  for method in pcqi cqi cqi2 pyeatt; do
    case $method in
      pyeatt) hp="" ;;
      *) hp="--alpha $2 --H-S $3" ;;
    esac
    taig-learn train --env "$1" --method $method $hp --steps $4 --seed 0 --eval-steps 20000 \
      --no-progress --out "$out/$1_$method.json" 2>/dev/null | head -1
  done
done
