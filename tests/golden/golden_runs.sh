#!/usr/bin/env bash
# Golden digests: the SHA-256 of trajectory.csv of three short runs, committed in
# tests/golden/digests.txt, so that any change of results between commits is seen (ctest
# golden.trajectory_digests) and explained in the commit that changes it.
#   tests/golden/golden_runs.sh HYBRIDNAV_BIN            compare with digests.txt (exit 1 on a change)
#   tests/golden/golden_runs.sh HYBRIDNAV_BIN --update   rewrite digests.txt (say why in the commit)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${1:?usage: golden_runs.sh HYBRIDNAV_BIN [--update]}
update=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# name | arguments after `run SCENARIO`
runs=(
  "kinematic-example2|scenarios/paper/example2.yaml --mode kinematic --set timing.duration_s=20"
  "physics-experiment2|scenarios/paper/experiment2.yaml --set timing.duration_s=20"
  "physics-experiment3-noise|scenarios/paper/experiment3.yaml --set timing.duration_s=10 --set noise.pose_sigma_m=0.005 --set noise.heading_sigma_rad=0.02 --set noise.wheel_radius_sigma=0.02 --set seed=7"
)
out=""
for r in "${runs[@]}"; do
  name=${r%%|*}
  # shellcheck disable=SC2086
  (cd "$root" && "$bin" run ${r#*|} --set 'snapshots.times_s=[]' --quiet --out "$work/$name") ||
    { echo "golden: the run $name failed" >&2; exit 1; }
  out+="$(sha256sum "$work/$name/trajectory.csv" | cut -d' ' -f1)  $name"$'\n'
done
if [ "$update" = "--update" ]; then
  printf '%s' "$out" > "$here/digests.txt"
  echo "golden: wrote $here/digests.txt"
  exit 0
fi
if ! diff <(printf '%s' "$out") "$here/digests.txt"; then
  echo "golden: trajectory.csv changed (above: new < > committed). If the change is intended, run" >&2
  echo "  tests/golden/golden_runs.sh build/hybridnav --update  and say why in the commit." >&2
  exit 1
fi
echo "golden: 3 trajectory digests unchanged"
