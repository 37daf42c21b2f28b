#!/usr/bin/env bash
# Installs what is missing, builds the test suite with AddressSanitizer and
# UndefinedBehaviorSanitizer (build-asan/, -O1), and runs all of it: any
# sanitizer report fails the run. This is what CI runs.
#   GEOGRASP_TEST_RELEASE=1 ./scripts/test.sh   also builds build/ (Release) with the
#                                               tests and runs the suite there first
# (one sanitized build keeps CI short: the Release and sanitized suites give the
# same results, golden files included; the Release one is run before each submission).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ "${GEOGRASP_TEST_RELEASE:-0}" = 1 ]; then
  "$root/scripts/setup.sh" test
  (cd "$root/build" && ctest --output-on-failure -j"$(nproc)")
fi
"$root/scripts/setup.sh" sanitize
cd "$root/build-asan"
ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 LSAN_OPTIONS=suppressions="$root/tests/lsan.supp" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j"$(nproc)" --timeout 900
