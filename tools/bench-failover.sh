#!/usr/bin/env bash
# ID switches caused by failovers, with and without state recovery, on a KITTI dev sequence.
#
#   tools/bench-failover.sh [--seq 0020] [--rate 50] [--kills 150,450] [--back-after 100]
#                           [--data DIR] [--domain 92] [--out DIR]
#
# The recorded-detections pipeline (cort-replay of the PointRCNN detections -> cort-tracker
# -c kitti with every class group on a cort-solver -> cort-record) runs three times on the same
# sequence and pace:
#   none      no solver dies (the reference);
#   empty     the solver host "dies" (every cort-solver SIGKILLed) when the recorder has each
#             frame of --kills, and new solvers start --back-after frames later, with
#             cort-tracker --no-state-recovery: each failover and hand-back restarts the groups
#             empty (new ids);
#   recovery  the same deaths with state recovery (the default): the tracker goes on from the
#             solvers' published states, and hands the tracks back.
# Each result is scored with cort-eval (KITTI benchmark, against label_02 of --data) and the
# table prints, per run: failovers, hand-backs, state recoveries, Car and Pedestrian IDSW and
# HOTA, and whether the result file is byte for byte the reference's. IDSW caused by the
# failovers = a run's IDSW minus the reference's. JSON: OUT/failover.json.
#
# DDS stays on this host: deploy/dds/loopback.xml (run it inside a private network namespace as
# well, e.g. /work/bin/isolated, if you like). Needs the shared data (../shared/data/kitti).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"
seq=0020 rate=50 kills=150,450 back_after=100 domain=92
data="${CORT_SHARED_DATA:-$root/../shared/data}"
out="$root/out/bench-failover"
usage() { awk 'NR > 1 && !/^#/{exit} NR > 1{sub(/^# ?/, ""); print}' "${BASH_SOURCE[0]}"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seq) seq="$2"; shift 2 ;;
    --rate) rate="$2"; shift 2 ;;
    --kills) kills="$2"; shift 2 ;;
    --back-after) back_after="$2"; shift 2 ;;
    --data) data="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench-failover: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
kitti="$data/kitti"
for class in Car Pedestrian Cyclist; do
  [[ -r "$kitti/detections/pointrcnn/$class/$seq.txt" ]] ||
    { echo "bench-failover: no $kitti/detections/pointrcnn/$class/$seq.txt (--data, --seq)" >&2; exit 1; }
done
[[ -r "$kitti/label_02/$seq.txt" ]] || { echo "bench-failover: no $kitti/label_02/$seq.txt" >&2; exit 1; }
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/deploy/dds/loopback.xml}"
bin_tracker="$build/services/tracker/cort-tracker" bin_solver="$build/services/solver/cort-solver"
bin_replay="$build/tools/cort-replay/cort-replay" bin_record="$build/tools/cort-record/cort-record"
bin_eval="$build/tools/cort-eval/cort-eval"
for b in "$bin_tracker" "$bin_solver" "$bin_replay" "$bin_record" "$bin_eval"; do
  [[ -x "$b" ]] || { echo "bench-failover: $b is not built (tools/build.sh)" >&2; exit 1; }
done
[[ -n "$out" && "$out" != / ]] || { echo "bench-failover: --out must name a folder of its own" >&2; exit 2; }
rm -rf "$out" && mkdir -p "$out/input"
# The one sequence, as a PointRCNN root.
for class in Car Pedestrian Cyclist; do
  mkdir -p "$out/input/$class"
  ln -s "$kitti/detections/pointrcnn/$class/$seq.txt" "$out/input/$class/$seq.txt"
done
IFS=, read -r -a kill_at <<<"$kills"
groups=(Car Pedestrian Cyclist)
pids=() solvers=()
# The solvers this script SIGKILLs (and any process left at an error) leave their Fast DDS files
# in /dev/shm: removed at the end with `fastdds shm clean` (Debian's fastdds-tools), which
# leaves alone what a live process holds.
cleanup() {
  for p in "${pids[@]}" "${solvers[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  if command -v fastdds >/dev/null; then fastdds shm clean >/dev/null 2>&1 || true; fi
}
trap cleanup EXIT

startSolvers() {  # startSolvers DIR TAG
  solvers=()
  for g in "${groups[@]}"; do
    "$bin_solver" --group "$g" --domain "$domain" --stats "$1/solver-$2-$g.json" >"$1/solver-$2-$g.log" 2>&1 &
    solvers+=($!)
  done
}
# waitFrame DIR N: until the recorder has echoed frame N or later of the sequence.
waitFrame() {
  local i
  for ((i = 0; i < 1200; i++)); do
    awk -v n="$2" '$2 >= n {found=1} END {exit !found}' "$1/record.log" 2>/dev/null && return 0
    sleep 0.05
  done
  echo "bench-failover: the recorder never reached frame $2 ($1/record.log)" >&2
  return 1
}

