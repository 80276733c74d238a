#!/usr/bin/env bash
# Installs the Debian 12 packages Reuleaux needs, only those that are missing,
# without questions. Runs `apt-get update` at most once, and only when something is missing.
# Uses sudo when not root. `--test` adds what only the tests use (chromium, to open the HTML
# reports in a real browser; pytest and scipy for the Python package, pip, venv, setuptools and
# wheel for its wheel; a PostgreSQL server for the
# store's tests; clang-format, which checks that the code keeps the root .clang-format); `--cluster` what scripts/slurm_smoke.sh runs (Slurm, munge, PostgreSQL); `--bench` adds the peers that only the benchmarks use (DART, Open3D);
# `--fuzz` adds clang and its libFuzzer runtime for scripts/fuzz.sh.
set -euo pipefail

packages=(
  g++ cmake make ninja-build git pkg-config python3
  libeigen3-dev libcgal-dev libassimp-dev libpcl-dev coinor-libipopt-dev catch2
  nlohmann-json3-dev libcli11-dev libnanoflann-dev pybind11-dev python3-dev python3-numpy libsqlite3-dev libpq-dev
  liborocos-kdl-dev liburdfdom-dev
  libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-modeling-data-dev libocct-foundation-dev
)
case "${1:-}" in
  --test) packages+=(chromium python3-pytest python3-scipy postgresql clang-format python3-pip python3-venv python3-setuptools python3-wheel) ;;
  --bench) packages+=(libdart-dev libdart-external-ikfast-dev python3-open3d) ;;  # DART; Open3D for analysis/peers/mosd_open3d.py
  --fuzz) packages+=(clang libclang-rt-14-dev) ;;  # libFuzzer and the sanitizers' runtimes
  --cluster) packages+=(slurm-wlm munge postgresql) ;;  # scripts/slurm_smoke.sh: a one-node Slurm and a PostgreSQL server
esac

missing=()
for p in "${packages[@]}"; do
  # dpkg-query prints "install ok installed" only for a fully installed package.
  if [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

sudo_cmd=()
if [[ "$(id -u)" != 0 ]]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "reuleaux setup: these packages are missing and installing them needs root or sudo: ${missing[*]}" >&2
    exit 1
  fi
  sudo_cmd=(sudo)
fi

echo "reuleaux setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
