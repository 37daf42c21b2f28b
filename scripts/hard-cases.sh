#!/usr/bin/env bash
# Issue 36's rendered hard cases, each its own set of 40 scenes with per-point labels (OSD's
# convention: what can be lifted alone is one object), rendered by geograsp-synth with SEED (1 the
# README's; 2 its second seed; 3 stays untouched until a method is chosen) and scored by
# scripts/segmentation_eval.py (IoU 0.5) for each method:
#   OUTDIR/stacks  1-2 columns of 2-4 objects resting flush on one another
#   OUTDIR/piles   10-20 objects, 2-4 of them flat things lying on the table, most touching a neighbour
#   OUTDIR/pairs   1-3 pairs of boxes face to face, 0.5-1 mm apart
# Needs the Python module (a test build has it).
# Usage: hard-cases.sh [OUTDIR] [SEED] [METHODS] [KINDS]   (KINDS: default stacks,piles,pairs)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -x build/bin/geograsp-synth ] && [ -d build/python/geograsp ] || ./scripts/setup.sh test
out=${1:-$(mktemp -d)}
seed=${2:-1}
methods=${3:-euclidean,convex,lccp}
kinds=${4:-stacks,piles,pairs}
for kind in ${kinds//,/ }; do
  ./build/bin/geograsp-synth "$kind" "$out/$kind" --count 40 --seed "$seed" --meshes data/samples/meshes
  echo "== $kind (seed $seed)"
  PYTHONPATH=build/python /usr/bin/python3 scripts/segmentation_eval.py "$out/$kind" --object-min-label 2 \
    --table-labels 1 --methods "$methods" --group-by group --json "$out/$kind/segmentation.json"
done
echo "clouds and counts in $out"
