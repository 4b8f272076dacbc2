// Shared plumbing of the thin command-line tools: exit codes per failing
// stage, a rate-limited progress printer, and strict number parsing.
#pragma once

#include "scm/core/error.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

/// Shortest readable form of a range bound: 0.25, 1e-06, 1000.
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// A finite number in [lo, hi]; anything else is a usage error that names
/// the flag and the range.
inline double parse_double(const std::string& flag, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw UsageError(flag + " expects a number, got '" + text + "'");
  if (v < lo || v > hi)
    throw UsageError(flag + " must be in [" + format_number(lo) + ", " + format_number(hi) + "], got " + text);
  return v;
}

/// An integer in [lo, hi] (no silent truncation of large values).
inline long long parse_int(const std::string& flag, const std::string& text, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    throw UsageError(flag + " expects an integer, got '" + text + "'");
  if (v < lo || v > hi)
    throw UsageError(flag + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + text);
  return v;
}

/// The value after option argv[i], advancing i past it.
inline std::string option_value(int argc, char** argv, int& i) {
  if (i + 1 >= argc) throw UsageError(std::string(argv[i]) + " needs a value");
  return argv[++i];
}

/// One of the named values of an option, e.g. parse_choice("--predictor",
/// text, {{"butterfly", Butterfly}, {"midpoint", Midpoint}}); the error
/// lists the names.
template <class T>
T parse_choice(const std::string& flag, const std::string& text,
               const std::vector<std::pair<std::string, T>>& choices) {
  std::string names;
  for (const auto& [name, value] : choices) {
    if (name == text) return value;
    names += (names.empty() ? "" : ", ") + name;
  }
  throw UsageError(flag + " is one of " + names + ", not '" + text + "'");
}

/// A non-negative integer up to `max` (for counts and seeds up to 2^64 - 1).
inline std::uint64_t parse_count(const std::string& flag, const std::string& text,
                                 std::uint64_t max = ~std::uint64_t{0}) {
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos)
    throw UsageError(flag + " expects a non-negative integer, got '" + text + "'");
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v > max)
    throw UsageError(flag + " must be at most " + std::to_string(max) + ", got " + text);
  return v;
}

/// Empty when `path` can be written (its folder exists and is writable),
/// else the reason. Lets a tool fail before long work, not after it.
inline std::string why_not_writable(const std::string& path) {
  std::string dir = path.substr(0, path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/'));
  if (dir.empty()) dir = path.find('/') == 0 ? "/" : ".";
  if (::access(dir.c_str(), F_OK) != 0) return "cannot write " + path + ": folder " + dir + " does not exist";
  if (::access(dir.c_str(), W_OK) != 0) return "cannot write " + path + ": folder " + dir + " is not writable";
  return "";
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

/// OUTPUT_STEM_level<k>.EXT: where --all-levels / --all put level k.
inline std::string level_path(const std::string& output, int level) {
  const std::size_t dot = output.find_last_of('.');
  return output.substr(0, dot) + "_level" + std::to_string(level) + output.substr(dot);
}

}  // namespace scm::cli
