#!/usr/bin/env bash
# Installs what is missing, builds, and computes grasps on a real scene
# (data/samples/real/osd_learn33.pcd: cylinders, a bowl, mugs and a tin).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" runtime
cd "$root"
./build/bin/geograsp-cli grasp data/samples/real/osd_learn33.pcd --format table -q
