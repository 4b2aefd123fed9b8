#!/usr/bin/env bash
# The pipeline benchmark mode: end-to-end latency and throughput of the DDS tracking service on
# this host, measured side by side in one run. See --help.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"

usage() {
  cat <<'EOF'
tools/bench-pipeline.sh: end-to-end latency and throughput of the CORT DDS pipeline.

  cort-replay --(detections published)--> cort-tracker [--> cort-solver x3] --(tracks)--> cort-record

For each pace (10 Hz, and as fast as RELIABLE flow control allows) it runs, one after another:
  ddsperf  (10 Hz only) Eclipse Cyclone DDS's ddsperf ping-pong: a 2 kB round trip (two hops,
           reliable, taken in the listener) between two processes: the floor another DDS reaches
           on this machine. On loopback only (services/examples/cyclone_peer/cyclonedds-loopback.xml:
           lo, no multicast). Needs ddsperf (Debian cyclonedds-tools, tools/install-deps.sh); skipped
           with a warning when it is missing
  ping     cort-ping: one bare DDS hop with the same message type and QoS, no tracking (the floor;
           the pipeline has two such hops). Its notes split the hop at the reader's listener:
           "dds" is stamp -> the listener took the sample (transport and Fast DDS), "hand-off"
           the listener -> the consumer thread has it (the queue)
  threads  the pipeline, every class group solved by threads in cort-tracker
  remote   the pipeline, each class group solved by its own cort-solver process
At full speed, cort-replay --max-speed and cort-tracker --lossless give back-pressure end to end
(recorder -> tracker -> replay), so the run goes at the pace of its slowest part and the
throughput is the most frames per second the chain sustains without loss.
Latency is cort-record's now - stamp_ns (stamped by cort-replay just before publishing), i.e.
detections published -> tracks received, on the steady clock. Throughput is the recorder's
arrival rate over the run at full speed; "lost" counts frames published but not recorded
(RELIABLE flow control: 0 is expected, and is checked). Every recorded result file is compared
with cort-track's on the same input: they must be identical.

Input: a synthetic 3-class scene written by cort-synth (6 cars, 4 pedestrians, 2 cyclists,
about 10 detections per frame), deterministic.

Options:
  --frames-10hz N   frames per 10 Hz run (default 600: one minute each)
  --frames-max N    frames per full-speed run (default 20000)
  --embeddings      also publish 16-d embeddings; the tracker joins them (stage 2 on)
  --busy-poll       tracker, solvers, recorder and the ping subscriber poll instead of sleeping
                    (--busy-poll on each: no wake-up latency, cores kept busy)
  --only LIST       comma list of scenarios to run: ddsperf,ping,threads,remote (default: all)
  --pipeline-depth N  remote: cort-tracker --pipeline-depth N, frames of the stream in flight to
                    the solvers at once (default 16, cort-tracker's default; 1 = one round trip per frame)
  --state-period N  remote: cort-solver --state-period N, frames of a stream between two published
                    track states (default the solver's, 10; 0: none, state recovery off)
  --domain N        DDS domain id (default 77); every process of the run uses it
  --security DIR    DDS Security: every process runs with its role's profile DIR/ROLE, DIR being
                    what deploy/security/make-security.sh made (authenticated, encrypted);
                    tools/bench-security.sh compares secured and plain runs
  --netns           across hosts: cort-tracker, the cort-solvers, and cort-replay with cort-record
                    each in a network namespace of its own (tools/netns-hosts.sh: veth pairs
                    through a private bridge, a private /dev/shm each; needs root), on
                    deploy/dds/multihost-udp.xml (UDP only) unless FASTRTPS_DEFAULT_PROFILES_FILE
                    is set. Every hop of the pipeline then crosses a veth. Runs the threads and
                    remote scenarios only (ping and ddsperf are one host's floor)
  --out DIR         work and result folder (default out/bench-pipeline)
  -h, --help        this text

DDS: every process runs on the Fast DDS profile of $FASTRTPS_DEFAULT_PROFILES_FILE when it is set,
else on deploy/dds/loopback.xml (UDP on 127.0.0.1 only, no multicast, data over shared memory:
no DDS traffic leaves this host), or with --netns on deploy/dds/multihost-udp.xml (the
namespaces have no link but theirs). deploy/dds/README.md describes the profiles.

Writes DIR/bench.json and DIR/bench.md (the table it prints). Every figure comes from the
processes' --stats JSON files (DIR/ping-PACE.json, DIR/SCENARIO-PACE/record.json and
tracker.json, kept with the logs), never from their printed lines; python3 reads them. ddsperf
has no such file: its figures come from its per-second lines (DIR/ddsperf-ping.log): p50 is the
median of the per-second medians (weighted by count), max the largest round trip, and p99 the
k-th largest of the per-second maxima (k = 1 % of the pings), a lower bound of the true p99. Build first (tools/build.sh); this
script does not install or build. Figures are only meaningful from a Release (-O3) build on an
otherwise idle machine.
EOF
}

frames_10hz=600
frames_max=20000
embeddings=0
busy=()
depth=(--pipeline-depth 16)
only="ddsperf,ping,threads,remote"
domain=77
security=""
netns=0
state_period=()
out="$root/out/bench-pipeline"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --frames-10hz) frames_10hz="$2"; shift 2 ;;
    --frames-max) frames_max="$2"; shift 2 ;;
    --embeddings) embeddings=1; shift ;;
    --busy-poll) busy=(--busy-poll); shift ;;
    --only) only="$2"; shift 2 ;;
    --pipeline-depth) depth=(--pipeline-depth "$2"); shift 2 ;;
    --state-period) state_period=(--state-period "$2"); shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --security) security="$2"; shift 2 ;;
    --netns) netns=1; shift ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench-pipeline: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$frames_10hz" "$frames_max" "$domain"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "bench-pipeline: '$n' is not a non-negative integer" >&2; exit 2; }
