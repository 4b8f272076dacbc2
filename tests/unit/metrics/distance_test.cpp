// Distances: closed-form point-to-triangle cases in every Voronoi region,
// exact surface figures for shifted grids, the tree against brute force.
#include "scm/metrics/distance.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

using scm::TriangleMesh;
using scm::Vec3;

namespace {

// The right triangle (0,0,0), (1,0,0), (0,1,0) in the plane z = 0.
TriangleMesh unit_triangle() {
  TriangleMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  return m;
}

TriangleMesh translated(TriangleMesh m, const Vec3& offset) {
  for (Vec3& p : m.points) p += offset;
  return m;
}

// Brute-force reference: one single-triangle index per triangle, the
// nearest of them all.
struct BruteForce {
  std::vector<scm::TriangleDistanceIndex> singles;
  explicit BruteForce(const TriangleMesh& mesh) {
    for (const scm::Triangle& t : mesh.triangles) {
      TriangleMesh one;
      one.points = {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]};
      one.triangles = {{0, 1, 2}};
      singles.emplace_back(one);
    }
  }
  double distance(const Vec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const scm::TriangleDistanceIndex& one : singles) best = std::min(best, one.distance(p));
    return best;
  }
};

}  // namespace

TEST_CASE("point-to-triangle distance in each Voronoi region", "[metrics]") {
  const scm::TriangleDistanceIndex index(unit_triangle());
  struct Case {
    const char* region;
    Vec3 p, nearest;
  };
  // Each point sits at z = 2 above (or beside) the region named; the nearest
  // point is worked out by hand.
  const Case cases[] = {
      {"face", Vec3(0.25, 0.25, 2), Vec3(0.25, 0.25, 0)},
      {"face below", Vec3(0.1, 0.2, -3), Vec3(0.1, 0.2, 0)},
      {"corner a", Vec3(-1, -2, 2), Vec3(0, 0, 0)},
      {"corner b", Vec3(3, -1, 2), Vec3(1, 0, 0)},
      {"corner c", Vec3(-1, 4, 2), Vec3(0, 1, 0)},
      {"edge ab", Vec3(0.3, -2, 2), Vec3(0.3, 0, 0)},
      {"edge ac", Vec3(-5, 0.6, 2), Vec3(0, 0.6, 0)},
      // Edge bc is x + y = 1: (1, 1, 2) projects onto (0.5, 0.5, 0).
      {"edge bc", Vec3(1, 1, 2), Vec3(0.5, 0.5, 0)},
      {"on the surface", Vec3(0.2, 0.3, 0), Vec3(0.2, 0.3, 0)},
  };
  for (const Case& c : cases) {
    INFO(c.region);
    int tri = -7;
    Vec3 q;
    const double d = index.distance(c.p, &tri, &q);
    CHECK(tri == 0);
    CHECK(d == Approx((c.p - c.nearest).norm()).margin(1e-15));
    CHECK((q - c.nearest).norm() < 1e-15);
  }
  // The closed forms, spelled out for three of them.
  CHECK(index.distance(Vec3(0.25, 0.25, 2)) == Approx(2.0).epsilon(1e-15));
  CHECK(index.distance(Vec3(-1, -2, 2)) == Approx(3.0).epsilon(1e-15));  // sqrt(1 + 4 + 4)
  CHECK(index.distance(Vec3(1, 1, 2)) == Approx(std::sqrt(0.5 + 4.0)).epsilon(1e-15));
}

