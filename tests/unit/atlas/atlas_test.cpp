// Surfaces of any topology through charts (atlas/atlas.h, remesh.h:
// remesh_surface): one hierarchy whose every level is edge-manifold and
// watertight with the input's genus, boundary loops and components, whose
// vertices lie on the input, which is balanced and closed as a .scm reader
// rebuilds it, and which meets the adaptive bound. Disks keep the disk
// pipeline.
#include "scm/atlas/atlas.h"
#include "scm/core/error.h"
#include "scm/format/scm_decode.h"
#include "scm/format/scm_encode.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/remesh.h"
#include "scm/remesh_to_scm.h"
#include "scm/topology/orientation.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace scm;

namespace {


TriangleMesh append(TriangleMesh a, const TriangleMesh& b) {
  const int n = static_cast<int>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (const Triangle& t : b.triangles) a.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  return a;
}

/// Every level of `h`: manifold, oriented, the topology of `input`, no two
/// vertices at one place, every vertex on the input.
void check_watertight(const ScmHierarchy& h, const TriangleMesh& input) {
  const TopologyReport in = analyze_mesh(test::raw_of(input));
  const DistanceReference reference(input);
  for (int l = 0; l <= h.finest_level(); ++l) {
    INFO("level " << l);
    const TriangleMesh level = h.level_mesh(l);
    const TopologyReport r = analyze_mesh(test::raw_of(level));
    CHECK(r.is_manifold());
    CHECK(r.n_misoriented_edges == 0);
    CHECK(r.n_unreferenced_points == 0);
    CHECK(r.genus == in.genus);
    CHECK(r.n_boundary_loops == in.n_boundary_loops);
    CHECK(r.n_components == in.n_components);
    // One vertex where two charts meet, not two copies at one place: the
    // merge makes the curve vertices one (is_manifold above fails
    // otherwise). A few inner vertices of a chart can still fall on one place
    // where the disk pipeline moves midpoints outside a domain onto its
    // nearest point (docs/design/atlas.md): at most one in 10,000 here.
    CHECK(r.n_duplicate_positions >= in.n_duplicate_positions);
    CHECK(r.n_duplicate_positions - in.n_duplicate_positions <= level.points.size() / 10000);
    CHECK(reference.max_vertex_distance(level) <= 1e-6 * in.bbox_diagonal);
  }
  CHECK_NOTHROW(check_balanced(h));
}

RefineOptions uniform(int levels) {
  RefineOptions o;
  o.levels = levels;
  return o;
}

}  // namespace

TEST_CASE("atlas: a torus remeshed uniformly is one closed genus-1 hierarchy at every level", "[atlas]") {
  const TriangleMesh t = test::torus_mesh(48, 24);
  const AtlasRemesh a = remesh_atlas(t, {}, {}, uniform(3));
  CHECK(a.charts.count >= 2);
  CHECK(a.remesh.hierarchy.is_uniform());
  CHECK(a.remesh.hierarchy.levels[3].triangles.size() == 64 * a.remesh.hierarchy.levels[0].triangles.size());
  check_watertight(a.remesh.hierarchy, t);
  // The charts' vertices map onto the merged ones: a curve vertex from both
  // sides to one index.
  std::size_t mapped = 0;
  for (const AtlasChart& c : a.chart) mapped += c.atlas_vertex.size();
  CHECK(mapped > a.remesh.hierarchy.positions.size());
  // The finest level is close to the torus.
  const double d = one_sided_distance(t, a.remesh.hierarchy.level_mesh(3)).max;
  CHECK(d < 0.01 * bbox_diagonal(t));
}

TEST_CASE("atlas: adaptive refinement splits the curves alike on both sides and meets the bound", "[atlas]") {
  const TriangleMesh t = test::torus_mesh(48, 24);
  RefineOptions o;
  o.adaptive = true;
  // 1e-3: at 5e-4 the certification of the charts' insides takes 15 s on
  // this coarse, faceted torus (docs/design/adaptive_error_bound.md).
  o.max_error = 1e-3 * bbox_diagonal(t);
  const AtlasRemesh a = remesh_atlas(t, {}, {}, o);
  const ScmHierarchy& h = a.remesh.hierarchy;
  CHECK_FALSE(h.is_uniform());
  CHECK(a.consistency_rounds >= 2);
  check_watertight(h, t);
  CHECK(a.remesh.over_bound_at_max_level == 0);
  CHECK(one_sided_distance(t, h.level_mesh(h.finest_level())).max <= o.max_error * (1 + 1e-9));
}

