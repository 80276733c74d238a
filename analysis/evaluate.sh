#!/usr/bin/env bash
# Regenerates the evaluation report: analysis/out/report.md (+ SVG plots), the bundled and
# third-party parts against their labels, and the benchmarks, in one run.
#   bash analysis/evaluate.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --bench
bash scripts/build.sh --target reuleaux reuleaux_evaluate reuleaux_bench_lie reuleaux_bench_engine reuleaux_bench_load reuleaux_bench_kinematics reuleaux_bench_grasp
out=analysis/out
mkdir -p "$out"
build/bin/reuleaux_evaluate "$out" "$@" > /dev/null
{
  echo
  echo "## Bundled and third-party parts against meshes/labels.json"
  echo
  echo '```'
  build/bin/reuleaux batch meshes --labels meshes/labels.json --out "$out/meshes.jsonl" --quiet 2>&1 || true
  echo '```'
  echo
  echo "## Benchmarks (same run; ratios matter, absolute times on shared machines are noise)"
  echo
  build/bin/reuleaux_bench_lie 1000000
  echo
  build/bin/reuleaux_bench_engine
  echo
  build/bin/reuleaux_bench_load "$out"
  echo
  build/bin/reuleaux_bench_kinematics 10000
  echo
  build/bin/reuleaux_bench_grasp meshes
} >> "$out/report.md"
echo "wrote $out/report.md"
