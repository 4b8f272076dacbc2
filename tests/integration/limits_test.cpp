// Limits known up front: the input's size (bytes, vertices, faces), the
// remesh's memory and time, and the work an adaptive bound implies are
// refused early with the figure and the option to raise; a solver that
// stops before converging says so.
#include "scm/core/error.h"
#include "scm/io/gltf_read.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh.h"
#include "support/robustness_record.h"
#include "support/run_tool.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

namespace {

using scm::test::TempDir;

// A curved disk: a grid lifted onto a paraboloid.
scm::TriangleMesh curved_disk(int n) {
  scm::TriangleMesh m = scm::test::grid_mesh(n, n);
  for (scm::Vec3& p : m.points) p[2] = 0.8 * ((p[0] - 0.5) * (p[0] - 0.5) + (p[1] - 0.5) * (p[1] - 0.5));
  return m;
}

}  // namespace

TEST_CASE("an input over --max-input-bytes, -vertices or -triangles is refused before it is remeshed",
          "[limits][tools]") {
  const std::string tool = scm::test::tool_path("scm-remesh");
  const std::string input = scm::test::project_corpus_file("cone_patch.obj");
  const scm::RawMesh whole = scm::read_raw_mesh(input);
  const auto bytes = std::filesystem::file_size(input);
  TempDir dir;
  struct Case {
    std::string option, value, message_part;
  };
  const Case cases[] = {
      {"--max-input-bytes", std::to_string(bytes - 1),
       "bytes, more than the input limit of " + std::to_string(bytes - 1)},
      {"--max-input-vertices", std::to_string(whole.points.size() - 1), "vertices, more than the input limit"},
      {"--max-input-triangles", std::to_string(whole.faces.size() - 1), "faces, more than the input limit"},
  };
  for (const Case& c : cases) {
    INFO(c.option);
    const std::string out = dir.file("out.scm"), err = dir.file("err.txt");
    CHECK(scm::test::run_tool(tool, "'" + input + "' -o '" + out + "' " + c.option + " " + c.value, err) == 3);
    const std::string message = scm::test::read_bytes(err);
    INFO(message);
    CHECK(message.find(c.message_part) != std::string::npos);
    CHECK(message.find(c.option) != std::string::npos);
    CHECK(!std::filesystem::exists(out));
    // At the limit itself the input is taken.
    CHECK(scm::test::run_tool(tool, "'" + input + "' -o '" + out + "' --levels 1 " + c.option + " " +
                                        std::to_string(std::stoull(c.value) + 1)) == 0);
    std::filesystem::remove(out);
    scm::test::record_robustness("limits", "input one over an input limit", c.option,
                                 "exit 3, nothing written: " + scm::test::record_excerpt(message, "input limit"));
  }
}

