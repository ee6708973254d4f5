#!/usr/bin/env bash
# The figures of docs/figures/ (README, docs/paper-reproduction.md, docs/baselines.md): the six
# paper scenarios' overviews, snapshots and plots, and the baselines' controllers side by side
# (overviews and plots of the three controllers on one scenario). Runs go to runs/report/.
#   scripts/report_figures.sh [NAME...]   (default: everything; names: example1 example2 example3
#                                          experiment1 experiment2 experiment3 swap8 ellipse4 formation_disc
#                                          baselines_experiment1 baselines_experiment2 baselines_experiment3)
#   HYBRIDNAV_RENDER_ONLY=1 redraws the pictures of the runs already in runs/report/.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${HYBRIDNAV_BIN:-build/hybridnav}
runs=${HYBRIDNAV_RUNS_DIR:-runs/report}
fig=docs/figures
mkdir -p "$runs" "$fig"

paper() {  # name, mode, extra settings...
  local name=$1 mode=$2
  shift 2
  [ -n "${HYBRIDNAV_RENDER_ONLY:-}" ] || "$bin" run "scenarios/paper/$name.yaml" --mode "$mode" --out "$runs/$name" --force --quiet "$@"
  "$bin" render "$runs/$name" --overview --plots --quiet
  cp "$runs/$name/overview.png" "$fig/${name}_overview.png"
  for p in V distances gains wheels; do
    [ -f "$runs/$name/plots/$p.png" ] && cp "$runs/$name/plots/$p.png" "$fig/${name}_$p.png"
  done
}

baselines() {  # name, scenario file, extra settings...
  local name=$1 file=$2
  shift 2
  local dirs=()
  for c in hybrid barrier_certificate orca; do
    [ -n "${HYBRIDNAV_RENDER_ONLY:-}" ] || "$bin" run "$file" --out "$runs/$name-$c" --force --quiet --set controller.type=$c "$@"
    dirs+=("$runs/$name-$c")
  done
  if [ "$name" = swap8 ]; then
    # The barrier certificates through the Robotarium's own pipeline too (scripts/baselines.sh's settings).
    [ -n "${HYBRIDNAV_RENDER_ONLY:-}" ] || "$bin" run "$file" --out "$runs/$name-robotarium" --force --quiet \
      --set controller.type=barrier_certificate --set controller.barrier_certificate.pipeline=robotarium \
      --set controller.task_gain=0.8 --set robot_defaults.lookahead_m=0.001 "$@"
    dirs+=("$runs/$name-robotarium")
  fi
  "$bin" render "${dirs[0]}" --compare "${dirs[@]:1}" --size 960x600 --out "$runs/$name-compare" --quiet
  cp "$runs/$name-compare/overview_compare.png" "$fig/baselines_$name.png"
  "$bin" render "${dirs[@]}" --plots --out "$runs/$name-compare" --quiet
  for p in V distances clearance; do cp "$runs/$name-compare/plots/$p.png" "$fig/baselines_${name}_$p.png"; done
}

names=("$@")
[ ${#names[@]} -gt 0 ] || names=(example1 example2 example3 experiment1 experiment2 experiment3 swap8 ellipse4 formation_disc
                                   baselines_experiment1 baselines_experiment2 baselines_experiment3)
for n in "${names[@]}"; do
  case $n in
    example1) paper example1 kinematic --set timing.duration_s=1500 --set "robots[2].y_m=0.001" ;;
    example2)
      paper example2 kinematic --set timing.output_period_s=0.005
      "$bin" render "$runs/example2" --at 10 --quiet && cp "$runs/example2/snapshots/t_010.00.png" "$fig/example2_t_010.00.png" ;;
    example3) paper example3 kinematic ;;
    experiment1) paper experiment1 physics ;;
    experiment2)
      paper experiment2 physics
      "$bin" render "$runs/experiment2" --at 30 --quiet && cp "$runs/experiment2/snapshots/t_030.00.png" "$fig/experiment2_t_030.00.png" ;;
    experiment3)
      paper experiment3 physics
      "$bin" render "$runs/experiment3" --at 20 --quiet && cp "$runs/experiment3/snapshots/t_020.00.png" "$fig/experiment3_t_020.00.png" ;;
    swap8) baselines swap8 scenarios/baselines/swap8.yaml ;;
    ellipse4) baselines ellipse4 scenarios/baselines/ellipse4.yaml ;;
    formation_disc) baselines formation_disc scenarios/baselines/formation_disc.yaml ;;
    # The paper's experiments under the three controllers, with scripts/baselines.sh's settings.
    baselines_experiment1)
      baselines experiment1 scenarios/paper/experiment1.yaml --set timing.duration_s=600 \
        --set controller.barrier_certificate.safety_radius_m=0.3 ;;
    baselines_experiment2)
      baselines experiment2 scenarios/paper/experiment2.yaml --set controller.barrier_certificate.safety_radius_m=0.3 \
        --set controller.chi_mode=unit_speed ;;
    baselines_experiment3)
      baselines experiment3 scenarios/paper/experiment3.yaml --set controller.barrier_certificate.safety_radius_m=0.3 ;;
    *) echo "unknown figure set '$n'" >&2; exit 2 ;;
  esac
  echo "report_figures: $n done"
done
