#!/usr/bin/env bash
# Batch throughput: 600 rendered isolated objects of 2,000-5,000 points
# (geograsp-synth dataset), scored at -j 1 and -j 2; then the same clouds three
# times over (1,800 inputs) to show that peak memory does not grow with the inputs.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -x build/bin/geograsp-synth ] || ./scripts/setup.sh runtime
data=build/bench/dataset
if [ ! -d "$data" ]; then
  ./build/bin/geograsp-synth dataset "$data" --count 600 --meshes data/samples/meshes >/dev/null
fi
find "$root/$data" -name '*.pcd' | sort > build/bench/once.txt  # absolute: manifest paths are relative to the manifest
for i in 1 2 3; do cat build/bench/once.txt; done > build/bench/thrice.txt
run() {  # inputs jobs
  local out=build/bench/results.jsonl
  /usr/bin/time -f '%e %M' -o build/bench/time.txt ./build/bin/geograsp-cli batch "$1" -j "$2" -q -o "$out" || [ $? -eq 3 ]
  read -r secs kb < <(tail -1 build/bench/time.txt)  # time adds a "non-zero status" line for exit 3
  local n
  n=$(wc -l < "$out")
  printf '%-12s -j %s  %5d clouds  %6.2f s  %7.1f clouds/s  peak RSS %6.1f MB\n' "$(basename "$1" .txt)" "$2" "$n" \
    "$secs" "$(echo "$n / $secs" | bc -l)" "$(echo "$kb / 1024" | bc -l)"
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
run build/bench/once.txt 1
run build/bench/once.txt 2
run build/bench/thrice.txt 2
