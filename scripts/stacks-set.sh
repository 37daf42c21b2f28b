#!/usr/bin/env bash
# The stacks set of issue 36 (segmentation of objects resting flush on one another): 40 scenes
# rendered by geograsp-synth stacks with SEED (1 is the README's; 2 its second seed; 3 stays
# untouched until a method is chosen), then the segmentation of each method against the rendered
# labels (scripts/segmentation_eval.py, IoU 0.5). Needs the Python module (a test build has it).
# Usage: stacks-set.sh [OUTDIR] [SEED] [METHODS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -x build/bin/geograsp-synth ] && [ -d build/python/geograsp ] || ./scripts/setup.sh test
out=${1:-$(mktemp -d)}
seed=${2:-1}
methods=${3:-euclidean,convex,lccp}
./build/bin/geograsp-synth stacks "$out" --count 40 --seed "$seed" --meshes data/samples/meshes
PYTHONPATH=build/python /usr/bin/python3 scripts/segmentation_eval.py "$out" --object-min-label 2 --table-labels 1 \
  --methods "$methods" --json "$out/segmentation.json"
echo "clouds and counts in $out"
