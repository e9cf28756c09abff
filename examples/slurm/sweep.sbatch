#!/bin/bash
# One shard of a `sandbox sweep` per task of a Slurm job array.
#
#   sbatch --array=0-$((N - 1)) examples/slurm/sweep.sbatch STUDY.json OUT_DIR N
#
# Task I runs the cases whose id is I mod N into OUT_DIR/results-shard-I-of-N.jsonl. A task that
# was cancelled, timed out or lost its node is rerun with the same command and `--array=I`: the
# shard resumes, keeping every finished case. Relative paths are relative to the directory
# sbatch ran in; STUDY.json, its scenario and OUT_DIR must be on a filesystem every node sees.
# `sandbox` is $SANDBOX, else the one on PATH; it runs on the task's CPUs (--cpus-per-task).
# Join the shards with merge.sh once every task has finished.
#SBATCH --job-name=sandbox-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail

if [ $# -ne 3 ]; then
  echo "usage: sbatch --array=0-<N-1> sweep.sbatch STUDY.json OUT_DIR N" >&2
  exit 2
fi
study="$1"
out="$2"
shards="$3"
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "SLURM_ARRAY_TASK_ID is not set: submit with sbatch --array=0-$((shards - 1))" >&2
  exit 2
fi

srun "${SANDBOX:-sandbox}" sweep "$study" --out "$out" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$shards" --quiet
