#!/usr/bin/env bash
# What batch isolation costs: the bundled parts analysed by `reuleaux batch` (in worker processes,
# replaced when one dies) against `reuleaux analyze --json` over the same files in one process, one job each,
# and batch with two jobs; best of three runs each, in one run. Usage: analysis/bench/bench_isolation.sh [DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-meshes}
bin=build/bin/reuleaux
mapfile -t files < <(find "$dir" -type f \( -iname '*.stl' -o -iname '*.obj' -o -iname '*.ply' -o -iname '*.off' -o -iname '*.pcd' -o -iname '*.xyz' \) | sort)
best() {
  local best=1e9
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1 || true
    t1=$(date +%s.%N)
    best=$(python3 -c "print(min($best, $t1 - $t0))")
  done
  echo "$best"
}
in_process=$(best "$bin" analyze --json "${files[@]}")
isolated=$(best "$bin" batch "${files[@]}" --jobs 1 --quiet)
isolated2=$(best "$bin" batch "${files[@]}" --jobs 2 --quiet)
python3 - "$in_process" "$isolated" "$isolated2" "${#files[@]}" <<'PY'
import sys
a, b, c, n = map(float, sys.argv[1:])
print(f"batch isolation on {int(n)} files (best of 3)\n")
print("| run | seconds | files/s | throughput vs in-process |\n|---|---|---|---|")
print(f"| analyze --json, all files in one process | {a:.2f} | {n/a:.1f} | 1.00 |")
print(f"| batch --jobs 1, files in a worker process | {b:.2f} | {n/b:.1f} | {a/b:.2f} |")
print(f"| batch --jobs 2 | {c:.2f} | {n/c:.1f} | {a/c:.2f} |")
PY
