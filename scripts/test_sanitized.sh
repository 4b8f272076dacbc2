#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer:
# builds everything with -DSCM_SANITIZE=ON into build-asan/ and runs CTest
# there. Any sanitizer report aborts the test that caused it, so the run
# passes only with zero reports; leaks count. scripts/test.sh runs it after
# the normal suite.
# clang, -O1 -g1, asserts on: clang builds the sanitized tree in a third of
# g++'s time (4.5 against 15 minutes on two cores), and -O2 runs no faster.
# The package tests are left out: they build a consumer project outside this
# tree against the installed libraries, without the sanitizer runtimes.
# Usage: scripts/test_sanitized.sh [CTEST ARGUMENTS...]   (e.g. -R io)
# Exit status: CTest's (0: every test passed with no report); 0 with
# "SKIPPED" when clang is missing, unless SANITIZE_REQUIRED=1.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
skip() {
  echo "test_sanitized: $1 (scripts/setup.sh installs it): the sanitized suite is SKIPPED"
  [ "${SANITIZE_REQUIRED:-0}" = 1 ] && { echo "test_sanitized: SANITIZE_REQUIRED=1: failing"; exit 1; }
  exit 0
}
command -v clang++ >/dev/null 2>&1 || skip "clang++ not found"
# The sanitizer runtimes are a package of their own (libclang-rt-dev): only
# linking a program shows that they are there.
probe=$(mktemp -d)
echo 'int main() { return 0; }' >"$probe/probe.cpp"
if ! clang++ -fsanitize=address,undefined "$probe/probe.cpp" -o "$probe/probe" >/dev/null 2>&1; then
  rm -rf "$probe"
  skip "clang++ cannot link with -fsanitize=address,undefined (the runtimes are missing)"
fi
rm -rf "$probe"
# A tree configured with another compiler cannot be switched in place.
if [ -f "$build/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$build/CMakeCache.txt"; then
  rm -rf "$build"
fi
corpus=$(sed -n 's/^SCM_SHARED_CORPUS:[A-Z]*=//p' build/CMakeCache.txt 2>/dev/null || true)
CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DSCM_SANITIZE=ON -DSCM_BUILD_BENCH=OFF ${corpus:+-DSCM_SHARED_CORPUS="$corpus"} >/dev/null
jobs=$(nproc 2>/dev/null || echo 2)
cmake --build "$build" -j "$jobs"
# Every test case runs, the loops over the shared corpus on their first mesh
# (the smallest disk, or the smallest of a tag): sanitized code runs eight
# to ten times slower.
export SCM_TEST_CORPUS_FIRST=${SCM_TEST_CORPUS_FIRST-1}
echo "test_sanitized: running the suite under ASan + UBSan ($build/; corpus loops on the first $SCM_TEST_CORPUS_FIRST mesh)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$build" --output-on-failure -j "$jobs" -E '^package:' "$@"
