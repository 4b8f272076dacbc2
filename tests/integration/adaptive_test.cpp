// End-to-end properties of adaptive red-green refinement: crack-free
// and balanced meshes that rebuild from their masks, the error bound measured
// by the metrics module, fewer triangles than uniform refinement, and no
// refinement where the surface is flat.
#include "refine/uniform_equivalent.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/certified_distance.h"
#include "support/scm_checks.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace scm;

namespace {

RemeshResult remesh_adaptive(const TriangleMesh& input, double relative_error,
                             int max_level = RefineOptions{}.max_level) {
  RemeshOptions o;
  o.refine.adaptive = true;
  o.refine.max_error = relative_error * bbox_diagonal(input);
  o.refine.max_level = max_level;
  return remesh(input, o);
}

std::size_t triangle_count(const RemeshResult& r) { return r.remesh.levels.back().n_triangles; }

/// Everything an adaptive remesh must satisfy; returns its triangle count.
std::size_t check_adaptive(const std::string& name, const TriangleMesh& input, double relative_error) {
  INFO(name << " at a bound of " << relative_error << " of the diagonal");
  const double diag = bbox_diagonal(input);
  const double bound = relative_error * diag;
  const RemeshResult r = remesh_adaptive(input, relative_error);
  const ScmHierarchy& h = r.remesh.hierarchy;
  CHECK(r.remesh.over_bound_at_max_level == 0);
  for (int l = 0; l <= h.finest_level(); ++l) test::check_crack_free(h, l);
  test::check_rebuilds_from_masks(h);

  const TriangleMesh finest = h.level_mesh(h.finest_level());
  // The metrics module's one-sided Hausdorff distance input -> remesh, on
  // the refinement's own points (within the bound by construction: the
  // nearest point of the whole remesh is at most as far as the point's own
  // triangle) ...
  const double own = one_sided_distance(input, finest, DistanceOptions{}).max;
  CHECK(r.remesh.error_bound <= bound);
  CHECK(own <= r.remesh.error_bound);
  // ... and on twice as many samples it never saw.
  DistanceOptions unseen_options;
  unseen_options.samples = 200000;
  unseen_options.seed = 20261212;
  const double unseen = one_sided_distance(input, finest, unseen_options).max;
  CHECK(unseen <= bound);
  // Everywhere, not only at samples: a branch and bound with CGAL's
  // point-triangle distance certifies an upper bound of the distance of
  // every point of the input from the remesh.
  const test::CertifiedDistance certified = test::certified_hausdorff(input, finest, bound);
  INFO("certified bound " << certified.upper / diag << ", farthest point found " << certified.lower / diag << " at ("
                          << certified.farthest[0] << ", " << certified.farthest[1] << ", " << certified.farthest[2]
                          << ")");
  CHECK(certified.upper <= bound);
  // Every vertex on the input surface.
  CHECK(max_vertex_distance(finest, input) <= 1e-9 * diag);
  WARN(name << " at " << relative_error << ": " << triangle_count(r) << " triangles (input " << input.triangles.size()
            << "), levels 0-" << h.finest_level() << ", Hausdorff input->remesh " << own / diag << " (unseen samples "
            << unseen / diag << ", certified " << certified.upper / diag << "; the remesher's own certification: "
            << r.remesh.certify_rounds << " rounds, " << r.remesh.uncertified_parts << " parts unproven)");
  return triangle_count(r);
}

TriangleMesh project_disk(const char* name) { return require_disk(read_raw_mesh(test::project_corpus_file(name))); }

void check_shared_corpus(double relative_error) {
  for (const std::string& name : test::shared_disk_meshes()) {
    const auto path = test::shared_corpus_file(name);
    SKIP_WITHOUT_SHARED_CORPUS(path, name);
    check_adaptive(name, require_disk(read_raw_mesh(*path)), relative_error);
  }
}

}  // namespace

TEST_CASE("Adaptive remeshes of the project's disks are crack-free, balanced and within the bound", "[adaptive]") {
  for (const char* name : {"heightfield_corners.obj", "cylinder_patch.obj", "cone_patch.obj", "hemisphere_cap.obj"})
    for (double e : {0.01, 0.002}) check_adaptive(name, project_disk(name), e);
}

TEST_CASE("Adaptive remeshes of the shared corpus at 1% of the diagonal", "[adaptive][corpus]") {
  check_shared_corpus(0.01);
}
TEST_CASE("Adaptive remeshes of the shared corpus at 0.5% of the diagonal", "[adaptive][corpus]") {
  check_shared_corpus(0.005);
}
TEST_CASE("Adaptive remeshes of the shared corpus at 0.1% of the diagonal", "[adaptive][corpus]") {
  check_shared_corpus(0.001);
}

TEST_CASE("The triangle count falls as the bound grows", "[adaptive]") {
  for (const char* name : {"heightfield_corners.obj", "hemisphere_cap.obj"}) {
    INFO(name);
    const TriangleMesh input = project_disk(name);
    std::size_t previous = 0;
    for (double e : {0.0005, 0.001, 0.002, 0.004, 0.008, 0.016}) {
      const std::size_t n = triangle_count(remesh_adaptive(input, e));
      INFO("bound " << e << ": " << n << " triangles");
      if (previous > 0) CHECK(n <= previous);
      previous = n;
    }
  }
}

