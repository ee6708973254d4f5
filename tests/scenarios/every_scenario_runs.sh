#!/usr/bin/env bash
# Every scenario file the project ships (scenarios/**/*.yaml) runs on its own settings in both
# modes for DURATION simulated seconds (default 10): the run completes (status ok, no integration
# failure), and each run stays within PER_RUN wall seconds and all of them within TOTAL.
#   tests/scenarios/every_scenario_runs.sh HYBRIDNAV_BIN [DURATION] [PER_RUN] [TOTAL]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${1:?usage: every_scenario_runs.sh HYBRIDNAV_BIN [DURATION] [PER_RUN] [TOTAL]}
duration=${2:-10}
per_run=${3:-60}
total=${4:-400}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$SECONDS
failures=0
while IFS= read -r file; do
  for mode in kinematic physics; do
    name=$(echo "${file#scenarios/}" | tr '/' '_')-$mode
    t0=$SECONDS
    rc=0
    (cd "$root" && timeout "$per_run" "$bin" run "$file" --mode "$mode" --set "timing.duration_s=$duration" \
      --set 'snapshots.times_s=[]' --quiet --out "$work/$name") > "$work/$name.log" 2>&1 || rc=$?
    took=$((SECONDS - t0))
    status=$(sed -n 's/.*"status": *"\([a-z]*\)".*/\1/p' "$work/$name/summary.json" 2>/dev/null | head -1)
    if [ "$rc" -eq 124 ]; then
      echo "FAIL $file ($mode): more than $per_run s of wall time for $duration simulated s"; failures=$((failures + 1))
    elif [ "$status" != ok ]; then
      echo "FAIL $file ($mode): exit $rc, status '${status:-none}'"; sed -n '1,5p' "$work/$name.log"
      failures=$((failures + 1))
    else
      echo "ok   $file ($mode): ${took} s"
    fi
  done
done < <(cd "$root" && find scenarios -name '*.yaml' | sort)
elapsed=$((SECONDS - start))
echo "every scenario: $elapsed s of wall time in all (budget $total s)"
if [ "$elapsed" -gt "$total" ]; then
  echo "FAIL: over the budget of $total s"; failures=$((failures + 1))
fi
[ "$failures" -eq 0 ]
