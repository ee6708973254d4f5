#!/usr/bin/env bash
# The runs behind docs/scaling.md: every scenarios/scaling/ file under four controllers (local:
# the file as written, local barrier and tuning: auto; product: the paper's barrier with the
# default parameters; bc: the barrier certificates; orca), in kinematic and/or physics mode.
#   scripts/scaling.sh [kinematic|physics|all] [NAME...] [-- CONTROLLER...]
# Runs go to runs/scaling/MODE/NAME/CONTROLLER/; a folder that already holds a summary.json is
# kept (HYBRIDNAV_FORCE=1 reruns it). HYBRIDNAV_JOBS runs at once (default 2).
# Then: scripts/scaling_table.py runs/scaling   (the markdown tables)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${HYBRIDNAV_BIN:-build/hybridnav}
jobs=${HYBRIDNAV_JOBS:-2}
modes=(kinematic physics)
if [ $# -gt 0 ]; then
  case "$1" in
    kinematic|physics) modes=("$1"); shift ;;
    all) shift ;;
  esac
fi
names=() controllers=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do names+=("$1"); shift; done
[ $# -gt 0 ] && shift
while [ $# -gt 0 ]; do controllers+=("$1"); shift; done
[ ${#names[@]} -gt 0 ] || names=(circle10 circle20 circle50 circle100 swap4 swap10 swap20 swap50 formation10 two_rings30)
[ ${#controllers[@]} -gt 0 ] || controllers=(local product bc orca)
settings() {
  case "$1" in
    local) echo "" ;;
    product) echo "--set controller.barrier=product --set controller.tuning=manual" ;;
    bc) echo "--set controller.type=barrier_certificate --set controller.barrier_certificate.safety_radius_m=0.2" ;;
    orca) echo "--set controller.type=orca" ;;
    *) echo "unknown controller '$1' (local, product, bc, orca)" >&2; exit 2 ;;
  esac
}
list=$(mktemp)
trap 'rm -f "$list"' EXIT
for mode in "${modes[@]}"; do
  for n in "${names[@]}"; do
    [ -f "scenarios/scaling/$n.yaml" ] || { echo "no scenarios/scaling/$n.yaml" >&2; exit 2; }
    for c in "${controllers[@]}"; do
      out="runs/scaling/$mode/$n/$c"
      [ -f "$out/summary.json" ] && [ "${HYBRIDNAV_FORCE:-0}" != 1 ] && continue
      echo "$bin run scenarios/scaling/$n.yaml --mode $mode --out $out --force --set 'snapshots.times_s=[]' $(settings "$c") > /dev/null 2> $out.log || echo 'failed: $out (see $out.log)' >&2" >> "$list"
      mkdir -p "$(dirname "$out")"
    done
  done
done
xargs -d '\n' -P "$jobs" -n 1 bash -c < "$list"
