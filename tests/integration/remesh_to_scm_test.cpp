// remesh_to_scm: the library call makes the very file scm-remesh writes, and
// refuses options that do not go together before any work.
#include "scm/remesh_to_scm.h"
#include "scm/io/mesh_io.h"
#include "support/run_tool.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace scm;
namespace fs = std::filesystem;

namespace {

fs::path write_bumpy_grid(const fs::path& dir) {
  const fs::path path = dir / "grid.obj";
  test::write_bumpy_grid_with_uv(path.string());
  return path;
}

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The code of the Error that remesh_to_scm throws, and that it came from
// the options check.
ErrorCode refused(const RemeshToScmOptions& o) {
  TriangleMesh grid = test::grid_mesh(4, 4);
  RawMesh raw;
  raw.points = grid.points;
  for (const auto& t : grid.triangles) raw.faces.push_back({t[0], t[1], t[2]});
  try {
    remesh_to_scm(raw, o);
  } catch (const RemeshToScmError& e) {
    CHECK(e.stage() == RemeshToScmStage::Options);
    return e.code();
  }
  FAIL("no error");
  return ErrorCode::Io;
}

}  // namespace

TEST_CASE("remesh_to_scm makes the file scm-remesh writes, with finite non-increasing level errors",
          "[tools][format]") {
  test::TempDir dir;
  const fs::path input = write_bumpy_grid(dir.path());
  struct Case {
    const char* name;
    std::string flags;
    RemeshToScmOptions options;
  };
  std::vector<Case> cases(4);
  cases[0].name = "lossless";
  cases[0].flags = "--levels 3";
  cases[0].options.remesh.refine.levels = 3;
  cases[1].name = "quantized, local frames (the default), butterfly";
  cases[1].flags = "--levels 3 --quantization-bits 11";
  cases[1].options.remesh.refine.levels = 3;
  cases[1].options.encode.quantization_bits = 11;
  cases[2].name = "normal lift (tangent shift 2 implied)";
  cases[2].flags = "--levels 4 --quantization-bits 11 --normal-lift";
  cases[2].options.remesh.refine.levels = 4;
  cases[2].options.encode.quantization_bits = 11;
  cases[2].options.normal_lift = true;
  cases[3].name = "adaptive, relative bound, xyz, midpoint, no attributes";
  cases[3].flags =
      "--max-error 0.01 --quantization-bits 12 --coefficient-frame xyz --predictor midpoint "
      "--no-attributes";
  cases[3].options.max_error_relative = 0.01;
  cases[3].options.encode.quantization_bits = 12;
  cases[3].options.encode.local_frame = false;
  cases[3].options.encode.predictor = ScmPredictor::Midpoint;
  cases[3].options.attributes = false;
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path out = dir.path() / "tool.scm";
    REQUIRE(test::run_tool(test::tool_path("scm-remesh"),
                           "'" + input.string() + "' -o '" + out.string() + "' -q " + c.flags) == 0);
    const RemeshToScmResult r = remesh_to_scm(read_raw_mesh(input.string()), c.options);
    CHECK(r.bytes == bytes_of(out));
    const int finest = r.remesh.remesh.hierarchy.finest_level();
    REQUIRE(r.level_error.size() == static_cast<std::size_t>(finest + 1));
    for (std::size_t l = 0; l < r.level_error.size(); ++l) {
      CHECK(std::isfinite(r.level_error[l]));
      if (l > 0) CHECK(r.level_error[l] <= r.level_error[l - 1]);
    }
    // What the file says is what the result holds.
    ScmDecoder d;
    REQUIRE(d.feed(r.bytes) == ScmDecoder::Status::Complete);
    CHECK(d.level_error() == r.level_error);
    CHECK(d.header().has_texcoords() == c.options.attributes);
    if (c.options.encode.quantization_bits > 0) {
      CHECK(d.header().position_coding == (c.options.encode.local_frame ? 2 : 1));
      CHECK(r.decoded.positions == d.hierarchy().positions);
    }
    CHECK(d.header().tangent_shift == (c.options.normal_lift ? 2 : 0));
    CHECK(r.normal_lift.empty() == !c.options.normal_lift);
  }
}

