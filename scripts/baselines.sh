#!/usr/bin/env bash
# The comparison of docs/baselines.md: for each scenario, the hybrid controller, the barrier
# certificates and ORCA, each over 10 seeds at pose noise 0, 1 and 2 cm and wheel friction 1.0
# (the creep model's default) and 0.3 (low friction), in physics mode. One sweep per scenario;
# each writes runs/baselines/NAME/report.md with the controllers side by side.
# A second sweep per scenario runs the barrier certificates through the Robotarium's own pipeline
# (controller.barrier_certificate.pipeline: robotarium, rps's position-controller gain 0.8) into
# runs/baselines/NAME-robotarium. That pipeline steers the axle midpoint (rps's pose) to the
# targets, so its robots get lookahead_m 0.001: the metrics, taken at P, then read within 1 mm of
# the point it controls (at the scenarios' 0.1 m, V stays at N (0.1 m)^2 and the P's come closer
# than the barrier keeps the axles).
#   scripts/baselines.sh [NAME...]     (default: all six; -j from HYBRIDNAV_JOBS, else every core;
#                                      seeds per cell from HYBRIDNAV_RUNS, else 10;
#                                      HYBRIDNAV_BASELINES_ONLY=robotarium: the second sweep only)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${HYBRIDNAV_BIN:-build/hybridnav}
jobs=${HYBRIDNAV_JOBS:-$(nproc)}
# name, scenario file, extra settings: the barrier certificates keep the scenario's pair threshold
# (0.3 m in the paper's scenarios, whose collision_radius_m is 0.15; 0.2 m in the baseline files,
# which set it themselves); Experiment 1 is cut from 1200 s to 600 s to keep the campaign within
# an hour on 2 cores.
declare -A file=(
  [experiment1]=scenarios/paper/experiment1.yaml [experiment2]=scenarios/paper/experiment2.yaml
  [experiment3]=scenarios/paper/experiment3.yaml [swap8]=scenarios/baselines/swap8.yaml
  [ellipse4]=scenarios/baselines/ellipse4.yaml [formation_disc]=scenarios/baselines/formation_disc.yaml)
declare -A extra=(
  [experiment1]="--set timing.duration_s=600 --set controller.barrier_certificate.safety_radius_m=0.3"
  [experiment2]="--set controller.barrier_certificate.safety_radius_m=0.3 --set controller.chi_mode=unit_speed"
  [experiment3]="--set controller.barrier_certificate.safety_radius_m=0.3"
  [swap8]="" [ellipse4]="" [formation_disc]="")
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(swap8 ellipse4 formation_disc experiment2 experiment3 experiment1)
for n in "${names[@]}"; do
  [ -n "${file[$n]:-}" ] || { echo "unknown scenario '$n' (known: ${!file[*]})" >&2; exit 2; }
  if [ "${HYBRIDNAV_BASELINES_ONLY:-}" != robotarium ]; then
    # shellcheck disable=SC2086
    "$bin" sweep "${file[$n]}" --set controller.type=hybrid,barrier_certificate,orca \
      --set noise.pose_sigma_m=0,0.01,0.02 --set ground.wheel_friction=1.0,0.3 --set 'snapshots.times_s=[]' \
      ${extra[$n]} --runs "${HYBRIDNAV_RUNS:-10}" --seed 2023 --out "runs/baselines/$n" -j "$jobs"
  fi
  # shellcheck disable=SC2086
  "$bin" sweep "${file[$n]}" --set controller.type=barrier_certificate \
    --set controller.barrier_certificate.pipeline=robotarium --set controller.task_gain=0.8 \
    --set robot_defaults.lookahead_m=0.001 \
    --set noise.pose_sigma_m=0,0.01,0.02 --set ground.wheel_friction=1.0,0.3 --set 'snapshots.times_s=[]' \
    ${extra[$n]} --runs "${HYBRIDNAV_RUNS:-10}" --seed 2023 --out "runs/baselines/$n-robotarium" -j "$jobs"
done
