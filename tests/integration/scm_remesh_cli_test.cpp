// scm-remesh as a user runs it: exit codes per failing stage, nothing left
// behind on failure, every promised output on success.
#include "scm/base/base_mesh.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/topology/validate.h"
#include "support/robustness_record.h"
#include "support/run_tool.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace scm;
namespace fs = std::filesystem;

namespace {

const std::string kTool = test::tool_path("scm-remesh");

int remesh(const std::string& arguments) { return test::run_tool(kTool, arguments); }

}  // namespace

TEST_CASE("scm-remesh refuses bad inputs with the input's exit code and writes nothing", "[tools]") {
  REQUIRE(fs::exists(kTool));
  const test::TempDir scratch("scm_remesh_cli_bad_");
  const fs::path& dir = scratch.path();
  const fs::path out = dir / "out.obj";
  // The tool's messages, for the records, apart: nothing may appear in `dir`.
  const test::TempDir messages("scm_remesh_cli_bad_err_");
  const std::string err = messages.file("err.txt"), bad = test::project_corpus_file("bad/");
  // Unreadable or malformed files: 3. Read but not a usable surface: 4.
  const std::pair<const char*, int> cases[] = {{"truncated.ply", 3},
                                               {"truncated_binary.ply", 3},
                                               {"garbage.off", 3},
                                               {"nonmanifold_edge.obj", 4},
                                               {"bowtie_vertex.obj", 4},
                                               {"flipped_face.obj", 4},
                                               {"nan_vertex.obj", 4},
                                               {"inf_vertex.obj", 4},
                                               {"empty.obj", 4},
                                               {"quad_face.obj", 4},
                                               {"degenerate_face.obj", 4},
                                               {"bad_index.obj", 4},
                                               // glTF, GLB and Draco: every fault of the file is 3; a NaN
                                               // position is read and refused by validation (4); points
                                               // and lines are refused by name when read (3).
                                               {"truncated.glb", 3},
                                               {"bad_magic.glb", 3},
                                               {"glb_length_lies.glb", 3},
                                               {"json_garbage.gltf", 3},
                                               {"missing_buffer.gltf", 3},
                                               {"accessor_out_of_range.gltf", 3},
                                               {"huge_count.gltf", 3},
                                               {"index_out_of_range.gltf", 3},
                                               {"nan_position.gltf", 4},
                                               {"lines.gltf", 3},
                                               {"points.gltf", 3},
                                               {"not_draco.drc", 3},
                                               {"garbage_after_header.drc", 3}};
  for (const auto& [file, code] : cases) {
    INFO(file);
    const int exit_code = test::run_tool(kTool,
                                         "'" + test::project_corpus_file(std::string("bad/") + file) + "' -o '" +
                                             out.string() + "' -q --stats '" + (dir / "s.json").string() + "'",
                                         err);
    CHECK(exit_code == code);
    CHECK(!fs::exists(out));
    CHECK(!fs::exists(dir / "s.json"));
    const std::string outcome = "exit " + std::to_string(exit_code) + ", nothing written: '" +
                                scm::test::record_excerpt(test::read_bytes(err)) + "'";
    if (code == 3)
      test::record_robustness("readers", "a hand-made bad " + fs::path(file).extension().string() + " (corpus/bad/)",
                              file, outcome);
    else test::record_robustness("geometry", "a hand-made invalid surface (corpus/bad/)", file, outcome);
  }
  const int missing = test::run_tool(kTool, "'" + (dir / "missing.obj").string() + "' -o '" + out.string() + "'", err);
  CHECK(missing == 3);
  CHECK(fs::is_empty(dir));  // no temporary files either
  test::record_robustness("readers", "a path that is no mesh file: missing, a directory, empty, of no known format",
                          "missing.obj, through scm-remesh",
                          "exit " + std::to_string(missing) + ", nothing written: '" +
                              scm::test::record_excerpt(test::read_bytes(err)) + "'");
}

