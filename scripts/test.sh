#!/usr/bin/env bash
# Set-up plus the test suite (Catch2 through CTest). Tests that need the
# shared real-mesh corpus (../shared/corpus) say SKIPPED when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ ! -d ../shared/corpus ]; then
  echo "test: ../shared/corpus not found: the tests on real meshes are SKIPPED (they pass without checking)"
fi
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs"
# A short fuzz run of the .scm decoder (libFuzzer, ASan, UBSan): a crash,
# leak or sanitizer report fails the test command.
bash scripts/fuzz.sh 60