TEST_CASE("remesh_to_scm reproduces a reference file written by an earlier scm-remesh, byte for byte", "[format]") {
  // tests/data/scm/heightfield_corners_q11_t1.scm: scripts/make_reference_scm.sh,
  // scm-remesh corpus/heightfield_corners.obj --levels 3 --base-triangles 8 --quantization-bits 11
  // --tangent-shift 1.
  RemeshToScmOptions options;
  options.remesh.refine.levels = 3;
  options.remesh.base.target_triangles = 8;
  options.encode.quantization_bits = 11;
  options.tangent_shift = 1;
  const RemeshToScmResult r =
      remesh_to_scm(read_raw_mesh(test::project_corpus_file("heightfield_corners.obj")), options);
  const std::vector<std::uint8_t> reference =
      bytes_of(fs::path(SCM_TEST_DATA) / "scm" / "heightfield_corners_q11_t1.scm");
  REQUIRE(reference.size() > 100);
  CHECK(r.bytes == reference);
}

TEST_CASE("remesh_to_scm refuses options that do not go together, before any work", "[format]") {
  RemeshToScmOptions lift_lossless;
  lift_lossless.normal_lift = true;
  CHECK(refused(lift_lossless) == ErrorCode::InvalidArgument);

  RemeshToScmOptions lift_xyz;
  lift_xyz.normal_lift = true;
  lift_xyz.encode.quantization_bits = 12;
  lift_xyz.encode.local_frame = false;
  CHECK(refused(lift_xyz) == ErrorCode::InvalidArgument);

  RemeshToScmOptions lift_adaptive;
  lift_adaptive.normal_lift = true;
  lift_adaptive.encode.quantization_bits = 12;
  lift_adaptive.max_error_relative = 0.01;
  CHECK(refused(lift_adaptive) == ErrorCode::InvalidArgument);

  RemeshToScmOptions shift_lossless;
  shift_lossless.tangent_shift = 1;
  CHECK(refused(shift_lossless) == ErrorCode::InvalidArgument);

  RemeshToScmOptions shift_too_far;
  shift_too_far.encode.quantization_bits = 12;
  shift_too_far.tangent_shift = ScmHeader::kMaxTangentShift + 1;
  CHECK(refused(shift_too_far) == ErrorCode::InvalidArgument);

  RemeshToScmOptions draco_lossless;
  draco_lossless.encode.base_coding = ScmBaseCoding::Draco;
  CHECK(refused(draco_lossless) == ErrorCode::InvalidArgument);

  RemeshToScmOptions relative_too_large;
  relative_too_large.max_error_relative = 2.0;
  CHECK(refused(relative_too_large) == ErrorCode::InvalidArgument);

  RemeshToScmOptions errors_given;
  errors_given.encode.level_error = {1.0};
  CHECK(refused(errors_given) == ErrorCode::InvalidArgument);

  // An explicit tangent shift 0 holds with normal lifting.
  RemeshToScmOptions lift_no_shift;
  lift_no_shift.normal_lift = true;
  lift_no_shift.encode.quantization_bits = 12;
  lift_no_shift.tangent_shift = 0;
  CHECK_NOTHROW(check_remesh_to_scm_options(lift_no_shift));
}

TEST_CASE("remesh_to_scm says at which stage an input fails", "[format]") {
  RawMesh bowtie;  // two triangles touching at vertex 0: non-manifold
  bowtie.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  bowtie.faces = {{0, 1, 2}, {0, 3, 4}};
  try {
    remesh_to_scm(bowtie);
    FAIL("no error");
  } catch (const RemeshToScmError& e) {
    CHECK(e.stage() == RemeshToScmStage::Input);
    CHECK(e.code() == ErrorCode::InvalidTopology);
  }
}
