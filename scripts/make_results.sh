#!/usr/bin/env bash
# Writes docs/results.md: every measured figure of libscm, one section per
# bench run, each with the machine, the date, the exact command, its wall
# time and the bench's Markdown output verbatim (its headings moved two
# levels down). Builds nothing: run scripts/setup.sh (or cmake --build build)
# first. The benches run one after the other, on the shared corpus that they
# find by default (../shared/corpus, set at configure time).
#
# Usage: scripts/make_results.sh [--build DIR] [--out FILE] [--skip A,B,...] [--only A,B,...] [--list]
#
#   --build DIR   where the benches are (default build; DIR/bench/<name>)
#   --out FILE    the file written (default docs/results.md)
#   --skip LIST   do not run these sections (names from --list)
#   --only LIST   run only these sections
#   --list        print the section names with their commands and exit
#
# Sections not run keep what FILE already has for them, so
# `--only draco` re-measures one section of an existing file. A whole run
# took 23 minutes on a busy 2-core machine: adaptive 14 (uniform comparisons
# up to 2.9M triangles; `--skip adaptive` for a quick run), draco 3, every
# other section at most about one. FILE is rewritten after every section, so
# an interrupted run leaves the sections done so far.
# Exit status: 0 every section ran, 1 a bench failed (its section says so),
# 2 usage.
set -uo pipefail
cd "$(dirname "$0")/.."

build=build
out=docs/results.md
skip=""
only=""
list=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --skip) skip=",$2,"; shift 2 ;;
    --only) only=",$2,"; shift 2 ;;
    --list) list=1; shift ;;
    -h|--help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make_results: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done

# name | title | what the figures are | command (relative to the repository root)
sections=(
  "corpus|Remesh quality on the corpus|Uniform remeshes to level 5 of every shared-corpus disk: base mesh, MIPS energy, per level the symmetric Hausdorff and RMS distance to the input (relative to the bounding-box diagonal), the largest distance of a remesh vertex from the input, and level 5's triangle quality.|BENCH/corpus_report --levels 5"
  "remesh-speed|Remeshing time and memory|Per-stage time and peak memory of scm::remesh on igea_front.ply (199k triangles) to level 6, median of 3 runs.|BENCH/remesh_bench"
  "param-fig10|Parametrizations on the synthetic hexagon (Fig. 10)|Triangle quality of the level-5 remesh under each parametrization of corpus/heightfield_corners.obj.|BENCH/param_comparison corpus/heightfield_corners.obj"
  "param-corpus|Parametrizations on the corpus|The same comparison on every shared-corpus disk.|BENCH/param_comparison"
  "adaptive|Adaptive refinement|Adaptive remeshes to error bounds of 1%, 0.5% and 0.1% of the diagonal: triangles, measured distance, the uniform level that is as close; the paper's reference point per error check; monotonicity.|BENCH/adaptive_report"
  "coding|Position codings of the .scm|Bytes per level and in total of a uniform level-5 remesh in every position coding (lossless, quantized in x y z, quantized in local frames) at 11 and 14 bits.|BENCH/scm_coding_report"
  "draco|.scm against Draco: size and decoding speed|Uniform level 5 of every disk in the four quantized codings (midpoint or butterfly prediction, x y z or local frame) against draco_encoder -qp N on the finest level; decoding every .scm level against Draco's library decoding the finest level, medians of 21 interleaved runs.|BENCH/scm_vs_draco --bits 11,14 --repeat 21"
  "draco-tangent|The tangent shift|The default coding (butterfly, local frames) with tangent shifts 0, 1 and 2: bytes against the geometric error of the decoded finest level.|BENCH/scm_vs_draco --bits 11,14 --coding butterfly-frame --tangent-shifts 0,1,2"
  "draco-lift|Normal lifting against Draco|Files written with --normal-lift (tangent shift 2), against Draco on the finest level they decode to; decoding speed, medians of 21 runs.|BENCH/scm_vs_draco --bits 11,14 --repeat 21 --coding butterfly-frame --tangent-shifts 2 --normal-lift"
  "draco-adaptive|.scm against Draco on adaptive remeshes|Adaptive remeshes to 0.2% of the diagonal, default coding, against Draco on the finest level; decoding speed, medians of 21 runs.|BENCH/scm_vs_draco --bits 11,14 --repeat 21 --coding butterfly-frame --max-error 0.002"
  "draco-level6|.scm against Draco one level finer|Uniform level 6 (33k-160k triangles), default coding.|BENCH/scm_vs_draco --bits 11,14 --coding butterfly-frame --levels 6"
  "normal-lift|Normal lifting against the paper's remesh|The default remesh and the --normal-lift one, each against Draco on itself and both against the input surface.|BENCH/normal_lift_report --bits 11,14"
)

