// Running the built command-line tools from tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>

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

}  // namespace scm::test
