#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer:
# builds everything with -DSCM_SANITIZE=ON (g++, -O2 -g1, asserts on) into
# build-asan/ and runs CTest there. Any sanitizer report aborts the test
# that caused it, so the run passes only with zero reports; leaks count.
# The package tests are left out: they build a consumer project outside this
# tree against the installed libraries, without the sanitizer runtimes.
# Usage: scripts/test_sanitized.sh [CTEST ARGUMENTS...]   (e.g. -R io)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
corpus=$(sed -n 's/^SCM_SHARED_CORPUS:[A-Z]*=//p' build/CMakeCache.txt 2>/dev/null || true)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" \
  -DSCM_SANITIZE=ON -DSCM_BUILD_BENCH=OFF ${corpus:+-DSCM_SHARED_CORPUS="$corpus"} >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)"
# Every test case runs, the loops over the shared corpus on its first meshes
# (the smallest disks): sanitized code runs seven to ten times slower.
export SCM_TEST_CORPUS_FIRST=${SCM_TEST_CORPUS_FIRST-2}
echo "test_sanitized: running the suite under ASan + UBSan ($build/; corpus loops on the first $SCM_TEST_CORPUS_FIRST meshes)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$build" --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" -E '^package:' "$@"