TEST_CASE("degenerate triangles are measured as segments, without NaN", "[metrics]") {
  TriangleMesh m;
  // A collinear triangle along the x axis from 0 to 2, and a point triangle.
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(5, 5, 5)};
  m.triangles = {{0, 1, 2}, {3, 3, 3}};
  const scm::TriangleDistanceIndex index(m);
  int tri = -1;
  CHECK(index.distance(Vec3(1.5, -3, -4), &tri) == Approx(5.0));
  CHECK(tri == 0);
  CHECK(index.distance(Vec3(-3, 0, 4)) == Approx(5.0));
  CHECK(index.distance(Vec3(5, 5, 6), &tri) == Approx(1.0));
  CHECK(tri == 1);
  // Two coincident corners: the segment from (0,0,0) to (0,2,0).
  TriangleMesh pinched;
  pinched.points = {Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 2, 0)};
  pinched.triangles = {{0, 1, 2}};
  CHECK(scm::TriangleDistanceIndex(pinched).distance(Vec3(1, 1, 0)) == Approx(1.0));

  // Whole surfaces with zero area: no random samples, only vertices, no NaN.
  const scm::OneSidedDistance d = scm::one_sided_distance(m, unit_triangle());
  CHECK(d.n_samples == 4);
  CHECK(std::isfinite(d.mean));
  CHECK(std::isfinite(d.rms));
}

TEST_CASE("the AABB tree agrees with brute force on a random soup", "[metrics]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), small(-0.2, 0.2);
  TriangleMesh soup;
  for (int f = 0; f < 500; ++f) {
    const Vec3 centre(coord(rng), coord(rng), coord(rng));
    for (int k = 0; k < 3; ++k) soup.points.push_back(centre + Vec3(small(rng), small(rng), small(rng)));
    soup.triangles.push_back({3 * f, 3 * f + 1, 3 * f + 2});
  }
  // A few degenerate ones in the mix.
  soup.points.push_back(Vec3(0, 0, 0));
  soup.points.push_back(Vec3(0.5, 0.5, 0.5));
  soup.triangles.push_back({1500, 1501, 1501});
  soup.triangles.push_back({1500, 1500, 1500});

  const scm::TriangleDistanceIndex index(soup);
  const BruteForce brute_force(soup);
  std::uniform_real_distribution<double> query(-1.5, 1.5);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(query(rng), query(rng), query(rng));
    int tri = -1;
    Vec3 q;
    const double d = index.distance(p, &tri, &q);
    REQUIRE(d == brute_force.distance(p));  // same arithmetic, so exactly
    REQUIRE(tri >= 0);
    REQUIRE((p - q).norm() == Approx(d).margin(1e-14));
  }
}

TEST_CASE("an empty index answers infinity", "[metrics]") {
  const scm::TriangleDistanceIndex index{TriangleMesh{}};
  int tri = 5;
  CHECK(std::isinf(index.distance(Vec3(0, 0, 0), &tri)));
  CHECK(tri == -1);
  CHECK_THROWS_AS(scm::one_sided_distance(unit_triangle(), TriangleMesh{}), scm::Error);
}

TEST_CASE("parallel grids at offset h are exactly h apart", "[metrics]") {
  const double h = 0.1;
  const TriangleMesh a = scm::test::grid_mesh(10, 7, 2.0, 1.5);
  const TriangleMesh b = translated(a, Vec3(0, 0, h));
  scm::DistanceOptions options;
  options.samples = 20000;
  const scm::SurfaceDistance d = scm::surface_distance(a, b, options);
  for (const scm::OneSidedDistance& one : {d.a_to_b, d.b_to_a}) {
    CHECK(one.max == Approx(h).margin(1e-12));
    CHECK(one.mean == Approx(h).margin(1e-12));
    CHECK(one.rms == Approx(h).margin(1e-12));
  }
  CHECK(d.hausdorff == Approx(h).margin(1e-12));
  CHECK(d.mean == Approx(h).margin(1e-12));
  CHECK(d.rms == Approx(h).margin(1e-12));
  CHECK(d.diagonal == Approx(2.5));  // sqrt(2^2 + 1.5^2)
}

TEST_CASE("a grid is at distance 0 from itself", "[metrics]") {
  const TriangleMesh a = scm::test::grid_mesh(16, 16);
  scm::DistanceOptions options;
  options.samples = 10000;
  const scm::SurfaceDistance d = scm::surface_distance(a, a, options);
  CHECK(d.hausdorff == 0.0);
  CHECK(d.mean == 0.0);
  CHECK(d.rms == 0.0);
  CHECK(scm::max_vertex_distance(a, a) == 0.0);
}

