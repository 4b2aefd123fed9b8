#!/usr/bin/env bash
# ctest's cort_tune test: cort-tune on the KITTI dev data (skipped, exit 77, without it), a 2 x 2
# grid on sequence 0003:
#   - results.csv has one row per candidate, and results.json's best is the best of them;
#   - the best candidate's overrides, run through cort-track and cort-eval by hand, give its score;
#   - best.yaml is what cort-track --print-config prints for them, and what stdout shows;
#   - the same grid on 1 job and on 2 gives the same rows; a random search is the same for a seed;
#   - --version; an unknown key (exit 1, the key named), --range without --samples (exit 2).
#
#   cort_tune_test.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build=${1:?usage: cort_tune_test.sh BUILD_DIR SCRATCH_DIR} scratch=${2:?usage: cort_tune_test.sh BUILD_DIR SCRATCH_DIR}
data="${CORT_SHARED_DATA:-}"
kitti="$data/kitti"
if [[ -z "$data" || ! -d "$kitti/detections/pointrcnn" || ! -d "$kitti/label_02" ]]; then
  echo "cort_tune_test: skipped: no KITTI data (CORT_SHARED_DATA='$data')"
  exit 77
fi
tune="$build/tools/cort-tune/cort-tune" track="$build/tools/cort-track" eval="$build/tools/cort-eval/cort-eval"
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "cort_tune_test: $*" >&2; exit 1; }
input="$kitti/detections/pointrcnn"
common=(--gt "$kitti" --sequences 0003 -c kitti --set offline.min_track_hits=0)
grid=(--grid stage1.max_cost=0.6,0.9 --grid track.in_patience=1,3)

"$tune" --version | grep -q "^cort-tune " || fail "--version"
"$tune" "$input" "${common[@]}" "${grid[@]}" --jobs 2 --out "$scratch/a" >"$scratch/a.out" 2>"$scratch/a.err" ||
  { cat "$scratch/a.err" >&2; fail "the grid search failed"; }
rows=$(($(wc -l <"$scratch/a/results.csv") - 1))
[[ $rows == 4 ]] || fail "results.csv has $rows rows, not 4"
/usr/bin/python3 - "$scratch/a" <<'PY' || fail "results.json's best is not the best row"
import csv, json, sys
d = sys.argv[1]
j = json.load(open(d + "/results.json"))
rows = list(csv.DictReader(open(d + "/results.csv")))
scores = [float(r["score (car.HOTA)"]) for r in rows]
assert j["scored"] == 4 and j["best"]["score"] == max(scores), (j["best"]["score"], scores)
assert len({tuple(sorted(r["values"].items())) for r in j["results"]}) == 4, "four different candidates"
open(d + "/best-overrides", "w").write("\n".join(j["best_overrides"]) + "\n")
open(d + "/best-score", "w").write(repr(j["best"]["score"]))
PY
# The best candidate by hand: cort-track with its overrides, cort-eval, the same car HOTA.
sets=()
while read -r kv; do sets+=(--set "$kv"); done <"$scratch/a/best-overrides"
"$track" "$input" -q -c kitti "${sets[@]}" -o "$scratch/by-hand" || fail "cort-track with the best overrides failed"
"$eval" --benchmark kitti --gt "$kitti" --tracker "$scratch/by-hand" --sequences 0003 -q --json "$scratch/by-hand.json" ||
  fail "cort-eval failed"
/usr/bin/python3 - "$scratch" <<'PY' || fail "the best candidate does not score as cort-track + cort-eval do"
import json, sys
d = sys.argv[1]
want = float(open(d + "/a/best-score").read())
got = round(100.0 * json.load(open(d + "/by-hand.json"))["classes"]["car"]["COMBINED_SEQ"]["HOTA"]["HOTA"], 4)
assert got == want, (got, want)
PY
"$track" "$input" -c kitti "${sets[@]}" --print-config >"$scratch/print-config.yaml" || fail "--print-config"
cmp -s "$scratch/a/best.yaml" "$scratch/print-config.yaml" || fail "best.yaml is not cort-track --print-config's"
tail -n +2 "$scratch/a.out" | cmp -s - "$scratch/a/best.yaml" || fail "stdout is not the comment line and best.yaml"
grep -q "^# cort-tune: best car.HOTA " "$scratch/a.out" || fail "no best line on stdout"
grep -q "4/4" "$scratch/a.err" || fail "no progress on stderr"
# One job or two: the same rows.
"$tune" "$input" "${common[@]}" "${grid[@]}" --jobs 1 --out "$scratch/b" >/dev/null 2>&1 || fail "--jobs 1 failed"
cmp -s "$scratch/a/results.csv" "$scratch/b/results.csv" || fail "--jobs 1 and --jobs 2 differ"
# A random search is the same for the same seed.
random=(--range stage1.max_cost=0.5:0.9 --range track.out_patience=5:20:int --samples 3 --seed 7)
"$tune" "$input" "${common[@]}" "${random[@]}" --out "$scratch/r1" >/dev/null 2>&1 || fail "random search failed"
"$tune" "$input" "${common[@]}" "${random[@]}" --out "$scratch/r2" >/dev/null 2>&1 || fail "random search failed"
cmp -s "$scratch/r1/results.csv" "$scratch/r2/results.csv" || fail "the same seed gave different candidates"
# Bad input: a key cort-track refuses (its message, exit 1); --range without --samples (exit 2).
set +e
"$tune" "$input" "${common[@]}" --grid stage1.bogus=1 --out "$scratch/c" >/dev/null 2>"$scratch/c.err"
rc=$?
set -e
[[ $rc == 1 ]] || fail "an unknown key exited $rc, not 1"
grep -q "unknown key 'stage1.bogus'" "$scratch/c.err" || fail "the unknown key is not named: $(cat "$scratch/c.err")"
set +e
"$tune" "$input" "${common[@]}" --range stage1.max_cost=0.5:0.9 --out "$scratch/d" >/dev/null 2>"$scratch/d.err"
rc=$?
set -e
[[ $rc == 2 ]] || fail "--range without --samples exited $rc, not 2"
echo "cort_tune_test: ok ($(head -1 "$scratch/a.out"))"
