#!/usr/bin/env bash
# Prints a SHA-256 per output file of the tools on every disk of the shared
# corpus, for a fixed set of option choices. Run it before and after a
# change that must not alter any output, and diff the two listings:
#
#   bash scripts/output_digests.sh build > before.txt
#   ... change, rebuild ...
#   bash scripts/output_digests.sh build > after.txt && diff before.txt after.txt
#
# --stats files hold timings, so they are compared with every "seconds" and
# "timings_seconds" entry removed (python3). scm-info and scm-metrics name
# their files, so the temporary directory's (random) name is cut from
# their output before hashing.
set -euo pipefail
build="${1:-build}"
corpus="${2:-$(dirname "$0")/../../shared/corpus}"
tools="$build/tools"
[ -x "$tools/scm-remesh" ] || { echo "output_digests: no $tools/scm-remesh: build first" >&2; exit 2; }
[ -d "$corpus/disk" ] || { echo "output_digests: no $corpus/disk" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

strip_timings() {
  python3 -c '
import json, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in ("seconds", "timings_seconds")}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
print(json.dumps(strip(json.load(open(sys.argv[1]))), sort_keys=True))' "$1"
}

# name|options: the codings and modes a user can choose, each once.
configs=(
  "lossless|--levels 3"
  "q11|--levels 4 --quantization-bits 11"
  "q14-xyz-midpoint|--levels 3 --quantization-bits 14 --coefficient-frame xyz --predictor midpoint"
  "q11-lift|--levels 4 --quantization-bits 11 --normal-lift"
  "q12-shift1-plain|--levels 3 --quantization-bits 12 --tangent-shift 1 --base-coding plain"
  "adaptive|--max-error 0.005 --quantization-bits 11"
)
for mesh in "$corpus"/disk/*; do
  name=$(basename "$mesh")
  for config in "${configs[@]}"; do
    tag=${config%%|*}
    read -r -a opts <<< "${config#*|}"
    out="$work/$name.$tag"
    "$tools/scm-remesh" "$mesh" -o "$out.scm" "${opts[@]}" --stats "$out.json" -q --metric-samples 5000
    echo "$(sha256sum < "$out.scm" | cut -c1-16)  $name $tag .scm"
    echo "$(strip_timings "$out.json" | sha256sum | cut -c1-16)  $name $tag stats"
    "$tools/scm-info" "$out.scm" | sed "s|$work/||g" > "$out.info"
    echo "$(sha256sum < "$out.info" | cut -c1-16)  $name $tag scm-info"
    "$tools/scm-extract-lod" "$out.scm" -o "$out.obj" --all -q
    echo "$(cat "$out"_level*.obj | sha256sum | cut -c1-16)  $name $tag extract-lod --all"
  done
  "$tools/scm-remesh" "$mesh" -o "$work/$name.obj" --levels 3 --all-levels -q \
    --param-obj "$work/$name.param.obj" --param-svg "$work/$name.svg" --base-obj "$work/$name.base.obj"
  echo "$(cat "$work/$name".obj "$work/$name"_level*.obj "$work/$name".param.obj "$work/$name".svg \
          "$work/$name".base.obj | sha256sum | cut -c1-16)  $name obj outputs"
  "$tools/scm-metrics" "$mesh" "$work/$name.obj" --samples 5000 --json "$work/$name.metrics.json" > /dev/null
  echo "$(sed "s|$work/||g" "$work/$name.metrics.json" | sha256sum | cut -c1-16)  $name scm-metrics"
done
