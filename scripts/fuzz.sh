#!/usr/bin/env bash
# Fuzzes the .scm decoder: builds tests/fuzz (libFuzzer, ASan, UBSan; clang)
# in build-fuzz/ and runs it for SECONDS (default 60) on a fresh copy of the
# seed corpus tests/fuzz/seeds/, so the tree stays clean.
# Usage: scripts/fuzz.sh [SECONDS]
# Exit status: 0 no crash, leak, timeout or sanitizer report (or skipped: no
# clang or libFuzzer, unless FUZZ_REQUIRED=1); 1 a report, whose reproducer
# is in build-fuzz/fuzz-artifacts/ and whose log is build-fuzz/fuzz.log.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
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
  cmake --build "$build" --target scm_decoder_fuzz -j "$(nproc 2>/dev/null || echo 2)"
}

# One libFuzzer statistic from the final stats (-print_final_stats=1).
stat() { sed -n "s/^stat::$1: *//p" "$build/fuzz.log" | tail -n 1; }

command -v clang++ >/dev/null 2>&1 || skip "clang++ not found"
have_libfuzzer || skip "clang++ cannot link -fsanitize=fuzzer,address,undefined (libFuzzer missing)"
configure_and_build

corpus=$build/fuzz-corpus artifacts=$build/fuzz-artifacts
rm -rf "$corpus" "$artifacts"
mkdir -p "$corpus" "$artifacts"
cp tests/fuzz/seeds/*.scm "$corpus/"
echo "fuzz: running the .scm decoder fuzzer for ${seconds}s on $(ls "$corpus" | wc -l) seeds (log: $build/fuzz.log)"
rc=0
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  "$build/tests/fuzz/scm_decoder_fuzz" "$corpus" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
  -print_final_stats=1 -artifact_prefix="$artifacts/" >"$build/fuzz.log" 2>&1 || rc=$?

# libFuzzer exits non-zero on a crash, leak, timeout or OOM; a sanitizer
# report that did not stop it would still be in the log.
if [ $rc -ne 0 ] || grep -qE '^==[0-9]+==ERROR|runtime error:|^SUMMARY: ' "$build/fuzz.log"; then
  tail -n 60 "$build/fuzz.log"
  echo "fuzz: FAILED (libFuzzer exit status $rc); reproducer(s): $(ls "$artifacts" | sed "s|^|$artifacts/|" | tr '\n' ' ')"
  exit 1
fi
grep -E '^#[0-9]+' "$build/fuzz.log" | tail -n 1
echo "fuzz: $(stat number_of_executed_units) executions in ${seconds}s ($(stat average_exec_per_sec)/s)," \
     "peak RSS $(stat peak_rss_mb) MB: no crash, leak, timeout or sanitizer report"
