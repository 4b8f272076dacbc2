#!/usr/bin/env bash
# The evaluation against meshoptimizer and Draco, side by side in one run
# (bench/evaluate.cpp), with its plots and report (evaluation_report.py).
#
#   scripts/evaluate.sh                      every shared-corpus disk: writes
#                                            docs/evaluation.md, its data in
#                                            docs/evaluation/ (under 30 minutes)
#   scripts/evaluate.sh --quick [--out DIR] [--bench PATH]
#                                            two small disks and a short
#                                            scaling run into DIR (default: a
#                                            temporary directory, removed),
#                                            checking that every output is
#                                            produced and well-formed
#
# Needs the build of scripts/setup.sh (build/bench/evaluate) and Debian's
# python3-matplotlib (--bench: another build's evaluate). Exit status: 0
# done, 1 a step failed or a figure is implausible, 2 usage, 77 (--quick)
# matplotlib is missing.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
quick=0
out=""
bench="$root/build/bench/evaluate"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --out) [ $# -ge 2 ] || { echo "evaluate.sh: --out needs a directory" >&2; exit 2; }; out="$2"; shift ;;
    --bench) [ $# -ge 2 ] || { echo "evaluate.sh: --bench needs a path" >&2; exit 2; }; bench="$2"; shift ;;
    -h|--help) sed -n 2,20p "$0"; exit 0 ;;
    *) echo "evaluate.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$bench" ] || { echo "evaluate.sh: $bench is missing: run scripts/setup.sh first" >&2; exit 1; }
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "evaluate.sh: python3-matplotlib is missing: run scripts/setup.sh first" >&2
  [ $quick -eq 1 ] && exit 77
  exit 1
fi

start=$(date +%s)
if [ $quick -eq 1 ]; then
  if [ -z "$out" ]; then
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
  fi
  mkdir -p "$out"
  "$bench" --quick --out "$out/data"
  /usr/bin/python3 "$root/scripts/evaluation_report.py" "$out/data" "$out/evaluation.md" "$out/img" \
    "scripts/evaluate.sh --quick"
  # Well-formed: every section and plot the full report has.
  for section in "## LODs" "## Bytes against PSNR" "## Decoding speed" "## Time and memory"; do
    grep -q "^$section" "$out/evaluation.md" || { echo "evaluate.sh: the report lacks '$section'" >&2; exit 1; }
  done
  echo "evaluate.sh: quick evaluation done in $(( $(date +%s) - start )) s ($out)"
else
  data="$root/docs/evaluation"
  mkdir -p "$data"
  "$bench" --out "$data"
  /usr/bin/python3 "$root/scripts/evaluation_report.py" "$data" "$root/docs/evaluation.md" "$root/docs/img" \
    "scripts/evaluate.sh"
  echo "evaluate.sh: evaluation done in $(( $(date +%s) - start )) s (docs/evaluation.md)"
fi
