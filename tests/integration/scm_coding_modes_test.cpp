// The .scm encoder's modes as scm-remesh offers them: a grid step per level
// from each level's own error (--level-steps), a file that ends at the first
// level within a target error (--target-error) or at the most levels that
// fit a byte budget (--max-bytes).
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/topology/validate.h"
#include "support/run_tool.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace scm;
namespace fs = std::filesystem;

TEST_CASE("scm-remesh --level-steps gives each level its own step, coarser where the level is", "[tools][format]") {
  const std::string tool = test::tool_path("scm-remesh");
  REQUIRE(fs::exists(tool));
  const test::TempDir scratch("scm_level_steps_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("hemisphere_cap.obj");
  const std::string one = (dir / "one.scm").string(), per_level = (dir / "steps.scm").string();
  // 8 base triangles: at level 5 that is 8,192 triangles, whose coarse
  // levels are far enough from the input for their coarser steps to pay
  // (docs/design/quantization_steps.md: they do not from about 60 dB on).
  REQUIRE(test::run_tool(
              tool, "'" + input + "' -o '" + one + "' --levels 5 --base-triangles 8 --quantization-bits 14 -q") == 0);
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + per_level +
                                   "' --levels 5 --base-triangles 8 --quantization-bits 14 --level-steps 0.5 -q") == 0);
  const ScmFile a = read_scm(one), b = read_scm(per_level);
  REQUIRE(a.status == ScmDecoder::Status::Complete);
  REQUIRE(b.status == ScmDecoder::Status::Complete);
  REQUIRE(b.level_step.size() == 6);
  const double grid = a.level_step[0];
  for (std::size_t l = 0; l < b.level_step.size(); ++l) {
    INFO("level " << l << ": step " << b.level_step[l] << ", grid " << grid);
    CHECK(b.level_step[l] >= grid * (1 - 1e-12));  // never finer than the bits' grid
    if (l + 1 < b.level_step.size()) {
      CHECK(b.level_step[l] >= b.level_step[l + 1]);                      // coarser levels, coarser steps
      CHECK(b.level_step[l] <= 2.0 * b.level_step[l + 1] * (1 + 1e-12));  // at most doubling
    }
  }
  CHECK(b.level_step[0] > b.level_step[5]);
  // Fewer bytes; the finest level no farther than the level's own error allows.
  CHECK(fs::file_size(per_level) < fs::file_size(one));
  const TriangleMesh in = require_disk(read_raw_mesh(input));
  DistanceOptions o;
  o.include_vertices = false;
  const double rms_one = surface_distance(in, a.hierarchy.level_mesh(5), o).rms;
  const double rms_steps = surface_distance(in, b.hierarchy.level_mesh(5), o).rms;
  INFO("finest level RMS: one step " << rms_one << ", per level " << rms_steps);
  CHECK(rms_steps <= 1.25 * rms_one);
  // Refused: lossless positions, mesh output.
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + per_level + "' --level-steps 0.5") == 2);
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + (dir / "x.obj").string() + "' --level-steps 0.5") == 2);
}

TEST_CASE("scm-remesh --target-error and --max-bytes end the file at the level that meets them", "[tools][format]") {
  const std::string tool = test::tool_path("scm-remesh");
  REQUIRE(fs::exists(tool));
  const test::TempDir scratch("scm_file_modes_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("hemisphere_cap.obj");
  const std::string all = (dir / "all.scm").string(), out = (dir / "out.scm").string();
  const std::string args = " --levels 5 --quantization-bits 12 -q";
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + all + "'" + args) == 0);
  const ScmFile full = read_scm(all);
  REQUIRE(full.hierarchy.finest_level() == 5);
  const double diag = full.header.diagonal();

  // A target between levels 2 and 3's errors ends the file at level 3.
  const double target = 0.5 * (full.level_error[2] + full.level_error[3]) / diag;
  const std::string log = (dir / "log.txt").string();
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + out + "'" + args + " --target-error " + std::to_string(target),
                         log) == 0);
  ScmFile cut = read_scm(out);
  REQUIRE(cut.status == ScmDecoder::Status::Complete);
  CHECK(cut.hierarchy.finest_level() == 3);
  CHECK(cut.level_error[3] <= target * diag);
  CHECK(cut.level_error[2] > target * diag);
  std::stringstream note;
  note << std::ifstream(log).rdbuf();
  CHECK(note.str().find("the file ends at level 3 of 5") != std::string::npos);
  // The levels it keeps are the full file's, byte for byte in their positions.
  for (std::size_t v = 0; v < cut.hierarchy.positions.size(); ++v)
    CHECK(cut.hierarchy.positions[v] == full.hierarchy.positions[v]);

  // A budget a little larger than the file of levels 0-3 gives levels 0-3.
  const std::size_t budget = fs::file_size(out) + 16;
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + out + "'" + args + " --max-bytes " + std::to_string(budget)) ==
          0);
  cut = read_scm(out);
  CHECK(cut.hierarchy.finest_level() == 3);
  CHECK(fs::file_size(out) <= budget);
  // Not even the base mesh: refused (exit 5), nothing written.
  fs::remove(out);
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + out + "'" + args + " --max-bytes 40") == 5);
  CHECK(!fs::exists(out));
  // Mesh output has levels to choose instead.
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + (dir / "x.obj").string() + "' --max-bytes 1000") == 2);
}
