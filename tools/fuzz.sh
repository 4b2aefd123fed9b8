#!/usr/bin/env bash
# Builds CORT's libFuzzer targets (tests/fuzz) with clang, AddressSanitizer and UBSan into a
# build folder of their own, and runs each for a bounded time. Exits 1 if any target finds a
# crash, a sanitizer error, a leak, a timeout (60 s) or a broken postcondition; the input that
# did it is kept as FUZZ_BUILD/findings/<target>-crash-<sha1> (rerun: FUZZ_BUILD/tests/fuzz/<target> FILE).
#
#   tools/fuzz.sh [--time SECONDS] [--jobs N] [--seed N] [TARGET...]
#     --time S   seconds per target (default 10; tools/test.sh runs 5 in CI)
#     --jobs N   targets run at once (default: the number of cores)
#     --seed N   libFuzzer's random seed (default: a new one each run; tools/test.sh gives 1, so
#                CI's mutations are the same on every clean clone, and a finding is reproducible)
#     TARGET     only these targets (default: all; names as in tests/fuzz, e.g. config_fuzz)
#   CORT_FUZZ_BUILD_DIR   the build folder (default build-fuzz)
#   CORT_SHARED_DATA      evaluation data whose files also seed the corpora (default ../shared/data)
#
# The corpora grow in FUZZ_BUILD/corpus/<target> and are reused by the next run; the seeds are
# remade every run from tests/fuzz/seeds, deploy/samples, tests/golden, deploy/config and (when
# present) the shared data. A summary line per target gives executions, coverage and the result.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_FUZZ_BUILD_DIR:-$root/build-fuzz}"
shared="${CORT_SHARED_DATA:-$root/../shared/data}"
seconds=10
jobs="$(nproc)"
seed_opt=""
targets=()
while (($#)); do
  case "$1" in
    --time) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --seed) seed_opt="-seed=$2"; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

# --- build -------------------------------------------------------------------------------------
"$root/tools/install-deps.sh"   # clang and its sanitizer and libFuzzer runtimes among them
if [[ ! -f "$build/build.ninja" ]]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ \
        -DCORT_BUILD_FUZZERS=ON -DCORT_BUILD_TESTS=OFF -DCORT_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
