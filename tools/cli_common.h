// Shared plumbing of the thin command-line tools: exit codes per failing
// stage, a rate-limited progress printer, and strict number parsing.
#pragma once

#include "scm/core/error.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace scm::cli {

/// One exit code per failing stage, the same in every tool.
enum Exit : int {
  kOk = 0,
  kUsage = 2,          ///< bad command line
  kInputRead = 3,      ///< input missing, unreadable or malformed
  kInputInvalid = 4,   ///< input read but not what the tool takes (topology, NaN, ...)
  kProcessing = 5,     ///< the algorithm failed (numerical failure)
  kOutputWrite = 6     ///< an output could not be written
};

/// Maps a library error raised while reading input to an exit code.
inline int exit_code_for_input(const Error& e) {
  return e.code() == ErrorCode::Io ? kInputRead : kInputInvalid;
}

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline double parse_double(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw UsageError(flag + " expects a number, got '" + text + "'");
  return v;
}

inline long parse_int(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') throw UsageError(flag + " expects an integer, got '" + text + "'");
  return v;
}

/// Prints "tool: stage 42%" on stderr at most a few times a second.
class ProgressPrinter {
 public:
  ProgressPrinter(std::string tool, bool enabled) : tool_(std::move(tool)), enabled_(enabled) {}
  void operator()(const std::string& stage, double fraction) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool new_stage = stage != stage_;
    if (!new_stage && fraction < 1.0 && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    stage_ = stage;
    std::fprintf(stderr, "%s: %s %3.0f%%\n", tool_.c_str(), stage.c_str(), 100.0 * fraction);
  }

 private:
  std::string tool_, stage_;
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace scm::cli
