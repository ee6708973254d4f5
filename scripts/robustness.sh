#!/usr/bin/env bash
# The robustness campaign of the README ("Which noise or slip level first breaks each paper
# experiment?"): Experiments 1, 2 (with unit-speed chi, so that it patrols) and 3 (run 800 s, not
# the paper's 400 s: at 400 s its leader is still 11 mm off its circle, so even the undisturbed run
# fails the 5 mm verdict; it holds 5 mm from about 630 s) in physics mode, one factor at a time from the nominal run (no noise, default creep contact, exact calibration):
#   noise        pose noise sigma 0, 5, 10, 20, 40 mm
#   stiffness    creep slip stiffness 1, 0.3, 0.1 N/(m/s) (default 5)
#   friction     wheel friction 0.3, 0.1, 0.03 (default 1)
#   calibration  wheel radius and axle length sigma 2, 5, 10 % (both at once)
#   push         random pushes, 0.05 per s per robot, of 0.01 and 0.03 N s
# each over 10 seeds. Output: runs/robustness/EXPERIMENT/AXIS[-LEVEL]/campaign.csv; the tables
# come from scripts/robustness_tables.py.
#   scripts/robustness.sh [EXPERIMENT...]   (default all three; -j from HYBRIDNAV_JOBS, else every
#                                           core; seeds per cell from HYBRIDNAV_RUNS, else 10)
#
# With --estimation first, the campaign of docs/robustness.md's estimation section (issue 26): each
# controller (HYBRIDNAV_CONTROLLERS, default hybrid,barrier_certificate,orca) without and with the
# pose filter and the online wheel calibration (estimation.pose_filter: kalman together with
# estimation.wheel_calibration: online), on Experiments 1-3 and the baselines' scenarios (swap8,
# ellipse4, formation_disc):
#   nominal      no noise, exact calibration, without and with (one seed: nothing is drawn); it sets
#                each scenario's reference tolerance (scripts/robustness_estimation_tables.py)
#   target       calibration sigma 5 % and pose noise 10 mm at once, all four on/off combinations
#   calibration  calibration sigma 2, 5, 10 % (no noise), without and with
#   noise        pose noise 10, 20, 40 mm (exact calibration), without and with
#   grid         the 3 x 3 product of the two, without and with
#   long         the target cell (all four combinations), run twice as long so that the undisturbed run
#                meets the 5 mm verdict with margin (Experiment 3: 800 s; converged from 630 s; others: skipped)
# 10 seeds a level (HYBRIDNAV_RUNS); the whole grid is 6,312 runs, about 10 job-hours on a loaded core here.
# Output: runs/robustness/estimation/SCENARIO/AXIS[-LEVEL][-without|-with]/; which axes from
# HYBRIDNAV_AXES (default all six; HYBRIDNAV_GRID=full is kept as a no-op), tables from
# scripts/robustness_estimation_tables.py. Sharding, as campaigns do (docs/campaigns.md): with
# HYBRIDNAV_SHARD=i/n each sweep runs its shard i into FOLDER/shard-i; after every shard ran,
# HYBRIDNAV_MERGE=n with the same arguments merges FOLDER/shard-0..n-1 into FOLDER. HYBRIDNAV_TAG=T
# writes FOLDER+T instead (a part of a cell run separately, e.g. one controller; the tables read both).
#   scripts/robustness.sh --estimation [SCENARIO...]   (default: experiment2 experiment3
#                                                       experiment1 swap8 ellipse4 formation_disc)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${HYBRIDNAV_BIN:-build/hybridnav}
jobs=${HYBRIDNAV_JOBS:-$(nproc)}
runs=${HYBRIDNAV_RUNS:-10}
declare -A extra=(
  [experiment1]="" [experiment2]="--set controller.chi_mode=unit_speed" [experiment3]="--set timing.duration_s=800")