TEST_CASE("atlas: the triangle limit holds for all charts together, not for each", "[atlas][limits]") {
  const TriangleMesh t = test::torus_mesh(32, 16);
  RefineOptions o;
  o.adaptive = true;
  o.max_error = 1e-3 * bbox_diagonal(t);
  const AtlasRemesh a = remesh_atlas(t, {}, {}, o);
  REQUIRE(a.charts.count >= 2);
  REQUIRE(a.consistency_rounds >= 2);  // the kept charts count in later rounds
  std::size_t total = 0;
  for (const RefineLevelStats& level : a.remesh.levels) total += level.n_red;
  INFO(total << " red triangles over " << a.charts.count << " charts");
  // Exactly the triangles the remesh needs: allowed.
  o.max_triangles = total;
  CHECK(remesh_atlas(t, {}, {}, o).remesh.levels.back().n_triangles == a.remesh.levels.back().n_triangles);
  // One fewer: refused, although every chart alone is far below it.
  o.max_triangles = total - 1;
  try {
    (void)remesh_atlas(t, {}, {}, o);
    FAIL("a limit one below the remesh's triangles was not refused");
  } catch (const Error& e) {
    INFO(e.what());
    CHECK(e.code() == ErrorCode::InvalidArgument);
    CHECK(std::string(e.what()).find("charts") != std::string::npos);
  }
}

TEST_CASE("atlas: the merged hierarchy goes through a .scm file unchanged", "[atlas][format]") {
  const TriangleMesh t = test::torus_mesh(32, 16);
  const AtlasRemesh a = remesh_atlas(t, {}, {}, uniform(2));
  ScmDecoder d;
  d.feed(encode_scm(a.remesh.hierarchy));
  const ScmHierarchy back = d.take_hierarchy();
  REQUIRE(back.finest_level() == 2);
  for (int l = 0; l <= 2; ++l) {
    const TriangleMesh x = a.remesh.hierarchy.level_mesh(l), y = back.level_mesh(l);
    CHECK(x.triangles == y.triangles);
    CHECK(x.points == y.points);
  }
}

