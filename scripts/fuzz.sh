#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, AddressSanitizer + UBSan) in build-fuzz/
# and runs each for SECONDS (default 600) on a copy of tests/fuzz/corpus/TARGET.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     targets: pcd ply config reference grasp lzf truth manifest pointcloud2 rosbag
# Inputs that crash, hang (> 10 s) or break a promise of the target are saved in
# build-fuzz/findings/TARGET/; add each to tests/fuzz/regressions/TARGET/ once fixed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(pcd ply config reference grasp lzf truth manifest pointcloud2 rosbag)
command -v clang++ >/dev/null || { echo "fuzz: needs clang++ (apt-get install clang libclang-rt-dev)" >&2; exit 1; }
build="$root/build-fuzz"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DGEOGRASP_FUZZ=ON -DGEOGRASP_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  cp -n "$root/tests/fuzz/corpus/$t/"* "$corpus/" 2>/dev/null || true
  dict=()
  [ -f "$root/tests/fuzz/$t.dict" ] && dict=(-dict="$root/tests/fuzz/$t.dict")
  echo "fuzz: $t for ${seconds}s" >&2
  log="$build/$t.log"
  if ! "$build/bin/fuzz_$t" "$corpus" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1; then
    status=1
    echo "fuzz: $t FOUND something; see $log and $findings" >&2
  fi
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|cov:" "$log" | tail -3 >&2 || true
done
exit $status
