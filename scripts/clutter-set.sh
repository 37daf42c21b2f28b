#!/usr/bin/env bash
# The clutter set of issue 34 with another seed (the bundled one, data/samples/clutter, is seed 1):
# 40 scenes of 3-6 objects rendered by geograsp-synth clutter, then scored as the README's clutter
# results are: the batch truth summary (success with and without the hand's collisions counted, and
# of the grasps given) and the clearing trials. A check that the method is not tuned to the bundled
# scenes; seed 3 is kept untouched until the method is chosen. Usage: clutter-set.sh [OUTDIR] [SEED]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -x build/bin/geograsp-synth ] || ./scripts/setup.sh runtime
out=${1:-$(mktemp -d)}
seed=${2:-2}
./build/bin/geograsp-synth clutter "$out" --count 40 --seed "$seed" --meshes data/samples/meshes
./build/bin/geograsp-cli batch "$out" -o "$out/results.jsonl" --summary "$out/summary.json" -q --truth auto ||
  [ $? -eq 3 ]
python3 - "$out/summary.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))["truth"]
print("objects %d: success %.3f (without collisions %.3f), grasps given %d, of them %.3f succeed; segmentation %.3f" % (
    t["objects"], t["success_rate"], t["success_rate_without_collisions"], t["grasps_given"],
    t["success_of_given"] or 0, t["segmentation_recall"]))
PY
python3 scripts/clearing_trials.py "$out" --json "$out/trials.json" | tail -n 1
echo "clouds and results in $out"
