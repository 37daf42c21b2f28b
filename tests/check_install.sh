#!/usr/bin/env bash
# The library as a package, end to end: configure the project with the library
# alone (no CLI11, spdlog or cairo needed), build, install into a temporary
# prefix; build examples/cpp against it with find_package(geograsp) (grasp_one,
# and grasp_pcl with PCL's reader and <geograsp/pcl.hpp>) and, with pkg-config,
# by hand; run them on a sample and compare their output with the CLI's. Usage: check_install.sh SOURCE_DIR GEOGRASP_CLI
set -euo pipefail
src=$1 cli=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
jobs=$(nproc)
cmake -S "$src" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release -DGEOGRASP_BUILD_APPS=OFF -DGEOGRASP_BUILD_TESTS=OFF \
  -DGEOGRASP_INSTALL=ON -DCMAKE_INSTALL_PREFIX="$tmp/prefix" >"$tmp/configure.log"
# The library alone must not have looked for the apps' packages.
if grep -q -E "^(CLI11_DIR|spdlog_DIR|CAIRO_[A-Z_]*):" "$tmp/build/CMakeCache.txt"; then
  echo "the library-only configuration looked for CLI11, spdlog or cairo" >&2
  exit 1
fi
cmake --build "$tmp/build" -j "$jobs" >"$tmp/build.log"
cmake --install "$tmp/build" >"$tmp/install.log"
test -f "$tmp/prefix/lib/cmake/geograsp/geograsp-config.cmake"
test -f "$tmp/prefix/include/geograsp/geograsp.hpp"
test -f "$tmp/prefix/include/geograsp/pcl.hpp"
test ! -e "$tmp/prefix/include/geograsp/synth"
# Position independent: a shared object can take the archive whole.
echo 'int geograsp_probe() { return 0; }' >"$tmp/probe.cpp"
g++ -shared -fPIC -o "$tmp/probe.so" "$tmp/probe.cpp" -Wl,--whole-archive "$tmp/prefix/lib/libgeograsp.a" \
  -Wl,--no-whole-archive -llzf

cmake -S "$src/examples/cpp" -B "$tmp/example" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  >"$tmp/example-configure.log"
cmake --build "$tmp/example" -j "$jobs" >"$tmp/example-build.log"
export PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig"
# shellcheck disable=SC2046
g++ -O2 -o "$tmp/grasp_one_pc" "$src/examples/cpp/grasp_one.cpp" $(pkg-config --cflags --libs geograsp)

sample="$src/data/samples/real/osd_learn33.pcd"
"$tmp/example/grasp_one" "$sample" >"$tmp/cmake.txt"
"$tmp/grasp_one_pc" "$sample" >"$tmp/pc.txt"
cmp "$tmp/cmake.txt" "$tmp/pc.txt"
"$tmp/example/grasp_pcl" "$sample" >"$tmp/pcl.txt" 2>"$tmp/pcl.err"
cmp "$tmp/cmake.txt" "$tmp/pcl.txt"
grep -q -E "^[1-9][0-9]* table points$" "$tmp/pcl.err"
# The same objects, statuses and widths as the CLI's JSON.
"$cli" grasp "$sample" -q -o "$tmp/cli.json"
python3 - "$tmp/cmake.txt" "$tmp/cli.json" <<'PY'
import json, re, sys
lines = open(sys.argv[1]).read().splitlines()
doc = json.load(open(sys.argv[2]))
assert len(lines) == len(doc["objects"]) > 0, (lines, len(doc["objects"]))
for line, o in zip(lines, doc["objects"]):
    assert line.startswith("object %d: %s" % (o["id"], o["status"])), (line, o["status"])
    if o["grasps"]:
        width = float(re.search(r"width ([0-9.]+) m", line).group(1))
        assert abs(width - o["grasps"][0]["width_m"]) < 1e-3, (width, o["grasps"][0]["width_m"])
        printed = [float(v) for v in re.findall(r"-?[0-9]+\.[0-9]+", line.split("contacts", 1)[1])]
        expected = [v for c in o["grasps"][0]["contacts"] for v in c]
        assert len(printed) == 6 and max(abs(a - b) for a, b in zip(printed, expected)) < 1e-3, (printed, expected)
print("installed package: find_package (plain and PCL) and pkg-config builds agree with the CLI on %d objects" % len(lines))
PY
