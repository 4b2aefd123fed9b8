#!/usr/bin/env bash
# The soak: a long run of replay -> tracker -> record, with the memory of every process sampled
# as it goes, and nothing lost. See --help.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"

usage() {
  cat <<'EOF'
tools/soak.sh: a soak of the CORT DDS pipeline: cort-replay -> cort-tracker -> cort-record.

The input is one synthetic 3-class scene (cort-synth, about 10 detections per frame, 16-d
embeddings, so stage 2 runs) replayed as SEQUENCES streams one after another, each a new stream
name: the tracker starts, ends and forgets a stream per sequence, the recorder writes a file per
stream. Every process runs at full speed with RELIABLE back-pressure end to end (cort-replay
--max-speed, cort-tracker --lossless), so nothing may be lost.

While it runs, the resident memory (VmRSS) and thread count of cort-tracker and cort-record are
sampled every second into DIR/memory.csv; the report gives them at the start (once the first
stream is done), in the middle (half the streams done) and at the end. Checks, each failing the run:
  - every frame published is recorded (the recorder's --stats frames = SEQUENCES x FRAMES);
  - nothing dropped, lost or refused anywhere (the tracker's and recorder's --stats);
  - every recorded file equals cort-track's result for the scene, byte for byte.

Options:
  --frames N      frames per sequence (default 20000)
  --sequences N   sequences (streams) replayed one after another (default 50: 1,000,000 frames)
  --domain N      DDS domain id (default 78)
  --out DIR       work and result folder (default out/soak)
  -h, --help      this text

DDS: the profile of $FASTRTPS_DEFAULT_PROFILES_FILE when it is set, else deploy/dds/loopback.xml
(nothing leaves this host). Writes DIR/soak.json and DIR/soak.md. Build first (tools/build.sh):
this script does not install or build.
EOF
}

frames=20000
sequences=50
domain=78
out="$root/out/soak"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --frames) frames="$2"; shift 2 ;;
    --sequences) sequences="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "soak: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$frames" "$sequences" "$domain"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "soak: '$n' is not a non-negative integer" >&2; exit 2; }
done
(( frames > 0 && sequences > 0 && sequences <= 10000 )) || { echo "soak: --frames must be positive, --sequences 1..10000" >&2; exit 2; }

synth="$build/tools/synth/cort-synth"
track="$build/tools/cort-track"
replay="$build/tools/cort-replay/cort-replay"
record="$build/tools/cort-record/cort-record"
tracker="$build/services/tracker/cort-tracker"
for b in "$synth" "$track" "$replay" "$record" "$tracker"; do
  [[ -x "$b" ]] || { echo "soak: $b is missing: build first (tools/build.sh)" >&2; exit 1; }
done
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/deploy/dds/loopback.xml}"

