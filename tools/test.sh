#!/usr/bin/env bash
# The README's second command (and what CI runs): set up, build, and run the whole test suite,
# then every fuzz target for a bounded time (tools/fuzz.sh: its own clang build in build-fuzz/).
# Data-driven tests read ../shared/data when it is there and skip, saying so, when it is not.
# CORT_FUZZ_SECONDS sets the seconds per fuzz target (default 5, which keeps CI under 20 minutes; 0 skips fuzzing).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
fuzz_seconds="${CORT_FUZZ_SECONDS:-5}"
if [[ "$fuzz_seconds" != 0 ]]; then
  "$root/tools/fuzz.sh" --time "$fuzz_seconds" --seed 1
fi
