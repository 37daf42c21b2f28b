#!/usr/bin/env bash
# Shared by demo.sh and test.sh: installs the Debian 12 packages that are
# missing, then configures and builds geograsp (Release) in build/.
#   setup.sh runtime   what geograsp-cli needs
#   setup.sh test      that, plus the test suite's PCL, Catch2 and jsonschema
set -euo pipefail
mode=${1:-runtime}
root=$(cd "$(dirname "$0")/.." && pwd)

packages=(cmake g++ make libeigen3-dev libcli11-dev nlohmann-json3-dev libspdlog-dev liblzf-dev)
if [ "$mode" = test ]; then
  packages+=(libpcl-dev catch2 python3-jsonschema)
fi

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

tests=OFF
[ "$mode" = test ] && tests=ON
# The runtime set-up keeps a build that already has the tests (demo after test).
[ "$mode" = runtime ] && grep -q '^GEOGRASP_BUILD_TESTS:BOOL=ON' "$root/build/CMakeCache.txt" 2>/dev/null && tests=ON
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# Quiet when it works, the whole log when it does not.
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DGEOGRASP_BUILD_TESTS=$tests >"$log" 2>&1 ||
  { cat "$log" >&2; exit 1; }
cmake --build "$root/build" -j"$(nproc)" >"$log" 2>&1 || { cat "$log" >&2; exit 1; }
