// glTF, GLB and Draco through the tools as an asset pipeline runs them:
// a textured glTF disk into a .scm and out as levels of detail, the Draco
// twin of the same asset, the assets the remesher cannot take yet, and
// scm-convert in every direction.
#include "scm/format/scm_file.h"
#include "scm/io/gltf_read.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh_to_scm.h"
#include "scm/topology/validate.h"
#include "support/gltf_samples.h"
#include "support/run_tool.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

using namespace scm;
namespace fs = std::filesystem;

namespace {

int run(const char* tool, const std::string& arguments, const std::string& stderr_path = "") {
  return test::run_tool(test::tool_path(tool), arguments, stderr_path);
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// The triangles of a RawMesh read from a glTF or Draco file.
TriangleMesh triangles_of(const RawMesh& raw) {
  TriangleMesh m;
  m.points = raw.points;
  for (const std::vector<int>& f : raw.faces) m.triangles.push_back({f[0], f[1], f[2]});
  return m;
}

}  // namespace

TEST_CASE("A textured glTF disk remeshes into a .scm with a baked material and comes out as a LOD chain",
          "[tools][gltf][corpus]") {
  const auto duck = test::shared_corpus_file("gltf/Duck_front.glb");
  SKIP_WITHOUT_SHARED_CORPUS(duck, "gltf/Duck_front.glb");
  const test::TempDir scratch("gltf_tools_");
  const fs::path& dir = scratch.path();
  const fs::path scm = dir / "duck.scm";
  REQUIRE(run("scm-remesh", q(*duck) + " -o " + q(scm) + " --levels 4 -q") == 0);
  const ScmFile f = read_scm(scm.string());
  REQUIRE(f.status == ScmDecoder::Status::Complete);
  CHECK(f.header.has_texcoords());
  CHECK(f.header.has_normals());
  REQUIRE(f.material.has_value());
  REQUIRE(f.material->material.base_color.present());
  const std::vector<Image> images = decode_scm_images(*f.material);
  REQUIRE(images.size() == 1);
  const int size = images[0].width;
  CHECK(images[0].height == size);
  // Baked coordinates: one seamless atlas in [0, 1]^2.
  for (const Vec2& t : f.attributes.texcoords) {
    CHECK(t[0] >= 0.0);
    CHECK(t[0] <= 1.0);
    CHECK(t[1] >= 0.0);
    CHECK(t[1] <= 1.0);
  }
  const int finest = f.hierarchy.finest_level();
  REQUIRE(finest == 4);
  CHECK(run("scm-info", q(scm)) == 0);

  // One GLB with MSFT_lod: a reader without the extension sees LOD0.
  const fs::path chain = dir / "chain.glb";
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(chain) + " --lod-chain -q") == 0);
  const RawMesh lod0 = read_gltf(chain.string());
  CHECK(lod0.faces.size() == f.hierarchy.leaf_triangles(finest).size());
  REQUIRE(lod0.materials.size() == 1);
  CHECK(lod0.materials[0].base_color.present());
  REQUIRE(lod0.images.size() == 1);
  CHECK(lod0.images[0].width == size);
  CHECK(lod0.images[0].rgba == images[0].rgba);

  // NAME_LOD0 .. NAME_LODn, finest first, each coarser than the one before.
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(dir / "duck.glb") + " --lod-files -q") == 0);
  std::size_t previous = 0;
  int lods = 0;
  for (; fs::exists(dir / ("duck_LOD" + std::to_string(lods) + ".glb")); ++lods) {
    const RawMesh m = read_gltf((dir / ("duck_LOD" + std::to_string(lods) + ".glb")).string());
    if (lods > 0) CHECK(2 * m.faces.size() <= previous);
    previous = m.faces.size();
    CHECK(m.materials.size() == 1);
  }
  CHECK(lods == 4);  // uniform levels 4, 3, 2, 1

  // A chain chosen by triangle counts, and the textured OBJ form.
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(dir / "t.glb") + " --lod-files --triangles 100,1000,100000 -q") ==
          0);
  CHECK(fs::exists(dir / "t_LOD2.glb"));
  CHECK_FALSE(fs::exists(dir / "t_LOD3.glb"));
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(dir / "lod0.obj") + " -q") == 0);
  CHECK(fs::exists(dir / "lod0.mtl"));
  const RawMesh obj = read_raw_mesh((dir / "lod0.obj").string());
  CHECK(obj.faces.size() == lod0.faces.size());
  CHECK(obj.texcoords.size() == obj.points.size());

  // Draco forms: the same triangles, positions within the quantization.
  for (const char* name : {"draco.glb", "lod0.drc"}) {
    if (!SCM_WITH_DRACO) {
      INFO(name);
      CHECK(run("scm-extract-lod", q(scm) + " -o " + q(dir / name) + (name[0] == 'd' ? " --draco" : "")) == 2);
      continue;
    }
    INFO(name);
    const fs::path out = dir / name;
    const std::string extra = std::string(name) == "draco.glb" ? " --draco" : "";
    REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(out) + extra + " --position-bits 14 -q") == 0);
    const RawMesh d = std::string(name) == "draco.glb" ? read_gltf(out.string()) : read_drc(out.string());
    CHECK(d.faces.size() == lod0.faces.size());
    const TriangleMesh a = triangles_of(lod0), b = triangles_of(d);
    const double step = bbox_diagonal(a) / ((1 << 14) - 1);
    CHECK(one_sided_distance(a, b).max <= 2.0 * step);
    CHECK(one_sided_distance(b, a).max <= 2.0 * step);
    // The texture coordinates come back the right way up: the same mean.
    auto mean_uv = [](const RawMesh& m) {
      Vec2 sum(0, 0);
      for (const Vec2& t : m.corner_texcoords.at(0)) sum += t;
      return sum / static_cast<double>(m.corner_texcoords[0].size());
    };
    REQUIRE(d.corner_texcoords.size() >= 1);
    CHECK((mean_uv(d) - mean_uv(lod0)).norm() < 1e-3);
  }
}