fi
nice cmake --build "$build" --target cort_fuzzers -- -j "$(nproc)"
bin="$build/tests/fuzz"
if ((${#targets[@]} == 0)); then
  for f in "$root"/tests/fuzz/*_fuzz.cpp; do
    t="$(basename "$f" .cpp)"
    [[ -x "$bin/$t" ]] && targets+=("$t")
  done
fi

# --- seeds -------------------------------------------------------------------------------------
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds" "$build/corpus" "$build/findings" "$build/logs"
for t in "${targets[@]}"; do
  mkdir -p "$seeds/$t" "$build/corpus/$t"
  [[ -d "$root/tests/fuzz/seeds/$t" ]] && cp "$root/tests/fuzz/seeds/$t"/* "$seeds/$t/"
done
sample="$root/deploy/samples/synthetic"
# The first frames of a KITTI-layout file (frame number in column 1), of a CSV (frame first too),
# or of a MOT file: seeds stay small, so the fuzzer spends its time on mutations.
frames() { awk -v n="$1" -F'[ ,]' '$1 < n' "$2"; }
seed() { local t="$1" name="$2"; shift 2; [[ -d "$seeds/$t" ]] && "$@" > "$seeds/$t/$name"; return 0; }
nul() { printf '\0'; }
seed kitti_detections_fuzz synthetic frames 8 "$sample/detections.txt"
seed kitti_tracks_fuzz synthetic-gt frames 8 "$sample/gt.txt"
seed kitti_tracks_fuzz golden-result frames 8 "$root/tests/golden/synthetic-demo-cort.txt"
seed embeddings_fuzz synthetic bash -c "awk -F' ' '\$1 < 4' '$sample/detections.txt'; printf '\\0'; awk -F, '\$1 < 4' '$sample/embeddings.csv'"
seed kitti_eval_fuzz synthetic bash -c "printf '\\010'; awk '\$1 < 8' '$sample/gt.txt'; printf '\\0'; awk '\$1 < 8' '$root/tests/golden/synthetic-demo-cort.txt'"
if [[ -d "$seeds/config_fuzz" ]]; then
  for preset in "$root"/deploy/config/*.yaml; do cp "$preset" "$seeds/config_fuzz/"; done
  { cat "$root/deploy/config/kitti.yaml"; nul; printf 'track.out_patience=20'; nul; printf 'groups.Car.stage1.max_cost=0.9'; } \
    > "$seeds/config_fuzz/kitti-with-set"
fi
if [[ -d "$shared" ]]; then
  ciwt="$shared/metrics-reference/kitti-ciwt/0000.txt"
  [[ -f "$ciwt" ]] && seed kitti_tracks_fuzz ciwt-0000 frames 10 "$ciwt"
  [[ -f "$ciwt" ]] && seed kitti_eval_fuzz ciwt-0000 bash -c "printf '\\012'; awk '\$1 < 10' '$shared/kitti/label_02/0000.txt'; printf '\\0'; awk '\$1 < 10' '$ciwt'"
  [[ -f "$shared/kitti/label_02/0000.txt" ]] && seed kitti_tracks_fuzz label-0000 frames 10 "$shared/kitti/label_02/0000.txt"
  [[ -f "$shared/kitti/evaluate_tracking.seqmap.val" ]] && seed kitti_seqmap_fuzz val cat "$shared/kitti/evaluate_tracking.seqmap.val"
  campus="$shared/metrics-reference/motchallenge/TUD-Campus"
  [[ -d "$campus" ]] && seed mot_tracks_fuzz campus-gt frames 4 "$campus/gt.txt"
  [[ -d "$campus" ]] && seed mot_eval_fuzz campus bash -c "printf '\\004\\000'; awk -F, '\$1 < 4' '$campus/gt.txt'; printf '\\0'; awk -F, '\$1 < 4' '$campus/test.txt'"
  for dir in "$shared"/mot15/*/; do
    [[ -f "$dir/det/det.txt" ]] || continue
    seed mot_detections_fuzz "$(basename "$dir")" bash -c "printf '\\000'; awk -F, '\$1 < 3' '$dir/det/det.txt'"
    seed seqinfo_fuzz "$(basename "$dir")" cat "$dir/seqinfo.ini"
    break
  done
  rcnn="$shared/kitti/detections/pointrcnn"
  [[ -d "$rcnn/Car" ]] && seed pointrcnn_fuzz dev-0000 bash -c \
    "awk -F, '\$1 < 3' '$rcnn/Pedestrian/0000.txt'; printf '\\0'; awk -F, '\$1 < 3' '$rcnn/Car/0000.txt'; printf '\\0'; awk -F, '\$1 < 3' '$rcnn/Cyclist/0000.txt'"
fi
[[ -x "$bin/make_message_seeds" ]] && "$bin/make_message_seeds" "$sample" "$seeds" >/dev/null

# --- run ---------------------------------------------------------------------------------------
# One target: libFuzzer's own limits (an input running 60 s is a finding, as is 2 GB of memory),
# its final statistics, and a summary line: target, executions, exec/s, coverage, corpus, result.
# Not less than 60 s: a one-line detection file with frame 9999999 is a sequence of 10^7 frames
# (io::kMaxFrames, the documented limit), which takes the readers about 15 s under ASan.
# `timeout` bounds the whole run, as libFuzzer can hang reporting a finding: on reaching its RSS
# limit it prints ASan's memory profile, which stops the world with ptrace, and that never
# returns in some containers. So a run killed this way is a finding too (memory, most likely).
run_one() {
  local t="$1" log="$build/logs/$1.log" status=0 wall=$((seconds + 120))
  timeout --kill-after=10 "$wall" nice "$bin/$t" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 \
       -print_final_stats=1 ${seed_opt:+"$seed_opt"} -artifact_prefix="$build/findings/$t-" \
       "$build/corpus/$t" "$seeds/$t" > "$log" 2>&1 || status=$?
  local execs cov corpus result
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  cov="$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)"
  corpus="$(find "$build/corpus/$t" -type f | wc -l)"
  if ((status == 0)); then
    result=ok
  elif ((status == 124 || status == 137)); then
    result="FINDING: killed after ${wall} s, libFuzzer stuck reporting: $(grep -m1 'ERROR: libFuzzer' "$log" || echo "see $log")"
  else
    result="FINDING (exit $status): $(grep -m1 -o "Test unit written to .*" "$log" || echo "see $log")"
  fi
  printf '%-32s %12s execs %8s exec/s  cov %6s  corpus %6s  %s\n' "$t" "${execs:-?}" \
    "$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)" "${cov:-?}" "$corpus" "$result"
  return "$status"
}
export -f run_one
export build bin seeds seconds seed_opt
echo "fuzz: ${#targets[@]} targets, ${seconds}s each, $jobs at a time (logs: $build/logs)"
failed=0
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {} || failed=1
if ((failed)); then
  echo "fuzz: FINDINGS: the failing targets' logs are in $build/logs, their inputs in $build/findings" >&2
  exit 1
fi
echo "fuzz: no findings"
