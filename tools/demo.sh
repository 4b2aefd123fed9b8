#!/usr/bin/env bash
# The README's first command: set up, build, and run CORT's camera pipeline over Fast DDS on
# loopback (deploy/dds/loopback.xml: no DDS traffic leaves this host).
#
#   tools/demo.sh               the camera pipeline on a rendered clip, scored against its ground truth
#   tools/demo.sh --video FILE  the camera pipeline on a video of yours (no ground truth, no score),
#                               e.g. OpenCV's /usr/share/doc/opencv-doc/examples/data/vtest.avi
#   tools/demo.sh --replay      the recorded-detections pipeline, checked against cort-track
#
# Camera pipeline: cort-synth renders a clip (the paper's (2,2,2) class mix: 2 cars, 2
# pedestrians, 2 cyclists, 200 frames at 960x360, seed 1, objects occluding each other), then
#
#   cort-detector (motion backend, --publish-images) -> cort-reid (hsv-stripes embeddings)
#     -> cort-tracker --embeddings -> cort-record (KITTI result file)
#                                  -> cort-view --live (video and snapshots, drawn as tracks come)
#
# and cort-eval scores the result against the clip's ground truth (KITTI benchmark). It prints
# each process's summary line, HOTA / IDF1 / IDSW per class and where the video and snapshots
# are. --replay: cort-replay publishes deploy/samples/synthetic (detections and embeddings) ->
# cort-tracker -> cort-record, and the result must equal cort-track's on the same input.
# Outputs go to out/demo/ (a run replaces them). CORT_DOMAIN_ID picks the DDS domain (default 42).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"
mode=camera video=""
case "${1:-}" in
  "") ;;
  --replay) mode=replay ;;
  --video)
    [[ $# -ge 2 ]] || { echo "usage: $0 [--replay | --video FILE]" >&2; exit 2; }
    mode=video video="$2" ;;
  -h|--help) awk 'NR > 1 && !/^#/{exit} NR > 1{sub(/^# ?/, ""); print}' "${BASH_SOURCE[0]}"; exit 0 ;;
  *) echo "usage: $0 [--replay | --video FILE]" >&2; exit 2 ;;
esac
[[ "$mode" != video || -r "$video" ]] || { echo "demo: cannot read the video '$video'" >&2; exit 1; }
# Only the binaries the demo runs: a fresh clone builds in a few minutes, not the whole suite's.
"$root/tools/build.sh" cort-synth cort-detector cort-reid cort-tracker cort-record cort-view cort-eval cort-replay cort-track
out="$root/out/demo"
domain="${CORT_DOMAIN_ID:-42}"
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/deploy/dds/loopback.xml}"
bin_detector="$build/services/detector/cort-detector" bin_reid="$build/services/reid/cort-reid"
bin_tracker="$build/services/tracker/cort-tracker" bin_record="$build/tools/cort-record/cort-record"
bin_view="$build/tools/cort-view/cort-view" bin_replay="$build/tools/cort-replay/cort-replay"
rm -rf "$out" && mkdir -p "$out"
started=$SECONDS
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done' EXIT
# waitAll NAME...: waits for each background process started in order; a failure names its log.
waitAll() {
  local i=0 name
  for name in "$@"; do
    if ! wait "${pids[$i]}"; then
      echo "demo: $name failed; its log:" >&2
      cat "$out/$name.log" >&2
      exit 1
    fi
    i=$((i + 1))
  done
  pids=()
}

replayDemo() {
  local sample="$root/deploy/samples/synthetic" frames
  frames=$(awk '{print $1}' "$sample/detections.txt" | sort -n | tail -1)
  frames=$((frames + 1))
  "$bin_record" -o "$out/live" --latency --expect-frames "$frames" --domain "$domain" \
    --stats "$out/latency.json" >"$out/cort-record.log" 2>&1 &
  pids+=($!)
  # The start-up chain: the tracker subscribes to detections only once the recorder listens to
  # its tracks (tracks are VOLATILE), and cort-replay waits for the tracker's readers.
  "$bin_tracker" -c synthetic --embeddings --frames "$frames" --domain "$domain" \
    --wait-subscribers 1 --wait-timeout 30 >"$out/cort-tracker.log" 2>&1 &
  pids+=($!)
  # 5x the recorded 10 frames/s, so the demo takes a few seconds.
  "$bin_replay" "$sample/detections.txt" -e "$sample/embeddings.csv" -c synthetic \
    --speed 5 --domain "$domain" --wait-timeout 30
  waitAll cort-record cort-tracker
  echo "--- cort-tracker"
  grep -E "^(frames|streams|tracks|iou_only_late|invalid_frames|step_mean_us|step_p99_us) " "$out/cort-tracker.log"
  echo "--- cort-record"
  tail -n 3 "$out/cort-record.log"
  "$build/tools/cort-track" "$sample/detections.txt" -e "$sample/embeddings.csv" -c synthetic -q -o "$out/cort-track.txt"
  if cmp -s "$out/live/synthetic.txt" "$out/cort-track.txt"; then
    echo "demo: tracks in $out/live/synthetic.txt (identical to cort-track's $out/cort-track.txt)"
  else
    echo "demo: tracks in $out/live/synthetic.txt DIFFER from cort-track's $out/cort-track.txt" >&2
    exit 1
  fi
}

