#!/usr/bin/env bash
# Installs dependencies and builds CORT in Release (-O3) into build/ (or $CORT_BUILD_DIR).
#   tools/build.sh              everything (tests and tools included)
#   tools/build.sh TARGET...    only those targets and what they need (tools/demo.sh's binaries)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"
"$root/tools/install-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
if (($#)); then
  cmake --build "$build" -j "$(nproc)" --target "$@"
else
  cmake --build "$build" -j "$(nproc)"
fi