run() {  # run NAME [tracker options...]
  local name="$1"; shift
  local dir="$out/$name"
  mkdir -p "$dir"
  startSolvers "$dir" 1
  "$bin_record" -q --echo -o "$dir/result" --idle-timeout 3 --domain "$domain" >"$dir/record.log" 2>&1 &
  pids=($!)
  "$bin_tracker" -c kitti --remote-groups Car,Pedestrian,Cyclist --solver-timeout-ms 500 --wait-solvers 20 --wait-subscribers 1 \
    --wait-timeout 30 --idle-timeout 3 --domain "$domain" --stats "$dir/tracker.json" "$@" >"$dir/tracker.log" 2>&1 &
  pids+=($!)
  "$bin_replay" "$out/input" -q -c kitti --rate "$rate" --wait-timeout 30 --domain "$domain" >"$dir/replay.log" 2>&1 &
  pids+=($!)
  if [[ "$name" != none ]]; then
    local k n=1
    for k in "${kill_at[@]}"; do
      waitFrame "$dir" "$k"
      kill -9 "${solvers[@]}" 2>/dev/null || true
      wait "${solvers[@]}" 2>/dev/null || true
      waitFrame "$dir" $((k + back_after))
      n=$((n + 1))
      startSolvers "$dir" "$n"
    done
  fi
  local i=0 what
  for what in cort-record cort-tracker cort-replay; do
    if ! wait "${pids[$i]}"; then echo "bench-failover: $name: $what failed ($dir)" >&2; exit 1; fi
    i=$((i + 1))
  done
  pids=()
  kill -INT "${solvers[@]}" 2>/dev/null || true
  wait "${solvers[@]}" 2>/dev/null || true
  solvers=()
  "$bin_eval" --benchmark kitti --gt "$kitti" --tracker "$dir/result" --sequences "$seq" --json "$dir/eval.json" \
    >"$dir/eval.txt" 2>&1 || { cat "$dir/eval.txt" >&2; exit 1; }
  echo "bench-failover: $name done" >&2
}

run none
run empty --no-state-recovery
run recovery
python3 - "$out" "$seq" "$rate" "$kills" "$back_after" <<'EOF'
import json, sys, filecmp, os
out, seq, rate, kills, back = sys.argv[1:]
rows = []
ref = os.path.join(out, "none", "result", seq + ".txt")
for name in ("none", "empty", "recovery"):
    d = os.path.join(out, name)
    t = json.load(open(os.path.join(d, "tracker.json")))
    e = json.load(open(os.path.join(d, "eval.json")))
    row = {"run": name, "failovers": t.get("failovers", 0), "handbacks": t.get("handbacks", 0),
           "state_recoveries": t.get("state_recoveries", 0), "state_losses": t.get("state_losses", 0),
           "frames": t.get("frames", 0),
           "same_as_reference": filecmp.cmp(ref, os.path.join(d, "result", seq + ".txt"), shallow=False)}
    for cls in ("car", "pedestrian"):
        c = e["classes"][cls]["COMBINED_SEQ"]
        row[cls] = {"HOTA": round(100 * c["HOTA"]["HOTA"], 2), "IDSW": c["CLEAR"]["IDSW"],
                    "MOTA": round(100 * c["CLEAR"]["MOTA"], 2), "IDF1": round(100 * c["Identity"]["IDF1"], 2)}
    rows.append(row)
json.dump({"sequence": seq, "rate_hz": float(rate), "kills_at": kills, "back_after": int(back), "runs": rows},
          open(os.path.join(out, "failover.json"), "w"), indent=1)
base = {cls: rows[0][cls]["IDSW"] for cls in ("car", "pedestrian")}
print(f"KITTI {seq}, {rate} Hz, every cort-solver killed at frames {kills}, new ones {back} frames later")
print("| run | failovers | hand-backs | state recoveries | Car IDSW (+ by failovers) | Car HOTA | Ped IDSW (+) | Ped HOTA | file = reference |")
print("|---|---|---|---|---|---|---|---|---|")
for r in rows:
    c, p = r["car"], r["pedestrian"]
    print(f"| {r['run']} | {r['failovers']} | {r['handbacks']} | {r['state_recoveries']} | {c['IDSW']} (+{c['IDSW'] - base['car']}) | "
          f"{c['HOTA']:.2f} | {p['IDSW']} (+{p['IDSW'] - base['pedestrian']}) | {p['HOTA']:.2f} | {'yes' if r['same_as_reference'] else 'no'} |")
EOF
echo "wrote $out/failover.json"
