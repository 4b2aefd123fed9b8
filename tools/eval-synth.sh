#!/usr/bin/env bash
# Scores one tracker result file against a cort-synth scene's ground truth with cort-eval and
# prints HOTA / IDF1 / IDSW per class and class-averaged. See --help.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CORT_BUILD_DIR:-$root/build}"

usage() {
  cat <<'EOF'
tools/eval-synth.sh: score a tracker's result on a cort-synth scene (cort-eval, KITTI benchmark).

Usage: tools/eval-synth.sh --scene DIR --tracks FILE [--out DIR] [--json FILE]

  --scene DIR    a cort-synth --output directory: its gt.txt and scene.txt (the frame count)
  --tracks FILE  the tracker's result in KITTI label_02 layout (cort-track -o, cort-record)
  --out DIR      where cort-eval's layout and log go (default: a temporary directory, removed)
  --json FILE    also write cort-eval's JSON (every metric, per class and combined)
  -h, --help     this text

cort-eval's KITTI layout is GT/<sequence>.txt, GT/evaluate_tracking.seqmap.training and
TRACKER/<sequence>.txt; this script lays the scene and the result out so, as one sequence named
"scene", runs cort-eval (from $CORT_BUILD_DIR, else build/) and prints, for each class and for
the class average: HOTA, IDF1 and IDSW. The KITTI benchmark scores its classes car and
pedestrian (cyclist rows are ignored, as in TrackEval's Kitti2DBox).

Example: the stage-2 motion gate on the crowded preset, off and on:
  build/tools/synth/cort-synth --preset crowded --frames 500 --seed 1 --output S
  build/tools/cort-track S/detections.txt -e S/embeddings.csv -c synthetic -q -o off.txt
  build/tools/cort-track S/detections.txt -e S/embeddings.csv -c synthetic -q -o on.txt --set stage2.motion_gate=3
  tools/eval-synth.sh --scene S --tracks off.txt; tools/eval-synth.sh --scene S --tracks on.txt
EOF
}

scene="" tracks="" out="" json=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scene) scene="${2:-}"; shift 2 ;;
    --tracks) tracks="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --json) json="${2:-}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "eval-synth: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -n "$scene" && -n "$tracks" ]] || { echo "eval-synth: --scene and --tracks are required (see --help)" >&2; exit 2; }
[[ -r "$scene/gt.txt" ]] || { echo "eval-synth: $scene/gt.txt is missing: --scene is a cort-synth --output directory" >&2; exit 1; }
[[ -r "$tracks" ]] || { echo "eval-synth: cannot read the result file '$tracks'" >&2; exit 1; }
eval_bin="$build/tools/cort-eval/cort-eval"
[[ -x "$eval_bin" ]] || { echo "eval-synth: $eval_bin is missing: build first (tools/build.sh cort-eval)" >&2; exit 1; }
# scene.txt says "frames: N ..."; the seqmap needs the sequence's length.
frames="$(awk '$1 == "frames:" {print $2; exit}' "$scene/scene.txt" 2>/dev/null || true)"
[[ "$frames" =~ ^[0-9]+$ ]] || { echo "eval-synth: $scene/scene.txt does not give the frame count ('frames: N')" >&2; exit 1; }

if [[ -z "$out" ]]; then
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out/gt" "$out/tracker"
cp "$scene/gt.txt" "$out/gt/scene.txt"
cp "$tracks" "$out/tracker/scene.txt"
echo "scene empty 0 $frames" >"$out/gt/evaluate_tracking.seqmap.training"
json_args=()
[[ -n "$json" ]] && json_args=(--json "$json")
"$eval_bin" --benchmark kitti --gt "$out/gt" --tracker "$out/tracker" "${json_args[@]}" >"$out/cort-eval.log" ||
  { echo "eval-synth: cort-eval failed:" >&2; cat "$out/cort-eval.log" >&2; exit 1; }
# The table's last columns line up with its header's, whatever the row label.
awk '/^[a-z].* HOTA /{cls=$1; for (i = 1; i <= NF; i++) col[$i] = NF - i}
     /^(COMBINED|class-averaged) /{if ($1 == "class-averaged") cls = "classes avg"
       printf "%-11s  HOTA %6.2f  IDF1 %6.2f  IDSW %d\n", cls, $(NF - col["HOTA"]), $(NF - col["IDF1"]), $(NF - col["IDSW"])}' \
  "$out/cort-eval.log"