TEST_CASE("one lifted vertex shows in one direction only", "[metrics]") {
  // Lifting an interior vertex of a planar grid by d makes a tent: its apex
  // is d from the flat grid, while every point of the flat grid is within
  // less than d of the tent.
  const double lift = 0.3;
  const TriangleMesh flat = scm::test::grid_mesh(8, 8);
  TriangleMesh tent = flat;
  const int apex = 4 * 9 + 4;  // vertex (4, 4) of the 9 x 9 grid points
  tent.points[apex][2] += lift;

  scm::DistanceOptions options;
  options.samples = 5000;
  const scm::OneSidedDistance up = scm::one_sided_distance(tent, flat, options);
  const scm::OneSidedDistance down = scm::one_sided_distance(flat, tent, options);
  CHECK(up.max == lift);  // measured at the apex itself: exact
  CHECK(down.max < lift);
  CHECK(down.max > 0.0);
  CHECK(scm::max_vertex_distance(tent, flat) == lift);
  CHECK(scm::max_vertex_distance(flat, tent) < lift);

  const scm::SurfaceDistance both = scm::surface_distance(flat, tent, options);
  CHECK(both.hausdorff == lift);
  CHECK(both.b_to_a.max == lift);
  CHECK(both.a_to_b.max == down.max);
}

TEST_CASE("a DistanceReference gives exactly what surface_distance gives, comparison after comparison", "[metrics]") {
  const TriangleMesh flat = scm::test::grid_mesh(8, 8);
  scm::DistanceOptions options;
  options.samples = 3000;
  const scm::DistanceReference reference(flat, options);
  CHECK(reference.diagonal() == scm::bbox_diagonal(flat));
  for (double lift : {0.3, 0.05, 0.0}) {
    TriangleMesh tent = flat;
    tent.points[4 * 9 + 4][2] += lift;
    const scm::SurfaceDistance once = scm::surface_distance(flat, tent, options);
    const scm::SurfaceDistance reused = reference.compare(tent);
    CHECK(reused.hausdorff == once.hausdorff);
    CHECK(reused.mean == once.mean);
    CHECK(reused.rms == once.rms);
    CHECK(reused.a_to_b.max == once.a_to_b.max);
    CHECK(reused.b_to_a.n_samples == once.b_to_a.n_samples);
    CHECK(reference.max_vertex_distance(tent) == scm::max_vertex_distance(tent, flat));
    CHECK(reference.max_vertex_distance(tent) == lift);
  }
  CHECK_THROWS_AS(scm::DistanceReference(TriangleMesh{}), scm::Error);
}

TEST_CASE("sample counts are as requested", "[metrics]") {
  const TriangleMesh a = scm::test::grid_mesh(5, 3);  // 24 vertices
  const TriangleMesh b = translated(a, Vec3(0, 0, 1));
  scm::DistanceOptions options;
  options.samples = 1234;
  CHECK(scm::one_sided_distance(a, b, options).n_samples == 1234 + 24);
  options.include_vertices = false;
  CHECK(scm::one_sided_distance(a, b, options).n_samples == 1234);
  options.samples = 0;
  const scm::OneSidedDistance none = scm::one_sided_distance(a, b, options);
  CHECK(none.n_samples == 0);
  CHECK(none.max == 0.0);

  // Unused points are no part of the surface: neither sampled nor counted.
  TriangleMesh with_stray = a;
  with_stray.points.push_back(Vec3(100, 100, 100));
  options.samples = 10;
  options.include_vertices = true;
  const scm::OneSidedDistance d = scm::one_sided_distance(with_stray, b, options);
  CHECK(d.n_samples == 10 + 24);
  CHECK(d.max == Approx(1.0));
}