TEST_CASE("A glTF asset and its Draco twin give the same remesh within Draco's quantization", "[tools][gltf][corpus]") {
  const auto plain = test::shared_corpus_file("gltf/Duck_front.glb");
  SKIP_WITHOUT_SHARED_CORPUS(plain, "gltf/Duck_front.glb");
  const auto draco = test::shared_corpus_file("gltf/Duck_front_draco.glb");
  SKIP_WITHOUT_SHARED_CORPUS(draco, "gltf/Duck_front_draco.glb");
  if (!SCM_WITH_DRACO) {
    test::record_skip("this build has no Draco decoder (SCM_WITH_DRACO=OFF)");
    WARN("SKIPPED: no Draco in this build");
    return;
  }
  // Through the tools, the Draco twin also comes out as a textured chain.
  const test::TempDir scratch("gltf_twin_");
  const fs::path scm = scratch.path() / "twin.scm", chain = scratch.path() / "twin.glb";
  REQUIRE(run("scm-remesh", q(*draco) + " -o " + q(scm) + " --levels 3 -q") == 0);
  REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(chain) + " --lod-chain -q") == 0);
  const RawMesh lod0 = read_gltf(chain.string());
  REQUIRE(lod0.materials.size() == 1);
  CHECK(lod0.materials[0].base_color.present());
  CHECK(lod0.faces.size() == read_scm(scm.string()).hierarchy.leaf_triangles(3).size());

  RemeshToScmOptions o;
  o.remesh.refine.levels = 3;
  o.texture = TextureTransfer::None;
  // 8 base triangles: at the default 32, one boundary chord of the twins
  // falls on either side of the straying threshold (18 against 20 boundary
  // vertices), and the remeshes then differ by that decision (level 3: 2.9%
  // against 4.3% Hausdorff from the input), not by the quantization.
  o.remesh.base.target_triangles = 8;
  const RemeshToScmResult a = remesh_disk(read_gltf(*plain), o);
  const RemeshToScmResult b = remesh_disk(read_gltf(*draco), o);
  const ScmHierarchy& ha = a.remesh.remesh.hierarchy;
  const ScmHierarchy& hb = b.remesh.remesh.hierarchy;
  // The inputs: the same surface, Draco's positions within its grid.
  const double diagonal = a.report.bbox_diagonal;
  CHECK(a.input.triangles.size() == b.input.triangles.size());
  const double input_gap = surface_distance(a.input, b.input).hausdorff / diagonal;
  CHECK(input_gap < 1e-3);
  // The remeshes: the same base mesh with the same boundary vertices, the
  // same triangles on every level; the interior differs by how far MIPS
  // converged (its sweeps stop at a relative gain), not by the quantization.
  REQUIRE(ha.levels[0].triangles.size() == hb.levels[0].triangles.size());
  for (int l = 0; l <= 3; ++l) CHECK(ha.leaf_triangles(l).size() == hb.leaf_triangles(l).size());
  const double base_gap = surface_distance(ha.level_mesh(0), hb.level_mesh(0)).hausdorff / diagonal;
  const SurfaceDistance d = surface_distance(ha.level_mesh(3), hb.level_mesh(3));
  WARN("Duck_front vs its Draco twin: inputs " << input_gap << ", base meshes " << base_gap << ", level 3 "
                                               << d.hausdorff / diagonal << " (Hausdorff), " << d.rms / diagonal
                                               << " (RMS) of the diagonal");
  CHECK(d.rms / diagonal < 2e-3);
  // Far below the level's own distance from the input (5% here).
  CHECK(d.hausdorff < 0.5 * one_sided_distance(a.input, ha.level_mesh(3)).max);
}

