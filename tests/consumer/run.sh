#!/usr/bin/env bash
# Installs the build into a temporary prefix, then configures, builds and runs tests/consumer
# against it with find_package(Reuleaux), and compiles a Lie-core program with pkg-config.
# With a Python (third argument), the installed Python package is imported from the prefix too.
#   run.sh BUILD_DIR SOURCE_DIR [PYTHON]
set -euo pipefail
build=$1 source=$2 python=${3:-}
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
if [[ -n $python && -f "$build/python/reuleaux/__init__.py" ]]; then
  # The package where cmake --install put it, imported from there alone (no build tree on the path).
  site=$(dirname "$(find "$work/prefix" -path '*site-packages/reuleaux/__init__.py' | head -1)")
  [[ -f $site/py.typed && -f $site/__init__.pyi ]] || { echo "the installed Python package lacks its stubs: $site"; exit 1; }
  (cd "$work" && PYTHONPATH=$(dirname "$site") "$python" -c "
import numpy as np, reuleaux
assert reuleaux.__file__.startswith('$work/prefix'), reuleaux.__file__
t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
z = np.repeat(np.linspace(0, 1, 20), 400)
p = np.c_[np.tile(np.cos(t), 20), np.tile(np.sin(t), 20), z]
assert reuleaux.analyze_points(p, np.c_[p[:, :2], 0 * z])['symmetry']['class'] == 'cylindrical'
")
  echo "installed Python package imports from the prefix"
fi
echo "installed package: find_package(Reuleaux) and pkg-config both work"
