// The test runner: Catch2's own, plus the tally of skipped test cases
// (support/skip.h). It exits with kSkipExitCode when the run passed and
// every test case it ran skipped, so that CTest, which runs one test case
// per process, reports such a test as skipped rather than passed. Run
// directly (many test cases at once), it says how many skipped and which.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "support/corpus_registry.h"
#include "support/skip.h"

#include <iostream>

namespace {

class SkipListener : public Catch::TestEventListenerBase {
 public:
  using TestEventListenerBase::TestEventListenerBase;
  void testCaseStarting(Catch::TestCaseInfo const& info) override { scm::test::skip_test_case_started(info.name); }
  void testCaseEnded(Catch::TestCaseStats const&) override { scm::test::skip_test_case_ended(); }
};

}  // namespace

CATCH_REGISTER_LISTENER(SkipListener)

int main(int argc, char* argv[]) {
  Catch::Session session;
  const int result = session.run(argc, argv);
  const scm::test::SkipTally& tally = scm::test::skip_tally();
  if (tally.skipped.empty()) return result;
  // To stderr: stdout may be a reporter's XML or JUnit document.
  std::cerr << "scm_tests: " << tally.skipped.size() << " of " << tally.test_cases
            << " test cases SKIPPED (some or all of their checks were not run)";
  if (!scm::corpus::present()) std::cerr << "; the shared corpus is absent: " << scm::corpus::root();
  std::cerr << "\n";
  for (const auto& [name, why] : tally.skipped) std::cerr << "  skipped: " << name << ": " << why << "\n";
  if (result == 0 && tally.skipped.size() == tally.test_cases) return scm::test::kSkipExitCode;
  return result;
}