TEST_CASE("scm-remesh takes what is not a disk through charts: closed, holes, genus, components", "[tools][atlas]") {
  REQUIRE(fs::exists(kTool));
  const test::TempDir scratch("scm_remesh_cli_atlas_");
  const fs::path& dir = scratch.path();
  // Bad inputs for a disk, good ones for the tool.
  for (const char* file :
       {"closed_octahedron.obj", "annulus_hole.obj", "two_components.obj", "genus_one_with_boundary.obj"}) {
    INFO(file);
    const std::string input = test::project_corpus_file(std::string("bad/") + file);
    const fs::path out = dir / "out.obj", stats = dir / "s.json";
    REQUIRE(remesh("'" + input + "' -o '" + out.string() + "' --levels 2 -q --stats '" + stats.string() + "'") == 0);
    const TopologyReport in = analyze_mesh(read_raw_mesh(input));
    const TopologyReport r = analyze_mesh(read_raw_mesh(out.string()));
    CHECK(r.is_manifold());
    CHECK(r.n_misoriented_edges == 0);
    CHECK(r.genus == in.genus);
    CHECK(r.n_boundary_loops == in.n_boundary_loops);
    CHECK(r.n_components == in.n_components);
    std::ifstream js(stats);
    const nlohmann::json j = nlohmann::json::parse(js);
    CHECK(j["charts"]["count"].get<int>() >= 1);
    // Adaptive with --stats: the uniform comparison needs one domain, so it
    // is reported as not available rather than run.
    REQUIRE(remesh("'" + input + "' -o '" + out.string() + "' --max-error 0.01 -q --stats '" + stats.string() + "'") ==
            0);
    std::ifstream js2(stats);
    const nlohmann::json j2 = nlohmann::json::parse(js2);
    CHECK(j2["refinement"]["uniform_equivalent"].is_string());
    // One domain per chart: --param-svg has none to draw, and says so.
    CHECK(remesh("'" + input + "' -o '" + (dir / "x.obj").string() + "' --levels 1 -q --param-svg '" +
                 (dir / "p.svg").string() + "'") == 2);
    CHECK_FALSE(fs::exists(dir / "x.obj"));
    CHECK_FALSE(fs::exists(dir / "p.svg"));
    test::record_robustness("geometry", "not a disk: closed, with holes, in pieces, of genus 1 (corpus/bad/)", file,
                            "exit 0, remeshed through " + std::to_string(j["charts"]["count"].get<int>()) +
                                " charts: manifold, " + std::to_string(r.n_misoriented_edges) +
                                " misoriented edges; genus " + std::to_string(r.genus) + ", " +
                                std::to_string(r.n_boundary_loops) + " boundary loops and " +
                                std::to_string(r.n_components) + " components, as the input");
    fs::remove(out);
    fs::remove(stats);
  }
}

TEST_CASE("scm-remesh usage errors exit 2", "[tools]") {
  REQUIRE(fs::exists(kTool));
  const std::string square = test::project_corpus_file("tiny_square.obj");
  CHECK(remesh("--help") == 0);
  CHECK(remesh("") == 2);
  CHECK(remesh("'" + square + "'") == 2);                             // no -o
  CHECK(remesh("'" + square + "' -o /tmp/x.scm --all-levels") == 2);  // a .scm has every level
  CHECK(remesh("'" + square + "' -o /tmp/x.xyz") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --levels 11") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --levels two") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --param lscm") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --bogus") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --base-triangles 0") == 2);   // out of range
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --levels 4294967300") == 2);  // no silent truncation
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --smoothing-omega 5") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --mips-tolerance nan") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --metric-samples -1") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --corner-scale 0.5") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --max-error 0.01 --levels 3") == 2);  // adaptive or uniform
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --max-level 5") == 2);                // needs --max-error
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --max-error 0.01 --max-error-abs 1") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --max-error -0.1") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --max-error 0") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --max-error 0.01 --max-level 21") == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --max-error 0.01 --error-check everywhere") == 2);
  const int unwritable = remesh("'" + square + "' -o /no/such/dir/x.obj -q");
  CHECK(unwritable == 6);
  test::record_robustness("outputs", "an output path that cannot be written", "-o into a missing directory",
                          "exit " + std::to_string(unwritable));
  // Over the triangle limit: refused before any work, the estimate said.
  const std::string err = (fs::temp_directory_path() / ("scm_cli_limit_" + std::to_string(::getpid()))).string();
  const int over_limit = test::run_tool(kTool, "'" + square + "' -o /tmp/x.obj --levels 10", err);
  CHECK(over_limit == 2);
  CHECK(remesh("'" + square + "' -o /tmp/x.obj --levels 2 --max-triangles 100") == 2);
  {
    std::ifstream in(err);
    const std::string message((std::istreambuf_iterator<char>(in)), {});
    CHECK(message.find("more than the limit of 1048576") != std::string::npos);
    CHECK(message.find("MB and") != std::string::npos);
    CHECK(message.find("--max-triangles") != std::string::npos);
    test::record_robustness("limits", "a request beyond the triangle limit", "scm-remesh --levels 10 on 32 triangles",
                            "exit " + std::to_string(over_limit) + ", the estimate said: '" +
                                scm::test::record_excerpt(message, "more than the limit") + "'");
  }
  fs::remove(err);
  // An unwritable optional output is found before any work: no main output either.
  const fs::path out = fs::temp_directory_path() / ("scm_cli_early_" + std::to_string(::getpid()) + ".obj");
  const int unwritable_stats = remesh("'" + square + "' -o '" + out.string() + "' --stats /no/such/dir/s.json -q");
  CHECK(unwritable_stats == 6);
  CHECK(!fs::exists(out));
  test::record_robustness("outputs", "an output path that cannot be written", "--stats into a missing directory",
                          "exit " + std::to_string(unwritable_stats) + ", the main output not written either");
}

