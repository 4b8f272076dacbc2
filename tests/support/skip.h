// Skipped tests. Catch2 v2 has no SKIP: a test case that cannot check what
// it is about (the shared corpus is absent) calls record_skip and returns;
// main.cpp counts the test cases that did, prints them, and exits with
// kSkipExitCode when every test case it ran skipped, which CTest reports as
// skipped (SKIP_RETURN_CODE in tests/CMakeLists.txt), not as passed. A test
// case that skipped a part is reported as skipped even if it checked others.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace scm::test {

/// Exit code of scm_tests when it passed and every test case it ran skipped.
constexpr int kSkipExitCode = 77;

/// The running test case skipped (a part of) its checks, for `why`.
void record_skip(const std::string& why);

/// The tally that main.cpp's listener keeps.
struct SkipTally {
  std::size_t test_cases = 0;                                ///< test cases started
  std::vector<std::pair<std::string, std::string>> skipped;  ///< test case, first reason
};
const SkipTally& skip_tally();
void skip_test_case_started(const std::string& name);
void skip_test_case_ended();

}  // namespace scm::test
