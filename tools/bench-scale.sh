#!/usr/bin/env bash
# Scale figures of CORT, one command per figure: per-frame time at 10,000 objects, the parallel
# speed-up of one big class, and the peak memory of cort-track and cort-replay at 100k and 1M
# frames. See --help.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"
out="$root/out/bench-scale"
repeat=3

usage() {
  cat <<'EOF'
tools/bench-scale.sh: CORT's scale figures, one command per figure.

Usage: tools/bench-scale.sh [--build DIR] [--out DIR] [--repeat N] FIGURE...

FIGURE (any of them, or all):
  objects      per-frame time of 10,000 objects (20 classes x 500, 128-d embeddings) on a
               15360x8640 image, where boxes overlap few others, on 1 and 2 threads
  overlap      the same scene on a 1242x375 image, where nearly every box overlaps many
  threads      3 classes x 300 objects (1242x375, 128-d), 2 threads over 1; beside it, as the
               machine's ceiling for this work, two 1-thread cort-track processes at once over
               one alone (2 x its time over theirs: 2.0 when the cores do not slow each other)
  rss-track    cort-track's peak memory (max RSS) tracking 100,000 and 1,000,000 frames of the
               3-class demo mix (4 cars, 3 pedestrians, 2 cyclists; no embeddings)
  rss-replay   cort-replay's peak memory publishing the same 1,000,000 frames as fast as it can
               (no subscriber), inside a private network namespace (loopback only)
  all          every one of them

The remote cort-solver throughput and the DDS latency are tools/bench-pipeline.sh's.

Per-frame times are cort-track's own (us_per_frame and match_us_per_frame of --stats, the
median of --repeat N runs, default 3); memory is /usr/bin/time's maximum resident set size.
Scenes are written once by cort-synth into DIR/scenes (deterministic; seed 1) and reused.
--build DIR takes the binaries of another build (e.g. an older checkout's, for a before/after
comparison with the same scenes); default build/. Writes DIR/scale.json and DIR/scale.md
(default DIR out/bench-scale). Figures mean something only from a Release (-O3) build on an
otherwise idle machine: the script prints the load average with them.
EOF
}

figures=()
while (($#)); do
  case "$1" in
    --build) build="$(cd "$2" && pwd)"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    objects|overlap|threads|rss-track|rss-replay) figures+=("$1"); shift ;;
    all) figures+=(objects overlap threads rss-track rss-replay); shift ;;
    *) echo "bench-scale: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