TEST_CASE("Closed glTF and Draco assets are remeshed through charts; a non-manifold one is refused by name",
          "[tools][gltf][corpus]") {
  const test::TempDir scratch("gltf_closed_");
  for (const char* file : {"gltf/Duck.glb", "gltf/Box_Draco.glb", "gltf/2CylinderEngine-Draco/2CylinderEngine.gltf"}) {
    INFO(file);
    const auto path = test::shared_corpus_file(file);
    SKIP_WITHOUT_SHARED_CORPUS(path, file);
    const std::string err = scratch.file("err.txt");
    const std::string out = scratch.file("x.scm");
    if (!SCM_WITH_DRACO && std::string(file).find("Draco") != std::string::npos) {
      // Without a Draco decoder the file cannot be read, and the tool says why.
      CHECK(run("scm-remesh", q(*path) + " -o " + q(out) + " -q", err) == 3);
      CHECK_THAT(test::read_bytes(err), Catch::Contains("Draco"));
      continue;
    }
    const RawMesh raw = read_gltf(*path);
    CHECK_FALSE(raw.faces.empty());
    if (std::string(file).find("Engine") != std::string::npos) {
      // 132 parts, some with collapsed faces: refused, naming a face.
      CHECK(run("scm-remesh", q(*path) + " -o " + q(out) + " -q", err) == 4);
      CHECK_THAT(test::read_bytes(err), Catch::Contains("face"));
      CHECK_FALSE(fs::exists(out));
      continue;
    }
    // Closed: remeshed through charts into a closed hierarchy.
    REQUIRE(run("scm-remesh", q(*path) + " -o " + q(out) + " --levels 2 -q", err) == 0);
    const ScmFile f = read_scm(out);
    const TopologyReport in = analyze_mesh(raw);
    const TopologyReport fine = analyze_mesh(test::raw_of(f.hierarchy.level_mesh(2)));
    CHECK(fine.is_manifold());
    CHECK(fine.n_boundary_loops == 0);
    CHECK(fine.genus == 0);
    CHECK(fine.n_components == in.n_components);
    fs::remove(out);
  }
}

