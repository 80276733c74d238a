#!/usr/bin/env bash
# Builds the libFuzzer targets (one per format reader) with clang, ASan and UBSan into build-fuzz/
# and runs each for SECONDS (default 60) or for N executions, seeded from tests/fuzz/seeds/ (small
# files of every encoding) and the small files of meshes/ and tests/data. A finding is minimised and
# copied to tests/data/crashers/fuzz-<format>-<hash>.<ext>, where the test suite runs it through
# `analyze` and `batch` from then on.
#   scripts/fuzz.sh [SECONDS | --runs N] [FORMAT…]     FORMAT: stl ply off obj pcd text_points
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time="${1:-60}")
if [[ "${1:-}" == "--runs" ]]; then
  limit=(-runs="$2")
  shift
fi
shift || true
formats=("$@")
((${#formats[@]})) || formats=(stl ply off obj pcd text_points)
bash scripts/setup.sh --fuzz
if [[ ! -f build-fuzz/CMakeCache.txt ]]; then
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DREULEAUX_FUZZ=ON >/dev/null
fi
cmake --build build-fuzz --parallel "$(nproc)"
declare -A ext=([stl]=stl [ply]=ply [off]=off [obj]=obj [pcd]=pcd [text_points]="xyz pwn txt")
status=0
for f in "${formats[@]}"; do
  corpus=build-fuzz/corpus/$f
  mkdir -p "$corpus" build-fuzz/findings/$f
  cp tests/fuzz/seeds/"$f"/* "$corpus"/
  for e in ${ext[$f]}; do
    find meshes tests/data -type f -iname "*.$e" -size -8k -exec cp {} "$corpus"/ \; 2>/dev/null || true
  done
  echo "fuzz_$f: ${limit[*]}" >&2
  if ! build-fuzz/bin/fuzz_$f "$corpus" "${limit[@]}" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix=build-fuzz/findings/$f/ -print_final_stats=1 2> build-fuzz/fuzz_$f.log; then
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" build-fuzz/fuzz_$f.log | tail -2 >&2 || true
  for crash in build-fuzz/findings/$f/*; do
    [[ -f $crash ]] || continue
    build-fuzz/bin/fuzz_$f -minimize_crash=1 -max_total_time=30 -exact_artifact_path="$crash.min" "$crash" >/dev/null 2>&1 || true
    src=$crash; [[ -f $crash.min ]] && src=$crash.min
    first=(${ext[$f]})
    cp "$src" "tests/data/crashers/fuzz-$f-$(sha1sum "$src" | cut -c1-10).${first[0]}"
    echo "finding: $crash (copied to tests/data/crashers)" >&2
  done
done
exit $status
