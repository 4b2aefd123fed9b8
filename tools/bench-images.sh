#!/usr/bin/env bash
# Images over DDS, measured: the one-hop time of cort/images (raw bgr8 and JPEG) and of the
# bounded SharedImage with Fast DDS data-sharing off and on, at 1242x375 and 1280x720, at 30 Hz
# and as fast as flow control allows. See --help.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"

usage() {
  cat <<'EOF2'
tools/bench-images.sh: one DDS hop of an image, publisher write -> subscriber take, on this host.

Every run is cort-ping (a publisher and its forked subscriber) with one of these payloads:
  bgr8        cort::msg::Image as cort/images carries it, raw pixels: vision::toImageMessage
              copies them in (prepare), Fast DDS serializes, sends over the SHM transport and
              deserializes, vision::fromImageMessage copies them out (consume)
  jpeg        the same with JPEG (--jpeg-quality, default 90): prepare is the encoding, consume
              the decoding; the hop carries the JPEG bytes
  shared-off  cort::msg::SharedImage (idl/cort_shared_image.idl, bounded and plain), written
              through loan_sample and taken with loans, data-sharing off: the SHM transport
  shared-on   the same with Fast DDS data-sharing on: the reader reads the writer's sample pool
for each size (default 1242x375 and 1280x720) and pace (30 Hz, and "max": as fast as RELIABLE
flow control allows, an acknowledgment wait every 2 images). QoS: cort/images' (imagesQos),
RELIABLE. Each run sends --warmup images first, not measured (the first images after matching
take 100-300 ms while memory is touched for the first time), then --count measured ones.

Options:
  --count N         measured images per run (default 300)
  --warmup N        images sent first and not measured (default 30)
  --rounds N        repeat every run N times, interleaved; the table shows medians (default 1)
  --sizes LIST      comma list of WIDTHxHEIGHT (default 1242x375,1280x720)
  --only LIST       comma list of payloads: bgr8,jpeg,shared-off,shared-on (default: all)
  --paces LIST      comma list of 30hz,max (default: both)
  --jpeg-quality Q  JPEG quality (default 90)
  --domain N        DDS domain id (default 69)
  --out DIR         work and result folder (default out/bench-images)
  -h, --help        this text

DDS: every process runs on the Fast DDS profile of $FASTRTPS_DEFAULT_PROFILES_FILE when it is set,
else on deploy/dds/loopback.xml (nothing leaves the host). Run it inside /work/bin/isolated (or
any private network namespace) on a shared machine.

Writes DIR/images.md (the table it prints) and DIR/images.json; every figure comes from
cort-ping's --stats JSON (DIR/runs/*.json, kept). Build first (tools/build.sh, Release: figures
from another build type are flagged).
EOF2
}

count=300
warmup=30
rounds=1
sizes="1242x375,1280x720"
only="bgr8,jpeg,shared-off,shared-on"
paces="30hz,max"
quality=90
domain=69
out="$root/out/bench-images"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --count) count="$2"; shift 2 ;;
    --warmup) warmup="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --paces) paces="$2"; shift 2 ;;
    --jpeg-quality) quality="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench-images: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$count" "$warmup" "$rounds" "$quality" "$domain"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "bench-images: '$n' is not a non-negative integer" >&2; exit 2; }
done
(( count > 0 && rounds > 0 )) || { echo "bench-images: --count and --rounds must be positive" >&2; exit 2; }

ping="$build/tools/cort-ping/cort-ping"
[[ -x "$ping" ]] || { echo "bench-images: $ping is missing: build first (tools/build.sh)" >&2; exit 1; }
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
[[ "$build_type" == Release ]] ||
  echo "bench-images: warning: the build is '${build_type:-unknown}', not Release: figures are not representative" >&2

