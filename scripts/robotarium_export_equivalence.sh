#!/bin/sh
# The whole runs of the export's equivalence test (docs/robotarium.md, "Export"): Examples 2-3,
# Experiments 1-3 and scenarios/baselines/*.yaml, each with every controller type the export has
# (hybrid, barrier_certificate, orca; the scenario as written first), plus the local barrier and the
# barrier certificates' robotarium pipelines with obstacles: exported, run in rps (MPLBACKEND=Agg,
# no real-time wait, from the exported initial poses) and compared with `hybridnav run --mode
# kinematic` under the Robotarium integration, pose for pose bit for bit (within 1e-6 m and the
# jumps of k at the same iterations where numpy's own AVX-512 sin/cos/arctan2 are kept in rps:
# CHECK_ARGS=--numpy-simd, see tests/python/robotarium_export_check.py); then Experiments 1-3 as
# the Robotarium runs them (rps's initialization drive first) for rps's error counts. One JSON line
# per case; exits 1 when a case differs. About 8 minutes of wall time. Usage, from the repository:
#   [CHECK_ARGS=--numpy-simd] scripts/robotarium_export_equivalence.sh [build/hybridnav]
set -eu
BIN=${1:-build/hybridnav}
export HYBRIDNAV_BINARY="$BIN" MPLBACKEND=Agg
CHECK="/usr/bin/python3 tests/python/robotarium_export_check.py ${CHECK_ARGS:-}"
P=scenarios/paper
B=scenarios/baselines
HYBRID="$P/example2.yaml $P/example3.yaml $P/experiment1.yaml $P/experiment2.yaml $P/experiment3.yaml \
  $B/ellipse4.yaml $B/formation_disc.yaml $B/swap8.yaml"
status=0
$CHECK $HYBRID $B/swap4.yaml || status=1
$CHECK --set controller.type=hybrid $B/swap4.yaml || status=1
$CHECK --set controller.type=barrier_certificate $HYBRID || status=1
$CHECK --set controller.type=orca $HYBRID $B/swap4.yaml || status=1
$CHECK --set controller.barrier=local $P/experiment2.yaml $P/experiment3.yaml || status=1
$CHECK --set controller.type=barrier_certificate --set controller.barrier_certificate.pipeline=robotarium \
  $P/experiment2.yaml $P/experiment3.yaml || status=1
$CHECK --set controller.type=barrier_certificate --set controller.barrier_certificate.pipeline=robotarium_unicycle \
  $P/experiment2.yaml $P/experiment3.yaml || status=1
$CHECK --initialize $P/experiment1.yaml $P/experiment2.yaml $P/experiment3.yaml || status=1
exit $status
