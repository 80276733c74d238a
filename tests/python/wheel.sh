#!/usr/bin/env bash
# `pip wheel .` builds a wheel that a fresh virtual environment installs and imports, with its
# type stubs (issue #38). The wheel reuses the configured build (REULEAUX_BUILD_DIR), so the C++
# is not built a second time; the package's sources are copied first, so that setuptools' own
# build folders stay out of the tree.
#   wheel.sh PYTHON BUILD_DIR SOURCE_DIR
set -euo pipefail
python=$1 build=$2 source=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/src"
cp -r "$source/setup.py" "$source/pyproject.toml" "$source/README.md" "$source/python" "$work/src/"
(cd "$work/src" && REULEAUX_BUILD_DIR="$build" "$python" -m pip wheel -q --no-build-isolation --no-deps --no-index -w "$work/dist" .)
"$python" -m venv --system-site-packages "$work/venv"  # numpy from the system (python3-numpy)
"$work/venv/bin/python" -m pip install -q --no-deps --no-index "$work"/dist/reuleaux-*.whl
cd "$work"
"$work/venv/bin/python" - <<'PY'
import os, numpy as np, reuleaux
here = os.path.dirname(reuleaux.__file__)
assert "/venv/" in here, here
assert os.path.exists(os.path.join(here, "__init__.pyi")) and os.path.exists(os.path.join(here, "py.typed"))
# A barrel about z, radius 1.5 + z²/2 for z in [-1, 1], sampled here with its exact normals
# (cos θ, sin θ, −dr/dz): its symmetry is the rotation about z.
t = np.tile(np.linspace(0, 2 * np.pi, 300, endpoint=False), 30)
z = np.repeat(np.linspace(-1, 1, 30), 300)
r = 1.5 + 0.5 * z * z
p = np.c_[r * np.cos(t), r * np.sin(t), z]
n = np.c_[np.cos(t), np.sin(t), -z]
n /= np.linalg.norm(n, axis=1)[:, None]
r = reuleaux.analyze_points(p, n)
assert r["symmetry"]["class"] == "revolute", r["symmetry"]["class"]
assert abs(abs(r.symmetry.axis.direction[2]) - 1) < 1e-6
print("wheel", reuleaux.__version__, "installs and imports in a fresh venv")
PY
