// scm-remesh -o FILE.scm, scm-info and scm-extract-lod as a user runs them.
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/topology/validate.h"
#include "support/robustness_record.h"
#include "support/run_tool.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <zlib.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>


#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

using namespace scm;
namespace fs = std::filesystem;

namespace {

int run(const char* tool, const std::string& arguments) { return test::run_tool(test::tool_path(tool), arguments); }

std::vector<char> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& p, const std::vector<char>& b) {
  std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A damaged .scm and what the tools did with it, for the records.
void record_damaged(const std::string& case_name, const std::string& outcome) {
  test::record_robustness("decoder", "a damaged .scm through scm-info and scm-extract-lod", case_name, outcome);
}

}  // namespace

TEST_CASE("scm-remesh writes a .scm that scm-info validates and scm-extract-lod unpacks", "[tools][format]") {
  const test::TempDir scratch("scm_file_tools_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("heightfield_corners.obj");
  const fs::path scm = dir / "hf.scm";
  REQUIRE(run("scm-remesh", "'" + input + "' -o " + q(scm) + " --max-error 0.005 -q") == 0);
  CHECK(run("scm-info", q(scm)) == 0);
  const ScmFile f = read_scm(scm.string());
  REQUIRE(f.status == ScmDecoder::Status::Complete);
  const ScmHierarchy& h = f.hierarchy;
  const TriangleMesh in = require_disk(read_raw_mesh(input));
  // The stated error of the finest level is the metrics module's figure, within the bound.
  CHECK(f.level_error.back() <= 0.005 * bbox_diagonal(in));
  for (std::size_t l = 1; l < f.level_error.size(); ++l) CHECK(f.level_error[l] < f.level_error[0]);

  // --all: every level as a mesh, identical to the decoded one.
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(dir / "lod.obj") + " --all -q") == 0);
  for (int l = 0; l <= h.finest_level(); ++l) {
    const RawMesh m = read_raw_mesh((dir / ("lod_level" + std::to_string(l) + ".obj")).string());
    CHECK(m.points == h.level_mesh(l).points);
    CHECK(m.faces.size() == h.level_mesh(l).triangles.size());
  }
  // --max-error: the coarsest level within the bound.
  const double diag = f.header.diagonal();
  const double wanted = f.level_error[1] / diag * 1.0001;
  REQUIRE(run("scm-extract-lod",
              q(scm) + " -o " + q(dir / "e.obj") + " --max-error " + std::to_string(wanted) + " -q") == 0);
  CHECK(read_raw_mesh((dir / "e.obj").string()).faces.size() == h.level_mesh(1).triangles.size());
  CHECK(run("scm-extract-lod", q(scm) + " -o " + q(dir / "x.obj") + " --max-error 0.000001 -q") == 5);
  // --triangles: the level closest in count; --level.
  const std::size_t level1 = h.level_mesh(1).triangles.size();
  REQUIRE(run("scm-extract-lod",
              q(scm) + " -o " + q(dir / "t.obj") + " --triangles " + std::to_string(level1 - 2) + " -q") == 0);
  CHECK(read_raw_mesh((dir / "t.obj").string()).faces.size() == level1);
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(dir / "l0.ply") + " --level 0 -q") == 0);
  CHECK(read_raw_mesh((dir / "l0.ply").string()).faces.size() == h.levels[0].triangles.size());
  CHECK(run("scm-extract-lod", q(scm) + " -o " + q(dir / "x.obj") + " --level 20 -q") == 4);

  // A truncated copy: scm-info says so (7, a valid prefix); scm-extract-lod
  // still gives the last complete level, with a warning, and refuses a copy
  // cut before its base mesh is complete (7).
  std::vector<char> b = bytes_of(scm);
  const std::size_t cut = f.chunks[2].offset + f.chunks[2].file_bytes + 10;  // inside level 2's chunk
  write_bytes(dir / "cut.scm", std::vector<char>(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(cut)));
  const int info_cut = run("scm-info", q(dir / "cut.scm") + " -q");
  CHECK(info_cut == 7);
  REQUIRE(run("scm-extract-lod", q(dir / "cut.scm") + " -o " + q(dir / "cut.obj") + " -q") == 0);
  const std::size_t cut_faces = read_raw_mesh((dir / "cut.obj").string()).faces.size();
  CHECK(cut_faces == h.level_mesh(1).triangles.size());
  record_damaged("cut inside level 2's chunk", "scm-info exit " + std::to_string(info_cut) +
                                                   "; scm-extract-lod exit 0, writing level 1 (" +
                                                   std::to_string(cut_faces) + " triangles)");
  write_bytes(dir / "head.scm",
              std::vector<char>(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(f.chunks[1].offset)));
  const int info_head = run("scm-info", q(dir / "head.scm") + " -q");
  CHECK(info_head == 7);
  const int extract_head = run("scm-extract-lod", q(dir / "head.scm") + " -o " + q(dir / "head.obj") + " -q");
  CHECK(extract_head == 7);
  record_damaged("cut before its base mesh", "scm-info exit " + std::to_string(info_head) + ", scm-extract-lod exit " +
                                                 std::to_string(extract_head));
  // One byte after END: not a valid file (4), though every level is there.
  std::vector<char> longer = b;
  longer.push_back(0);
  write_bytes(dir / "long.scm", longer);
  const int info_long = run("scm-info", q(dir / "long.scm") + " -q");
  CHECK(info_long == 4);
  record_damaged("a byte after END", "scm-info exit " + std::to_string(info_long));
  // Another major version: unsupported (8). HEAD's payload starts at byte
  // 24 (magic, chunk header); its CRC is made right again.
  std::vector<char> v4 = b;
  v4[24] = 4;
  const std::size_t head_end = f.chunks[0].offset + f.chunks[0].file_bytes;
  const std::uint32_t crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(v4.data() + 8), static_cast<uInt>(head_end - 4 - 8)));
  for (int i = 0; i < 4; ++i) v4[head_end - 4 + i] = static_cast<char>(crc >> (8 * i));
  write_bytes(dir / "v4.scm", v4);
  const int info_v4 = run("scm-info", q(dir / "v4.scm") + " -q");
  CHECK(info_v4 == 8);
  const int extract_v4 = run("scm-extract-lod", q(dir / "v4.scm") + " -o " + q(dir / "v4.obj") + " -q");
  CHECK(extract_v4 == 8);
  const ScmDecodeError v4_code = read_scm((dir / "v4.scm").string()).error_code;
  CHECK(v4_code == ScmDecodeError::UnsupportedVersion);
  record_damaged("major version 4, its CRC made right", "scm-info exit " + std::to_string(info_v4) +
                                                            ", scm-extract-lod exit " + std::to_string(extract_v4) +
                                                            "; read_scm: " + to_string(v4_code));
  // A flipped bit: both refuse it.
  b[b.size() / 2] ^= 4;
  write_bytes(dir / "bad.scm", b);
  const int info_bad = run("scm-info", q(dir / "bad.scm") + " -q");
  CHECK(info_bad == 4);
  const int extract_bad = run("scm-extract-lod", q(dir / "bad.scm") + " -o " + q(dir / "bad.obj") + " -q");
  CHECK(extract_bad == 4);
  CHECK(!fs::exists(dir / "bad.obj"));
  const ScmDecodeError bad_code = read_scm((dir / "bad.scm").string()).error_code;
  CHECK(bad_code == ScmDecodeError::CorruptChunk);
  record_damaged("a flipped bit in the middle", "scm-info exit " + std::to_string(info_bad) +
                                                    ", scm-extract-lod exit " + std::to_string(extract_bad) +
                                                    ", nothing written; read_scm: " + to_string(bad_code));
  // Not a .scm at all; missing; usage.
  const int info_obj = run("scm-info", "'" + input + "' -q");
  CHECK(info_obj == 4);
  const ScmDecodeError obj_code = read_scm(input).error_code;
  CHECK(obj_code == ScmDecodeError::BadMagic);
  record_damaged("an OBJ file given as a .scm",
                 "scm-info exit " + std::to_string(info_obj) + "; read_scm: " + to_string(obj_code));
  const int info_missing = run("scm-info", q(dir / "missing.scm"));
  CHECK(info_missing == 3);
  record_damaged("a .scm that is not there", "scm-info exit " + std::to_string(info_missing));
  CHECK(run("scm-info", "") == 2);
  CHECK(run("scm-extract-lod", q(scm) + " -o " + q(dir / "x.obj") + " --level 1 --all") == 2);
  CHECK(run("scm-extract-lod", q(scm) + " -o " + q(dir / "x.xyz")) == 2);
  CHECK(run("scm-extract-lod", q(scm) + " -o /no/such/dir/x.obj") == 6);
  CHECK(run("scm-remesh", "'" + input + "' -o " + q(dir / "x.obj") + " --quantization-bits 12") == 2);  // .scm only
}

