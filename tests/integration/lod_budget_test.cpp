// Levels of detail for engines: a triangle budget met within its tolerance
// by worst-first refinement under the red-green rules, on disks and through
// charts, and the tools' --triangles and --fit.
#include "scm/fit/fit.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/run_tool.h"
#include "support/scm_checks.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace scm;
namespace fs = std::filesystem;

namespace {

RemeshResult remesh_to_budget(const TriangleMesh& input, std::size_t triangles) {
  RemeshOptions o;
  o.refine.adaptive = true;
  o.refine.target_triangles = triangles;
  return remesh_surface(input, o);
}

// What a budget remesh must satisfy; returns its symmetric Hausdorff
// distance to the input.
double check_budget(const std::string& name, const TriangleMesh& input, std::size_t budget) {
  INFO(name << " at a budget of " << budget << " triangles");
  const RemeshResult r = remesh_to_budget(input, budget);
  const ScmHierarchy& h = r.remesh.hierarchy;
  const double n = static_cast<double>(r.remesh.levels.back().n_triangles);
  CHECK(std::abs(n - static_cast<double>(budget)) <= RefineOptions{}.target_tolerance * static_cast<double>(budget));
  for (int l = 0; l <= h.finest_level(); ++l) test::check_crack_free(h, l, !r.atlas);
  test::check_rebuilds_from_masks(h);
  const TriangleMesh finest = h.level_mesh(h.finest_level());
  CHECK(finest.triangles.size() == r.remesh.levels.back().n_triangles);
  const double diag = bbox_diagonal(input);
  CHECK(max_vertex_distance(finest, input) <= 1e-9 * diag);
  // The input's points the refinement checked (the metrics' samples with
  // the same count and seed) are within the bound it reports.
  const double own = one_sided_distance(input, finest, DistanceOptions{}).max;
  CHECK(own <= r.remesh.error_bound * (1.0 + 1e-12));
  // And the other way: every triangle's edge midpoints and centroid, the
  // remesh's points the refinement checked, within it of the input.
  const TriangleDistanceIndex to_input(input);
  double farthest = 0.0;
  for (const Triangle& t : finest.triangles) {
    const Vec3 &a = finest.points[t[0]], &b = finest.points[t[1]], &c = finest.points[t[2]];
    for (const Vec3& q : {0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a), (a + b + c) / 3.0})
      farthest = std::max(farthest, to_input.distance(q));
  }
  CHECK(farthest <= r.remesh.error_bound * (1.0 + 1e-9));
  const SurfaceDistance d = surface_distance(input, finest);
  WARN(name << ": budget " << budget << " -> " << n << " triangles in " << r.remesh.budget_searches
            << " refinements, symmetric Hausdorff " << d.hausdorff / diag << ", bound searched "
            << r.remesh.budget_bound / diag);
  return d.hausdorff;
}

TriangleMesh project_disk(const char* name) { return require_disk(read_raw_mesh(test::project_corpus_file(name))); }

}  // namespace

TEST_CASE("A triangle budget is met within its tolerance on the project's disks", "[budget]") {
  for (const char* name : {"heightfield_corners.obj", "hemisphere_cap.obj", "cone_patch.obj"}) {
    const TriangleMesh input = project_disk(name);
    const double coarse = check_budget(name, input, 150);
    const double fine = check_budget(name, input, 1200);
    CHECK(fine < coarse);
  }
}

TEST_CASE("A triangle budget is met through charts too", "[budget][atlas]") {
  const TriangleMesh torus = test::torus_mesh(48, 24);
  const RemeshResult r = remesh_to_budget(torus, 3000);
  REQUIRE(r.atlas);
  const double n = static_cast<double>(r.remesh.levels.back().n_triangles);
  // No top-up across charts: the bound's steps decide, a few percent.
  CHECK(std::abs(n - 3000.0) <= 0.1 * 3000.0);
  test::check_rebuilds_from_masks(r.remesh.hierarchy);
  for (int l = 0; l <= r.remesh.hierarchy.finest_level(); ++l) test::check_crack_free(r.remesh.hierarchy, l, false);
}

TEST_CASE("Budgets of 1/4 and 1/16 of every shared disk are met, the larger one closer", "[budget][corpus]") {
  test::for_each_shared_disk([](const std::string& name, const TriangleMesh& input) {
    const double coarse = check_budget(name, input, input.triangles.size() / 16);
    const double fine = check_budget(name, input, input.triangles.size() / 4);
    CHECK(fine < coarse);
  });
}