rm -rf "$out" && mkdir -p "$out/input/detections" "$out/input/embeddings" "$out/live"
pids=()
cleanup() {
  for p in "${pids[@]:-}"; do [[ -n "$p" ]] && kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "soak: scene of $frames frames..." >&2
"$synth" --classes Car,Pedestrian,Cyclist --objects 6,4,2 --frames "$frames" --embedding-dim 16 --seed 11 \
  --output "$out/scene" >/dev/null
"$track" "$out/scene/detections.txt" -e "$out/scene/embeddings.csv" -c synthetic -q -o "$out/cort-track.txt"
# One file per stream, all the same scene (links: the input costs one copy on disk).
for ((i = 0; i < sequences; ++i)); do
  name=$(printf 's%05d' "$i")
  ln -s "$out/scene/detections.txt" "$out/input/detections/$name.txt"
  ln -s "$out/scene/embeddings.csv" "$out/input/embeddings/$name.csv"
done
total=$((frames * sequences))

"$record" -o "$out/live" --expect-frames "$total" --domain "$domain" --idle-timeout 60 \
  --stats "$out/record.json" -q >"$out/record.log" 2>&1 &
rec=$!
pids+=("$rec")
"$tracker" -c synthetic --domain "$domain" --embeddings --join-wait-ms 1000 --wait-subscribers 1 --wait-timeout 60 \
  --idle-timeout 60 --lossless --stats "$out/tracker.json" >"$out/tracker.log" 2>&1 &
trk=$!
pids+=("$trk")

# Memory and threads of both services, once a second, until the recorder exits.
sample() {  # PID -> "rss_kib threads", or nothing once it has exited
  awk '/^VmRSS:/ {r = $2} /^Threads:/ {t = $2} END {if (r != "") print r, t}' "/proc/$1/status" 2>/dev/null || true
}
echo "seconds,recorded_files,tracker_rss_kib,tracker_threads,record_rss_kib,record_threads" >"$out/memory.csv"
(
  start=$(date +%s)
  while kill -0 "$rec" 2>/dev/null; do
    t=$(sample "$trk"); r=$(sample "$rec")
    files=$(find "$out/live" -name '*.txt' | wc -l)
    [[ -n "$t" && -n "$r" ]] && echo "$(( $(date +%s) - start )),$files,${t// /,},${r// /,}" >>"$out/memory.csv"
    sleep 1
  done
) &
sampler=$!

echo "soak: replaying $sequences sequences x $frames frames = $total frames..." >&2
began=$(date +%s)
"$replay" "$out/input/detections" -e "$out/input/embeddings" -c synthetic --domain "$domain" --wait-timeout 60 \
  --max-speed --stats "$out/replay.json" >"$out/replay.log" 2>&1 ||
  { echo "soak: cort-replay failed:" >&2; tail -5 "$out/replay.log" >&2; exit 1; }
wait "$rec" || { echo "soak: cort-record failed:" >&2; tail -5 "$out/record.log" >&2; exit 1; }
kill -TERM "$trk" 2>/dev/null || true
wait "$trk" || { echo "soak: cort-tracker failed:" >&2; tail -5 "$out/tracker.log" >&2; exit 1; }
wait "$sampler" 2>/dev/null || true
pids=()
seconds=$(( $(date +%s) - began ))

python3 - "$out" "$sequences" "$frames" "$seconds" <<'PY'
import csv, filecmp, json, os, sys
out, sequences, frames, seconds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
rows = [r for r in csv.DictReader(open(os.path.join(out, "memory.csv")))]
def at(files):  # the first sample once `files` result files exist (file k opens when stream k-1 is done)
    for r in rows:
        if int(r["recorded_files"]) >= files:
            return r
    return rows[-1] if rows else None
points = {"start": at(min(2, sequences)), "middle": at(sequences // 2 + 1), "end": rows[-1] if rows else None}
tracker = json.load(open(os.path.join(out, "tracker.json")))
record = json.load(open(os.path.join(out, "record.json")))
reference = os.path.join(out, "cort-track.txt")
names = sorted(n for n in os.listdir(os.path.join(out, "live")) if n.endswith(".txt"))
different = [n for n in names if not filecmp.cmp(os.path.join(out, "live", n), reference, shallow=False)]
def figure(stats, key):
    v = stats.get(key, 0)
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else 0
bad_tracker = {k: figure(tracker, k) for k in ("dropped", "lost", "publish_failures", "invalid_frames", "class_table_mismatches", "iou_only_late", "iou_only_overflow", "invalid_embeddings", "stale_embeddings", "mismatched_embeddings", "refused_samples", "refused_frames", "refused_streams", "dds_rejected", "duplicate_frames", "frame_jumps") if figure(tracker, k)}
bad_record = {k: figure(record, k) for k in ("invalid", "unconfigured", "gaps", "missing_frames", "dropped", "lost", "refused", "refused_frames", "refused_streams", "dds_rejected", "unrecordable", "repeated") if figure(record, k)}
total = sequences * frames
checks = {
    "every frame recorded": figure(record, "frames") == total,
    "one file per stream": len(names) == sequences,
    "every file equal to cort-track": not different and len(names) == sequences,
    "nothing dropped, lost or refused": not bad_tracker and not bad_record,
}
report = {
    "frames": total, "sequences": sequences, "frames_per_sequence": frames, "seconds": seconds,
    "recorded_frames": figure(record, "frames"), "files": len(names), "different_files": different,
    "memory": {k: ({"tracker_rss_kib": int(v["tracker_rss_kib"]), "tracker_threads": int(v["tracker_threads"]),
                    "record_rss_kib": int(v["record_rss_kib"]), "record_threads": int(v["record_threads"]),
                    "seconds": int(v["seconds"]), "recorded_files": int(v["recorded_files"])} if v else None)
               for k, v in points.items()},
    "tracker_problems": bad_tracker, "record_problems": bad_record, "checks": checks,
}
json.dump(report, open(os.path.join(out, "soak.json"), "w"), indent=2)
lines = [f"CORT soak: {total:,} frames ({sequences} streams x {frames:,}) in {seconds} s, "
         f"{figure(record, 'frames'):,} recorded, {len(names)} files.", "",
         "| point | seconds | files | tracker RSS MiB | tracker threads | recorder RSS MiB | recorder threads |",
         "|---|---|---|---|---|---|---|"]
for k, v in report["memory"].items():
    if v:
        lines.append(f"| {k} | {v['seconds']} | {v['recorded_files']} | {v['tracker_rss_kib'] / 1024:.1f} | "
                     f"{v['tracker_threads']} | {v['record_rss_kib'] / 1024:.1f} | {v['record_threads']} |")
lines.append("")
lines += [f"- {name}: {'yes' if ok else 'NO'}" for name, ok in checks.items()]
open(os.path.join(out, "soak.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
sys.exit(0 if all(checks.values()) else 1)
PY