export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/deploy/dds/loopback.xml}"
mkdir -p "$out/runs"
rm -f "$out"/runs/*.json

IFS=, read -r -a size_list <<<"$sizes"
IFS=, read -r -a payload_list <<<"$only"
IFS=, read -r -a pace_list <<<"$paces"
failed=()
for ((round = 1; round <= rounds; ++round)); do
  for size in "${size_list[@]}"; do
    for payload in "${payload_list[@]}"; do
      case "$payload" in
        bgr8) args=(--payload image --encoding bgr8) ;;
        jpeg) args=(--payload image --encoding jpeg --jpeg-quality "$quality") ;;
        shared-off) args=(--payload shared-image --data-sharing off) ;;
        shared-on) args=(--payload shared-image --data-sharing on) ;;
        *) echo "bench-images: unknown payload '$payload' (bgr8, jpeg, shared-off, shared-on)" >&2; exit 2 ;;
      esac
      for pace in "${pace_list[@]}"; do
        case "$pace" in
          30hz) rate=30 ;;
          max) rate=0 ;;
          *) echo "bench-images: unknown pace '$pace' (30hz, max)" >&2; exit 2 ;;
        esac
        name="$size-$payload-$pace-$round"
        echo "bench-images: $name ($warmup + $count images)..." >&2
        # Exit 1 is a lost image (reported in the table) or a failure (then no JSON).
        "$ping" "${args[@]}" --size "$size" --rate "$rate" --count "$count" --warmup "$warmup" \
          --domain "$domain" --stats "$out/runs/$name.json" >"$out/runs/$name.log" 2>&1 || true
        [[ -s "$out/runs/$name.json" ]] || { failed+=("$name"); cat "$out/runs/$name.log" >&2; }
      done
    done
  done
done

python3 - "$out" "$build_type" "$FASTRTPS_DEFAULT_PROFILES_FILE" "$(nproc)" "$count" "$warmup" "$rounds" "$quality" \
  "$sizes" "$only" "$paces" <<'PY'
import datetime, glob, json, os, statistics, sys
out, build_type, profile, cores, count, warmup, rounds, quality, sizes, only, paces = sys.argv[1:]
runs = {}
for path in sorted(glob.glob(os.path.join(out, "runs", "*.json"))):
    # SIZE-PAYLOAD-PACE-ROUND.json; PAYLOAD may hold a dash (shared-on).
    size, rest = os.path.basename(path)[:-5].split("-", 1)
    payload, pace, _round = rest.rsplit("-", 2)
    try:
        runs.setdefault((size, payload, pace), []).append(json.load(open(path)))
    except ValueError:
        pass  # a failed run (reported below): no figures

def med(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None

rows, table = [], []
for size in sizes.split(","):
    for payload in only.split(","):
        for pace in paces.split(","):
            rs = runs.get((size, payload, pace), [])
            if not rs:
                continue
            row = {
                "size": size, "payload": payload, "pace": pace, "rounds": len(rs),
                "count": rs[0]["count"], "received": sum(r["received"] for r in rs),
                "sent": sum(r["count"] for r in rs), "lost": sum(r["lost"] for r in rs),
                "bad_images": sum(r["image"]["bad_images"] for r in rs),
                "hop_p50_us": med([r["latency_us"]["p50"] for r in rs]),
                "hop_p99_us": med([r["latency_us"]["p99"] for r in rs]),
                "hop_p50_range_us": [min(r["latency_us"]["p50"] for r in rs), max(r["latency_us"]["p50"] for r in rs)],
                "images_per_s": med([r["arrival_fps"] for r in rs]),
                "bytes": med([r["image"]["bytes_mean"] for r in rs]),
                "prepare_p50_us": med([r["prepare_us"]["p50"] for r in rs]),
                "prepare_p99_us": med([r["prepare_us"]["p99"] for r in rs]),
                "consume_p50_us": med([r["consume_us"]["p50"] for r in rs]),
                "consume_p99_us": med([r["consume_us"]["p99"] for r in rs]),
            }
            # What an image costs from the publisher's cv::Mat to the subscriber's: a sum of medians.
            row["total_p50_us"] = row["prepare_p50_us"] + row["hop_p50_us"] + row["consume_p50_us"]
            rows.append(row)
            ms = lambda us: "%.2f" % (us / 1000.0)
            rng = "" if len(rs) == 1 else " [%s-%s]" % (ms(row["hop_p50_range_us"][0]), ms(row["hop_p50_range_us"][1]))
            table.append("| %s | %s | %s | %d/%d | %s%s | %s | %.0f | %s | %s / %s | %s / %s | %s |" % (
                size, payload, pace, row["received"], row["sent"], ms(row["hop_p50_us"]), rng, ms(row["hop_p99_us"]),
                row["images_per_s"], "{:,}".format(int(round(row["bytes"]))), ms(row["prepare_p50_us"]), ms(row["prepare_p99_us"]),
                ms(row["consume_p50_us"]), ms(row["consume_p99_us"]), ms(row["total_p50_us"])))
now = datetime.datetime.now(datetime.timezone.utc)
load = os.getloadavg()[0]
head = [
    "CORT images over DDS, %s, %s cores (load %.1f), build %s, profile %s." % (now.strftime("%Y-%m-%dT%H:%MZ"), cores, load, build_type, profile),
    "One hop = publisher write -> subscriber take, same host, RELIABLE, %s measured images per run after %s warm-up, %s round(s) (medians; p50 range in brackets)." % (count, warmup, rounds),
    "prepare = making the message (bgr8: copy in; jpeg: encode q%s; shared: loan + copy in); consume = back to a cv::Mat (copy out; jpeg: decode);" % quality,
    "total = prepare + hop + consume p50 (cv::Mat to cv::Mat). Times in ms. At max speed a hop includes waiting behind a slower subscriber (JPEG decoding).",
    "",
    "| size | payload | pace | received | hop p50 ms | hop p99 ms | images/s | bytes | prepare p50 / p99 ms | consume p50 / p99 ms | total p50 ms |",
    "|---|---|---|---|---|---|---|---|---|---|---|",
]
text = "\n".join(head + table) + "\n"
open(os.path.join(out, "images.md"), "w").write(text)
print(text, end="")
json.dump({"date": now.isoformat(), "cores": int(cores), "load": load, "build": build_type, "dds_profile": profile,
           "count": int(count), "warmup": int(warmup), "rounds": int(rounds), "jpeg_quality": int(quality), "runs": rows},
          open(os.path.join(out, "images.json"), "w"), indent=1)
PY
echo "bench-images: wrote $out/images.md and $out/images.json" >&2
if (( ${#failed[@]} )); then
  echo "bench-images: FAILED runs (no result): ${failed[*]}" >&2
  exit 1
fi
