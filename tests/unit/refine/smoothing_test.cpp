#include "scm/refine/smoothing.h"
#include "scm/param/param_domain.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace scm;

namespace {

/// A planar grid as its own parameter domain; the remesh is the same grid.
struct PlanarSetup {
  TriangleMesh grid;
  std::vector<Vec2> uv;
  std::vector<char> movable;
  explicit PlanarSetup(int n) : grid(test::grid_mesh(n, n)) {
    for (const Vec3& p : grid.points) {
      uv.push_back(Vec2(p[0], p[1]));
      const bool boundary = p[0] == 0.0 || p[1] == 0.0 || p[0] == 1.0 || p[1] == 1.0;
      movable.push_back(boundary ? 0 : 1);
    }
  }
};

std::size_t inverted(const ParamDomain& d, const std::vector<Triangle>& tris, const std::vector<Location>& loc) {
  std::size_t n = 0;
  for (const Triangle& t : tris) {
    const Vec2 a = d.uv(loc[t[0]]), b = d.uv(loc[t[1]]), c = d.uv(loc[t[2]]);
    const Vec2 e1 = b - a, e2 = c - a;
    if (!(e1[0] * e2[1] - e1[1] * e2[0] > 0.0)) ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("Smoothing evens out 3D triangle areas on a stretched height field", "[refine]") {
  // z = 2 sin(3x): the identity parametrization of this height field makes
  // the triangles on the steep flanks larger in 3D; eq. (2) with 3D star
  // areas as densities pulls vertices towards them.
  PlanarSetup s(12);
  for (Vec3& p : s.grid.points) p[2] = 0.3 * std::sin(9.0 * p[0]);
  const ParamDomain d(s.grid, s.uv);
  std::vector<Location> loc;
  for (std::size_t v = 0; v < s.uv.size(); ++v) loc.push_back(d.vertex_location(static_cast<int>(v)));
  auto area_cv = [&]() {
    std::vector<double> a;
    double mean = 0.0;
    for (const Triangle& t : s.grid.triangles) {
      const Vec3 p0 = d.lift(loc[t[0]]), p1 = d.lift(loc[t[1]]), p2 = d.lift(loc[t[2]]);
      a.push_back(0.5 * cross(p1 - p0, p2 - p0).norm());
      mean += a.back() / s.grid.triangles.size();
    }
    double var = 0.0;
    for (double x : a) var += (x - mean) * (x - mean) / a.size();
    return std::sqrt(var) / mean;
  };
  const double before = area_cv();
  smooth_density_weighted(d, s.grid.triangles, loc, s.movable);
  CHECK(area_cv() < 0.9 * before);  // measured: 0.314 -> 0.263
  CHECK(inverted(d, s.grid.triangles, loc) == 0);
}

TEST_CASE("Smoothing never inverts a triangle and untangles an inverted one", "[refine]") {
  PlanarSetup s(6);
  const ParamDomain d(s.grid, s.uv);
  std::vector<Location> loc;
  for (std::size_t v = 0; v < s.uv.size(); ++v) loc.push_back(d.vertex_location(static_cast<int>(v)));
  // Push interior vertex (2, 2) across its neighbour (3, 2): its star folds over.
  const int v = 2 * 7 + 2;
  loc[v] = d.locate(Vec2(3.4 / 6, 2.0 / 6));
  REQUIRE(inverted(d, s.grid.triangles, loc) > 0);
  const SmoothingStats stats = smooth_density_weighted(d, s.grid.triangles, loc, s.movable);
  CHECK(inverted(d, s.grid.triangles, loc) == 0);
  CHECK(stats.iterations >= 2);
  // Boundary vertices did not move.
  for (std::size_t w = 0; w < s.uv.size(); ++w)
    if (!s.movable[w]) CHECK((d.uv(loc[w]) - s.uv[w]).norm() == 0.0);
}

TEST_CASE("Untangling moves a vertex out of a folded star where the umbrella step does not", "[refine]") {
  // Interior vertex (2, 2) pushed past two rings, to (4.3, 2.6): without
  // smoothing sweeps, only the untangling passes can fold it back.
  PlanarSetup s(6);
  const ParamDomain d(s.grid, s.uv);
  std::vector<Location> start;
  for (std::size_t v = 0; v < s.uv.size(); ++v) start.push_back(d.vertex_location(static_cast<int>(v)));
  const int v = 2 * 7 + 2;
  start[v] = d.locate(Vec2(4.3 / 6, 2.6 / 6));
  REQUIRE(inverted(d, s.grid.triangles, start) > 0);
  SmoothingOptions none;
  none.max_iterations = 0;
  none.untangle_passes = 0;
  std::vector<Location> loc = start;
  smooth_density_weighted(d, s.grid.triangles, loc, s.movable, none);
  CHECK(inverted(d, s.grid.triangles, loc) > 0);
  SmoothingOptions untangle_only = none;
  untangle_only.untangle_passes = 8;
  loc = start;
  const SmoothingStats stats = smooth_density_weighted(d, s.grid.triangles, loc, s.movable, untangle_only);
  CHECK(inverted(d, s.grid.triangles, loc) == 0);
  CHECK(stats.untangled_moves >= 1);
  for (std::size_t w = 0; w < s.uv.size(); ++w)
    if (!s.movable[w]) CHECK((d.uv(loc[w]) - s.uv[w]).norm() == 0.0);
}
