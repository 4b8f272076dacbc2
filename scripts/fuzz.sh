#!/usr/bin/env bash
# Fuzzes the library: builds tests/fuzz (libFuzzer, ASan, UBSan; clang) in
# build-fuzz/ and runs each target for SECONDS (default 60) on a fresh seed
# corpus in build-fuzz/, so the tree stays clean:
#   scm_decoder_fuzz   the .scm decoder          seeds: tests/fuzz/seeds/*.scm
#   mesh_reader_fuzz   OBJ PLY OFF STL glTF GLB  seeds: tests/fuzz/mesh_seeds/, corpus/, corpus/bad/
#                      Draco, and validation     (each behind its format byte)
#   pipeline_fuzz      the remesher on small     seeds: tests/fuzz/make_pipeline_seeds.py
#                      meshes
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (default: every target)
# Exit status: 0 no crash, leak, timeout or sanitizer report (or skipped: no
# clang or libFuzzer, unless FUZZ_REQUIRED=1); 1 a report, whose reproducer
# is in build-fuzz/TARGET-artifacts/ and whose log is build-fuzz/TARGET.log.
# Each target that runs clean adds a line to build/robustness/fuzz.jsonl,
# the records scripts/robustness_report.py makes docs/robustness.md of.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scm_decoder_fuzz mesh_reader_fuzz pipeline_fuzz)
build=build-fuzz

skip() {
  echo "fuzz: $1 (scripts/setup.sh installs it): the fuzz step is SKIPPED"
  [ "${FUZZ_REQUIRED:-0}" = 1 ] && { echo "fuzz: FUZZ_REQUIRED=1: failing"; exit 1; }
  exit 0
}

# libFuzzer is a runtime library of clang's, packaged apart on Debian
# (libclang-rt-dev): only linking a target shows that it is there.
have_libfuzzer() {
  local dir rc=0
  dir=$(mktemp -d)
  echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' >"$dir/probe.cpp"
  clang++ -fsanitize=fuzzer,address,undefined "$dir/probe.cpp" -o "$dir/probe" >/dev/null 2>&1 || rc=1
  rm -rf "$dir"
  return $rc
}

configure_and_build() {
  # -O1 -g without NDEBUG: libscm's asserts stay on, and reports get line numbers.
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSCM_BUILD_FUZZ=ON \
    -DSCM_BUILD_TESTS=OFF -DSCM_BUILD_TOOLS=OFF -DSCM_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" --target "${targets[@]}" -j "$(nproc 2>/dev/null || echo 2)"
}

# One libFuzzer statistic of a target's log from the final stats (-print_final_stats=1).
stat() { sed -n "s/^stat::$2: *//p" "$build/$1.log" | tail -n 1; }

# The edges covered at the end of a target's run: the last "cov: N" of its log.
coverage() { grep -oE 'cov: [0-9]+' "$build/$1.log" | tail -n 1 | grep -oE '[0-9]+' || true; }

# The record of a target that ran clean, for docs/robustness.md (see
# tests/support/robustness_record.h): one JSON line in build/robustness/.
record() {
  local runs edges outcome
  runs=$(stat "$1" number_of_executed_units || true)
  edges=$(coverage "$1")
  runs=${runs//[^0-9]/} edges=${edges//[^0-9]/}  # figures only: the line stays valid JSON
  outcome="$seconds s: ${runs:-?} executions, coverage ${edges:-?} edges (cov), 0 crashes, leaks or sanitizer reports"
  mkdir -p build/robustness
  printf '{"area":"fuzzing","class":"libFuzzer target","case":"%s","outcome":"%s"}\n' "$1" "$outcome" \
    >>build/robustness/fuzz.jsonl
}

# The seeds of a target into the folder $2.
seed() {
  case "$1" in
    scm_decoder_fuzz) cp tests/fuzz/seeds/*.scm "$2/" ;;
    mesh_reader_fuzz)
      # The format byte: obj 0, ply 1, off 2, stl 3, gltf 4, glb 5, drc 6.
      local f ext byte
      for f in tests/fuzz/mesh_seeds/* corpus/*.obj corpus/*.glb corpus/bad/*; do
        ext=${f##*.}
        case "$ext" in
          obj) byte=0 ;; ply) byte=1 ;; off) byte=2 ;; stl) byte=3 ;; gltf) byte=4 ;; glb) byte=5 ;; drc) byte=6 ;;
          *) continue ;;
        esac
        { printf "\\$(printf '%03o' "$byte")"; cat "$f"; } >"$2/$(basename "$f")"
      done
      ;;
    pipeline_fuzz) python3 tests/fuzz/make_pipeline_seeds.py "$2" ;;
  esac
}

command -v clang++ >/dev/null 2>&1 || skip "clang++ not found"
have_libfuzzer || skip "clang++ cannot link -fsanitize=fuzzer,address,undefined (libFuzzer missing)"
configure_and_build

failed=0
for target in "${targets[@]}"; do
  corpus=$build/$target-corpus artifacts=$build/$target-artifacts log=$build/$target.log
  rm -rf "$corpus" "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  seed "$target" "$corpus"
  echo "fuzz: running $target for ${seconds}s on $(ls "$corpus" | wc -l) seeds (log: $log)"
  rc=0
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$build/tests/fuzz/$target" "$corpus" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1 || rc=$?

  # libFuzzer exits non-zero on a crash, leak, timeout or OOM; a sanitizer
  # report that did not stop it would still be in the log.
  if [ $rc -ne 0 ] || grep -qE '^==[0-9]+==ERROR|runtime error:|^SUMMARY: ' "$log"; then
    tail -n 60 "$log"
    echo "fuzz: $target FAILED (libFuzzer exit status $rc); reproducer(s): $(ls "$artifacts" | sed "s|^|$artifacts/|" | tr '\n' ' ')"
    failed=1
    continue
  fi
  cov=$(grep -E '^#[0-9]+' "$log" | tail -n 1 | grep -oE 'cov: [0-9]+' || true)
  echo "fuzz: $target: $(stat "$target" number_of_executed_units) executions in ${seconds}s" \
       "($(stat "$target" average_exec_per_sec)/s, ${cov:-cov: ?} edges), peak RSS $(stat "$target" peak_rss_mb) MB:" \
       "no crash, leak, timeout or sanitizer report"
  record "$target"
done
exit $failed