selected() {
  local name=$1
  [ -n "$only" ] && [[ "$only" != *",$name,"* ]] && return 1
  [[ "$skip" == *",$name,"* ]] && return 1
  return 0
}

if [ "$list" = 1 ]; then
  for s in "${sections[@]}"; do
    IFS='|' read -r name title what cmd <<<"$s"
    printf '%-15s %s\n' "$name" "${cmd//BENCH/$build/bench}"
  done
  exit 0
fi

for s in "${sections[@]}"; do
  IFS='|' read -r name title what cmd <<<"$s"
  selected "$name" || continue
  bin=${cmd#BENCH/}; bin=${bin%% *}
  if [ ! -x "$build/bench/$bin" ]; then
    echo "make_results: $build/bench/$bin not found: build first (bash scripts/setup.sh)" >&2
    exit 2
  fi
done

cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)
cores=$(nproc 2>/dev/null || echo "?")
machine="${cpu:-unknown CPU}, $cores cores, $(uname -sr)"
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0

# The sections FILE has already, one file each: $tmp/sec_<name>.md.
if [ -f "$out" ]; then
  awk -v dir="$tmp" '
    /^<a id="[a-z0-9-]*"><\/a>$/ { name = $0; sub(/^<a id="/, "", name); sub(/"><\/a>$/, "", name);
                                   file = dir "/sec_" name ".md" }
    file != "" { print > file }' "$out"
fi

write_file() {
  mkdir -p "$(dirname "$out")"
  local e n t rest
  {
    echo "# libscm: measured results"
    echo
    echo "Written by \`bash scripts/make_results.sh\`, which runs the benches in"
    echo "\`build/bench/\` one after the other, from the repository root, after a"
    echo "Release build, on the shared corpus (\`../shared/corpus\`). Each section"
    echo "gives its machine, date, wall time and exact command, then the bench's"
    echo "output verbatim (its headings two levels down). The figures quoted in"
    echo "README.md and docs/design/ come from these commands."
    echo
    echo "Sizes, distances, counts and triangle quality are deterministic (fixed"
    echo "seeds). Times are not: they depend on the machine and on what else runs"
    echo "on it. The benches therefore time competing decoders in the same process,"
    echo "interleaved, and report medians of repeated runs and ratios; quote those,"
    echo "not absolute times. Each section gives the load average when it started:"
    echo "above the number of cores, other jobs competed, and speed ratios come out"
    echo "lower and spread wider. Re-measure speed on a quiet machine with, e.g.,"
    echo "\`bash scripts/make_results.sh --only remesh-speed,draco,draco-lift,draco-adaptive\`."
    echo
    echo "Sections:"
    echo
    for e in "${sections[@]}"; do
      IFS='|' read -r n t rest <<<"$e"
      if [ -f "$tmp/sec_$n.md" ]; then echo "- [$t](#$n) (\`$n\`)"; else echo "- $t (\`$n\`): not measured yet"; fi
    done
    echo
    for e in "${sections[@]}"; do
      IFS='|' read -r n rest <<<"$e"
      if [ -f "$tmp/sec_$n.md" ]; then cat "$tmp/sec_$n.md"; fi
    done
  } >"$out.tmp"
  mv "$out.tmp" "$out"
}

for s in "${sections[@]}"; do
  IFS='|' read -r name title what cmd <<<"$s"
  selected "$name" || continue
  shown=${cmd//BENCH/$build/bench}
  echo "make_results: $name: $shown" >&2
  when=$(date -u '+%Y-%m-%d %H:%M UTC')
  load=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
  t0=$(date +%s)
  # shellcheck disable=SC2086
  $shown >"$tmp/out.md" 2>"$tmp/err.log"
  rc=$?
  secs=$(( $(date +%s) - t0 ))
  {
    echo "<a id=\"$name\"></a>"
    echo
    echo "## $title"
    echo
    echo "$what"
    echo
    echo "- machine: $machine"
    echo "- run: $when, $secs s wall, load average $load at the start, commit $commit"
    echo "- command: \`$shown\`"
    if [ $rc -ne 0 ]; then
      echo "- **the bench failed (exit status $rc)**; the end of its stderr:"
      echo
      echo '```'
      tail -n 20 "$tmp/err.log"
      echo '```'
      failed=1
    fi
    echo
    if grep -q '^|' "$tmp/out.md"; then
      sed 's/^#/###/' "$tmp/out.md"
    else
      echo '```text'
      cat "$tmp/out.md"
      echo '```'
    fi
    echo
  } >"$tmp/sec_$name.md"
  write_file
  echo "make_results: $name done in $secs s (exit $rc)" >&2
done
write_file
echo "make_results: wrote $out" >&2
exit $failed
