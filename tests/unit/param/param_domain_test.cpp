#include "scm/param/param_domain.h"
#include "scm/core/error.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace scm;

namespace {

/// A planar grid lifted onto z = x*y: the identity (x, y) is a valid
/// parametrization, so every lifted point must be (u, v, u*v) exactly on
/// the grid's vertices and within the piecewise-linear interpolation inside.
struct GridDomain {
  TriangleMesh surface;
  std::vector<Vec2> uv;
  GridDomain(int n) {
    surface = test::grid_mesh(n, n);
    for (Vec3& p : surface.points) {
      uv.push_back(Vec2(p[0], p[1]));
      p[2] = p[0] * p[1];
    }
  }
};

}  // namespace

TEST_CASE("ParamDomain locates, walks and lifts on a height field", "[lift]") {
  GridDomain g(8);
  ParamDomain d(g.surface, g.uv);
  CHECK(d.surface_area() > 1.0);
  CHECK(d.param_area() == Approx(1.0));
  CHECK(d.boundary_loop().size() == 32u);
  CHECK(d.boundary_length() > 4.0);  // the boundary rises along x = 1 and y = 1

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(u01(rng), u01(rng));
    const Location l = d.locate(p);
    REQUIRE(l.valid());
    CHECK((d.uv(l) - p).norm() < 1e-12);
    // Walking from an arbitrary start reaches the same point of the plane.
    const Location w = d.walk(p, d.vertex_location(0));
    CHECK((d.uv(w) - p).norm() < 1e-12);
    const Vec3 q = d.lift(l);
    CHECK(q[0] == Approx(p[0]).margin(1e-12));
    CHECK(q[1] == Approx(p[1]).margin(1e-12));
    // Inside a grid triangle z is linear, and bilinear x*y stays within 1/4 h^2.
    CHECK(std::abs(q[2] - p[0] * p[1]) <= 0.25 / 64 + 1e-12);
  }
  for (std::size_t v = 0; v < g.surface.points.size(); ++v)
    CHECK((d.lift(d.vertex_location(static_cast<int>(v))) - g.surface.points[v]).norm() == 0.0);
}

TEST_CASE("ParamDomain clamps points outside the domain onto its boundary", "[lift]") {
  GridDomain g(4);
  ParamDomain d(g.surface, g.uv);
  bool clamped = false;
  const Location l = d.walk(Vec2(1.5, 0.5), d.vertex_location(0), &clamped);
  CHECK(clamped);
  CHECK((d.uv(l) - Vec2(1.0, 0.5)).norm() < 1e-12);
  const Location g2 = d.locate(Vec2(-3.0, 0.25));
  CHECK((d.uv(g2) - Vec2(0.0, 0.25)).norm() < 1e-12);
}

TEST_CASE("ParamDomain measures the boundary by 3D arc length", "[lift]") {
  GridDomain g(4);
  ParamDomain d(g.surface, g.uv);
  const double L = d.boundary_length();
  for (int i = 0; i < 50; ++i) {
    const double s = L * i / 50.0;
    const BoundaryPoint b = d.boundary_point(s);
    CHECK(b.s == Approx(s).margin(1e-12));
    CHECK((d.lift(b.location) - b.position).norm() < 1e-12);
    CHECK((d.uv(b.location) - b.uv).norm() < 1e-12);
    // On the boundary of the unit square.
    const double edge_distance = std::min({b.uv[0], b.uv[1], 1.0 - b.uv[0], 1.0 - b.uv[1]});
    CHECK(edge_distance < 1e-12);
  }
  CHECK(d.boundary_forward_distance(0.9 * L, 0.1 * L) == Approx(0.2 * L));
  // The loop runs counter-clockwise: the domain lies to its left.
  const auto& loop = d.boundary_loop();
  double signed_area = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2 &a = g.uv[loop[i]], &b = g.uv[loop[(i + 1) % loop.size()]];
    signed_area += 0.5 * (a[0] * b[1] - a[1] * b[0]);
  }
  CHECK(signed_area == Approx(1.0));
}

TEST_CASE("ParamDomain rejects a flipped parametrization", "[lift]") {
  GridDomain g(3);
  std::swap(g.uv[5], g.uv[6]);
  CHECK_THROWS_AS(ParamDomain(g.surface, g.uv), Error);
}

TEST_CASE("Walking keeps a point on its sheet where the parameter domain overlaps itself", "[lift]") {
  // A helicoidal band of 1.5 turns, parametrized by its projection to the
  // plane: a valid parametrization (no triangle flips) whose domain covers
  // a quarter of the annulus twice - the global overlap of the paper's Fig. 5.
  const int turns_steps = 90, radial = 3;
  const double total = 3.0 * M_PI, pitch = 0.5;
  TriangleMesh band;
  std::vector<Vec2> uv;
  for (int i = 0; i <= turns_steps; ++i)
    for (int j = 0; j <= radial; ++j) {
      const double a = total * i / turns_steps, r = 1.0 + 0.5 * j / radial;
      band.points.push_back(Vec3(r * std::cos(a), r * std::sin(a), pitch * a));
      uv.push_back(Vec2(r * std::cos(a), r * std::sin(a)));
    }
  auto id = [&](int i, int j) { return i * (radial + 1) + j; };
  for (int i = 0; i < turns_steps; ++i)
    for (int j = 0; j < radial; ++j) {
      band.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      band.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  const ParamDomain d(band, uv);
  // Move a point along the band in small steps, as smoothing moves vertices:
  // after 1.25 turns it must be on the upper sheet, z = pitch * angle up to
  // the piecewise-linear interpolation (sheets are 2 pi * pitch = 3.1 apart).
  Location l = d.vertex_location(id(0, 1));
  const double r = 1.25;
  for (int step = 1; step <= 300; ++step) {
    const double a = 2.5 * M_PI * step / 300;
    l = d.walk(Vec2(r * std::cos(a), r * std::sin(a)), l);
    CHECK(d.lift(l)[2] == Approx(pitch * a).margin(0.01));
  }
  // A global query at the same parameter position cannot know the sheet:
  // both answers are points of the surface, 2 pi * pitch apart in z.
  const double z_global = d.lift(d.locate(Vec2(0.0, r)))[2];
  const bool on_a_sheet =
      std::abs(z_global - pitch * 0.5 * M_PI) < 0.01 || std::abs(z_global - pitch * 2.5 * M_PI) < 0.01;
  CHECK(on_a_sheet);
}
