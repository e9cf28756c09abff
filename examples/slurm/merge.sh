#!/bin/bash
# Join the shards written by sweep.sbatch into one results file, tables and plots.
#
#   sbatch --dependency=afterok:<array job id> examples/slurm/merge.sh STUDY.json SHARD_DIR OUT N
#   bash examples/slurm/merge.sh STUDY.json SHARD_DIR OUT N     (by hand, once the array is done)
#
# Reads SHARD_DIR/results-shard-{0..N-1}-of-N.jsonl; `sandbox merge` fails if a shard file is
# missing, reports cases no shard holds, and refuses two different records for one case.
#SBATCH --job-name=sandbox-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
set -euo pipefail

if [ $# -ne 4 ]; then
  echo "usage: merge.sh STUDY.json SHARD_DIR OUT N" >&2
  exit 2
fi
study="$1"
shard_dir="$2"
out="$3"
shards="$4"

files=()
for ((i = 0; i < shards; i++)); do
  files+=("$shard_dir/results-shard-$i-of-$shards.jsonl")
done
"${SANDBOX:-sandbox}" merge --study "$study" --out "$out" "${files[@]}"
