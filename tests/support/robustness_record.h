// The tests' own record of the bad inputs they try: one JSON line per case,
// appended to SCM_ROBUSTNESS_DIR/<test binary's pid>.jsonl, from which
// scripts/robustness_report.py writes docs/robustness.md (every bad-input
// class, how many cases, what the tool or library did). A record is written
// after the case's checks, so what it says is what the test asserted.
#pragma once

#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include <unistd.h>

namespace scm::test {

/// One JSON string literal (quotes, backslashes and control bytes escaped).
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += static_cast<char>(c);
    else if (c < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\u%04x", c);
      out += hex;
    } else out += static_cast<char>(c);
  }
  return out + "\"";
}

/// A message cut for a record: the line holding `part` (the first line
/// without one, or when no line has it), directories left out of paths
/// (they differ from run to run), at most 100 characters.
inline std::string record_excerpt(const std::string& message, const std::string& part = "") {
  const std::size_t at = part.empty() ? std::string::npos : message.find(part);
  const std::size_t begin = at == std::string::npos ? 0 : message.rfind('\n', at) + 1;  // npos + 1 is 0
  std::string line = message.substr(begin, message.find('\n', begin) - begin);
  line = std::regex_replace(line, std::regex("[^ '\"(:]*/"), "");
  return line.size() > 100 ? line.substr(0, 100) + "..." : line;
}

/// Records that a case of `bad_input_class` (e.g. "PLY header claims 2^31
/// elements") named `case_name` was tried and had `outcome` (what the tool
/// did, e.g. "exit 3: declares 2147483647 'face' items; peak RSS +3 MB").
/// `area` groups classes in the report: "readers", "decoder", "geometry",
/// "limits", "outputs", "concurrency". Without SCM_ROBUSTNESS_DIR
/// (a build that does not keep records), nothing is written.
inline void record_robustness(const std::string& area, const std::string& bad_input_class, const std::string& case_name,
                              const std::string& outcome) {
#ifdef SCM_ROBUSTNESS_DIR
  std::error_code ec;
  std::filesystem::create_directories(SCM_ROBUSTNESS_DIR, ec);
  const std::string path = std::string(SCM_ROBUSTNESS_DIR) + "/" + std::to_string(getpid()) + ".jsonl";
  const std::string line = "{\"area\":" + json_string(area) + ",\"class\":" + json_string(bad_input_class) +
                           ",\"case\":" + json_string(case_name) + ",\"outcome\":" + json_string(outcome) + "}\n";
  // One process per CTest test (catch_discover_tests), so one writer per file.
  if (std::FILE* f = std::fopen(path.c_str(), "a")) {
    std::fwrite(line.data(), 1, line.size(), f);
    std::fclose(f);
  }
#else
  (void)area, (void)bad_input_class, (void)case_name, (void)outcome;
#endif
}

}  // namespace scm::test
