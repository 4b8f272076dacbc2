#include "support/skip.h"

namespace scm::test {

namespace {

struct State {
  SkipTally tally;
  std::string current;  ///< the running test case
  std::string reason;   ///< its first skip, or empty
  bool skipped = false;
};

State& state() {
  static State s;
  return s;
}

}  // namespace

void record_skip(const std::string& why) {
  State& s = state();
  if (!s.skipped) s.reason = why;
  s.skipped = true;
}

const SkipTally& skip_tally() { return state().tally; }

void skip_test_case_started(const std::string& name) {
  State& s = state();
  ++s.tally.test_cases;
  s.current = name;
  s.reason.clear();
  s.skipped = false;
}

void skip_test_case_ended() {
  State& s = state();
  if (s.skipped) s.tally.skipped.emplace_back(s.current, s.reason);
  s.skipped = false;
}

}  // namespace scm::test
