#include "scm/refine/uniform_refine.h"
#include "scm/base/base_mesh.h"
#include "scm/core/error.h"
#include "scm/param/param_domain.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace scm;

namespace {

/// A grid on [0,1]^2 lifted to a curved height field; uv = (x, y) is a valid
/// parametrization, and the boundary's 3D arc length differs from its
/// parameter length, so border adaption has something to do.
struct CurvedPatch {
  TriangleMesh surface;
  std::vector<Vec2> uv;
  CurvedPatch() : surface(test::grid_mesh(24, 24)) {
    for (Vec3& p : surface.points) {
      uv.push_back(Vec2(p[0], p[1]));
      p[2] = 0.4 * std::sin(3.0 * p[0]) * std::cos(2.0 * p[1]);
    }
  }
};

/// The patch's base mesh refined to `levels`.
RefinedRemesh refine_patch(const ParamDomain& d, int levels, bool smooth) {
  RefineOptions o;
  o.levels = levels;
  o.smooth = smooth;
  return refine_uniform(d, build_base_mesh(d), o);
}

}  // namespace

TEST_CASE("Border adaption puts new boundary vertices at the 3D arc-length midpoint", "[refine]") {
  CurvedPatch c;
  const ParamDomain d(c.surface, c.uv);
  const RefinedRemesh r = refine_patch(d, 3, true);
  const ScmHierarchy& h = r.hierarchy;
  std::size_t checked = 0;
  for (int l = 1; l <= 3; ++l) {
    const ScmLevel& L = h.levels[l];
    for (std::size_t v = L.first_new_vertex; v < L.n_vertices; ++v) {
      if (!h.on_boundary[v]) {
        CHECK(r.boundary_s[v] < 0.0);
        continue;
      }
      const auto e = L.parent_edge[v - L.first_new_vertex];
      const double sa = r.boundary_s[e[0]], sb = r.boundary_s[e[1]], sm = r.boundary_s[v];
      REQUIRE(sa >= 0.0);
      REQUIRE(sb >= 0.0);
      // Halfway along the arc from the parent that comes first along the loop.
      const double ab = d.boundary_forward_distance(sa, sb), ba = d.boundary_forward_distance(sb, sa);
      const double from = ab < ba ? sa : sb, arc = std::min(ab, ba);
      CHECK(d.boundary_forward_distance(from, sm) == Approx(0.5 * arc).epsilon(1e-9));
      // ... and on the input boundary itself.
      CHECK((h.positions[v] - d.boundary_point(sm).position).norm() < 1e-12);
      ++checked;
    }
  }
  CHECK(checked > 0);
}

TEST_CASE("Without smoothing an interior vertex is its parent edge's parameter midpoint", "[refine]") {
  CurvedPatch c;
  const ParamDomain d(c.surface, c.uv);
  const RefinedRemesh r = refine_patch(d, 2, false);
  const ScmLevel& L = r.hierarchy.levels[2];
  for (std::size_t v = L.first_new_vertex; v < L.n_vertices; ++v) {
    if (r.hierarchy.on_boundary[v]) continue;
    const auto e = L.parent_edge[v - L.first_new_vertex];
    const Vec2 mid = (d.uv(r.locations[e[0]]) + d.uv(r.locations[e[1]])) * 0.5;
    CHECK((d.uv(r.locations[v]) - mid).norm() < 1e-12);  // the unit square is convex: never clamped
    CHECK((r.hierarchy.positions[v] - d.lift(r.locations[v])).norm() == 0.0);
  }
}

TEST_CASE("Refinement options out of range are refused", "[refine]") {
  CurvedPatch c;
  const ParamDomain d(c.surface, c.uv);
  const BaseMesh base = build_base_mesh(d);
  RefineOptions o;
  o.levels = 13;
  CHECK_THROWS_AS(refine_uniform(d, base, o), Error);
  o.levels = 2;
  o.smoothing.omega = 1.5;
  CHECK_THROWS_AS(refine_uniform(d, base, o), Error);
  o.smoothing.omega = std::nan("");
  CHECK_THROWS_AS(refine_uniform(d, base, o), Error);
  RefineOptions big;
  big.levels = 12;
  CHECK_THROWS_AS(check_refine_options(big, 1000), Error);  // 4.2e9 triangles: int indices overflow
  CHECK_THROWS_AS(check_refine_options(big, 8), Error);     // 1.3e8: over the default limit
  big.max_triangles = std::size_t{1} << 30;
  CHECK_NOTHROW(check_refine_options(big, 8));  // within int indices and the raised limit
}

TEST_CASE("Uniform refinement over the triangle limit is refused before it starts, with an estimate", "[refine]") {
  RefineOptions o;
  o.levels = 5;
  o.max_triangles = 32 * 1024;
  CHECK_NOTHROW(check_uniform_size(32, o));  // exactly at the limit
  o.levels = 6;
  try {
    check_uniform_size(32, o);
    FAIL("not refused");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::InvalidArgument);
    const std::string what = e.what();
    CHECK(what.find("level 6 of 32 base triangles has 131072 triangles") != std::string::npos);
    CHECK(what.find("more than the limit of 32768") != std::string::npos);
  }
}
