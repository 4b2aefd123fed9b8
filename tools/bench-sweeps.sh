#!/usr/bin/env bash
# The benchmark chain in one command: build cort-bench (Release), run the whole suite (the
# paper's scenarios and the scale sweeps) into one JSON file, and draw its plots and tables
# (tools/plot-bench.py). See --help.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"

usage() {
  cat <<'EOF2'
tools/bench-sweeps.sh: cort-bench's paper scenarios and scale sweeps, plots and tables.

Runs build/tools/cort-bench once (every ratio comes from variants that ran back to back in this
one run), then /usr/bin/python3 tools/plot-bench.py on its JSON.

Options:
  --quick           fewer sweep points and frames, shorter paper runs (about a minute)
  --repetitions N   run every benchmark N times; plots and tables use the medians (default 1)
  --motion-gate G   also the sparse variants with stage2.motion_gate G (needs the core's key)
  --filter REGEX    only the benchmarks matching REGEX (Google Benchmark's --benchmark_filter)
  --no-build        use the cort-bench already built
  --docs            copy the PNGs to docs/images/ and the tables into docs/benchmarks.md (between
                    its bench-tables marks): what docs/benchmarks.md shows
  --out DIR         result folder (default out/bench-sweeps)
  -h, --help        this text

Writes DIR/bench.json (Google Benchmark's JSON: per frame, each stage's mean and standard
deviation as counters), DIR/bench.txt (the console), DIR/ratios.json (the paper scenarios' mode
ratios), DIR/bench-*.png and DIR/tables.md. The full run takes 4 to 6 minutes on 2 cores.
Quote figures from a quiet machine: other processes on the cores show up in the ratios.
EOF2
}

quick=0
repetitions=1
gate=""
filter=""
do_build=1
docs=0
out="$root/out/bench-sweeps"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --repetitions) repetitions="${2:?--repetitions needs N}"; shift 2 ;;
    --motion-gate) gate="${2:?--motion-gate needs G}"; shift 2 ;;
    --filter) filter="${2:?--filter needs REGEX}"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --docs) docs=1; shift ;;
    --out) out="${2:?--out needs DIR}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench-sweeps: unknown option '$1' (--help)" >&2; exit 2 ;;
  esac
done
[[ "$repetitions" =~ ^[1-9][0-9]*$ ]] || { echo "bench-sweeps: --repetitions wants a positive integer" >&2; exit 2; }

if ((do_build)); then
  "$root/tools/build.sh" cort-bench
fi
bench="$build/tools/cort-bench"
[[ -x "$bench" ]] || { echo "bench-sweeps: $bench is missing (tools/build.sh cort-bench)" >&2; exit 1; }
grep -q '^CMAKE_BUILD_TYPE:STRING=Release$' "$build/CMakeCache.txt" 2>/dev/null ||
  echo "bench-sweeps: warning: $build is not a Release build; do not quote these figures" >&2

mkdir -p "$out"
args=(--benchmark_out="$out/bench.json" --benchmark_out_format=json --ratios_out="$out/ratios.json")
if ((quick)); then
  args+=(--quick --benchmark_min_time=0.02)
else
  args+=(--benchmark_min_time=0.2)
fi
((repetitions > 1)) && args+=(--benchmark_repetitions="$repetitions")
[[ -n "$gate" ]] && args+=(--motion_gate="$gate")
[[ -n "$filter" ]] && args+=(--benchmark_filter="$filter")

echo "bench-sweeps: $bench ${args[*]}"
start=$SECONDS
"$bench" --benchmark_color=false "${args[@]}" >"$out/bench.txt"
echo "bench-sweeps: cort-bench took $((SECONDS - start)) s; console in $out/bench.txt"
doc_args=()
((docs)) && doc_args=(--update-doc "$root/docs/benchmarks.md")
/usr/bin/python3 "$root/tools/plot-bench.py" "$out/bench.json" --out "$out" "${doc_args[@]}"
if ((docs)); then
  mkdir -p "$root/docs/images"
  cp "$out"/bench-*.png "$root/docs/images/"
  echo "bench-sweeps: copied $(ls "$out"/bench-*.png | wc -l) plots to docs/images/"
fi
