#!/usr/bin/env bash
# A hybridnav robustness campaign as a Slurm job array: task i runs shard i/SHARDS into
# $OUT/shard-i (docs/campaigns.md). From the repository root, after building into build/:
#
#   jid=$(sbatch --parsable scripts/sweep.sbatch)
#   sbatch --dependency=afterok:$jid --wrap "build/hybridnav merge campaigns/noise-friction/shard-* --out campaigns/noise-friction/merged"
#
# A task that was killed (time limit, preemption) keeps its finished runs; resubmit just that task,
# e.g. `sbatch --array=3 scripts/sweep.sbatch`: it resumes (the shard is 3/SHARDS whatever the array).
# Options after the script name are added to the sweep: `sbatch scripts/sweep.sbatch --mode kinematic`.
# HYBRIDNAV, SCENARIO and OUT can be set in the environment (sbatch exports it).
#
#SBATCH --job-name=hybridnav-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail

SHARDS=8  # must match --array=0-(SHARDS-1) above
HYBRIDNAV="${HYBRIDNAV:-build/hybridnav}"
SCENARIO="${SCENARIO:-scenarios/paper/experiment2.yaml}"
OUT="${OUT:-campaigns/noise-friction}"

cd "${SLURM_SUBMIT_DIR:-.}"
if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  echo "sweep.sbatch: SLURM_ARRAY_TASK_ID is not set: submit with sbatch (it is a job array)" >&2
  exit 2
fi
if (( SLURM_ARRAY_TASK_ID < 0 || SLURM_ARRAY_TASK_ID >= SHARDS )); then
  echo "sweep.sbatch: array task ${SLURM_ARRAY_TASK_ID} is outside 0..$((SHARDS - 1)) (SHARDS=${SHARDS})" >&2
  exit 2
fi

# exec: the sweep gets Slurm's SIGTERM itself, keeps its finished runs and exits.
exec "$HYBRIDNAV" sweep "$SCENARIO" \
  --set noise.pose_sigma_m=0,0.005,0.01,0.02 \
  --set ground.wheel_friction=1,0.5,0.2 \
  --runs 20 --seed 2023 --mode physics \
  --perturb-poses 0.01 --perturb-heading 0.05 \
  --time-limit 900 \
  -j "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
  --out "${OUT}/shard-${SLURM_ARRAY_TASK_ID}" \
  "$@"