((${#figures[@]})) || { usage >&2; exit 2; }
[[ "$repeat" =~ ^[1-9][0-9]*$ ]] || { echo "bench-scale: --repeat must be a positive integer" >&2; exit 2; }

synth="$build/tools/synth/cort-synth"
track="$build/tools/cort-track"
replay="$build/tools/cort-replay/cort-replay"
for b in "$synth" "$track" "$replay"; do
  [[ -x "$b" ]] || { echo "bench-scale: $b is missing: build first (tools/build.sh)" >&2; exit 1; }
done
[[ -x /usr/bin/time ]] || { echo "bench-scale: /usr/bin/time is missing (apt-get install time)" >&2; exit 1; }

mkdir -p "$out/scenes" "$out/runs"
# cort-replay's DDS stays on loopback (and rss-replay runs it in a network namespace of its own).
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/deploy/dds/loopback.xml}"
results="$out/results.jsonl"
: >"$results"
version="$("$track" --version | head -1)"
echo "bench-scale: $version, build $build, load $(cut -d' ' -f1-3 /proc/loadavg)"

many_classes="$(python3 -c "print(','.join('C%d' % i for i in range(20)))")"

# scene NAME ARGS...: writes the scene once (a finished one has scene.txt).
scene() {
  local name="$1"; shift
  local dir="$out/scenes/$name"
  if [[ ! -f "$dir/scene.txt" ]]; then
    echo "bench-scale: writing scene $name" >&2
    rm -rf "$dir"
    "$synth" "$@" --seed 1 --output "$dir" >/dev/null ||
      { echo "bench-scale: cort-synth $* failed" >&2; exit 1; }
  fi
  echo "$dir"
}

# timed FIGURE LABEL SCENE_DIR THREADS [cort-track args...]: one JSON line with the per-frame times.
timed() {
  local figure="$1" label="$2" dir="$3" threads="$4"; shift 4
  local stats="$out/runs/$figure-$label.json"
  "$track" "$dir/detections.txt" -e "$dir/embeddings.csv" -c synthetic -t "$threads" -r "$repeat" -q \
    -o "$out/runs/$figure-$label.txt" --stats "$stats" "$@" >/dev/null
  python3 - "$stats" "$figure" "$label" "$threads" >>"$results" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
m = s["modes"][0]
print(json.dumps({"figure": sys.argv[2], "label": sys.argv[3], "threads": int(sys.argv[4]),
                  "frames": m["frames"], "us_per_frame": m["us_per_frame"],
                  "match_us_per_frame": m["match_us_per_frame"]}))
EOF
  tail -1 "$results"
}

big_scene_args=(--classes "$many_classes" --objects "$(python3 -c "print(','.join(['500'] * 20))")"
                --frames 50 --embedding-dim 128)
big_track_args=(--set "classes=[$many_classes]" --set limits.max_detections=100000)

# rss FIGURE LABEL CMD...: the command's max RSS in MB, one JSON line.
rss() {
  local figure="$1" label="$2"; shift 2
  local log="$out/runs/$figure-$label.time"
  /usr/bin/time -f '%M %e' -o "$log" "$@" >"$out/runs/$figure-$label.log" 2>&1 ||
    { echo "bench-scale: '$*' failed (log: $out/runs/$figure-$label.log)" >&2; exit 1; }
  read -r kb seconds <"$log"
  echo "{\"figure\": \"$figure\", \"label\": \"$label\", \"max_rss_mb\": $((kb / 1024)), \"seconds\": $seconds}" |
    tee -a "$results"
}

long_scene() {
  scene "mix-$1" --classes Car,Pedestrian,Cyclist --objects 4,3,2 --frames "$1" --embedding-dim 0
}

for figure in "${figures[@]}"; do
  case "$figure" in
    objects)
      dir="$(scene objects-15360x8640 "${big_scene_args[@]}" --width 15360 --height 8640)"
      for t in 1 2; do timed objects "t$t" "$dir" "$t" "${big_track_args[@]}"; done ;;
    overlap)
      dir="$(scene objects-1242x375 "${big_scene_args[@]}" --width 1242 --height 375)"
      for t in 1 2; do timed overlap "t$t" "$dir" "$t" "${big_track_args[@]}"; done ;;
    threads)
      dir="$(scene three-by-300 --classes Car,Pedestrian,Cyclist --objects 300,300,300 --frames 200 \
             --embedding-dim 128)"
      for t in 1 2; do timed threads "t$t" "$dir" "$t"; done
      # The ceiling: the same 1-thread run twice at once, as separate processes (no hand-offs).
      timed threads-pair a "$dir" 1 & pair_a=$!
      timed threads-pair b "$dir" 1 & pair_b=$!
      wait "$pair_a" && wait "$pair_b" || { echo "bench-scale: the paired 1-thread runs failed" >&2; exit 1; } ;;
    rss-track)
      for n in 100000 1000000; do
        dir="$(long_scene "$n")"
        rss rss-track "$n" "$track" "$dir/detections.txt" -c synthetic -q -o "$out/runs/rss-track-$n.txt"
      done ;;
    rss-replay)
      dir="$(long_scene 1000000)"
      rss rss-replay 1000000 unshare -n bash -c 'ip link set lo up; exec "$@"' replay \
        "$replay" "$dir/detections.txt" -c synthetic --max-speed --wait-subscribers 0 -q --domain 68 ;;
  esac
done

python3 - "$results" "$out/scale.json" "$out/scale.md" "$version" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
json.dump({"version": sys.argv[4], "results": rows}, open(sys.argv[2], "w"), indent=1)
with open(sys.argv[3], "w") as md:
    md.write(f"# bench-scale ({sys.argv[4]})\n\n| figure | run | value |\n|---|---|---|\n")
    by, pair = {}, []
    for r in rows:
        if r["figure"].endswith("-pair"):
            pair.append(r["us_per_frame"])
            md.write(f"| {r['figure']} | 1 thread, process {r['label']} of 2 at once | "
                     f"{r['us_per_frame'] / 1000:.2f} ms per frame |\n")
        elif "us_per_frame" in r:
            md.write(f"| {r['figure']} | {r['threads']} thread(s) | {r['us_per_frame'] / 1000:.2f} ms per frame "
                     f"({r['match_us_per_frame'] / 1000:.2f} ms matching) |\n")
            by.setdefault(r["figure"], {})[r["threads"]] = r["us_per_frame"]
        else:
            md.write(f"| {r['figure']} | {r['label']} frames | max RSS {r['max_rss_mb']} MB ({r['seconds']} s) |\n")
    for f, t in by.items():
        if 1 in t and 2 in t:
            md.write(f"| {f} | 2 threads over 1 | {t[1] / t[2]:.2f}x |\n")
            if f == "threads" and len(pair) == 2:
                md.write(f"| {f} | 2 processes over 1 (the ceiling) | {2 * t[1] / (sum(pair) / 2):.2f}x |\n")
print(open(sys.argv[3]).read())
EOF
