#!/usr/bin/env bash
# Installs what is missing, builds with the tests, and runs the whole suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" test
cd "$root/build"
ctest --output-on-failure -j"$(nproc)"