done
(( frames_10hz > 0 && frames_max > 0 )) || { echo "bench-pipeline: frame counts must be positive" >&2; exit 2; }

synth="$build/tools/synth/cort-synth"
track="$build/tools/cort-track"
replay="$build/tools/cort-replay/cort-replay"
record="$build/tools/cort-record/cort-record"
ping="$build/tools/cort-ping/cort-ping"
cyclone_config="$root/services/examples/cyclone_peer/cyclonedds-loopback.xml"
tracker="$build/services/tracker/cort-tracker"
solver="$build/services/solver/cort-solver"
for b in "$synth" "$track" "$replay" "$record" "$ping" "$tracker" "$solver"; do
  [[ -x "$b" ]] || { echo "bench-pipeline: $b is missing: build first (tools/build.sh)" >&2; exit 1; }
done
if grep -q 'CMAKE_BUILD_TYPE:STRING=Release' "$build/CMakeCache.txt" 2>/dev/null; then build_type=Release; else
  build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
  echo "bench-pipeline: warning: the build is '${build_type:-unknown}', not Release: figures are not representative" >&2
fi

# --security DIR: each process's role profile (deploy/security/README.md), e.g. $(sec tracker).
if [[ -n "$security" ]]; then
  security="$(cd "$security" && pwd)" || { echo "bench-pipeline: --security: no directory '$security'" >&2; exit 2; }
fi
sec() { [[ -z "$security" ]] || printf -- '--security\n%s\n' "$security/$1"; }
mapfile -t sec_ping < <(sec ping)
mapfile -t sec_replay < <(sec replay)
mapfile -t sec_tracker < <(sec tracker)
mapfile -t sec_solver < <(sec solver)
mapfile -t sec_record < <(sec recorder)

# The loopback-only DDS profile unless the caller chose one (deploy/dds/README.md); across
# namespaces the UDP-only one.
if (( netns )); then default_profile="$root/deploy/dds/multihost-udp.xml"; else default_profile="$root/deploy/dds/loopback.xml"; fi
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$default_profile}"