TEST_CASE("Refining everywhere gives the uniform hierarchy", "[adaptive]") {
  // A bound of 0 on a curved surface refines every triangle that holds an
  // input point; at level 3 all of them do.
  const TriangleMesh input = project_disk("hemisphere_cap.obj");
  const RemeshResult a = remesh_adaptive(input, 0.0, 3);
  RemeshOptions uniform;
  uniform.refine.levels = 3;
  const RemeshResult u = remesh(input, uniform);
  const ScmHierarchy &ha = a.remesh.hierarchy, &hu = u.remesh.hierarchy;
  REQUIRE(ha.finest_level() == 3);
  CHECK(ha.is_uniform());
  for (int l = 0; l <= 3; ++l) {
    CHECK(ha.levels[l].triangles == hu.levels[l].triangles);
    CHECK(ha.levels[l].parent_edge == hu.levels[l].parent_edge);
  }
  // Both smooth every interior vertex on every level; only the order of the
  // Gauss-Seidel sweeps may differ.
  REQUIRE(ha.positions.size() == hu.positions.size());
  double worst = 0.0;
  for (std::size_t v = 0; v < ha.positions.size(); ++v)
    worst = std::max(worst, (ha.positions[v] - hu.positions[v]).norm());
  CHECK(worst <= 1e-3 * bbox_diagonal(input));
}

TEST_CASE("A flat region is never refined past the base level", "[adaptive]") {
  SECTION("a planar square stays its base mesh at any bound") {
    const TriangleMesh square = test::grid_mesh(12, 12);
    for (double e : {0.01, 0.001, 1e-6}) {
      const RemeshResult r = remesh_adaptive(square, e);
      const ScmHierarchy& h = r.remesh.hierarchy;
      CHECK(h.finest_level() == 0);
      CHECK(r.remesh.error_bound <= e * bbox_diagonal(square));
      CHECK(one_sided_distance(square, h.level_mesh(0)).max <= 1e-12);
    }
  }
  SECTION("a strip flat but for a bump at one end is refined at that end only") {
    // [0, 4] x [0, 1], z = 0 except within 0.3 of (3.6, 0.5).
    TriangleMesh strip = test::grid_mesh(64, 16, 4.0, 1.0);
    for (Vec3& p : strip.points) {
      const double r2 = (p[0] - 3.6) * (p[0] - 3.6) + (p[1] - 0.5) * (p[1] - 0.5);
      const double s = std::max(0.0, 1.0 - r2 / 0.09);
      p[2] = 0.2 * s * s;
    }
    const RemeshResult r = remesh_adaptive(strip, 0.001);
    const ScmHierarchy& h = r.remesh.hierarchy;
    CHECK(h.finest_level() >= 3);
    const ScmLevel& base = h.levels[0];
    std::size_t far_from_bump = 0;
    for (std::size_t t = 0; t < base.triangles.size(); ++t) {
      double max_x = 0.0;
      for (int v : base.triangles[t]) max_x = std::max(max_x, h.positions[v][0]);
      if (max_x >= 2.0) continue;
      ++far_from_bump;
      CHECK_FALSE(base.refined[t]);
    }
    CHECK(far_from_bump > 0);
  }
}

TEST_CASE("A bound the level cap cannot meet is reported, not hidden", "[adaptive]") {
  const TriangleMesh input = project_disk("hemisphere_cap.obj");
  const RemeshResult r = remesh_adaptive(input, 1e-5, 1);
  CHECK(r.remesh.hierarchy.finest_level() == 1);
  CHECK(r.remesh.over_bound_at_max_level > 0);
  CHECK(r.remesh.error_bound > 1e-5 * bbox_diagonal(input));
  const double measured = one_sided_distance(input, r.remesh.hierarchy.level_mesh(1)).max;
  CHECK(measured <= r.remesh.error_bound);
}

TEST_CASE("Adaptive options out of range are refused", "[adaptive]") {
  RefineOptions o;
  o.adaptive = true;
  o.max_error = -1.0;
  CHECK_THROWS_AS(check_refine_options(o), Error);
  o.max_error = std::nan("");
  CHECK_THROWS_AS(check_refine_options(o), Error);
  o.max_error = 0.01;
  o.max_level = 21;
  CHECK_THROWS_AS(check_refine_options(o), Error);
  o.max_level = 20;
  CHECK_NOTHROW(check_refine_options(o));
}

TEST_CASE("Adaptive refinement needs fewer triangles than uniform for the same error", "[adaptive][corpus]") {
  for (const std::string& name : test::shared_disk_meshes()) {
    const auto path = test::shared_corpus_file(name);
    SKIP_WITHOUT_SHARED_CORPUS(path, name);
    INFO(name);
    const TriangleMesh input = require_disk(read_raw_mesh(*path));
    const RemeshResult r = remesh_adaptive(input, 0.01);
    const ScmHierarchy& h = r.remesh.hierarchy;
    const DistanceOptions d;
    const double achieved = one_sided_distance(input, h.level_mesh(h.finest_level()), d).max;
    RefineOptions o;
    const UniformEquivalent u = uniform_equivalent(*r.domain, r.base, o, achieved, d, 10);
    REQUIRE(u.level >= 0);
    CHECK(triangle_count(r) < u.triangles);
    WARN(name << " at 1%: adaptive " << triangle_count(r) << " triangles, uniform level " << u.level << " "
              << u.triangles << " triangles, ratio " << static_cast<double>(triangle_count(r)) / u.triangles);
  }
}
