#!/usr/bin/env bash
# Installs what is missing, builds, and analyses every bundled part in meshes/, comparing the
# results with meshes/labels.json. The README's first command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh --target reuleaux _reuleaux
mkdir -p build/results
build/bin/reuleaux batch meshes --patches --labels meshes/labels.json \
  --out build/results/meshes.jsonl --csv build/results/meshes.csv
echo "results: build/results/meshes.jsonl (one JSON object per file), build/results/meshes.csv"