mkdir -p "$out"
config=synthetic
groups=(Car Pedestrian Cyclist)
pids=()
hosts_pid=""
cleanup() {
  for p in "${pids[@]:-}"; do [[ -n "$p" ]] && kill "$p" 2>/dev/null || true; done
  [[ -z "$hosts_pid" ]] || kill "$hosts_pid" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Where each process runs: this host, or with --netns its namespace ("host"), e.g.
# "${on_tracker[@]}" cort-tracker ...
on_tracker=() on_solver=() on_io=()
if (( netns )); then
  hosts="$out/hosts"
  rm -f "$hosts/ready"  # a previous run's
  "$root/tools/netns-hosts.sh" hold "$hosts" tracker solver io 2>"$out/hosts.log" &
  hosts_pid=$!
  while [[ ! -e "$hosts/ready" ]]; do
    kill -0 "$hosts_pid" 2>/dev/null || { cat "$out/hosts.log" >&2; echo "bench-pipeline: --netns: no namespaces" >&2; exit 1; }
    sleep 0.05
  done
  on_tracker=("$root/tools/netns-hosts.sh" exec "$hosts" tracker)
  on_solver=("$root/tools/netns-hosts.sh" exec "$hosts" solver)
  on_io=("$root/tools/netns-hosts.sh" exec "$hosts" io)
fi

# A figure of a process's --stats JSON: json_num FILE KEY[.KEY...] [KEY...]: the sum of the
# keys' values, empty when the file or a key is missing. Every figure of this script comes from
# these files, never from printed text.
json_num() {
  python3 - "$@" <<'PY' 2>/dev/null || true
import json, sys
try:
    stats = json.load(open(sys.argv[1]))
    total = 0
    for path in sys.argv[2:]:
        v = stats
        for key in path.split("."):
            v = v[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise KeyError(path)
        total += v
    print(total)
except (OSError, ValueError, KeyError, TypeError):
    pass
PY
}

scene() {  # scene DIR FRAMES
  local dir="$1" n="$2"
  [[ -f "$dir/scene.txt" ]] && grep -q "^frames: $n " "$dir/scene.txt" && return 0
  "$synth" --classes Car,Pedestrian,Cyclist --objects 6,4,2 --frames "$n" --embedding-dim 16 --seed 11 \
    --output "$dir" >/dev/null
}

rows=()
json_rows=()
fmt() { [[ "$1" == - ]] && { printf -- '-'; return; }; [[ -n "$1" ]] && printf '%.0f' "$1" || printf '?'; }
fmt2() { [[ -n "$1" ]] && printf '%.2f' "$1" || printf '?'; }
add_row() {  # scenario pace frames received p50 p99 max fps extra
  rows+=("| $1 | $2 | $3 | $4 | $(fmt "$5") | $(fmt "$6") | $(fmt "$7") | $(fmt "$8") | $9 |")
  local j=() v
  for v in "$3" "$4" "$5" "$6" "$7" "$8"; do [[ "$v" == - ]] && v=""; j+=("${v:-null}"); done
  json_rows+=("{\"scenario\":\"$1\",\"pace\":\"$2\",\"frames\":${j[0]},\"received\":${j[1]},\"p50_us\":${j[2]},\"p99_us\":${j[3]},\"max_us\":${j[4]},\"fps\":${j[5]},\"notes\":\"$9\"}")
}

run_ping() {  # pace_name rate frames
  local name="$1" rate="$2" n="$3" j="$out/ping-$1.json"
  echo "bench-pipeline: ping $name ($n messages)..." >&2
  "$ping" --rate "$rate" --count "$n" --detections 10 --domain "$domain" --stats "$j" "${busy[@]}" "${sec_ping[@]}" >"$out/ping-$name.log" 2>&1 ||
    { echo "bench-pipeline: cort-ping failed:" >&2; cat "$out/ping-$name.log" >&2; exit 1; }
  add_row ping "$name" "$n" "$(json_num "$j" received)" "$(json_num "$j" latency_us.p50)" "$(json_num "$j" latency_us.p99)" \
    "$(json_num "$j" latency_us.max)" "$(json_num "$j" arrival_fps)" \
    "one hop, no tracking; dds p50 $(fmt "$(json_num "$j" dds_hop_us.p50)") p99 $(fmt "$(json_num "$j" dds_hop_us.p99)"), hand-off p50 $(fmt "$(json_num "$j" handoff_us.p50)") p99 $(fmt "$(json_num "$j" handoff_us.p99)") us"
}

# ddsperf's ping-pong (Cyclone DDS, another vendor) at 10 Hz with 2 kB samples: the floor. Both
# processes on loopback only (lo, no multicast: the cyclone_peer example's configuration).
run_ddsperf() {  # pings
  local n="$1" log="$out/ddsperf-ping.log"
  if ! command -v ddsperf >/dev/null; then
    echo "bench-pipeline: warning: ddsperf is missing (Debian cyclonedds-tools: tools/install-deps.sh); no floor row" >&2
    return 0
  fi
  echo "bench-pipeline: ddsperf ping-pong 10 Hz ($n round trips)..." >&2
  local seconds=$(( (n + 9) / 10 ))
  CYCLONEDDS_URI="file://$cyclone_config" ddsperf -i "$domain" -D $((seconds + 15)) pong >"$out/ddsperf-pong.log" 2>&1 &
  local pong=$!
  pids=("$pong")
  CYCLONEDDS_URI="file://$cyclone_config" ddsperf -i "$domain" -D "$seconds" -Qminmatch:1 -Qinitwait:10 \
    ping 10Hz size 2k >"$log" 2>&1 || { echo "bench-pipeline: ddsperf ping failed:" >&2; cat "$log" >&2; kill "$pong" 2>/dev/null; exit 1; }
  kill -INT "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  pids=()
  local figures
  figures=$(python3 - "$log" <<'PY'
import math, re, sys
rows = []
for line in open(sys.argv[1]):
    m = re.search(r" size \d+ mean [\d.]+us min [\d.]+us 50% ([\d.]+)us .* max ([\d.]+)us cnt (\d+)", line)
    if m:
        rows.append((float(m.group(1)), float(m.group(2)), int(m.group(3))))
total = sum(c for _, _, c in rows)
if total == 0:
    print("0 null null null"); sys.exit()
medians = sorted((p50, c) for p50, _, c in rows)
acc, p50 = 0, medians[-1][0]
for v, c in medians:
    acc += c
    if 2 * acc >= total:
        p50 = v; break
maxima = sorted((mx for _, mx, _ in rows), reverse=True)
k = max(1, math.ceil(total / 100))
print(total, p50, maxima[min(k, len(maxima)) - 1], maxima[0])
PY
)
  local count p50 p99 max
  read -r count p50 p99 max <<<"$figures"
  [[ "$p50" == null ]] && p50="" && p99="" && max=""
  add_row ddsperf 10hz "$n" "$count" "$p50" "$p99" "$max" - \
    "Cyclone DDS round trip (two hops), 2 kB, listener; p99 from per-second maxima (a lower bound)"
}

run_pipeline() {  # mode(threads|remote) pace_name replay_pace_args frames
  local mode="$1" name="$2" pace="$3" n="$4"
  local dir="$out/$mode-$name" input="$out/scene-$n"
  echo "bench-pipeline: $mode $name ($n frames)..." >&2
  rm -rf "$dir" && mkdir -p "$dir"
  local emb_replay=() emb_tracker=() remote=()
  if (( embeddings )); then emb_replay=(-e "$input/embeddings.csv"); emb_tracker=(--embeddings --join-wait-ms 50); fi
  pids=()
  "${on_io[@]}" "$record" -o "$dir/live" --latency --expect-frames "$n" --domain "$domain" --idle-timeout 30 \
    --stats "$dir/record.json" -q "${busy[@]}" "${sec_record[@]}" >"$dir/record.log" 2>&1 &
  local rec=$!
  pids+=("$rec")
  if [[ "$mode" == remote ]]; then
    for g in "${groups[@]}"; do
      "${on_solver[@]}" "$solver" --group "$g" --domain "$domain" "${busy[@]}" "${state_period[@]}" "${sec_solver[@]}" >"$dir/solver-$g.log" 2>&1 &
      pids+=($!)
    done
    remote=(--remote-groups all --wait-solvers 30 --solver-timeout-ms 2000 "${depth[@]}")
  fi
  # Start-up chain: the tracker subscribes to detections only once the recorder (and the solvers)
  # are matched, and cort-replay waits for the tracker's readers, so no frame is published early.
  "${on_tracker[@]}" "$tracker" -c "$config" --frames "$n" --domain "$domain" --wait-subscribers 1 --wait-timeout 30 --idle-timeout 20 --lossless \
    --stats "$dir/tracker.json" "${emb_tracker[@]}" "${remote[@]}" "${busy[@]}" "${sec_tracker[@]}" >"$dir/tracker.log" 2>&1 &
  local trk=$!
  pids+=("$trk")
  # shellcheck disable=SC2086
  "${on_io[@]}" "$replay" "$input/detections.txt" "${emb_replay[@]}" -c "$config" --domain "$domain" --wait-timeout 60 -q \
    --stream bench "${sec_replay[@]}" $pace >"$dir/replay.log" 2>&1 ||
    { echo "bench-pipeline: cort-replay failed:" >&2; cat "$dir/replay.log" >&2; exit 1; }
  wait "$trk" || { echo "bench-pipeline: cort-tracker failed:" >&2; cat "$dir/tracker.log" >&2; exit 1; }
  wait "$rec" || { echo "bench-pipeline: cort-record failed:" >&2; cat "$dir/record.log" >&2; exit 1; }
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done  # the solvers
  wait "${pids[@]}" 2>/dev/null || true  # not the --netns hosts' holder
  pids=()

  # Correctness: identical to cort-track on the same input.
  local emb_track=()
  (( embeddings )) && emb_track=(-e "$input/embeddings.csv")
  "$track" "$input/detections.txt" "${emb_track[@]}" -c "$config" -q -o "$dir/cort-track.txt"
  local same=identical
  cmp -s "$dir/live/bench.txt" "$dir/cort-track.txt" || same=DIFFERENT
  local j="$dir/record.json" t="$dir/tracker.json" received dropped failovers remote_frames lost step_mean
  received=$(json_num "$j" frames)
  dropped=$(json_num "$t" dropped publish_failures)
  lost=$(json_num "$t" lost)
  failovers=$(json_num "$t" failovers)
  remote_frames=$(json_num "$t" remote_frames)
  step_mean=$(json_num "$t" step_mean_us)
  local extra="tracks $same to cort-track; step mean $(fmt2 "$step_mean") us; dropped ${dropped:-?}, lost ${lost:-?}"
  [[ "$mode" == remote ]] && extra+="; remote group frames ${remote_frames:-?}, failovers ${failovers:-?}, most frames in flight $(json_num "$t" pipeline_peak)"
  add_row "$mode" "$name" "$n" "$received" "$(json_num "$j" latency_us.p50)" "$(json_num "$j" latency_us.p99)" \
    "$(json_num "$j" latency_us.max)" "$(json_num "$j" arrival_fps)" "$extra"
  if [[ "$same" != identical || "$received" != "$n" || "${dropped:-1}" != 0 || "${lost:-1}" != 0 || ( "$mode" == remote && "${failovers:-1}" != 0 ) ]]; then
    failed+=("$mode $name")
  fi
}

failed=()
want() { [[ ",$only," == *",$1,"* ]] && { (( ! netns )) || [[ "$1" == threads || "$1" == remote ]]; }; }
scene "$out/scene-$frames_10hz" "$frames_10hz"
scene "$out/scene-$frames_max" "$frames_max"
want ddsperf && run_ddsperf "$frames_10hz"
want ping && run_ping 10hz 10 "$frames_10hz"
want threads && run_pipeline threads 10hz "--rate 10" "$frames_10hz"
want remote && run_pipeline remote 10hz "--rate 10" "$frames_10hz"
want ping && run_ping max 0 "$frames_max"
want threads && run_pipeline threads max "--max-speed" "$frames_max"
want remote && run_pipeline remote max "--max-speed" "$frames_max"

{
  echo "CORT pipeline benchmark, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, build $build_type,"
  echo "synthetic scene ~10 detections/frame, $( (( embeddings )) && echo "with 16-d embeddings" || echo "no embeddings (IoU-only)"), $( (( ${#busy[@]} )) && echo "busy polling" || echo "blocking waits")."
  echo "DDS profile: $FASTRTPS_DEFAULT_PROFILES_FILE; DDS Security: ${security:-none}."
  (( netns )) && echo "Across network namespaces (--netns): cort-tracker | cort-solver x3 | cort-replay + cort-record, joined by veth through a bridge."
  echo "Latency = detections published -> tracks received (ping: one bare DDS hop; ddsperf: a Cyclone DDS round trip), microseconds."
  echo
  echo "| scenario | pace | frames | received | p50 us | p99 us | max us | frames/s | notes |"
  echo "|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} | tee "$out/bench.md"
{
  echo "{\"date\":\"$(date -u +%Y-%m-%dT%H:%M:%SZ)\",\"cores\":$(nproc),\"build\":\"$build_type\",\"embeddings\":$embeddings,\"busy_poll\":$( (( ${#busy[@]} )) && echo true || echo false),\"dds_profile\":\"$FASTRTPS_DEFAULT_PROFILES_FILE\",\"security\":\"$security\",\"netns\":$( (( netns )) && echo true || echo false),\"runs\":["
  (IFS=,; echo "${json_rows[*]}")
  echo "]}"
} >"$out/bench.json"
echo "bench-pipeline: wrote $out/bench.md and $out/bench.json" >&2
if (( ${#failed[@]} )); then
  echo "bench-pipeline: FAILED checks (lost frames, drops, failovers or tracks differing from cort-track): ${failed[*]}" >&2
  exit 1
fi
