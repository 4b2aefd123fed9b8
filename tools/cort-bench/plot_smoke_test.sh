#!/usr/bin/env bash
# ctest cort_bench_plot_smoke: the benchmark chain on a few tiny benchmarks, cort-bench's JSON
# -> tools/plot-bench.py -> PNGs and tables.md. Checks that the files are there and are what
# they claim, never a time. Exits 77 (skipped) when /usr/bin/python3 has no matplotlib.
#   plot_smoke_test.sh CORT_BENCH PLOT_BENCH_PY WORK_DIR
set -euo pipefail
bench="$1" plot="$2" work="$3"
if ! /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  echo "skipped: /usr/bin/python3 has no matplotlib (tools/install-deps.sh installs python3-matplotlib)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
"$bench" --quick --benchmark_min_time=0.001 \
  --benchmark_filter='BM_TrackerFrame/scenario:0/|BM_PaperClasses/scenario:0$|BM_Sweep/objects/geometry:spread/n:10/|BM_Sweep/classes/.*/classes:3/dist:balanced/|BM_Sweep/threads/.*/n:9/classes:3/dist:balanced/' \
  --benchmark_out="$work/bench.json" --ratios_out="$work/ratios.json" >"$work/bench.txt"
/usr/bin/python3 "$plot" "$work/bench.json" --out "$work" >"$work/plot.txt"
for png in bench-paper bench-objects bench-stages bench-classes bench-threads bench-sparse; do
  [[ "$(head -c 8 "$work/$png.png" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] ||
    { echo "FAIL: $work/$png.png is missing or not a PNG"; exit 1; }
done
grep -q '^| (2,2,2) | 1.56 ± 0.52 |' "$work/tables.md" || { echo "FAIL: no (2,2,2) row beside the paper's"; exit 1; }
grep -q '^| spread | 10 |' "$work/tables.md" || { echo "FAIL: no objects row"; exit 1; }
# A file that is not cort-bench's is refused with a message, exit status 1.
echo '{"benchmarks": 3}' >"$work/bad.json"
if /usr/bin/python3 "$plot" "$work/bad.json" --out "$work/bad" 2>"$work/bad.txt"; then
  echo "FAIL: plot-bench.py accepted a file without a benchmarks list"; exit 1
fi
grep -q "not a Google Benchmark JSON file" "$work/bad.txt" || { echo "FAIL: unclear refusal: $(cat "$work/bad.txt")"; exit 1; }
echo "ok: $(wc -l <"$work/plot.txt") files from $(grep -c '"name"' "$work/bench.json") benchmarks"