TEST_CASE("scm-convert: mesh to .scm, .scm to meshes and chains, mesh to mesh", "[tools][gltf]") {
  const test::TempDir scratch("scm_convert_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("heightfield_corners.obj");
  // Mesh to .scm: the same bytes as scm-remesh with the same options.
  REQUIRE(run("scm-convert", "'" + input + "' " + q(dir / "a.scm") + " --levels 2 -q") == 0);
  REQUIRE(run("scm-remesh", "'" + input + "' -o " + q(dir / "b.scm") + " --levels 2 -q") == 0);
  CHECK(test::read_bytes((dir / "a.scm").string()) == test::read_bytes((dir / "b.scm").string()));
  // .scm to one level and to a chain.
  REQUIRE(run("scm-convert", q(dir / "a.scm") + " " + q(dir / "l1.glb") + " --level 1 -q") == 0);
  const ScmFile f = read_scm((dir / "a.scm").string());
  CHECK(read_gltf((dir / "l1.glb").string()).faces.size() == f.hierarchy.leaf_triangles(1).size());
  REQUIRE(run("scm-convert", q(dir / "a.scm") + " " + q(dir / "c.gltf") + " --lod-chain -q") == 0);
  CHECK(fs::exists(dir / "c.gltf"));
  CHECK(fs::exists(dir / "c.bin"));
  // Mesh to mesh as it is: the same triangles and positions.
  REQUIRE(run("scm-convert", "'" + input + "' " + q(dir / "same.glb") + " -q") == 0);
  const RawMesh in = read_raw_mesh(input), out = read_gltf((dir / "same.glb").string());
  CHECK(out.faces.size() == in.faces.size());
  const TriangleMesh a = require_disk(in);
  CHECK(one_sided_distance(a, triangles_of(out)).max <= 1e-6 * bbox_diagonal(a));
  // Mesh to mesh through the hierarchy.
  REQUIRE(run("scm-convert", "'" + input + "' " + q(dir / "r.glb") + " --remesh --levels 3 --lod-files -q") == 0);
  REQUIRE(fs::exists(dir / "r_LOD0.glb"));
  // Without --fit every LOD stays on the input; with it the coarser ones leave it.
  const double diag = bbox_diagonal(a);
  for (int i : {0, 1, 2})
    CHECK(max_vertex_distance(triangles_of(read_gltf((dir / ("r_LOD" + std::to_string(i) + ".glb")).string())), a) <=
          1e-6 * diag);
  REQUIRE(run("scm-convert", "'" + input + "' " + q(dir / "f.glb") + " --remesh --levels 3 --lod-files --fit -q") == 0);
  CHECK(max_vertex_distance(triangles_of(read_gltf((dir / "f_LOD1.glb").string())), a) > 1e-6 * diag);
  // What does not go together is a usage error, and nothing is written.
  CHECK(run("scm-convert", "'" + input + "' " + q(dir / "x.glb") + " --levels 3") == 2);
  CHECK(run("scm-convert", "'" + input + "' " + q(dir / "x.scm") + " --lod-chain") == 2);
  CHECK(run("scm-convert", q(dir / "a.scm") + " " + q(dir / "x.obj") + " --lod-chain") == 2);
  CHECK(run("scm-convert", q(dir / "a.scm") + " " + q(dir / "x.scm")) == 2);
  // Options only a remesh uses are refused where nothing is remeshed.
  CHECK(run("scm-convert", q(dir / "a.scm") + " " + q(dir / "x.glb") + " --quantization-bits 12") == 2);
  CHECK(run("scm-convert", "'" + input + "' " + q(dir / "x.glb") + " --texture none") == 2);
  CHECK_FALSE(fs::exists(dir / "x.glb"));
  CHECK_FALSE(fs::exists(dir / "x.obj"));
}

TEST_CASE("Every glTF the tools write passes the Khronos glTF Validator with no error and no warning",
          "[tools][gltf][validator]") {
  const std::string validator = SCM_GLTF_VALIDATOR_DIR;
  if (!test::have_program("node") || !fs::exists(validator + "/node_modules/gltf-validator/package.json")) {
    test::record_skip("node or the glTF validator is not installed (scripts/setup.sh runs npm ci in " + validator +
                      ")");
    WARN("SKIPPED: no validator");
    return;
  }
  const test::TempDir scratch("gltf_tools_validator_");
  const fs::path& dir = scratch.path();
  std::vector<std::string> files;
  // The project's textured cap (UV seam, COLOR_0, node transform) and, when
  // the shared corpus is there, the Duck.
  std::vector<std::pair<std::string, std::string>> inputs = {{"cap", test::project_corpus_file("textured_cap.glb")}};
  if (const auto duck = test::shared_corpus_file("gltf/Duck_front.glb")) inputs.emplace_back("duck", *duck);
  for (const auto& [name, input] : inputs) {
    INFO(name);
    const fs::path scm = dir / (name + ".scm");
    REQUIRE(run("scm-remesh", "'" + input + "' -o " + q(scm) + " --levels 3 --texture-size 256 -q") == 0);
    std::vector<std::pair<std::string, std::string>> outputs = {{name + ".glb", ""},
                                                                {name + ".gltf", ""},
                                                                {name + "_quantized.glb", " --quantize"},
                                                                {name + "_chain.glb", " --lod-chain"},
                                                                {name + "_chain.gltf", " --lod-chain --quantize"},
                                                                {name + ".glb", " --lod-files"}};
    if (SCM_WITH_DRACO) {
      outputs.emplace_back(name + "_draco.glb", " --draco");  // its uncompressed twin: NAME.glb
      outputs.emplace_back(name + "_draco_chain.glb", " --draco --lod-chain");
    }
    for (const auto& [out, flags] : outputs) {
      REQUIRE(run("scm-extract-lod", q(scm) + " -o " + q(dir / out) + flags + " -q") == 0);
      if (flags != " --lod-files") files.push_back((dir / out).string());
    }
    for (int k = 0; fs::exists(dir / (name + "_LOD" + std::to_string(k) + ".glb")); ++k)
      files.push_back((dir / (name + "_LOD" + std::to_string(k) + ".glb")).string());
    // The input converted as it is (attributes split at their seams again).
    REQUIRE(run("scm-convert", "'" + input + "' " + q(dir / (name + "_as_is.glb")) + " -q") == 0);
    files.push_back((dir / (name + "_as_is.glb")).string());
  }
  std::string command = "node '" + validator + "/validate.mjs'";
  for (const std::string& f : files) command += " '" + f + "'";
  std::string output;
  const int code = test::run_capturing(command, output, (dir / "validator.txt").string());
  INFO(output);
  CHECK(code == 0);
  for (const std::string& f : files) CHECK(output.find(f + ": 0 errors, 0 warnings") != std::string::npos);
}

TEST_CASE("A chain from a file without error bounds: LOD files yes, MSFT_lod (coverage from errors) refused",
          "[tools][gltf]") {
  const test::TempDir scratch("lod_no_errors_");
  RemeshOptions o;
  o.refine.levels = 2;
  const RemeshResult r = remesh(require_disk(read_raw_mesh(test::project_corpus_file("heightfield_corners.obj"))), o);
  const std::string scm = scratch.file("unknown.scm");
  write_scm(scm, r.remesh.hierarchy);  // no level errors: unknown in the file
  const std::string err = scratch.file("err.txt");
  CHECK(run("scm-extract-lod", "'" + scm + "' -o " + q(scratch.file("c.glb")) + " --lod-chain", err) == 4);
  CHECK_THAT(test::read_bytes(err), Catch::Contains("no error bound") && Catch::Contains("--lod-files"));
  CHECK_FALSE(fs::exists(scratch.file("c.glb")));
  CHECK(run("scm-extract-lod", "'" + scm + "' -o " + q(scratch.file("f.glb")) + " --lod-files -q") == 0);
  CHECK(fs::exists(scratch.file("f_LOD2.glb")));
}