if [ "${1:-}" = --estimation ]; then
  shift
  controllers=${HYBRIDNAV_CONTROLLERS:-hybrid,barrier_certificate,orca}
  axes=${HYBRIDNAV_AXES:-nominal target calibration noise grid long}
  declare -A file=(
    [experiment1]=scenarios/paper/experiment1.yaml [experiment2]=scenarios/paper/experiment2.yaml
    [experiment3]=scenarios/paper/experiment3.yaml [swap8]=scenarios/baselines/swap8.yaml
    [ellipse4]=scenarios/baselines/ellipse4.yaml [formation_disc]=scenarios/baselines/formation_disc.yaml)
  # As scripts/baselines.sh: the barrier certificates keep the paper's 0.3 m pair threshold.
  declare -A est_extra=(
    [experiment1]="--set controller.barrier_certificate.safety_radius_m=0.3"
    [experiment2]="--set controller.barrier_certificate.safety_radius_m=0.3 --set controller.chi_mode=unit_speed"
    [experiment3]="--set controller.barrier_certificate.safety_radius_m=0.3" [swap8]="" [ellipse4]="" [formation_disc]="")
  with="--set estimation.pose_filter=kalman --set estimation.wheel_calibration=online"
  declare -A long=([experiment3]="--set timing.duration_s=800")
  names=("$@")
  [ ${#names[@]} -gt 0 ] || names=(experiment2 experiment3 experiment1 swap8 ellipse4 formation_disc)
  esweep() {  # NAME OUT [--runs N] ARGS...
    local n=$1 out=$2 r=$runs dir
    shift 2
    if [ "${1:-}" = --runs ]; then r=$2; shift 2; fi
    dir=runs/robustness/estimation/$n/$out${HYBRIDNAV_TAG:++$HYBRIDNAV_TAG}
    if [ -n "${HYBRIDNAV_MERGE:-}" ]; then
      local shards=()
      for ((i = 0; i < HYBRIDNAV_MERGE; i++)); do shards+=("$dir/shard-$i"); done
      "$bin" merge "${shards[@]}" --out "$dir"
      return
    fi
    local shard=()
    if [ -n "${HYBRIDNAV_SHARD:-}" ]; then shard=(--shard "$HYBRIDNAV_SHARD"); dir=$dir/shard-${HYBRIDNAV_SHARD%%/*}; fi
    # shellcheck disable=SC2086
    "$bin" sweep "${file[$n]}" --set 'snapshots.times_s=[]' --set controller.type="$controllers" ${est_extra[$n]} "$@" \
      --runs "$r" --seed 2023 --drop-trajectories --no-plots --quiet -j "$jobs" "${shard[@]}" --out "$dir"
  }
  levels="0.02 0.05 0.1"
  for n in "${names[@]}"; do
    [ -n "${file[$n]:-}" ] || { echo "unknown scenario '$n' (known: ${!file[*]})" >&2; exit 2; }
    for axis in $axes; do
      echo "robustness --estimation: $n $axis"
      case $axis in
        nominal)
          esweep "$n" nominal --runs 1 --set estimation.pose_filter=none,kalman \
            --set estimation.wheel_calibration=none,online ;;
        target)
          esweep "$n" target --set noise.pose_sigma_m=0.01 --set noise.wheel_radius_sigma=0.05 \
            --set noise.axle_length_sigma=0.05 --set estimation.pose_filter=none,kalman \
            --set estimation.wheel_calibration=none,online ;;
        calibration)
          for s in $levels; do
            esweep "$n" "calibration-$s-without" --set noise.wheel_radius_sigma="$s" --set noise.axle_length_sigma="$s"
            # shellcheck disable=SC2086
            esweep "$n" "calibration-$s-with" --set noise.wheel_radius_sigma="$s" --set noise.axle_length_sigma="$s" $with
          done ;;
        noise)
          esweep "$n" noise-without --set noise.pose_sigma_m=0.01,0.02,0.04
          # shellcheck disable=SC2086
          esweep "$n" noise-with --set noise.pose_sigma_m=0.01,0.02,0.04 $with ;;
        grid)
          for s in $levels; do
            esweep "$n" "grid-$s-without" --set noise.wheel_radius_sigma="$s" --set noise.axle_length_sigma="$s" \
              --set noise.pose_sigma_m=0.01,0.02,0.04
            # shellcheck disable=SC2086
            esweep "$n" "grid-$s-with" --set noise.wheel_radius_sigma="$s" --set noise.axle_length_sigma="$s" \
              --set noise.pose_sigma_m=0.01,0.02,0.04 $with
          done ;;
        long)
          [ -z "${long[$n]:-}" ] && continue
          # shellcheck disable=SC2086
          esweep "$n" long ${long[$n]} --set noise.pose_sigma_m=0.01 --set noise.wheel_radius_sigma=0.05 \
            --set noise.axle_length_sigma=0.05 --set estimation.pose_filter=none,kalman \
            --set estimation.wheel_calibration=none,online ;;
        *) echo "unknown axis '$axis' (known: nominal target calibration noise grid long)" >&2; exit 2 ;;
      esac
    done
  done
  exit 0
fi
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
    sweep "$n" "calibration-$s" --set noise.wheel_radius_sigma="$s" --set noise.axle_length_sigma="$s"
  done
  sweep "$n" push --set noise.push_rate_per_s=0.05 --set noise.push_impulse_Ns=0.01,0.03
done
