#!/usr/bin/env bash
# The Python package installed both documented ways, offline, from a copy of
# the sources: cmake --install into a prefix, and pip install
# --no-build-isolation in a venv made with --system-site-packages. Each install
# is imported from a neutral folder and must give the CLI's grasps on osd_learn33.
# Usage: check_python_package.sh SOURCE_DIR GEOGRASP_CLI PYTHON
set -euo pipefail
src=$1 cli=$2 python=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
jobs=$(nproc)
mkdir "$tmp/src"
cp -r "$src/CMakeLists.txt" "$src/setup.py" "$src/pyproject.toml" "$src/README.md" "$src/LICENSE" "$src/cmake" \
  "$src/lib" "$src/python" "$tmp/src/"
sample="$src/data/samples/real/osd_learn33.pcd"
"$cli" grasp "$sample" -q --set output.timings=false -o "$tmp/cli.json"
cat >"$tmp/check.py" <<'PY'
import json, sys, geograsp
s = geograsp.Settings(); s["output.timings"] = False
doc = geograsp.compute_grasps(geograsp.read_cloud(sys.argv[1]), settings=s).to_dict()
cli = json.load(open(sys.argv[2]))
assert doc["objects"] == cli["objects"], "the objects differ from the CLI document"
print(sys.argv[3] + ": geograsp", geograsp.__version__, "from", geograsp.__file__.rsplit("/", 2)[0], "gives the CLI grasps:",
      len(doc["objects"]), "objects")
PY
# 1. cmake --install with a prefix (and PYTHONPATH to its package folder).
cmake -S "$tmp/src" -B "$tmp/cmake" -DCMAKE_BUILD_TYPE=Release -DGEOGRASP_PYTHON=ON -DGEOGRASP_BUILD_APPS=OFF \
  -DGEOGRASP_BUILD_TESTS=OFF -DPython_EXECUTABLE="$python" -DCMAKE_INSTALL_PREFIX="$tmp/prefix" >"$tmp/cmake.log"
cmake --build "$tmp/cmake" -j "$jobs" >>"$tmp/cmake.log"
cmake --install "$tmp/cmake" >>"$tmp/cmake.log"
site=$(find "$tmp/prefix" -name dist-packages -type d | head -1)
test -f "$site/geograsp/__init__.py" && test -f "$site/geograsp/__init__.pyi"
(cd "$tmp" && PYTHONPATH="$site" "$python" "$tmp/check.py" "$sample" "$tmp/cli.json" "cmake --install")
# 2. pip in a venv that sees Debian's numpy; no package index is used. It reuses
# the build folder above (GEOGRASP_BUILD_DIR), so the module is not compiled twice.
"$python" -m venv --system-site-packages "$tmp/venv"
GEOGRASP_BUILD_DIR="$tmp/cmake" "$tmp/venv/bin/python" -m pip install --no-build-isolation --no-index --no-deps -q "$tmp/src" >"$tmp/pip.log" 2>&1 ||
  { cat "$tmp/pip.log" >&2; exit 1; }
(cd "$tmp" && "$tmp/venv/bin/python" "$tmp/check.py" "$sample" "$tmp/cli.json" "pip install")
