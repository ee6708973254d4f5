#!/bin/sh
# The whole runs of the export's equivalence test (docs/robotarium.md, "Export"): every exportable
# case exported, run in rps (MPLBACKEND=Agg, no real-time wait, from the exported initial poses)
# and compared with `hybridnav run --mode kinematic` under the Robotarium integration, pose for
# pose within 1e-6 m and the jumps of k at the same iterations; then Experiments 1-3 as the
# Robotarium runs them (rps's initialization drive first) for rps's error counts. One JSON line
# per case; exits 1 when a case differs. About 4 minutes of CPU. Usage, from the repository:
#   scripts/robotarium_export_equivalence.sh [build/hybridnav]
set -eu
BIN=${1:-build/hybridnav}
export HYBRIDNAV_BINARY="$BIN" MPLBACKEND=Agg
CHECK="/usr/bin/python3 tests/python/robotarium_export_check.py"
status=0
$CHECK scenarios/paper/example2.yaml scenarios/paper/example3.yaml scenarios/paper/experiment1.yaml \
  scenarios/paper/experiment2.yaml scenarios/paper/experiment3.yaml scenarios/baselines/ellipse4.yaml \
  scenarios/baselines/formation_disc.yaml scenarios/baselines/swap8.yaml scenarios/baselines/swap4.yaml || status=1
$CHECK --initialize scenarios/paper/experiment1.yaml scenarios/paper/experiment2.yaml scenarios/paper/experiment3.yaml || status=1
exit $status
