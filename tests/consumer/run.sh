#!/usr/bin/env bash
# Installs the build into a temporary prefix, then configures, builds and runs tests/consumer
# against it with find_package(Reuleaux), and compiles a Lie-core program with pkg-config.
#   run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
cmake -S "$source/tests/consumer" -B "$work/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/uses_lie"
"$work/build/uses_io" "$source/meshes/generated/thread.obj" helical
"$work/build/uses_io" "$source/meshes/generated/sphere_noisy.pcd" spherical
# pkg-config: the header-only core (Eigen only).
PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" c++ -std=c++17 "$source/tests/consumer/uses_lie.cpp" -o "$work/uses_lie_pc" \
  $(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs reuleaux)
"$work/uses_lie_pc"
"$work/prefix/bin/reuleaux" --version >/dev/null
echo "installed package: find_package(Reuleaux) and pkg-config both work"
