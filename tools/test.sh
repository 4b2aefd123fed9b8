#!/usr/bin/env bash
# The README's second command (and what CI runs): set up, build, and run the whole test suite.
# Data-driven tests read ../shared/data when it is there and skip, saying so, when it is not.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
