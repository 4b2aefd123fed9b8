#!/usr/bin/env bash
# The README's first command: set up, build, and run the whole DDS pipeline on the embedded demo
# input (deploy/samples/synthetic: a synthetic three-class scene with appearance embeddings):
#
#   cort-replay (detections + embeddings) -> cort-tracker -> cort-record (KITTI result file)
#
# It ends with the recorder's summary (frames, tracks, latency) and the result path, and checks
# the file against cort-track's on the same input (they must be identical).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"
"$root/tools/build.sh"
sample="$root/deploy/samples/synthetic"
out="$root/out/demo"
domain="${CORT_DOMAIN_ID:-42}"
# The loopback-only DDS profile unless the caller chose one: no DDS traffic leaves this host
# (deploy/dds/README.md).
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/deploy/dds/loopback.xml}"
frames=$(awk '{print $1}' "$sample/detections.txt" | sort -n | tail -1)
frames=$((frames + 1))
rm -rf "$out" && mkdir -p "$out"

"$build/tools/cort-record/cort-record" -o "$out/live" --latency --expect-frames "$frames" \
  --domain "$domain" --stats "$out/latency.json" >"$out/record.log" 2>&1 &
record=$!
# The start-up chain: the tracker subscribes to detections only once the recorder listens to its
# tracks (tracks are VOLATILE), and cort-replay waits for the tracker's readers.
"$build/services/tracker/cort-tracker" -c synthetic --embeddings --frames "$frames" --domain "$domain" \
  --wait-subscribers 1 --wait-timeout 30 >"$out/tracker.log" 2>&1 &
tracker=$!
trap 'kill $record $tracker 2>/dev/null || true' EXIT
# 5x the recorded 10 frames/s, so the demo takes a few seconds.
"$build/tools/cort-replay/cort-replay" "$sample/detections.txt" -e "$sample/embeddings.csv" -c synthetic \
  --speed 5 --domain "$domain" --wait-timeout 30
wait $tracker
wait $record
trap - EXIT

echo "--- cort-tracker"
grep -E "^(frames|streams|tracks|iou_only_late|invalid_frames|step_mean_us|step_p99_us) " "$out/tracker.log"
echo "--- cort-record"
tail -n 3 "$out/record.log"
"$build/tools/cort-track" "$sample/detections.txt" -e "$sample/embeddings.csv" -c synthetic -q -o "$out/cort-track.txt"
if cmp -s "$out/live/synthetic.txt" "$out/cort-track.txt"; then
  echo "demo: tracks in $out/live/synthetic.txt (identical to cort-track's $out/cort-track.txt)"
else
  echo "demo: tracks in $out/live/synthetic.txt DIFFER from cort-track's $out/cort-track.txt" >&2
  exit 1
fi