TEST_CASE("scm-remesh writes the levels, the parametrization and the statistics", "[tools]") {
  REQUIRE(fs::exists(kTool));
  const test::TempDir scratch("scm_remesh_cli_ok_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("heightfield_corners.obj");
  const fs::path out = dir / "remesh.ply";
  REQUIRE(remesh("'" + input + "' -o '" + out.string() + "' --levels 3 --all-levels -q --param-obj '" +
                 (dir / "param.obj").string() + "' --param-svg '" + (dir / "param.svg").string() + "' --base-obj '" +
                 (dir / "base.obj").string() + "' --stats '" + (dir / "stats.json").string() + "'") == 0);
  const RawMesh base = read_raw_mesh((dir / "base.obj").string());
  const RawMesh finest = read_raw_mesh(out.string());
  CHECK(finest.faces.size() == base.faces.size() * 64);
  for (int l = 0; l <= 3; ++l) {
    const RawMesh level = read_raw_mesh((dir / ("remesh_level" + std::to_string(l) + ".ply")).string());
    CHECK(level.faces.size() == base.faces.size() << (2 * l));
  }
  // The parametrization: one vt per input vertex.
  std::ifstream param(dir / "param.obj");
  std::string line;
  std::size_t vt = 0;
  while (std::getline(param, line)) vt += line.rfind("vt ", 0) == 0;
  CHECK(vt == read_raw_mesh(input).points.size());
  std::stringstream svg, stats;
  svg << std::ifstream(dir / "param.svg").rdbuf();
  stats << std::ifstream(dir / "stats.json").rdbuf();
  CHECK(svg.str().rfind("<svg", 0) == 0);
  for (const char* key : {"\"mean_energy\"", "\"hausdorff_relative\"", "\"min_angle_p05_deg\"", "\"parametrize\""})
    CHECK(stats.str().find(key) != std::string::npos);
}

TEST_CASE("scm-remesh --stats of an adaptive remesh whose uniform equivalent is over the triangle limit says so",
          "[tools][adaptive]") {
  // The adaptive remesh of heightfield_corners at 0.5% has 662 triangles;
  // the uniform one as close has 2,048, over a limit of 1,000. The
  // comparison stops short instead of failing the run (it did, exit 5).
  REQUIRE(fs::exists(kTool));
  const test::TempDir scratch("scm_remesh_cli_uniform_cap_");
  const fs::path out = scratch.path() / "remesh.obj", stats = scratch.path() / "stats.json";
  const std::string input = test::project_corpus_file("heightfield_corners.obj");
  REQUIRE(remesh("'" + input + "' -o '" + out.string() + "' --max-error 0.005 --max-triangles 1000 -q --stats '" +
                 stats.string() + "'") == 0);
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(stats)).at("refinement");
  CHECK(r.at("triangles").get<std::size_t>() <= 1000);
  const nlohmann::json& u = r.at("uniform_equivalent");
  CHECK(u.at("reached") == false);
  CHECK(u.at("triangles").get<std::size_t>() <= 1000);
  CHECK(u.at("last_level_tried").get<int>() == 2);
}

