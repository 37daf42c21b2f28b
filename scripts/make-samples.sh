#!/usr/bin/env bash
# Regenerates the bundled object set (data/samples/objects, data/samples/scenes)
# with geograsp-synth. Deterministic: the same files, byte for byte.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -x build/bin/geograsp-synth ] || ./scripts/setup.sh runtime
rm -rf data/samples/objects data/samples/scenes
./build/bin/geograsp-synth objects data/samples/objects --meshes data/samples/meshes
./build/bin/geograsp-synth scenes data/samples/scenes --meshes data/samples/meshes
