// Shared plumbing of the thin command-line tools: exit codes per failing
// stage, a rate-limited progress printer, and the CLI11 validators and
// parse step every tool uses.
#pragma once

#include "scm/core/error.h"
#include "scm/core/files.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace scm::cli {

/// One exit code per failing stage, the same in every tool.
enum Exit : int {
  kOk = 0,
  kUsage = 2,         ///< bad command line
  kInputRead = 3,     ///< input missing, unreadable or malformed
  kInputInvalid = 4,  ///< input read but not what the tool takes (topology, NaN, ...)
  kProcessing = 5,    ///< the algorithm failed (numerical failure)
  kOutputWrite = 6    ///< an output could not be written
};

/// Maps a library error raised while reading input to an exit code.
inline int exit_code_for_input(const Error& e) { return e.code() == ErrorCode::Io ? kInputRead : kInputInvalid; }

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

/// A finite number in [lo, hi] (in (lo, hi] with lo_open); CLI11 names the
/// flag before the message.
inline CLI::Validator number_in(double lo, double hi, bool lo_open = false) {
  const std::string range = (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v)) return "expects a number, got '" + text + "'";
        if (lo_open && !(v > lo)) return "must be > " + format_number(lo) + ", got " + text;
        if (v < lo || v > hi) return "must be in " + range + ", got " + text;
        return "";
      },
      range);
}

/// An integer in [lo, hi] (no silent truncation of large values).
inline CLI::Validator integer_in(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno == ERANGE) return "expects an integer, got '" + text + "'";
        if (v < lo || v > hi) return "must be in " + range + ", got " + text;
        return "";
      },
      range);
}

/// A non-negative integer up to `max` (for counts and seeds up to 2^64 - 1):
/// digits only, so "-1" does not wrap and "12abc" is refused.
inline CLI::Validator count_up_to(std::uint64_t max = ~std::uint64_t{0}) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos)
          return "expects a non-negative integer, got '" + text + "'";
        errno = 0;
        const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE || v > max) return "must be at most " + std::to_string(max) + ", got " + text;
        return "";
      },
      "<= " + std::to_string(max));
}

/// An option that takes one of the named values of `target`, e.g.
/// add_choice(app, "--predictor", o.predictor, {{"butterfly", Butterfly},
/// {"midpoint", Midpoint}}, "..."): the error lists the names, and --help
/// shows the name of target's value as the default.
template <class T>
CLI::Option* add_choice(CLI::App& app, const std::string& flag, T& target,
                        const std::vector<std::pair<std::string, T>>& choices, const std::string& description) {
  std::string names, current;
  for (const auto& [name, value] : choices) {
    names += (names.empty() ? "" : ", ") + name;
    if (value == target && current.empty()) current = name;
  }
  CLI::Option* o = app.add_option_function<std::string>(
      flag,
      [&target, choices](const std::string& text) {
        for (const auto& [name, value] : choices)
          if (name == text) target = value;
      },
      description);
  o->check(CLI::Validator(
      [choices, names](std::string& text) -> std::string {
        for (const auto& choice : choices)
          if (choice.first == text) return "";
        return "is one of " + names + ", not '" + text + "'";
      },
      "{" + names + "}"));
  o->default_str(current);
  return o;
}

/// A new App for `tool` with the settings every tool shares: "-h, --help"
/// prints the generated help; a repeated option takes its last value, as
/// the hand-written parsers did; defaults shown in --help are the values
/// the options are bound to when they are added (the library's).
inline void configure(CLI::App& app) {
  app.set_help_flag("-h,--help", "this text");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)->always_capture_default();
  app.get_formatter()->column_width(30);
}

/// `text` with its lines broken at spaces to at most `width` characters.
inline std::string wrap(const std::string& text, std::size_t width) {
  std::string out, line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    if (!line.empty() && line.size() + 1 + word.size() > width) out += line + "\n", line.clear();
    line += (line.empty() ? "" : " ") + word;
    word.clear();
  };
  for (const char c : text) {
    if (c == ' ') flush_word();
    else if (c == '\n') flush_word(), out += line + "\n", line.clear();
    else word += c;
  }
  flush_word();
  return out + line;
}

/// Parses argv into the options of `app`, then runs `check` (which throws
/// UsageError). Returns -1 to go on, else the exit code: 0 after --help
/// (printed on stdout), kUsage after "tool: what\ntry 'tool --help'" on
/// stderr.
template <class Check>
int parse(CLI::App& app, int argc, char** argv, Check&& check) {
  const std::string tool = app.get_name();
  // CLI11 indents the lines of a description under its first: break them
  // to fit beside the option column in 80.
  for (CLI::Option* o : app.get_options()) o->description(wrap(o->get_description(), 48));
  try {
    app.parse(argc, argv);
    check();
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\ntry '%s --help'\n", tool.c_str(), e.what(), tool.c_str());
    return kUsage;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\ntry '%s --help'\n", tool.c_str(), e.what(), tool.c_str());
    return kUsage;
  }
  return -1;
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

/// A file a tool reads or writes, with the option that names it ("INPUT",
/// "-o", "--stats").
struct NamedPath {
  std::string option, path;
};

/// True when `a` and `b` are one file: the same inode when both exist
/// (hard links, symbolic links), else the same normalised absolute path.
inline bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec))
    return std::filesystem::equivalent(a, b, ec) && !ec;
  const auto norm = [](const std::string& p) {
    std::error_code e;
    const std::filesystem::path w = std::filesystem::weakly_canonical(std::filesystem::absolute(p, e), e);
    return e ? std::filesystem::absolute(p).lexically_normal() : w;
  };
  return norm(a) == norm(b);
}

/// Throws UsageError when an output would replace an input, or two outputs
/// would land on one file (the second would silently replace the first).
/// Empty paths (options not given) are skipped.
inline void check_distinct_paths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    if (out.path.empty()) continue;
    for (const NamedPath& in : inputs)
      if (!in.path.empty() && same_file(in.path, out.path))
        throw UsageError(out.option + " " + out.path + " is the input " + in.path +
                         ": writing it would destroy the input; choose another path");
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() && same_file(outputs[j].path, out.path))
        throw UsageError(outputs[j].option + " and " + out.option + " both name " + out.path +
                         ": give each output its own path");
  }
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

/// The exit code of a failed mesh output: its own work (the --fit solve,
/// Draco's encoder) failing numerically is processing, anything else is
/// writing.
inline int exit_code_for_output(const Error& e) {
  return e.code() == ErrorCode::NumericalFailure ? kProcessing : kOutputWrite;
}

/// The exit code of a failed .scm encode: a byte budget that not even the
/// base mesh fits (InvalidArgument) is processing, not an output fault.
inline int exit_code_for_encode(const Error& e) {
  return e.code() == ErrorCode::InvalidArgument ? kProcessing : kOutputWrite;
}

/// A tool's main: parse into Settings (a usage exit or -1 to go on), run,
/// and turn an exception no stage caught (std::bad_alloc for a huge mesh)
/// into a message and kProcessing.
template <class Settings, class Parse, class Run>
int tool_main(const char* tool, int argc, char** argv, Parse&& parse, Run&& run) {
  Settings s;
  if (const int code = parse(argc, argv, s); code >= 0) return code;
  remove_temporary_files_on_signal();  // Ctrl-C while writing leaves no temporary file
  try {
    return run(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: unexpected error: %s\n", tool, e.what());
    return kProcessing;
  }
}

}  // namespace scm::cli
