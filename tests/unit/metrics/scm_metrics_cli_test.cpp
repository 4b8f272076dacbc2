// The scm-metrics front end: exit codes per failing stage and a JSON report.
// Runs the built tool; skips (with a warning) when it has not been built.
#include "support/run_tool.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const std::string kTool = scm::test::tool_path("scm-metrics");

int run_tool(const std::string& arguments) { return scm::test::run_tool(kTool, arguments); }

}  // namespace

TEST_CASE("scm-metrics exit codes and JSON report", "[metrics][tools]") {
  if (!std::filesystem::exists(kTool)) {
    WARN("SKIPPED: " << kTool << " not built");
    return;
  }
  const std::string square = scm::test::project_corpus_file("tiny_square.obj");
  const std::string cap = scm::test::project_corpus_file("hemisphere_cap.obj");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("scm_metrics_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);

  CHECK(run_tool("--help") == 0);
  CHECK(run_tool("") == 2);
  CHECK(run_tool("'" + square + "'") == 2);
  CHECK(run_tool("--samples -3 '" + square + "' '" + square + "'") == 2);
  CHECK(run_tool("--bogus '" + square + "' '" + square + "'") == 2);
  CHECK(run_tool("--quality-only '" + square + "' --seed 4") == 2);
  CHECK(run_tool("'" + (dir / "missing.obj").string() + "' '" + square + "'") == 3);

  const std::filesystem::path quad = dir / "quad.obj";
  std::ofstream(quad) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  CHECK(run_tool("'" + quad.string() + "' '" + square + "'") == 4);

  CHECK(run_tool("--quality-only '" + square + "' --json '" + (dir / "no" / "such" / "q.json").string() + "'") == 6);

  const std::filesystem::path json = dir / "report.json";
  std::filesystem::remove(json);
  REQUIRE(run_tool("'" + cap + "' '" + cap + "' --samples 2000 --json '" + json.string() + "'") == 0);
  std::ifstream in(json);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("\"hausdorff\"") != std::string::npos);
  CHECK(text.str().find("\"interior_valence\"") != std::string::npos);
  std::filesystem::remove_all(dir);
}
