#!/usr/bin/env bash
# The cost of DDS Security: tools/bench-pipeline.sh plain and secured, alternated, side by side in
# one run. See --help.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  cat <<'EOF'
tools/bench-security.sh: latency and throughput of the DDS pipeline, plain and with DDS Security.

Makes the profiles with deploy/security/make-security.sh (OUT/profiles), then runs
tools/bench-pipeline.sh ROUNDS times unsecured and ROUNDS times secured (every process with its
role's profile: authenticated, access-controlled, encrypted as deploy/security/README.md says),
alternating plain and secured and swapping which goes first each round, so that a change in the
machine's load hits both alike. Prints, per scenario and pace, the median and the range
(min-max) over the rounds of p50 and p99 latency and of frames per second, plain beside
secured, and the ratio of the medians. Every run checks its tracks against cort-track.

Options:
  --rounds N        runs of each variant (default 5)
  --frames-10hz N   frames per 10 Hz run (default 300)
  --frames-max N    frames per full-speed run (default 20000)
  --only LIST       bench-pipeline scenarios: ping,threads,remote (default ping,threads)
  --domain N        DDS domain id (default 78)
  --out DIR         work and result folder (default out/bench-security)
  -h, --help        this text
Other options go to bench-pipeline.sh as they are (e.g. --embeddings, --busy-poll).
Writes OUT/security.md and OUT/security.json. Release (-O3) build, idle machine.
EOF
}

rounds=5
out="$root/out/bench-security"
pass=(--frames-10hz 300 --frames-max 20000 --only ping,threads --domain 78)
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --frames-10hz|--frames-max|--only|--domain) pass+=("$1" "$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) pass+=("$1"); shift ;;
  esac
done
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bench-security: --rounds needs a positive integer" >&2; exit 2; }

mkdir -p "$out"
"$root/deploy/security/make-security.sh" "$out/profiles" >/dev/null
for ((r = 1; r <= rounds; r++)); do
  order=(plain secured)
  (( r % 2 == 0 )) && order=(secured plain)
  for v in "${order[@]}"; do
    sec=()
    [[ "$v" == secured ]] && sec=(--security "$out/profiles")
    echo "bench-security: round $r/$rounds, $v" >&2
    "$root/tools/bench-pipeline.sh" "${pass[@]}" "${sec[@]}" --out "$out/$v-$r" >"$out/$v-$r.log" 2>&1 ||
      { echo "bench-security: bench-pipeline.sh failed ($v, round $r):" >&2; tail -20 "$out/$v-$r.log" >&2; exit 1; }
  done
done

python3 - "$out" "$rounds" <<'PY'
import json, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
runs = {}  # (scenario, pace) -> variant -> list of rows
notes = set()
for variant in ("plain", "secured"):
    for r in range(1, rounds + 1):
        bench = json.load(open(f"{out}/{variant}-{r}/bench.json"))
        for row in bench["runs"]:
            runs.setdefault((row["scenario"], row["pace"]), {}).setdefault(variant, []).append(row)
            if "DIFFERENT" in row["notes"]:
                notes.add(f"{variant} round {r} {row['scenario']} {row['pace']}: tracks DIFFERENT from cort-track")

def summary(values):
    values = [v for v in values if v is not None]
    if not values:
        return None
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}

def cell(s, digits=0):
    return "?" if s is None else f"{s['median']:.{digits}f} ({s['min']:.{digits}f}-{s['max']:.{digits}f})"

def ratio(a, b):
    return "?" if a is None or b is None or a["median"] == 0 else f"{b['median'] / a['median']:.2f}"

table = ["| scenario | pace | metric | plain: median (range) | secured: median (range) | secured / plain |",
         "|---|---|---|---|---|---|"]
result = []
for (scenario, pace), variants in runs.items():
    for key, label in (("p50_us", "p50 us"), ("p99_us", "p99 us"), ("fps", "frames/s")):
        plain = summary([row[key] for row in variants.get("plain", [])])
        secured = summary([row[key] for row in variants.get("secured", [])])
        table.append(f"| {scenario} | {pace} | {label} | {cell(plain)} | {cell(secured)} | {ratio(plain, secured)} |")
        result.append({"scenario": scenario, "pace": pace, "metric": key, "plain": plain, "secured": secured})
lost = [f"{v} {s} {p}: received {row['received']} of {row['frames']}"
        for (s, p), variants in runs.items() for v, rows in variants.items() for row in rows
        if row["received"] != row["frames"]]
text = "\n".join([f"DDS Security cost: {rounds} rounds of each, alternated; median (min-max) over the rounds.", ""] + table)
if notes or lost:
    text += "\n\nPROBLEMS:\n" + "\n".join(sorted(notes) + lost)
print(text)
open(f"{out}/security.md", "w").write(text + "\n")
json.dump({"rounds": rounds, "rows": result, "problems": sorted(notes) + lost}, open(f"{out}/security.json", "w"), indent=1)
sys.exit(1 if notes or lost else 0)
PY
echo "bench-security: wrote $out/security.md and $out/security.json" >&2
