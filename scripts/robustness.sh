#!/usr/bin/env bash
# The robustness campaign of the README ("Which noise or slip level first breaks each paper
# experiment?"): Experiments 1, 2 (with unit-speed chi, so that it patrols) and 3 in physics mode,
# one factor at a time from the nominal run (no noise, default creep contact, exact calibration):
#   noise        pose noise sigma 0, 5, 10, 20, 40 mm
#   stiffness    creep slip stiffness 1, 0.3, 0.1 N/(m/s) (default 5)
#   friction     wheel friction 0.3, 0.1, 0.03 (default 1)
#   calibration  wheel radius and axle length sigma 2, 5, 10 % (both at once)
#   push         random pushes, 0.05 per s per robot, of 0.01 and 0.03 N s
# each over 10 seeds. Output: runs/robustness/EXPERIMENT/AXIS[-LEVEL]/campaign.csv; the tables
# come from scripts/robustness_tables.py.
#   scripts/robustness.sh [EXPERIMENT...]   (default all three; -j from HYBRIDNAV_JOBS, else every
#                                           core; seeds per cell from HYBRIDNAV_RUNS, else 10)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${HYBRIDNAV_BIN:-build/hybridnav}
jobs=${HYBRIDNAV_JOBS:-$(nproc)}
runs=${HYBRIDNAV_RUNS:-10}
declare -A extra=(
  [experiment1]="" [experiment2]="--set controller.chi_mode=unit_speed" [experiment3]="")
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(experiment2 experiment3 experiment1)
sweep() {  # NAME OUT ARGS...
  local n=$1 out=$2
  shift 2
  # shellcheck disable=SC2086
  "$bin" sweep "scenarios/paper/$n.yaml" --set 'snapshots.times_s=[]' ${extra[$n]} "$@" \
    --runs "$runs" --seed 2023 --drop-trajectories --no-plots --quiet -j "$jobs" --out "runs/robustness/$n/$out"
}
for n in "${names[@]}"; do
  [ -n "${extra[$n]+x}" ] || { echo "unknown experiment '$n' (known: ${!extra[*]})" >&2; exit 2; }
  echo "robustness: $n"
  sweep "$n" noise --set noise.pose_sigma_m=0,0.005,0.01,0.02,0.04
  sweep "$n" stiffness --set ground.slip_stiffness_N_per_mps=1,0.3,0.1
  sweep "$n" friction --set ground.wheel_friction=0.3,0.1,0.03
  for s in 0.02 0.05 0.1; do
    sweep "$n" "calibration-$s" --set noise.wheel_radius_sigma=$s --set noise.axle_length_sigma=$s
  done
  sweep "$n" push --set noise.push_rate_per_s=0.05 --set noise.push_impulse_Ns=0.01,0.03
done
