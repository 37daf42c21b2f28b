#!/usr/bin/env bash
# The library as a package, end to end, static and shared: configure the
# project with the library alone (no CLI11, spdlog or cairo needed), build,
# install into a temporary prefix; build examples/cpp against it with
# find_package(geograsp) (grasp_one, and grasp_pcl with PCL's reader and
# <geograsp/pcl.hpp>) and, with pkg-config, by hand; run them on a sample and
# compare their output with the CLI's. With PYTHON (the static build only):
# the Python package too, imported from the prefix, and installed with pip
# --no-build-isolation into a venv made with --system-site-packages, from a
# copy of the sources, reusing the same build folder.
# Usage: check_install.sh SOURCE_DIR GEOGRASP_CLI [PYTHON]
set -euo pipefail
src=$1 cli=$2 python=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
jobs=$(nproc)
sample="$src/data/samples/real/osd_learn33.pcd"
"$cli" grasp "$sample" -q -o "$tmp/cli.json"

check() {  # check KIND (static or shared) [PYTHON]
  local kind=$1 py=${2:-} shared=OFF
  [ "$kind" = shared ] && shared=ON
  local b="$tmp/$kind" prefix="$tmp/$kind/prefix" pyflags=() source="$src"
  if [ -n "$py" ]; then
    # From a copy of the library's sources: pip builds in its source folder,
    # and reuses this build folder, which must have been made from the same.
    pyflags=(-DGEOGRASP_PYTHON=ON -DPython_EXECUTABLE="$py")
    source="$tmp/src"
    mkdir "$source"
    cp -r "$src/CMakeLists.txt" "$src/setup.py" "$src/pyproject.toml" "$src/README.md" "$src/LICENSE" "$src/cmake" \
      "$src/lib" "$src/python" "$source/"
  fi
  cmake -S "$source" -B "$b/build" -DCMAKE_BUILD_TYPE=Release -DGEOGRASP_BUILD_APPS=OFF -DGEOGRASP_BUILD_TESTS=OFF \
    -DGEOGRASP_INSTALL=ON -DBUILD_SHARED_LIBS=$shared -DCMAKE_INSTALL_PREFIX="$prefix" "${pyflags[@]}" >"$b.configure.log"
  # The library alone must not have looked for the apps' packages.
  if grep -q -E "^(CLI11_DIR|spdlog_DIR|CAIRO_[A-Z_]*):" "$b/build/CMakeCache.txt"; then
    echo "the library-only configuration looked for CLI11, spdlog or cairo" >&2
    exit 1
  fi
  cmake --build "$b/build" -j "$jobs" >"$b.build.log"
  cmake --install "$b/build" >"$b.install.log"
  test -f "$prefix/lib/cmake/geograsp/geograsp-config.cmake"
  test -f "$prefix/include/geograsp/geograsp.hpp"
  test -f "$prefix/include/geograsp/pcl.hpp"
  # Only the public headers: no stage, generator or scorer header.
  for internal in table.hpp ranking.hpp truth.hpp render.hpp synth; do
    test ! -e "$prefix/include/geograsp/$internal"
  done
  if [ "$kind" = static ]; then
    # Position independent: a shared object can take the archives whole.
    echo 'int geograsp_probe() { return 0; }' >"$b/probe.cpp"
    g++ -shared -fPIC -o "$b/probe.so" "$b/probe.cpp" -Wl,--whole-archive "$prefix/lib/libgeograsp_io.a" \
      "$prefix/lib/libgeograsp_core.a" -Wl,--no-whole-archive -llzf
  else
    test -f "$prefix/lib/libgeograsp_core.so" && test -f "$prefix/lib/libgeograsp_io.so"
  fi

  cmake -S "$src/examples/cpp" -B "$b/example" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
    >"$b.example-configure.log"
  cmake --build "$b/example" -j "$jobs" >"$b.example-build.log"
  # shellcheck disable=SC2046
  g++ -O2 -o "$b/grasp_one_pc" "$src/examples/cpp/grasp_one.cpp" \
    $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs geograsp)

  export LD_LIBRARY_PATH="$prefix/lib"
  "$b/example/grasp_one" "$sample" >"$b/cmake.txt"
  "$b/grasp_one_pc" "$sample" >"$b/pc.txt"
  cmp "$b/cmake.txt" "$b/pc.txt"
  "$b/example/grasp_pcl" "$sample" >"$b/pcl.txt" 2>"$b/pcl.err"
  cmp "$b/cmake.txt" "$b/pcl.txt"
  grep -q -E "^[1-9][0-9]* table points$" "$b/pcl.err"
  unset LD_LIBRARY_PATH
  # The same objects, statuses, widths and contacts as the CLI's JSON.
  python3 - "$kind" "$b/cmake.txt" "$tmp/cli.json" <<'PY'