TEST_CASE("atlas: two components stay two, and a cube keeps its corners", "[atlas]") {
  const TriangleMesh two = append(test::torus_mesh(32, 16), test::torus_mesh(32, 16, Vec3(4, 0, 0)));
  check_watertight(remesh_atlas(two, {}, {}, uniform(2)).remesh.hierarchy, two);

  // The unit cube, 6 x 6 quads per side: its 8 corners are corners of the
  // curves (where charts meet, or where a curve turns sharply) and so base
  // vertices, exactly.
  TriangleMesh cube;
  const int n = 6;
  auto vertex = [&](const Vec3& p) {
    for (std::size_t i = 0; i < cube.points.size(); ++i)
      if ((cube.points[i] - p).norm() < 1e-12) return static_cast<int>(i);
    cube.points.push_back(p);
    return static_cast<int>(cube.points.size()) - 1;
  };
  const int sides[6][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},
                              {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},
                              {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (const auto& s : sides) {
    auto at = [&](int i, int j) {
      Vec3 p;
      for (int c = 0; c < 3; ++c) p[c] = (s[0][c] * n + i * s[1][c] + j * s[2][c]) / static_cast<double>(n);
      return vertex(p);
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        cube.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        cube.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  const AtlasRemesh a = remesh_atlas(cube, {}, {}, uniform(2));
  CHECK(a.charts.count >= 5);  // a side per chart, or two sides in one (a sharp turn of a curve is a corner)
  check_watertight(a.remesh.hierarchy, cube);
  const TriangleMesh base = a.remesh.hierarchy.level_mesh(0);
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) {
        bool found = false;
        for (const Vec3& p : base.points) found = found || (p - Vec3(x, y, z)).norm() < 1e-12;
        CHECK(found);
      }
  // Flat sides stay flat: every vertex of level 2 lies on a side of the cube.
  for (const Vec3& p : a.remesh.hierarchy.level_mesh(2).points) {
    double to_side = 1.0;
    for (int c = 0; c < 3; ++c) to_side = std::min({to_side, std::abs(p[c]), std::abs(p[c] - 1)});
    CHECK(to_side < 1e-9);
  }
}

TEST_CASE("remesh_surface: a disk keeps the disk pipeline, anything else goes through charts", "[atlas]") {
  const TriangleMesh disk = test::grid_mesh(12, 12);
  RemeshOptions o;
  o.refine.levels = 2;
  const RemeshResult viaSurface = remesh_surface(disk, o);
  const RemeshResult direct = remesh(disk, o);
  CHECK_FALSE(viaSurface.atlas);
  CHECK(viaSurface.remesh.hierarchy.positions == direct.remesh.hierarchy.positions);
  const RemeshResult closed = remesh_surface(test::torus_mesh(32, 16), o);
  REQUIRE(closed.atlas);
  CHECK_FALSE(closed.domain);
  CHECK(closed.base.triangles.size() == closed.remesh.hierarchy.levels[0].triangles.size());
}

TEST_CASE("remesh_to_scm: closed surfaces and holes are remeshed, non-manifold input is refused by name",
          "[atlas][format][corpus]") {
  RemeshToScmOptions o;
  o.remesh.refine.levels = 3;
  o.encode.quantization_bits = 14;
  for (const char* relative : {"other/spot.obj", "other/bun_zipper.ply", "other/3holes.off"}) {
    const auto path = test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    INFO(relative);
    const RemeshToScmResult r = remesh_to_scm(read_raw_mesh(*path), o);
    REQUIRE(r.remesh.atlas);
    check_watertight(r.remesh.remesh.hierarchy, r.input);
    // The file's levels are the watertight ones, decoded.
    ScmDecoder d;
    d.feed(r.bytes);
    const ScmHierarchy back = d.take_hierarchy();
    CHECK(back.finest_level() == 3);
    const TopologyReport fine = analyze_mesh(test::raw_of(back.level_mesh(3)));
    CHECK(fine.is_manifold());
    CHECK(fine.genus == r.report.genus);
    CHECK(fine.n_boundary_loops == r.report.n_boundary_loops);
    // Quality: the 5th-percentile smallest angle of the finest level, the
    // bar docs/design/atlas.md measures at level 4.
    CHECK(triangle_quality(r.remesh.remesh.hierarchy.level_mesh(3)).min_angle_p05_deg >= 15.0);
  }
  const std::string teapot_rel = "other/teapot.obj";
  const auto teapot = test::shared_corpus_file(teapot_rel);
  SKIP_WITHOUT_SHARED_CORPUS(teapot, teapot_rel);
  try {
    remesh_to_scm(read_raw_mesh(*teapot), o);
    FAIL("the teapot was remeshed");
  } catch (const RemeshToScmError& e) {
    CHECK(e.stage() == RemeshToScmStage::Input);
    CHECK(e.code() == ErrorCode::InvalidTopology);
    CHECK_THAT(std::string(e.what()), Catch::Contains("non-manifold vertex"));
  }
}

TEST_CASE("atlas: adaptive remeshes through charts keep their shape and the bound at every sample", "[atlas][corpus]") {
  // spot's thin triangles came from coarse shapes its deep patches kept (the
  // smoothing's surface candidate), human_neutral's from a base mesh with no
  // vertex on its feet (farthest points on the surface): p05 10.3 and 6.2
  // degrees before, and human_neutral had a sample 0.1026% from its 0.1%
  // remesh before the charts' insides were certified; bun_zipper one 0.11%
  // from it beside a hole, before the triangles at the surface's own
  // boundary were certified too.
  for (const char* relative : {"other/spot.obj", "other/human_neutral.obj", "other/bun_zipper.ply"}) {
    const auto path = test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    INFO(relative);
    const TriangleMesh input = require_manifold(read_raw_mesh(*path));
    RemeshOptions o;
    o.refine.adaptive = true;
    o.refine.max_error = 1e-3 * bbox_diagonal(input);
    const RemeshResult r = remesh_surface(input, o);
    REQUIRE(r.atlas);
    const ScmHierarchy& h = r.remesh.hierarchy;
    CHECK_FALSE(h.is_uniform());
    const TriangleMesh finest = h.level_mesh(h.finest_level());
    CHECK(triangle_quality(finest).min_angle_p05_deg >= 15.0);
    CHECK(one_sided_distance(input, finest).max <= o.refine.max_error);
    check_watertight(h, input);
  }
}

TEST_CASE("lionstatue: refused as stored, naming the faces; --fix-orientation turns exactly two", "[atlas][corpus]") {
  const std::string relative = "other/lionstatue.obj";
  const auto path = test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  RawMesh raw = read_raw_mesh(*path);
  try {
    require_manifold(raw);
    FAIL("the misoriented lion was taken");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::InvalidTopology);
    CHECK_THAT(std::string(e.what()), Catch::Contains("63303") && Catch::Contains("63304"));
  }
  CHECK(fix_orientation(raw) == 2);
  TopologyReport r;
  CHECK_NOTHROW(require_manifold(raw, {}, &r));
  CHECK(r.genus == 3);
  CHECK(r.n_boundary_loops == 1);
}
