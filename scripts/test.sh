#!/usr/bin/env bash
# Set-up plus the test suite (Catch2 through CTest), then a short fuzz run,
# then the suite under sanitizers, then the robustness report
# (build/robustness.md, from the records the tests and the fuzz run write in
# build/robustness/; docs/robustness.md is that page).
# A test that cannot check what it is about (the shared real-mesh corpus,
# ../shared/corpus, is absent; python3 is missing) is reported by CTest as
# skipped, never as passed; the summary below counts them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

# The corpus the build was configured with (SCM_SHARED_CORPUS, CMake cache);
# an SCM_SHARED_CORPUS in the environment overrides it, as in the tests.
corpus=$(sed -n 's/^SCM_SHARED_CORPUS:[A-Z]*=//p' build/CMakeCache.txt)
corpus=${SCM_SHARED_CORPUS:-${corpus:-../shared/corpus}}
if [ ! -d "$corpus" ]; then
  echo "test: the shared corpus is not found at $corpus: the tests on real meshes will be SKIPPED (not checked)"
fi

jobs=$(nproc 2>/dev/null || echo 2)
junit=build/ctest-results.xml
log=build/ctest-output.log
rm -f "$junit"
# The tests append their records of the bad inputs they try: this run's only.
rm -rf build/robustness
set +e
ctest --test-dir build --output-on-failure -j "$jobs" --output-junit "$PWD/$junit" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e

# The counts, from CTest's JUnit file (the attributes of its <testsuite>).
count() {  # count ATTRIBUTE: the value of ATTRIBUTE="N"
  tr '\n\t' '  ' <"$junit" | grep -o "<testsuite [^>]*" | grep -o " $1=\"[0-9]*\"" | grep -o "[0-9]*" | head -n 1
}
if [ ! -f "$junit" ]; then
  echo "test: ctest wrote no $junit (it needs CTest 3.21 or newer for --output-junit)" >&2
  exit $((status != 0 ? status : 1))
fi
total=$(count tests || true)
failed=$(count failures || true)
skipped=$(count skipped || true)
disabled=$(count disabled || true)
total=${total:-0} failed=${failed:-0} skipped=${skipped:-0} disabled=${disabled:-0}
passed=$((total - failed - skipped - disabled))
summary="test: $total tests: $passed passed, $skipped skipped, $failed failed"
[ "$disabled" -eq 0 ] || summary+=", $disabled disabled"
echo "$summary"
if [ "$skipped" -gt 0 ]; then
  if [ ! -d "$corpus" ]; then
    echo "test: the shared corpus is absent ($corpus): $skipped tests were SKIPPED, their real meshes not checked (see 'did not run' above)"
  else
    echo "test: $skipped tests were SKIPPED (see 'did not run' above)"
  fi
fi
[ "$status" -eq 0 ] || exit "$status"

# A short fuzz run of every target (the .scm decoder, the mesh readers, the
# remesher on small meshes; libFuzzer, ASan, UBSan): a crash, leak or
# sanitizer report fails the test command.
bash scripts/fuzz.sh 40

# The whole suite again, built with clang under ASan and UBSan into
# build-asan/ (every test case; the corpus loops on their first mesh): any
# sanitizer report, leak or failure fails the test command.
bash scripts/test_sanitized.sh

# Every bad-input class tried, how many cases, what the tool does: from the
# records above. A report that cannot be written does not fail the tests.
report=build/robustness.md
if ! command -v python3 >/dev/null 2>&1; then
  echo "test: python3 not found: the robustness report ($report) is SKIPPED"
elif python3 scripts/robustness_report.py --records build/robustness --out "$report"; then
  echo "test: the robustness report is $report (copied to docs/robustness.md, it is the published page)"
else
  echo "test: the robustness report could not be written (see above)"
fi
