#!/usr/bin/env bash
# Regenerates the bundled object set (data/samples/objects, data/samples/scenes, data/samples/clutter,
# data/samples/stacks, data/samples/piles)
# with geograsp-synth. Deterministic: the same files, byte for byte.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -x build/bin/geograsp-synth ] || ./scripts/setup.sh runtime
rm -rf data/samples/objects data/samples/scenes data/samples/clutter data/samples/stacks data/samples/piles
./build/bin/geograsp-synth objects data/samples/objects --meshes data/samples/meshes
./build/bin/geograsp-synth scenes data/samples/scenes --meshes data/samples/meshes
./build/bin/geograsp-synth clutter data/samples/clutter --count 40 --seed 1 --meshes data/samples/meshes
./build/bin/geograsp-synth stacks data/samples/stacks --count 10 --seed 1 --meshes data/samples/meshes
# Seed 1's piles 0, 1 and 8 (8: a card box against a notebook, another against a tray: the flat cut's case)
./build/bin/geograsp-synth piles data/samples/piles --count 9 --seed 1 --meshes data/samples/meshes
for k in 2 3 4 5 6 7; do rm data/samples/piles/piles_00$k.pcd data/samples/piles/piles_00$k.truth.json; done