TEST_CASE("scm-remesh --quantization-bits writes a smaller .scm within the quantization error", "[tools][format]") {
  const test::TempDir scratch("scm_file_tools_q_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("hemisphere_cap.obj");
  REQUIRE(run("scm-remesh", "'" + input + "' -o " + q(dir / "l.scm") + " --levels 3 -q") == 0);
  REQUIRE(run("scm-remesh", "'" + input + "' -o " + q(dir / "q.scm") + " --levels 3 -q --quantization-bits 12") == 0);
  CHECK(run("scm-info", q(dir / "q.scm") + " -q") == 0);
  const ScmFile l = read_scm((dir / "l.scm").string()), qf = read_scm((dir / "q.scm").string());
  REQUIRE(qf.status == ScmDecoder::Status::Complete);
  CHECK(fs::file_size(dir / "q.scm") < fs::file_size(dir / "l.scm"));
  CHECK(qf.header.position_coding == 2);  // local frames by default
  double worst = 0.0;
  for (std::size_t v = 0; v < l.hierarchy.positions.size(); ++v)
    worst = std::max(worst, (qf.hierarchy.positions[v] - l.hierarchy.positions[v]).norm());
  CHECK(worst <= std::sqrt(0.75) * qf.level_step[0] * (1 + 1e-9));
  REQUIRE(run("scm-remesh", "'" + input + "' -o " + q(dir / "x.scm") +
                                " --levels 3 -q --quantization-bits 12 --coefficient-frame xyz") == 0);
  CHECK(read_scm((dir / "x.scm").string()).header.position_coding == 1);
  CHECK(run("scm-remesh", "'" + input + "' -o " + q(dir / "x.scm") + " --coefficient-frame polar") == 2);
  // --tangent-shift: HEAD says it, and it needs quantized local frames.
  REQUIRE(run("scm-remesh", "'" + input + "' -o " + q(dir / "t.scm") +
                                " --levels 3 -q --quantization-bits 12 --tangent-shift 2") == 0);
  const ScmFile t = read_scm((dir / "t.scm").string());
  CHECK(t.header.tangent_shift == 2);
  CHECK(fs::file_size(dir / "t.scm") < fs::file_size(dir / "q.scm"));
  CHECK(run("scm-remesh", "'" + input + "' -o " + q(dir / "x.scm") + " --levels 3 --tangent-shift 1") == 2);
  CHECK(run("scm-remesh", "'" + input + "' -o " + q(dir / "x.scm") +
                              " --levels 3 --quantization-bits 12 --coefficient-frame xyz --tangent-shift 1") == 2);
  CHECK(run("scm-remesh", "'" + input + "' -o " + q(dir / "x.scm") + " --quantization-bits 12 --tangent-shift 9") == 2);
  // The stated errors are those of the quantized levels: close to the lossless ones.
  for (std::size_t k = 0; k < l.level_error.size(); ++k)
    CHECK(std::abs(qf.level_error[k] - l.level_error[k]) <= 2 * qf.level_step[0]);
}

namespace {

fs::path write_bumpy_grid_with_uv(const fs::path& dir) {
  const fs::path path = dir / "grid_uv.obj";
  test::write_bumpy_grid_with_uv(path.string());
  return path;
}

}  // namespace

TEST_CASE("Texture coordinates of the input go through scm-remesh, the .scm and scm-extract-lod", "[tools][format]") {
  const test::TempDir scratch("scm_attribute_tools_");
  const fs::path& dir = scratch.path();
  const fs::path input = write_bumpy_grid_with_uv(dir), scm = dir / "grid_uv.scm", level = dir / "level.obj";
  REQUIRE(run("scm-remesh", q(input) + " -o " + q(scm) + " --levels 3 -q") == 0);
  const ScmFile f = read_scm(scm.string());
  REQUIRE(f.status == ScmDecoder::Status::Complete);
  CHECK(f.header.has_texcoords());
  CHECK_FALSE(f.header.has_normals());
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(level) + " --level 2 -q") == 0);
  const RawMesh got = read_raw_mesh(level.string());
  REQUIRE(got.texcoords.size() == got.points.size());
  CHECK(got.points.size() == f.hierarchy.levels[2].n_vertices);
  double worst = 0.0;
  for (std::size_t v = 0; v < got.points.size(); ++v)
    worst = std::max(
        {worst, std::abs(got.texcoords[v][0] - got.points[v][0]), std::abs(got.texcoords[v][1] - got.points[v][1])});
  CHECK(worst < 1e-9);
  // Dropped on request, and quantized on a grid of their own.
  const fs::path bare = dir / "bare.scm", small = dir / "small.scm";
  REQUIRE(run("scm-remesh", q(input) + " -o " + q(bare) + " --levels 3 --no-attributes -q") == 0);
  CHECK_FALSE(read_scm(bare.string()).header.has_texcoords());
  REQUIRE(run("scm-remesh", q(input) + " -o " + q(small) + " --levels 3 --quantization-bits 12 --texcoord-bits 8 -q") ==
          0);
  const ScmFile s = read_scm(small.string());
  REQUIRE(s.attributes.texcoords.size() == s.hierarchy.positions.size());
  double uv_worst = 0.0;
  for (std::size_t v = 0; v < s.hierarchy.positions.size(); ++v)
    for (int c = 0; c < 2; ++c)
      uv_worst = std::max(uv_worst, std::abs(s.attributes.texcoords[v][c] - f.attributes.texcoords[v][c]));
  CHECK(uv_worst <= 0.5 * 2.0 / 255.0 * (1 + 1e-9));  // extent 2 over 2^8 - 1 steps
  CHECK(uv_worst > 0.0);
}