TEST_CASE("ReadLimits bound every reader, also a .gltf's own buffer files", "[limits][io]") {
  TempDir dir;
  // A .gltf whose 4000-byte buffer (a triangle and padding) is a file beside it.
  const std::string bin = dir.file("triangle.bin"), gltf = dir.file("triangle.gltf");
  std::string buffer(4000, '\0');
  const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::memcpy(buffer.data(), corners, sizeof corners);
  const std::uint16_t indices[3] = {0, 1, 2};
  std::memcpy(buffer.data() + 36, indices, sizeof indices);
  scm::test::write_bytes(bin, buffer);
  scm::test::write_bytes(
      gltf,
      "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":4000,\"uri\":\"triangle.bin\"}],"
      "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},{\"buffer\":0,\"byteOffset\":36,\"byteLength\":6}],"
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\",\"min\":[0,0,0],"
      "\"max\":[1,1,0]},{\"bufferView\":1,\"componentType\":5123,\"count\":3,\"type\":\"SCALAR\"}],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],\"nodes\":[{\"mesh\":0}],"
      "\"scenes\":[{\"nodes\":[0]}],\"scene\":0}");
  const auto gltf_bytes = std::filesystem::file_size(gltf);
  REQUIRE(gltf_bytes < 3999);
  scm::ReadLimits limits;
  CHECK(scm::read_raw_mesh(gltf, limits).faces.size() == 1);
  limits.max_bytes = 3999;  // the .gltf is within it, its buffer file is not
  CHECK_THROWS_WITH(scm::read_raw_mesh(gltf, limits), Catch::Contains("triangle.bin: the file has 4000 bytes"));
  scm::test::record_robustness("limits", "input one over an input limit", ".gltf buffer file over max_bytes",
                               "Error(Io) naming the buffer file and its size, before reading it");

  limits = {};
  limits.max_faces = 0;
  CHECK_THROWS_WITH(scm::read_raw_mesh(gltf, limits),
                    Catch::Contains("the primitives placed have more than 0 triangles"));
  limits = {};
  limits.max_vertices = 2;
  CHECK_THROWS_WITH(scm::read_raw_mesh(gltf, limits),
                    Catch::Contains("the primitives placed have more than 2 vertices"));

  // Every other reader, through read_raw_mesh.
  for (const char* name : {"tiny_square.obj", "textured_cap.glb"}) {
    INFO(name);
    const std::string path = scm::test::project_corpus_file(name);
    limits = {};
    limits.max_bytes = std::filesystem::file_size(path) - 1;
    CHECK_THROWS_AS(scm::read_raw_mesh(path, limits), scm::Error);
    limits.max_bytes = std::filesystem::file_size(path);
    CHECK(!scm::read_raw_mesh(path, limits).faces.empty());
  }
  const scm::TriangleMesh grid = scm::test::grid_mesh(3, 3);
  for (const char* ext : {"ply", "off", "stl"}) {
    INFO(ext);
    const std::string path = dir.file(std::string("grid.") + ext);
    scm::write_mesh(path, grid);
    limits = {};
    limits.max_faces = grid.triangles.size() - 1;
    CHECK_THROWS_WITH(scm::read_raw_mesh(path, limits), Catch::Contains("faces, more than the input limit"));
    limits.max_faces = grid.triangles.size();
    CHECK(scm::read_raw_mesh(path, limits).faces.size() == grid.triangles.size());
    scm::test::record_robustness("limits", "input one over an input limit", std::string(ext) + " one face over",
                                 "Error(Io) naming the count and the limit; at the limit it is read");
  }
}

TEST_CASE("an adaptive bound far beyond the triangle limit is refused from level 2's distances, at once",
          "[limits][refine]") {
  const scm::TriangleMesh disk = curved_disk(24);
  scm::RemeshOptions options;
  options.refine.adaptive = true;
  options.refine.max_error = 1e-9;
  try {
    (void)scm::remesh(disk, options);
    FAIL("a bound of 1e-9 was not refused");
  } catch (const scm::Error& e) {
    const std::string message = e.what();
    INFO(message);
    CHECK(e.code() == scm::ErrorCode::InvalidArgument);
    CHECK(message.find("estimated from the distances at level 2") != std::string::npos);
    CHECK(message.find("--max-triangles") != std::string::npos);
    scm::test::record_robustness("limits", "a request beyond the triangle limit", "adaptive bound 1e-9",
                                 "refused at level 2 with the estimate: " + scm::test::record_excerpt(message));
  }
  // A bound the limit allows is not refused by the estimate: the remesh is
  // the one refinement to that bound gives.
  options.refine.max_error = 2e-3;
  const scm::RemeshResult ok = scm::remesh(disk, options);
  CHECK(ok.remesh.error_bound <= 2e-3);
  // Nor one close to the limit: with twice the red triangles that 4e-4
  // builds allowed, it passes (on a smooth surface the estimate errs low).
  options.refine.max_error = 4e-4;
  const scm::RemeshResult fine = scm::remesh(disk, options);
  std::size_t red = 0;
  for (const scm::RefineLevelStats& level : fine.remesh.levels) red += level.n_red;
  options.refine.max_triangles = 2 * red;
  CHECK_NOTHROW(scm::remesh(disk, options));
}

