#!/usr/bin/env bash
# The README's first command: set up, build, and track the embedded demo sequence (a synthetic
# three-class scene with appearance embeddings, deploy/samples/synthetic) in CORT's mode and the
# two baselines, side by side. Results go to out/demo/<mode>/synthetic.txt (KITTI format).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
sample="$root/deploy/samples/synthetic"
"$build/tools/cort-track" "$sample/detections.txt" -e "$sample/embeddings.csv" -c synthetic \
  -m cort,monolithic,iou-only -r 5 -o "$root/out/demo" --json "$root/out/demo/timing.json" "$@"
echo "demo: tracks in $root/out/demo/cort/synthetic.txt, timings in $root/out/demo/timing.json"