TEST_CASE("scm-remesh --normal-lift writes a smaller file whose moved vertices keep their texture coordinates",
          "[tools][format][lift]") {
  const test::TempDir scratch("scm_normal_lift_tool_");
  const fs::path& dir = scratch.path();
  const fs::path input = write_bumpy_grid_with_uv(dir), plain = dir / "plain.scm", lifted = dir / "lifted.scm";
  REQUIRE(run("scm-remesh", q(input) + " -o " + q(plain) +
                                " --levels 4 -q --quantization-bits 12 --tangent-shift 2 "
                                "--texcoord-bits 16") == 0);
  const fs::path stats = dir / "lifted.json";
  REQUIRE(run("scm-remesh", q(input) + " -o " + q(lifted) +
                                " --levels 4 -q --quantization-bits 12 --normal-lift "
                                "--texcoord-bits 16 --stats " +
                                q(stats)) == 0);
  const ScmFile p = read_scm(plain.string()), f = read_scm(lifted.string());
  REQUIRE(f.status == ScmDecoder::Status::Complete);
  CHECK(f.header.tangent_shift == 2);  // implied by --normal-lift
  CHECK(fs::file_size(lifted) < fs::file_size(plain));
  // The vertices moved, and their texture coordinates are those of where
  // they now lie: still their x and y, up to the rounding of positions and
  // texture coordinates.
  std::size_t moved = 0;
  double worst = 0.0;
  const double step = f.level_step.back();
  for (std::size_t v = 0; v < f.hierarchy.positions.size(); ++v) {
    moved += (f.hierarchy.positions[v] - p.hierarchy.positions[v]).norm() > 4.0 * step;
    for (int c = 0; c < 2; ++c)
      worst = std::max(worst, std::abs(f.attributes.texcoords[v][c] - f.hierarchy.positions[v][c]));
  }
  CHECK(moved > f.hierarchy.positions.size() / 10);
  CHECK(worst <= std::sqrt(33.0) / 2.0 * step + 2.0 / 65535.0);
  // The stated errors are those of the lifted levels.
  const TriangleMesh original = require_disk(read_raw_mesh(input.string()));
  const int finest = f.hierarchy.finest_level();
  CHECK(f.level_error[finest] == Approx(one_sided_distance(original, f.hierarchy.level_mesh(finest)).max));
  // --stats says what the lifting did, per level, and measures the lifted
  // levels (the file's), beside the remesh's.
  std::ifstream stats_in(stats);
  const nlohmann::json j = nlohmann::json::parse(stats_in);
  REQUIRE(j.contains("normal_lift"));
  const nlohmann::json& lift_levels = j["normal_lift"]["levels"];
  REQUIRE(lift_levels.size() == 4);
  for (const nlohmann::json& e : lift_levels) {
    const std::size_t accounted = e["on_normal_line"].get<std::size_t>() + e["no_hit"].get<std::size_t>() +
                                  e["too_far"].get<std::size_t>() + e["boundary"].get<std::size_t>() +
                                  e["kept"].get<std::size_t>() + e["folded"].get<std::size_t>();
    CHECK(accounted == e["new_vertices"].get<std::size_t>());
  }
  const double rms = lift_levels[3]["distance"]["rms"].get<double>();
  CHECK(rms > 0.0);
  CHECK(rms <= lift_levels[3]["distance"]["hausdorff"].get<double>());
  CHECK(rms != j["levels"][4]["distance"]["rms"].get<double>());  // the lifted level, not the remesh's
  // It needs quantized local frames and a .scm.
  CHECK(run("scm-remesh", q(input) + " -o " + q(dir / "x.scm") + " --levels 3 --normal-lift") == 2);
  CHECK(run("scm-remesh", q(input) + " -o " + q(dir / "x.scm") +
                              " --levels 3 --quantization-bits 12 --coefficient-frame xyz --normal-lift") == 2);
  CHECK(run("scm-remesh", q(input) + " -o " + q(dir / "x.obj") + " --levels 3 --normal-lift") == 2);
  // Nor with an error bound: the bound was checked on the unmoved vertices.
  CHECK(run("scm-remesh",
            q(input) + " -o " + q(dir / "x.scm") + " --max-error 0.01 --quantization-bits 12 --normal-lift") == 2);
  CHECK_FALSE(fs::exists(dir / "x.scm"));
}
