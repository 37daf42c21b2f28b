#!/usr/bin/env bash
# Regenerates tests/golden/<method>/<set>/<sample>.json: geograsp-cli's output
# for every bundled sample (timings off), for the paper's method and for the
# default (completed), each with the configuration and settings tests/golden/methods.txt names (the
# paper's: config/paper.json, its segmentation too). Legitimate only for an intended change of a method or its output,
# explained in the commit that carries the new files.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cli=./build/bin/geograsp-cli
[ -x "$cli" ] || ./scripts/setup.sh runtime
for method in paper completed; do
  rm -rf "tests/golden/$method"
  for set in objects scenes real; do
    mkdir -p "tests/golden/$method/$set"
    for f in data/samples/$set/*.pcd; do
      config=$(awk -v f="$f" '$1 == f { print "-c " $2 }' tests/golden/configs.txt)
      # The method's own: configuration files (after the sample's) and settings.
      sets=$(awk -v m="$method" '$1 == m { for (i = 2; i <= NF; ++i) printf ($i ~ /\.json$/ ? " -c %s" : " --set %s"), $i }' tests/golden/methods.txt)
      echo "$method $f${config:+ $config}$sets"  # no trailing blank: xargs -L would join lines
    done
  done
done | xargs -P "$(nproc)" -L 1 bash -c 'method=$0; f=$1; shift; set=$(basename "$(dirname "$f")"); name=$(basename "$f" .pcd);
  '"$cli"' grasp "$f" "$@" --truth auto --set output.timings=false -q \
    -o "tests/golden/$method/$set/$name.json" || [ $? -eq 3 ]'
echo "golden files: $(find tests/golden -name '*.json' | wc -l)"
