#!/usr/bin/env bash
# The reentrancy test under ThreadSanitizer: builds libscm and that one test
# file (tests/integration/reentrancy_test.cpp: a disk and a closed surface
# remeshed at once in two threads, the charts' own worker threads too) with
# -fsanitize=thread into build-tsan/, and runs it. A data race is a report,
# and every report fails the run (halt_on_error).
# Usage: scripts/test_threads.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-tsan
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DSCM_SANITIZE_THREAD=ON -DSCM_BUILD_TOOLS=OFF -DSCM_BUILD_BENCH=OFF -DSCM_INSTALL=OFF >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)"
echo "test_threads: running the reentrancy test under ThreadSanitizer ($build/)"
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ctest --test-dir "$build" --output-on-failure