TEST_CASE("A budget sizes the base mesh unless the base size is given", "[budget]") {
  RemeshOptions o;
  CHECK(base_options_for(o).target_triangles == BaseMeshOptions{}.target_triangles);  // no budget
  o.refine.target_triangles = 100;
  CHECK(base_options_for(o).target_triangles == kMinBudgetBaseTriangles);  // not 32 of a budget of 100
  o.refine.target_triangles = 6400;
  CHECK(base_options_for(o).target_triangles == 200);
  o.refine.target_triangles = 10000000;
  CHECK(base_options_for(o).target_triangles == 1000);
  o.budget_base_divisor = 0.0;  // scm-remesh with --base-triangles
  o.base.target_triangles = 12;
  CHECK(base_options_for(o).target_triangles == 12);

  // Through the tool: --base-triangles holds with --triangles.
  const std::string tool = test::tool_path("scm-remesh");
  REQUIRE(fs::exists(tool));
  const test::TempDir scratch("scm_budget_base_");
  const std::string input = test::project_corpus_file("hemisphere_cap.obj");
  const std::string out = (scratch.path() / "b.obj").string(), base = (scratch.path() / "base.obj").string();
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + out + "' --triangles 3200 --base-obj '" + base + "' -q") == 0);
  const std::size_t from_budget = read_raw_mesh(base).faces.size();
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + out + "' --triangles 3200 --base-triangles 16 --base-obj '" +
                                   base + "' -q") == 0);
  const std::size_t given = read_raw_mesh(base).faces.size();
  INFO("base triangles: " << from_budget << " from the budget (3200 / 32), " << given << " given 16");
  CHECK(from_budget >= 90);
  CHECK(given >= 14);
  CHECK(given <= 24);
}

TEST_CASE("scm-remesh --triangles meets the budget; --fit writes it closer to the input", "[tools][budget]") {
  const std::string tool = test::tool_path("scm-remesh");
  REQUIRE(fs::exists(tool));
  const test::TempDir scratch("scm_budget_cli_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("hemisphere_cap.obj");
  const std::string plain = (dir / "plain.obj").string(), fitted = (dir / "fitted.obj").string();
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + plain + "' --triangles 500 -q") == 0);
  REQUIRE(test::run_tool(tool, "'" + input + "' -o '" + fitted + "' --triangles 500 --fit -q") == 0);
  const TriangleMesh in = require_disk(read_raw_mesh(input));
  const TriangleMesh a = require_disk(read_raw_mesh(plain)), b = require_disk(read_raw_mesh(fitted));
  CHECK(std::abs(static_cast<double>(a.triangles.size()) - 500.0) <= 10.0);
  CHECK(a.triangles == b.triangles);  // the fit keeps the connectivity
  DistanceOptions o;
  o.include_vertices = false;
  const SurfaceDistance da = surface_distance(in, a, o), db = surface_distance(in, b, o);
  CHECK(db.rms < 0.8 * da.rms);
  // The fitted vertices leave the surface; the plain ones lie on it.
  CHECK(max_vertex_distance(a, in) <= 1e-6 * da.diagonal);
  CHECK(max_vertex_distance(b, in) > 1e-6 * da.diagonal);

  // Usage errors: a bound and a budget, a budget with --levels, --fit of a .scm.
  const std::string scm = (dir / "x.scm").string();
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + plain + "' --triangles 500 --max-error 0.01") == 2);
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + plain + "' --triangles 500 --levels 3") == 2);
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + scm + "' --fit") == 2);
  CHECK(test::run_tool(tool, "'" + input + "' -o '" + plain + "' --triangles 0") == 2);
  CHECK(!fs::exists(scm));
}

TEST_CASE("scm-extract-lod --fit places a coarse level against the file's finest", "[tools][budget]") {
  const std::string remesh = test::tool_path("scm-remesh"), extract = test::tool_path("scm-extract-lod");
  REQUIRE(fs::exists(extract));
  const test::TempDir scratch("scm_extract_fit_");
  const fs::path& dir = scratch.path();
  const std::string input = test::project_corpus_file("hemisphere_cap.obj");
  const std::string file = (dir / "cap.scm").string();
  REQUIRE(test::run_tool(remesh, "'" + input + "' -o '" + file + "' --levels 5 -q") == 0);
  const std::string plain = (dir / "l2.obj").string(), fitted = (dir / "l2_fit.obj").string(),
                    finest = (dir / "l5.obj").string();
  REQUIRE(test::run_tool(extract, "'" + file + "' -o '" + plain + "' --level 2 -q") == 0);
  REQUIRE(test::run_tool(extract, "'" + file + "' -o '" + fitted + "' --level 2 --fit -q") == 0);
  REQUIRE(test::run_tool(extract, "'" + file + "' -o '" + finest + "' --level 5 -q") == 0);
  const TriangleMesh a = require_disk(read_raw_mesh(plain)), b = require_disk(read_raw_mesh(fitted)),
                     f = require_disk(read_raw_mesh(finest));
  CHECK(a.triangles == b.triangles);
  DistanceOptions o;
  o.include_vertices = false;
  CHECK(surface_distance(f, b, o).rms < 0.8 * surface_distance(f, a, o).rms);
}