TEST_CASE("scm-remesh --max-error refines adaptively and reports the bound it reached", "[tools][adaptive]") {
  REQUIRE(fs::exists(kTool));
  const test::TempDir scratch("scm_remesh_cli_adaptive_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("heightfield_corners.obj");
  const fs::path out = dir / "remesh.obj", stats = dir / "stats.json";
  REQUIRE(remesh("'" + input + "' -o '" + out.string() + "' --max-error 0.005 --all-levels -q --stats '" +
                 stats.string() + "'") == 0);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  const nlohmann::json& r = j.at("refinement");
  CHECK(r.at("mode") == "adaptive");
  CHECK(r.at("error_check") == "crossings");
  CHECK(r.at("bound_met") == true);
  CHECK(r.at("max_error_relative").get<double>() == Approx(0.005));
  CHECK(r.at("input_to_remesh_hausdorff_relative").get<double>() <= 0.005);
  CHECK(r.at("error_bound_relative").get<double>() <= 0.005);
  const int finest = r.at("finest_level");
  CHECK(finest >= 2);
  // The uniform remesh of the same error, and the saving.
  const nlohmann::json& u = r.at("uniform_equivalent");
  REQUIRE(u.at("reached") == true);
  CHECK(r.at("triangles").get<std::size_t>() < u.at("triangles").get<std::size_t>());
  CHECK(u.at("input_to_remesh_hausdorff_relative").get<double>() <=
        r.at("input_to_remesh_hausdorff_relative").get<double>());
  // Triangles per level, as written: the finest level is the output.
  const nlohmann::json& levels = j.at("levels");
  REQUIRE(levels.size() == static_cast<std::size_t>(finest + 1));
  for (int l = 0; l <= finest; ++l) {
    const RawMesh level = read_raw_mesh((dir / ("remesh_level" + std::to_string(l) + ".obj")).string());
    CHECK(level.faces.size() == levels[l].at("triangles").get<std::size_t>());
  }
  const TriangleMesh written = require_disk(read_raw_mesh(out.string()));
  CHECK(written.triangles.size() == r.at("triangles").get<std::size_t>());
  // Measured again from the files: the written mesh is within the bound.
  const TriangleMesh in = require_disk(read_raw_mesh(input));
  CHECK(one_sided_distance(in, written).max <= 0.005 * bbox_diagonal(in) * (1 + 1e-9));
}

TEST_CASE("scm-remesh warns when --max-level is too low for --max-error", "[tools][adaptive]") {
  REQUIRE(fs::exists(kTool));
  const test::TempDir scratch("scm_remesh_cli_cap_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("heightfield_corners.obj");
  const fs::path stats = dir / "stats.json";
  REQUIRE(test::run_tool(kTool,
                         "'" + input + "' -o '" + (dir / "out.obj").string() +
                             "' --max-error 0.0001 --max-level 1 -q --no-uniform-comparison --stats '" +
                             stats.string() + "'",
                         (dir / "err.txt").string()) == 0);
  std::stringstream err;
  err << std::ifstream(dir / "err.txt").rdbuf();
  CHECK(err.str().find("the bound is not met") != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  CHECK(j.at("refinement").at("bound_met") == false);
  CHECK(j.at("refinement").at("over_bound_at_max_level").get<std::size_t>() > 0);
  CHECK(!j.at("refinement").contains("uniform_equivalent"));
}

TEST_CASE("scm-remesh --fix-orientation turns a flipped face and says so", "[tools]") {
  const test::TempDir scratch("scm_remesh_cli_orient_");
  const std::string input = test::project_corpus_file("bad/flipped_face.obj");
  const std::string out = scratch.file("out.obj"), err = scratch.file("err.txt");
  CHECK(remesh("'" + input + "' -o '" + out + "' -q") == 4);
  REQUIRE(test::run_tool(kTool, "'" + input + "' -o '" + out + "' --levels 2 --fix-orientation", err) == 0);
  const std::string message = test::read_bytes(err);
  CHECK_THAT(message, Catch::Contains("turned 1 face to agree"));
  const std::size_t misoriented = analyze_mesh(read_raw_mesh(out)).n_misoriented_edges;
  CHECK(misoriented == 0);
  test::record_robustness("geometry", "a misoriented face, turned on request", "flipped_face.obj --fix-orientation",
                          "exit 0: '" + scm::test::record_excerpt(message, "turned 1 face") + "'; the output has " +
                              std::to_string(misoriented) + " misoriented edges");
}

TEST_CASE("scm-remesh ends with a one-line summary of what it made, which -q silences", "[tools]") {
  const test::TempDir scratch("scm_remesh_cli_summary_");
  const std::string input = test::project_corpus_file("heightfield_corners.obj");
  const std::string out = scratch.file("hf.scm"), err = scratch.file("err.txt");
  REQUIRE(test::run_tool(kTool, "'" + input + "' -o '" + out + "' --levels 2", err) == 0);
  const std::string text = test::read_bytes(err);
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  const ScmFile file = read_scm(out);
  REQUIRE(file.status == ScmDecoder::Status::Complete);
  // The default base mesh: about 32 triangles (corners may add a few).
  CHECK(file.hierarchy.levels[0].triangles.size() + 1 >= static_cast<std::size_t>(BaseMeshOptions{}.target_triangles));
  CHECK(file.hierarchy.levels[0].triangles.size() <= 2 * static_cast<std::size_t>(BaseMeshOptions{}.target_triangles));
  const std::string levels = "3 levels, " + std::to_string(file.hierarchy.levels[0].triangles.size()) + " -> " +
                             std::to_string(file.hierarchy.leaf_triangles(2).size()) + " triangles";
  CHECK_THAT(last, Catch::Contains("8256 triangles -> ") && Catch::Contains(levels) &&
                       Catch::Contains(std::to_string(std::filesystem::file_size(out)) + " bytes") &&
                       Catch::Contains("% of the diagonal"));
  REQUIRE(test::run_tool(kTool, "'" + input + "' -o '" + out + "' --levels 2 -q", err) == 0);
  CHECK(test::read_bytes(err).empty());
}
