#!/usr/bin/env bash
# Batch throughput (issue #19): parts per second of `reuleaux batch` with 1 and 2 jobs, on the
# bundled meshes/ and on 57 generated 40 000-point noisy scans without normals (1 % noise,
# binary PLY, written by reuleaux_make_samples --scans into a temporary folder).
#   bash analysis/bench/bench_batch.sh [build/bin]
set -euo pipefail
bin=${1:-build/bin}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/reuleaux_make_samples" --scans "$work/scans" 57 40000 >/dev/null
echo "| folder | files | jobs | seconds | parts / s | speed-up |"
echo "|---|---|---|---|---|---|"
for dir in meshes "$work/scans"; do
  
  one=
  for jobs in 1 2; do
    start=$(date +%s.%N)
    rm -f "$work/out.jsonl"
    "$bin/reuleaux" batch "$dir" --jobs "$jobs" --out "$work/out.jsonl" >/dev/null 2>&1 || true
    end=$(date +%s.%N)
    rows=$(wc -l <"$work/out.jsonl")
    secs=$(echo "$end - $start" | bc -l)
    [ -z "$one" ] && one=$secs
    label=$dir
    [ "$dir" != meshes ] && label="57 scans of 40 000 points"
    printf "| %s | %s | %s | %.2f | %.1f | %.2f× |\n" "$label" "$rows" "$jobs" "$secs" "$(echo "$rows / $secs" | bc -l)" "$(echo "$one / $secs" | bc -l)"
  done
done
