#!/usr/bin/env bash
# Regenerates the evaluation report: analysis/out/report.md (+ SVG plots), the bundled and
# third-party parts against their labels, and the benchmarks, in one run.
#   bash analysis/evaluate/evaluate.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --bench
bash scripts/build.sh --target reuleaux reuleaux_evaluate reuleaux_bench_lie reuleaux_bench_engine reuleaux_bench_load reuleaux_bench_kinematics reuleaux_bench_grasp \
  reuleaux_evaluate_visibility reuleaux_evaluate_real reuleaux_bench_scan reuleaux_make_samples _reuleaux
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
  echo
  echo "## Visibility from viewpoints (issue #17)"
  echo
  build/bin/reuleaux_evaluate_visibility | sed 's/^## /### /'
  echo
  echo "## Real third-party parts beside a plain slippage script (issue #18)"
  echo
  build/bin/reuleaux_evaluate_real
  echo
  echo "## A 200 000-point scan against PCL's normals, one core each (issue #19)"
  echo
  build/bin/reuleaux_bench_scan
  echo
  echo "## Batch throughput, 1 and 2 jobs (issue #19): \`bash analysis/bench/bench_batch.sh\`"
  echo
  bash analysis/bench/bench_batch.sh build/bin
  echo
  echo "## The Python binding's per-call overhead (issue #21): \`analysis/bench/bench_python.py\`"
  echo
  PYTHONPATH=build/python /usr/bin/python3 analysis/bench/bench_python.py
  echo
  echo "## The results store under concurrent writers (issue #22): \`reuleaux_bench_store\`"
  echo
  # PostgreSQL beside SQLite when a server can be started here (scripts/setup.sh --test).
  pg_dir=$(mktemp -d /tmp/reuleaux_bench_pg.XXXXXX)
  if pg_uri=$(bash scripts/pg_throwaway.sh start "$pg_dir" 2>/dev/null); then
    build/bin/reuleaux_bench_store --postgres "$pg_uri"
    bash scripts/pg_throwaway.sh stop "$pg_dir"
  else
    build/bin/reuleaux_bench_store
  fi
  rm -rf "$pg_dir"
} >> "$out/report.md"
echo "wrote $out/report.md"
