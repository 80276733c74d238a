#!/usr/bin/env bash
# Submits a Reuleaux job array over a shared folder, and, for an SQLite store, a job that merges
# the tasks' stores into one when they are done (--dependency=afterany: the finished shards are
# merged even when one task failed; run this again to resume the rest).
#   scripts/slurm/submit.sh INPUT DB TASKS [sbatch options…]
# Prints the job ids. Example:
#   scripts/slurm/submit.sh /shared/scans /shared/results.sqlite 64 --partition=cpu --time=04:00:00
set -euo pipefail
input=${1:?INPUT folder}
db=${2:?DB: an SQLite file or a postgresql:// address}
tasks=${3:?TASKS: how many array tasks}
shift 3
here=$(cd "$(dirname "$0")" && pwd)
program=${REULEAUX:-$(command -v reuleaux || true)}
[[ -n "$program" ]] || { echo "submit.sh: set REULEAUX to the program (not on PATH)" >&2; exit 2; }
array=$(sbatch --parsable --array=0-$((tasks - 1)) --export=ALL,INPUT="$input",DB="$db",REULEAUX="$program" "$@" \
  "$here/reuleaux_array.sbatch")
echo "array job $array"
if [[ "$db" != postgres://* && "$db" != postgresql://* ]]; then
  merge=$(sbatch --parsable --dependency=afterany:"$array" --job-name=reuleaux-merge --output=reuleaux-merge-%j.log \
    --export=ALL,REULEAUX="$program" "$@" "$here/merge_shards.sh" "$db" "$tasks")
  echo "merge job $merge"
fi