TEST_CASE("the same seed gives identical figures, another seed other samples", "[metrics]") {
  TriangleMesh a = scm::test::grid_mesh(12, 9);
  TriangleMesh b = scm::test::grid_mesh(7, 5);
  for (std::size_t i = 0; i < b.points.size(); ++i) b.points[i][2] = 0.05 * std::sin(3.0 * i);
  scm::DistanceOptions options;
  options.samples = 3000;
  options.seed = 77;
  const scm::SurfaceDistance d1 = scm::surface_distance(a, b, options);
  const scm::SurfaceDistance d2 = scm::surface_distance(a, b, options);
  CHECK(d1.hausdorff == d2.hausdorff);
  CHECK(d1.mean == d2.mean);
  CHECK(d1.rms == d2.rms);
  CHECK(d1.a_to_b.mean == d2.a_to_b.mean);
  CHECK(d1.b_to_a.rms == d2.b_to_a.rms);
  options.seed = 78;
  const scm::SurfaceDistance d3 = scm::surface_distance(a, b, options);
  CHECK(d3.mean != d1.mean);
  CHECK(d3.mean == Approx(d1.mean).epsilon(0.05));  // same surfaces, other samples
}

TEST_CASE("bad meshes are typed errors", "[metrics]") {
  TriangleMesh bad_index = unit_triangle();
  bad_index.triangles.push_back({0, 1, 3});
  CHECK_THROWS_AS(scm::TriangleDistanceIndex(bad_index), scm::Error);
  TriangleMesh nan_point = unit_triangle();
  nan_point.points[1][0] = std::numeric_limits<double>::quiet_NaN();
  try {
    scm::surface_distance(unit_triangle(), nan_point);
    FAIL("expected an error");
  } catch (const scm::Error& e) {
    CHECK(e.code() == scm::ErrorCode::InvalidGeometry);
  }
  CHECK(scm::bbox_diagonal(TriangleMesh{}) == 0.0);
}

namespace {

TriangleMesh read_triangles(const std::string& path) {
  const scm::RawMesh raw = scm::read_raw_mesh(path);
  TriangleMesh m;
  m.points = raw.points;
  std::size_t non_triangles = 0;
  for (const std::vector<int>& f : raw.faces) {
    if (f.size() == 3) m.triangles.push_back({f[0], f[1], f[2]});
    else ++non_triangles;
  }
  REQUIRE(non_triangles == 0);
  return m;
}

}  // namespace

TEST_CASE("distance invariants across the shared disk meshes", "[metrics][corpus]") {
  // A surface and its translate by t: every point p of one has p + t on the
  // other, so no figure exceeds |t|; a surface and itself: 0 up to rounding.
  for (const std::string& relative : scm::test::shared_disk_meshes()) {
    const auto path = scm::test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    INFO(relative);
    const TriangleMesh a = read_triangles(*path);
    const double diagonal = scm::bbox_diagonal(a);
    const double shift = 1e-3 * diagonal;
    scm::DistanceOptions options;
    options.samples = 20000;

    const scm::SurfaceDistance self = scm::surface_distance(a, a, options);
    CHECK(self.hausdorff <= 1e-12 * diagonal);
    const scm::SurfaceDistance moved = scm::surface_distance(a, translated(a, Vec3(0, 0, shift)), options);
    CHECK(moved.hausdorff <= shift * (1 + 1e-9));
    CHECK(moved.mean > 0.0);
    CHECK(moved.rms >= moved.mean);
    CHECK(moved.diagonal == diagonal);
    CHECK(moved.a_to_b.n_samples == options.samples + a.points.size());
  }
}

TEST_CASE("the AABB tree agrees with brute force on a real mesh", "[metrics][corpus]") {
  const std::string relative = "disk/hand_lowres.obj";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  const TriangleMesh mesh = read_triangles(*path);
  const scm::TriangleDistanceIndex index(mesh);
  const BruteForce brute_force(mesh);
  const double diagonal = scm::bbox_diagonal(mesh);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> vertex(0, mesh.points.size() - 1);
  std::normal_distribution<double> offset(0.0, 0.02 * diagonal);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = mesh.points[vertex(rng)] + Vec3(offset(rng), offset(rng), offset(rng));
    REQUIRE(index.distance(p) == brute_force.distance(p));
  }
}
