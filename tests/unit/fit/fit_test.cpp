// Least-squares placement of levels of detail (fit/fit.h): closer to the
// surface both ways than the interpolating mesh, connectivity kept, no
// triangle turned over, nothing moved where nothing is to gain.
#include "scm/fit/fit.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace scm;

namespace {

// grid_mesh(n, n) on the unit square lifted onto the dome z = 0.3 (1 - r^2)
// around its centre: every vertex on the dome, so the coarse version's
// chords cut inside it.
TriangleMesh dome(int n) {
  TriangleMesh m = test::grid_mesh(n, n);
  for (Vec3& p : m.points) {
    const double dx = p[0] - 0.5, dy = p[1] - 0.5;
    p[2] = 0.3 * (1.0 - 2.0 * (dx * dx + dy * dy));
  }
  return m;
}

// No triangle of `after` faces against the same triangle of `before`.
std::size_t turned_triangles(const TriangleMesh& before, const TriangleMesh& after) {
  std::size_t n = 0;
  for (const Triangle& t : before.triangles) {
    const Vec3 a = cross(before.points[t[1]] - before.points[t[0]], before.points[t[2]] - before.points[t[0]]);
    const Vec3 b = cross(after.points[t[1]] - after.points[t[0]], after.points[t[2]] - after.points[t[0]]);
    n += dot(a, b) > 0.0 ? 0 : 1;
  }
  return n;
}

double symmetric_rms(const TriangleMesh& surface, const TriangleMesh& m) {
  DistanceOptions o;
  o.include_vertices = false;
  o.samples = 50000;
  return surface_distance(surface, m, o).rms;
}

}  // namespace

TEST_CASE("Fitting a coarse dome halves its distance to the fine one, connectivity kept", "[fit]") {
  const TriangleMesh fine = dome(48), coarse = dome(6);
  FitStats stats;
  const TriangleMesh fitted = fit_to_surface(coarse, fine, FitOptions{}, &stats);
  REQUIRE(fitted.triangles == coarse.triangles);
  REQUIRE(fitted.points.size() == coarse.points.size());
  CHECK(turned_triangles(coarse, fitted) == 0);
  const double before = symmetric_rms(fine, coarse), after = symmetric_rms(fine, fitted);
  INFO("symmetric RMS " << before << " -> " << after);
  CHECK(after < 0.5 * before);
  // The fit's own figure agrees in direction with the metrics'.
  CHECK(stats.rms_after < stats.rms_before);
  CHECK(stats.iterations == FitOptions{}.iterations);
  // Chords cut inside the dome: the fit lifts the inner vertices off it,
  // outwards (up).
  int lifted = 0;
  for (std::size_t v = 0; v < coarse.points.size(); ++v) lifted += fitted.points[v][2] > coarse.points[v][2] ? 1 : 0;
  CHECK(lifted > static_cast<int>(coarse.points.size()) / 2);
}

TEST_CASE("A mesh that already covers the surface exactly stays where it is", "[fit]") {
  // A coarse planar grid over the same square as a fine one: zero distance
  // both ways, nothing to gain.
  const TriangleMesh fine = test::grid_mesh(30, 30), coarse = test::grid_mesh(5, 5);
  const TriangleMesh fitted = fit_to_surface(coarse, fine);
  double moved = 0.0;
  for (std::size_t v = 0; v < coarse.points.size(); ++v)
    moved = std::max(moved, (fitted.points[v] - coarse.points[v]).norm());
  CHECK(moved < 1e-9);
}

TEST_CASE("Fitting refuses empty meshes and non-finite coordinates", "[fit]") {
  const TriangleMesh fine = dome(8);
  CHECK_THROWS_MATCHES(
      fit_to_surface(TriangleMesh{}, fine), Error,
      Catch::Matchers::Predicate<Error>([](const Error& e) { return e.code() == ErrorCode::InvalidArgument; }));
  CHECK_THROWS_AS(fit_to_surface(fine, TriangleMesh{}), Error);
  TriangleMesh bad = dome(4);
  bad.points[3][1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_MATCHES(fit_to_surface(bad, fine), Error, Catch::Matchers::Predicate<Error>([](const Error& e) {
                         return e.code() == ErrorCode::InvalidGeometry;
                       }));
}

TEST_CASE("Fitted levels of every shared disk are closer to it both ways, no triangle turned", "[fit][corpus]") {
  test::for_each_shared_disk([](const std::string& name, const TriangleMesh& input) {
    RemeshOptions o;
    o.refine.levels = 3;
    const RemeshResult r = remesh(input, o);
    for (int l : {2, 3}) {
      const TriangleMesh level = r.remesh.hierarchy.level_mesh(l);
      const TriangleMesh fitted = fit_to_surface(level, input);
      INFO(name << " level " << l);
      CHECK(fitted.triangles == level.triangles);
      CHECK(turned_triangles(level, fitted) == 0);
      const double before = symmetric_rms(input, level), after = symmetric_rms(input, fitted);
      WARN(name << " level " << l << ": symmetric RMS " << before / bbox_diagonal(input) << " -> "
                << after / bbox_diagonal(input) << " of the diagonal");
      CHECK(after < 0.9 * before);
    }
  });
}