import json, re, sys
lines = open(sys.argv[2]).read().splitlines()
doc = json.load(open(sys.argv[3]))
assert len(lines) == len(doc["objects"]) > 0, (lines, len(doc["objects"]))
for line, o in zip(lines, doc["objects"]):
    assert line.startswith("object %d: %s" % (o["id"], o["status"])), (line, o["status"])
    if o["grasps"]:
        width = float(re.search(r"width ([0-9.]+) m", line).group(1))
        assert abs(width - o["grasps"][0]["width_m"]) < 1e-3, (width, o["grasps"][0]["width_m"])
        printed = [float(v) for v in re.findall(r"-?[0-9]+\.[0-9]+", line.split("contacts", 1)[1])]
        expected = [v for c in o["grasps"][0]["contacts"] for v in c]
        assert len(printed) == 6 and max(abs(a - b) for a, b in zip(printed, expected)) < 1e-3, (printed, expected)
print("installed package (%s): find_package (plain and PCL) and pkg-config builds agree with the CLI on %d objects"
      % (sys.argv[1], len(lines)))
PY
  [ -n "$py" ] || return 0
  # The Python package: from the prefix, then with pip.
  "$cli" grasp "$sample" -q --set output.timings=false -o "$tmp/cli-quiet.json"
  cat >"$tmp/check.py" <<'PY'
import json, sys, geograsp
s = geograsp.Settings(); s["output.timings"] = False
doc = geograsp.compute_grasps(geograsp.read_cloud(sys.argv[1]), settings=s).to_dict()
def same(a, b):  # numbers within 1e-5: the CLI may be another build (the sanitizers'), rounding a last digit apart
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(a, (int, float)) and isinstance(b, (int, float)) and abs(a - b) <= 1e-5
    return a == b
assert same(doc["objects"], json.load(open(sys.argv[2]))["objects"]), "the objects differ from the CLI document"
print(sys.argv[3] + ": geograsp", geograsp.__version__, "from", geograsp.__file__.rsplit("/", 2)[0],
      "gives the CLI grasps:", len(doc["objects"]), "objects")
PY
  local site
  site=$(find "$prefix" -name dist-packages -type d | head -1)
  test -f "$site/geograsp/__init__.py" && test -f "$site/geograsp/__init__.pyi"
  (cd "$tmp" && PYTHONPATH="$site" "$py" "$tmp/check.py" "$sample" "$tmp/cli-quiet.json" "cmake --install")
  "$py" -m venv --system-site-packages "$tmp/venv"
  GEOGRASP_BUILD_DIR="$b/build" "$tmp/venv/bin/python" -m pip install --no-build-isolation --no-index --no-deps -q \
    "$tmp/src" >"$tmp/pip.log" 2>&1 || { cat "$tmp/pip.log" >&2; exit 1; }
  (cd "$tmp" && "$tmp/venv/bin/python" "$tmp/check.py" "$sample" "$tmp/cli-quiet.json" "pip install")
}

check static "$python"
# GEOGRASP_INSTALL_SHARED=0 (the sanitizer suite of ./scripts/test.sh, for CI's time) skips the shared
# build; the Release suite (GEOGRASP_TEST_RELEASE=1 ./scripts/test.sh, or ctest in build/) runs it.
if [ "${GEOGRASP_INSTALL_SHARED:-1}" != 0 ]; then
  check shared
else
  echo "shared build skipped (GEOGRASP_INSTALL_SHARED=0)"
fi
