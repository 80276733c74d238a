#!/usr/bin/env bash
# Merges the per-task SQLite stores of a job array (DB.shard-I.sqlite) into DB.
#   scripts/slurm/merge_shards.sh DB TASKS
# A shard store that is missing (its task never started) is named and skipped; the exit status is
# then 1, so that the merge job shows as failed and the array can be run again for it.
set -euo pipefail
db=${1:?DB}
tasks=${2:?TASKS}
program=${REULEAUX:-reuleaux}
shards=()
missing=0
for ((i = 0; i < tasks; i++)); do
  s="${db%.sqlite}.shard-$i.sqlite"
  if [[ -f "$s" ]]; then shards+=("$s"); else echo "merge_shards: $s is missing" >&2; missing=1; fi
done
((${#shards[@]})) && "$program" merge "$db" "${shards[@]}"
exit "$missing"
