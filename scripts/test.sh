#!/usr/bin/env bash
# Installs what is missing, builds with the tests, and runs the whole suite:
# first the Release build, then the same suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer (build-asan/; any report fails the run).
#   GEOGRASP_SKIP_SANITIZE=1 ./scripts/test.sh   the Release suite only (quicker, local use)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" test
(cd "$root/build" && ctest --output-on-failure -j"$(nproc)")
[ "${GEOGRASP_SKIP_SANITIZE:-0}" = 1 ] && exit 0
echo "test.sh: the suite again under AddressSanitizer + UBSan (build-asan/)" >&2
"$root/scripts/setup.sh" sanitize
cd "$root/build-asan"
ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 LSAN_OPTIONS=suppressions="$root/tests/lsan.supp" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j"$(nproc)" --timeout 900
