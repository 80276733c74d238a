#!/usr/bin/env bash
# Configures and builds Reuleaux into ./build (Release), using both cores. Extra arguments are
# passed to `cmake --build` (e.g. `--target reuleaux`).
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [[ ! -f build/CMakeCache.txt ]]; then
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build build --parallel "$(nproc)" "$@"
