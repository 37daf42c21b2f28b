#!/usr/bin/env bash
# Shared by demo.sh and test.sh: installs the Debian 12 packages that are
# missing, then configures and builds geograsp (Release) in build/.
#   setup.sh runtime   what geograsp-cli needs
#   setup.sh test      that, plus the test suite's PCL, Catch2, jsonschema,
#                      Chromium with PIL for the HTML report's screenshot check, and
#                      the Python module's pybind11, numpy, pytest and Open3D
#   setup.sh sanitize  the test set-up, built with AddressSanitizer and UBSan in build-asan/
#   setup.sh ros       the runtime set-up and the ROS 1 node (Debian's ROS packages, -DGEOGRASP_ROS=ON)
# The test set-ups build the node too, and install roscore, rospy and rosbag for its tests.
set -euo pipefail
mode=${1:-runtime}
root=$(cd "$(dirname "$0")/.." && pwd)

packages=(cmake g++ make pkg-config libeigen3-dev libcli11-dev nlohmann-json3-dev libspdlog-dev liblzf-dev libcairo2-dev
          liblz4-dev libbz2-dev)
ros_packages=(libroscpp-dev libsensor-msgs-dev libstd-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev
              libtf2-ros-dev)
if [ "$mode" = test ] || [ "$mode" = sanitize ]; then
  packages+=(libpcl-dev catch2 python3-jsonschema chromium python3-pil
             python3-dev pybind11-dev python3-numpy python3-pytest python3-open3d
             "${ros_packages[@]}" ros-core python3-rospy python3-rosbag python3-sensor-msgs python3-std-msgs
             python3-geometry-msgs python3-visualization-msgs python3-tf2-msgs)
fi
[ "$mode" = ros ] && packages+=("${ros_packages[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: run as root or install sudo to get: ${missing[*]}" >&2; exit 1; }
    sudo=sudo
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

tests=OFF python=OFF ros=OFF
[ "$mode" = test ] && tests=ON python=ON ros=ON
[ "$mode" = ros ] && ros=ON
build="$root/build" flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "$mode" = sanitize ]; then
  # -O1: sanitizer reports stay readable and the build stays short.
  tests=ON python=ON ros=ON build="$root/build-asan" flags=(-DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1" -DGEOGRASP_SANITIZE=ON)
fi
# The runtime set-up keeps a build that already has the tests (demo after test).
[ "$mode" = runtime ] && grep -q '^GEOGRASP_BUILD_TESTS:BOOL=ON' "$root/build/CMakeCache.txt" 2>/dev/null &&
  tests=ON python=ON ros=ON
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# Quiet when it works, the whole log when it does not.
cmake -S "$root" -B "$build" "${flags[@]}" -DGEOGRASP_BUILD_TESTS=$tests -DGEOGRASP_PYTHON=$python -DGEOGRASP_ROS=$ros >"$log" 2>&1 ||
  { cat "$log" >&2; exit 1; }
cmake --build "$build" -j"$(nproc)" >"$log" 2>&1 || { cat "$log" >&2; exit 1; }