TEST_CASE("the memory limit refuses an input too large for it and lowers the triangle limit", "[limits][tools]") {
  const scm::TriangleMesh disk = curved_disk(24);
  scm::RemeshOptions options;
  // 16 MB of its own and 400 bytes per input triangle: the input alone needs more.
  options.max_memory_bytes = 16'000'000 + 400 * disk.triangles.size() - 1;
  CHECK_THROWS_WITH(scm::remesh(disk, options), Catch::Contains("more than the memory limit of"));
  // Room for some 3,000 remesh triangles at 300 bytes: level 4 of the base
  // mesh has more, level 1 fewer.
  options.max_memory_bytes = 16'000'000 + 400 * disk.triangles.size() + 300 * 3000;
  options.refine.levels = 4;
  try {
    (void)scm::remesh(disk, options);
    FAIL("level 4 fitted in the memory limit");
  } catch (const scm::Error& e) {
    const std::string message = e.what();
    INFO(message);
    CHECK(message.find("the memory limit of 17 MB") != std::string::npos);
    CHECK(message.find("--max-memory") != std::string::npos);
    scm::test::record_robustness("limits", "a request beyond the memory limit", "uniform level 4 in 17 MB",
                                 "refused before refining: " + scm::test::record_excerpt(message));
  }
  options.refine.levels = 1;
  CHECK_NOTHROW(scm::remesh(disk, options));

  const std::string tool = scm::test::tool_path("scm-remesh");
  TempDir dir;
  const std::string err = dir.file("err.txt"), out = dir.file("out.scm");
  CHECK(scm::test::run_tool(
            tool, "'" + scm::test::project_corpus_file("cone_patch.obj") + "' -o '" + out + "' --max-memory 1", err) ==
        2);
  const std::string message = scm::test::read_bytes(err);
  INFO(message);
  CHECK(message.find("more than the memory limit of 1 MB") != std::string::npos);
  CHECK(!std::filesystem::exists(out));
  scm::test::record_robustness("limits", "a request beyond the memory limit", "scm-remesh --max-memory 1",
                               "exit 2, nothing written: " + scm::test::record_excerpt(message, "memory limit"));
}

TEST_CASE("a time limit stops a run naming its stage; a solver stopped unconverged says so", "[limits][tools]") {
  const scm::TriangleMesh disk = curved_disk(40);
  scm::RemeshOptions options;
  options.time_limit_seconds = 1e-9;
  try {
    (void)scm::remesh(disk, options);
    FAIL("the run finished within a nanosecond");
  } catch (const scm::Error& e) {
    const std::string message = e.what();
    INFO(message);
    CHECK(e.code() == scm::ErrorCode::NumericalFailure);
    CHECK(message.find("longer than its time limit") != std::string::npos);
    CHECK(message.find("(it was at: ") != std::string::npos);
    scm::test::record_robustness("limits", "a run past its time limit", "remesh with 1 ns",
                                 "Error(NumericalFailure) naming the stage: " + scm::test::record_excerpt(message));
  }
  options.time_limit_seconds = 0.0;
  const scm::RemeshResult converged = scm::remesh(disk, options);
  CHECK(converged.param.converged);
  auto mips_note = [](const scm::RemeshResult& r) {
    for (const std::string& n : r.notes)
      if (n.find("MIPS parametrization stopped before converging") != std::string::npos) return n;
    return std::string();
  };
  CHECK(mips_note(converged).empty());

  options.param.mips.max_sweeps = 1;
  options.param.mips.relative_tolerance = 0.0;
  const scm::RemeshResult capped = scm::remesh(disk, options);
  CHECK_FALSE(capped.param.converged);
  const std::string note = mips_note(capped);
  CHECK(note.find("at its sweep cap (1 sweeps)") != std::string::npos);
  scm::test::record_robustness("limits", "a solver stopped before converging", "MIPS capped at 1 sweep",
                               "the remesh is made and a note says: " + scm::test::record_excerpt(note));

  // The tool: exit 5 and the message.
  const std::string tool = scm::test::tool_path("scm-remesh");
  TempDir dir;
  const std::string err = dir.file("err.txt"), out = dir.file("out.scm");
  CHECK(scm::test::run_tool(
            tool, "'" + scm::test::project_corpus_file("cone_patch.obj") + "' -o '" + out + "' --time-limit 0.000001",
            err) == 5);
  CHECK(scm::test::read_bytes(err).find("--time-limit") != std::string::npos);
  CHECK(!std::filesystem::exists(out));
}