# cameraPipeline SOURCE STREAM FRAMES SNAPSHOTS: detector -> reid -> tracker -> record and view.
# FRAMES 0: the whole source, cort-reid and cort-record then ending 3 s after their last input.
cameraPipeline() {
  local source="$1" stream="$2" frames="$3" snapshots="$4" until line name
  if [[ "$frames" == 0 ]]; then until="--idle-timeout 3"; else until="--frames $frames"; fi
  echo "demo: camera pipeline on $source (stream '$stream', DDS domain $domain)"
  "$bin_record" -q -o "$out/tracks" ${until/--frames/--expect-frames} --domain "$domain" \
    --stats "$out/cort-record.json" >"$out/cort-record.log" 2>&1 &
  pids+=($!)
  # It ends on the stream's end_of_stream.
  "$bin_view" --live "$source" -q --stream "$stream" -o "$out/view.avi" --snapshots "$out/snapshots" \
    --snapshot-frames "$snapshots" --idle-timeout 30 --domain "$domain" --stats "$out/cort-view.json" \
    >"$out/cort-view.log" 2>&1 &
  pids+=($!)
  # Two readers of its tracks (cort-record, cort-view) before it subscribes; --join-wait-ms: how
  # long a frame's detections wait for their embeddings. It ends when idle (not after N frames),
  # so that it passes the stream's end_of_stream on to cort-view.
  "$bin_tracker" -c synthetic --embeddings --join-wait-ms 2000 --idle-timeout 2 --domain "$domain" \
    --wait-subscribers 2 --wait-timeout 30 --stats "$out/cort-tracker.json" >"$out/cort-tracker.log" 2>&1 &
  pids+=($!)
  "$bin_reid" -q $until --domain "$domain" --stats "$out/cort-reid.json" >"$out/cort-reid.log" 2>&1 &
  pids+=($!)
  # Two readers of cort/detections (cort-tracker and cort-reid) before it publishes.
  if ! "$bin_detector" -q -c synthetic --stream "$stream" --publish-images \
      --wait-subscribers 2 --wait-timeout 30 --domain "$domain" --stats "$out/cort-detector.json" \
      "$source" >"$out/cort-detector.log" 2>&1; then
    echo "demo: cort-detector failed; its log:" >&2
    cat "$out/cort-detector.log" >&2
    exit 1
  fi
  waitAll cort-record cort-view cort-tracker cort-reid
  for name in cort-detector cort-reid cort-tracker cort-record cort-view; do
    if [[ "$name" == cort-tracker ]]; then
      line=$(grep -E "^(frames|tracks|step_mean_us|step_p99_us) " "$out/$name.log" | tr '\n' ' ')
    else
      line=$(grep -v '^cort-' "$out/$name.log" | tail -n 1)
    fi
    printf '%-14s %s\n' "$name" "$line"
  done
}

cameraDemo() {
  local frames=200 clip="$out/clip"
  "$build/tools/synth/cort-synth" --preset mix-2-2-2 --frames "$frames" --width 960 --height 360 --seed 1 \
    --render png --occlusion-rate 0 --fp-rate 0 --output "$clip" >"$out/cort-synth.log" 2>&1
  cameraPipeline "$clip/img1" clip "$frames" 50,100,150
  echo "--- cort-eval against the clip's ground truth (KITTI benchmark)"
  CORT_BUILD_DIR="$build" "$root/tools/eval-synth.sh" --scene "$clip" --tracks "$out/tracks/clip.txt" \
    --out "$out/eval" --json "$out/eval.json"
  echo "demo: tracks in $out/tracks/clip.txt, scores in $out/eval.json"
}

videoDemo() {
  local name
  name=$(basename "$video"); name="${name%%.*}"
  cameraPipeline "$video" "$name" 0 100,300,500
  echo "demo: tracks in $out/tracks/$name.txt"
}

case "$mode" in
  camera) cameraDemo ;;
  video) videoDemo ;;
  replay) replayDemo ;;
esac
trap - EXIT
if [[ "$mode" != replay ]]; then
  echo "demo: video $out/view.avi, snapshots $out/snapshots/frame-*.png"
fi
echo "demo: done in $((SECONDS - started)) s (build excluded)"
