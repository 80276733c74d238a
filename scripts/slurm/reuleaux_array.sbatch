#!/usr/bin/env bash
# One task of a Slurm job array: `reuleaux batch` over its shard of a shared folder.
#
#   sbatch --array=0-99 --export=ALL,INPUT=/shared/scans,DB=postgresql://reuleaux@dbhost/parts scripts/slurm/reuleaux_array.sbatch
#   sbatch --array=0-99 --export=ALL,INPUT=/shared/scans,DB=/shared/results.sqlite scripts/slurm/reuleaux_array.sbatch
#
# INPUT  the folder (or file) every task sees at the same path
# DB     a postgresql:// address, which every task writes at once; or an SQLite file name, in
#        which case each task writes its own store beside it (DB with .shard-I.sqlite; SQLite's
#        locking does not hold over network file systems) and scripts/slurm/submit.sh merges them
# REULEAUX the program (default: reuleaux on PATH); BATCH_ARGS more options for batch
#
# A task that is killed (time limit, preemption) and run again resumes: the store skips what it
# holds. Arrays must count from 0, as --shard does.
#SBATCH --job-name=reuleaux
#SBATCH --cpus-per-task=2
#SBATCH --output=reuleaux-%A_%a.log
set -euo pipefail
: "${INPUT:?set INPUT to the folder to analyse}" "${DB:?set DB to a store}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array (sbatch --array=0-N)}" "${SLURM_ARRAY_TASK_COUNT:?}"
program=${REULEAUX:-reuleaux}
target=$DB
if [[ "$DB" != postgres://* && "$DB" != postgresql://* ]]; then
  target="${DB%.sqlite}.shard-${SLURM_ARRAY_TASK_ID}.sqlite"
fi
# shellcheck disable=SC2086  # BATCH_ARGS is a list of options
exec "$program" batch "$INPUT" --db "$target" --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet ${BATCH_ARGS:-}
