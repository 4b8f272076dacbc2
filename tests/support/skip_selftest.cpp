// Hidden test cases ("[.]": never run unless named) that the "test support:"
// tests of tests/CMakeLists.txt run to check the exit codes of main.cpp.
#include <catch2/catch.hpp>

#include "support/skip.h"

TEST_CASE("skip self-test: skips", "[.][skip-selftest]") {
  scm::test::record_skip("a skip of the skip self-test");
  WARN("SKIPPED: a skip of the skip self-test");
}

TEST_CASE("skip self-test: checks a part and skips another", "[.][skip-selftest]") {
  CHECK(1 + 1 == 2);
  scm::test::record_skip("the second part of the skip self-test");
}

TEST_CASE("skip self-test: passes", "[.][skip-selftest]") { CHECK(2 * 2 == 4); }

TEST_CASE("skip self-test: skips and fails", "[.][skip-selftest]") {
  scm::test::record_skip("a skip of the skip self-test");
  CHECK(1 + 1 == 3);  // fails on purpose: a failure is never reported as a skip
}
