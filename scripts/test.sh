#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test. The README's second command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
bash scripts/build.sh --target reuleaux_tests reuleaux _reuleaux reuleaux_examples
ctest --test-dir build --output-on-failure --timeout 900 -j "$(nproc)"
