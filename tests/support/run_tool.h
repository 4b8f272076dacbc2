// Running the built command-line tools from tests.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace scm::test {

/// Path of a built tool (tools/ beside the test binary).
inline std::string tool_path(const std::string& name) { return std::string(SCM_TOOLS_DIR) + "/" + name; }

/// Runs `tool arguments` with its output discarded (or its stderr written
/// to `stderr_path`) and returns its exit code (-1 if it did not exit
/// normally, e.g. crashed).
inline int run_tool(const std::string& tool, const std::string& arguments, const std::string& stderr_path = "") {
  const std::string command = "'" + tool + "' " + arguments + " > /dev/null 2>" +
                              (stderr_path.empty() ? std::string("&1") : "'" + stderr_path + "'");
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What run_tool_measured saw: the exit code (-1 if the tool did not exit
/// normally) and the tool's peak resident memory.
struct MeasuredRun {
  int exit_code = -1;
  long peak_rss_kb = 0;
};

/// Runs `tool` with `arguments` (no shell), its stdout discarded and its
/// stderr written to `stderr_path`, and reports its own peak memory
/// (wait4's rusage of that one child, not of earlier ones).
inline MeasuredRun run_tool_measured(const std::string& tool, const std::vector<std::string>& arguments,
                                     const std::string& stderr_path) {
  MeasuredRun run;
  const pid_t pid = fork();
  if (pid < 0) return run;
  if (pid == 0) {
    const int out = open("/dev/null", O_WRONLY), err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0) _exit(127);
    std::vector<char*> argv{const_cast<char*>(tool.c_str())};
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(tool.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (wait4(pid, &status, 0, &usage) != pid) return run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.peak_rss_kb = usage.ru_maxrss;
  return run;
}

}  // namespace scm::test
