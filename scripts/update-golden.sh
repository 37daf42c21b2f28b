#!/usr/bin/env bash
# Regenerates tests/golden/<set>/<sample>.json: geograsp-cli's output for every
# bundled sample (timings off). Legitimate only for an intended change of the
# method or its output, explained in the commit that carries the new files.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cli=./build/bin/geograsp-cli
[ -x "$cli" ] || ./scripts/setup.sh runtime
rm -rf tests/golden/objects tests/golden/scenes tests/golden/real
for set in objects scenes real; do
  mkdir -p "tests/golden/$set"
  for f in data/samples/$set/*.pcd; do
    config=$(awk -v f="$f" '$1 == f { print "-c " $2 }' tests/golden/configs.txt)
    echo "$f${config:+ $config}"  # no trailing blank: xargs -L would join lines
  done
done | xargs -P "$(nproc)" -L 1 bash -c 'f=$0; set=$(basename "$(dirname "$f")"); name=$(basename "$f" .pcd);
  '"$cli"' grasp "$f" "$@" --set output.timings=false -q -o "tests/golden/$set/$name.json" || [ $? -eq 3 ]'
echo "golden files: $(find tests/golden -name '*.json' | wc -l)"
