// Triangle quality: hand-checked single triangles, exact valence histograms
// of the test grid and of small closed and open shapes.
#include "scm/metrics/quality.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using scm::TriangleMesh;
using scm::Vec3;

namespace {

TriangleMesh single(const Vec3& a, const Vec3& b, const Vec3& c) {
  TriangleMesh m;
  m.points = {a, b, c};
  m.triangles = {{0, 1, 2}};
  return m;
}

}  // namespace

TEST_CASE("an equilateral triangle has 60 degrees and aspect ratio 1", "[metrics]") {
  const scm::TriangleQuality q =
      scm::triangle_quality(single(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, std::sqrt(3.0), 0)));
  CHECK(q.n_triangles == 1);
  CHECK(q.min_angle_deg == Approx(60.0).epsilon(1e-13));
  CHECK(q.max_angle_deg == Approx(60.0).epsilon(1e-13));
  CHECK(q.min_angle_p05_deg == Approx(60.0).epsilon(1e-13));
  CHECK(q.min_angle_mean_deg == Approx(60.0).epsilon(1e-13));
  CHECK(q.aspect_ratio_mean == Approx(1.0).epsilon(1e-13));
  CHECK(q.aspect_ratio_max == Approx(1.0).epsilon(1e-13));
  CHECK(q.area_mean == Approx(std::sqrt(3.0)).epsilon(1e-13));
  CHECK(q.area_std == 0.0);
  CHECK(q.area_cv == 0.0);
  // Three corners, each on two boundary edges.
  CHECK(q.interior_valence.empty());
  CHECK(q.boundary_valence == std::map<int, std::size_t>{{2, 3}});
}

TEST_CASE("a right isosceles triangle has 45 and 90 degrees", "[metrics]") {
  const scm::TriangleQuality q = scm::triangle_quality(single(Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)));
  CHECK(q.min_angle_deg == Approx(45.0).epsilon(1e-13));
  CHECK(q.max_angle_deg == Approx(90.0).epsilon(1e-13));
  // Legs 1, hypotenuse sqrt 2, area 1/2: inradius = 2A / perimeter =
  // 1 / (2 + sqrt 2), so sqrt 2 / (2 sqrt 3 r) = (1 + sqrt 2) / sqrt 3.
  CHECK(q.aspect_ratio_max == Approx((1.0 + std::sqrt(2.0)) / std::sqrt(3.0)).epsilon(1e-13));
  CHECK(q.area_mean == Approx(0.5).epsilon(1e-15));
}

TEST_CASE("grid_mesh valence histogram is exact", "[metrics]") {
  // grid_mesh splits every quad along the diagonal (i,j)-(i+1,j+1): interior
  // vertices have 4 axis neighbours and 2 diagonal ones; on the boundary the
  // corners (0,0) and (nx,ny) have 3, the other two corners 2, and every
  // other boundary vertex 4.
  const int nx = 6, ny = 4;
  const scm::TriangleQuality q = scm::triangle_quality(scm::test::grid_mesh(nx, ny));
  CHECK(q.n_triangles == 2 * nx * ny);
  CHECK(q.interior_valence == std::map<int, std::size_t>{{6, (nx - 1) * (ny - 1)}});
  CHECK(q.boundary_valence == std::map<int, std::size_t>{{2, 2}, {3, 2}, {4, 2 * (nx - 1) + 2 * (ny - 1)}});
}

TEST_CASE("a uniform grid has area cv 0 and right isosceles triangles", "[metrics]") {
  // Spacing a power of two: coordinates, and hence areas, are exact.
  const scm::TriangleQuality exact = scm::triangle_quality(scm::test::grid_mesh(8, 4, 1.0, 0.5));
  CHECK(exact.area_cv == 0.0);
  CHECK(exact.area_std == 0.0);
  CHECK(exact.area_mean == 1.0 / 128.0);
  CHECK(exact.min_angle_deg == Approx(45.0).epsilon(1e-13));
  CHECK(exact.min_angle_p05_deg == Approx(45.0).epsilon(1e-13));
  CHECK(exact.max_angle_deg == Approx(90.0).epsilon(1e-13));

  // Any other spacing: equal up to rounding.
  const scm::TriangleQuality rounded = scm::triangle_quality(scm::test::grid_mesh(10, 7, 1.0, 0.7));
  CHECK(rounded.area_cv < 1e-12);
}

TEST_CASE("the 5th percentile interpolates between order statistics", "[metrics]") {
  // 21 isosceles triangles with apex angles 10, 12, ..., 50 degrees (their
  // smallest angle): rank 0.05 * 20 = 1 is the second smallest, 12.
  TriangleMesh m;
  for (int i = 0; i < 21; ++i) {
    const double apex = (10.0 + 2.0 * i) * M_PI / 180.0;
    const double height = 0.5 / std::tan(apex / 2.0);
    const int base = static_cast<int>(m.points.size());
    m.points.push_back(Vec3(10.0 * i, 0, 0));
    m.points.push_back(Vec3(10.0 * i + 1.0, 0, 0));
    m.points.push_back(Vec3(10.0 * i + 0.5, height, 0));
    m.triangles.push_back({base, base + 1, base + 2});
  }
  const scm::TriangleQuality q = scm::triangle_quality(m);
  CHECK(q.min_angle_deg == Approx(10.0).epsilon(1e-12));
  CHECK(q.min_angle_p05_deg == Approx(12.0).epsilon(1e-12));
  CHECK(q.min_angle_mean_deg == Approx(30.0).epsilon(1e-12));
  CHECK(q.max_angle_deg == Approx(85.0).epsilon(1e-12));  // base angles of the 10-degree one
}

TEST_CASE("degenerate triangles count with angle 0 and clamped aspect", "[metrics]") {
  TriangleMesh m = single(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0));
  m.points.push_back(Vec3(3, 3, 3));
  m.triangles.push_back({3, 3, 3});
  const scm::TriangleQuality q = scm::triangle_quality(m);
  CHECK(q.min_angle_deg == 0.0);
  CHECK(q.max_angle_deg == 180.0);
  CHECK(q.aspect_ratio_max == 1e12);
  CHECK(q.area_mean == 0.0);
  CHECK(q.area_cv == 0.0);
  CHECK(std::isfinite(q.aspect_ratio_mean));
}

TEST_CASE("valence on closed and two-triangle meshes", "[metrics]") {
  // A tetrahedron is closed: four interior vertices of valence 3.
  TriangleMesh tet;
  tet.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const scm::TriangleQuality closed = scm::triangle_quality(tet);
  CHECK(closed.interior_valence == std::map<int, std::size_t>{{3, 4}});
  CHECK(closed.boundary_valence.empty());

  // Two triangles sharing edge 1-2: every vertex is on a boundary edge; the
  // shared edge's ends have 3 neighbours, the others 2. A stray point counts
  // nowhere.
  TriangleMesh quad;
  quad.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(9, 9, 9)};
  quad.triangles = {{0, 1, 2}, {1, 3, 2}};
  const scm::TriangleQuality open = scm::triangle_quality(quad);
  CHECK(open.interior_valence.empty());
  CHECK(open.boundary_valence == std::map<int, std::size_t>{{2, 2}, {3, 2}});
}

TEST_CASE("quality of an empty mesh and of bad indices", "[metrics]") {
  const scm::TriangleQuality q = scm::triangle_quality(TriangleMesh{});
  CHECK(q.n_triangles == 0);
  CHECK(q.min_angle_deg == 0.0);
  CHECK(q.interior_valence.empty());
  TriangleMesh bad = single(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
  bad.triangles.push_back({0, 1, -1});
  CHECK_THROWS_AS(scm::triangle_quality(bad), scm::Error);
}

TEST_CASE("quality invariants across the shared disk meshes", "[metrics][corpus]") {
  for (const std::string& relative : scm::test::shared_disk_meshes()) {
    const auto path = scm::test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    INFO(relative);
    const scm::RawMesh raw = scm::read_raw_mesh(*path);
    TriangleMesh m;
    m.points = raw.points;
    for (const std::vector<int>& f : raw.faces)
      if (f.size() == 3) m.triangles.push_back({f[0], f[1], f[2]});
    REQUIRE(m.triangles.size() == raw.faces.size());

    const scm::TriangleQuality q = scm::triangle_quality(m);
    CHECK(q.n_triangles == m.triangles.size());
    CHECK(0.0 <= q.min_angle_deg);
    CHECK(q.min_angle_deg <= q.min_angle_p05_deg);
    CHECK(q.min_angle_p05_deg <= 60.0);
    CHECK(q.min_angle_mean_deg <= 60.0);
    CHECK(q.max_angle_deg >= 60.0);
    CHECK(q.max_angle_deg <= 180.0);
    CHECK(q.aspect_ratio_mean >= 1.0);
    CHECK(q.aspect_ratio_max >= q.aspect_ratio_mean);
    CHECK(q.area_mean > 0.0);
    // Every vertex in one histogram; each edge counted from both ends; a
    // disk has a boundary.
    std::size_t vertices = 0, valence_sum = 0;
    for (const auto* h : {&q.interior_valence, &q.boundary_valence})
      for (const auto& [valence, count] : *h) {
        vertices += count;
        valence_sum += static_cast<std::size_t>(valence) * count;
      }
    CHECK(vertices == m.points.size());  // the corpus has no unused points
    CHECK(valence_sum % 2 == 0);
    CHECK(!q.boundary_valence.empty());
  }
}

TEST_CASE("tiny_square of the project corpus: union-jack valences", "[metrics]") {
  // 4 x 4 squares with diagonals alternating by parity: an interior vertex
  // has either all four diagonals (valence 8) or none (4); on the 3 x 3
  // interior grid those alternate too, 5 of one kind and 4 of the other.
  const scm::RawMesh raw = scm::read_raw_mesh(scm::test::project_corpus_file("tiny_square.obj"));
  TriangleMesh m;
  m.points = raw.points;
  for (const std::vector<int>& f : raw.faces) m.triangles.push_back({f[0], f[1], f[2]});
  const scm::TriangleQuality q = scm::triangle_quality(m);
  REQUIRE(q.interior_valence.size() == 2);
  const std::size_t n4 = q.interior_valence.at(4), n8 = q.interior_valence.at(8);
  CHECK(n4 + n8 == 9);
  CHECK((n4 == 4 || n4 == 5));
  CHECK(q.area_cv == 0.0);  // exact quarter coordinates
  CHECK(q.min_angle_deg == Approx(45.0).epsilon(1e-13));
}

TEST_CASE("count_folds: a triangle turned over in its domain, one without area, the rest fine", "[metrics]") {
  // Four triangles of a remesh level in 3D, and where their corners lie in
  // the parameter domain: the second runs clockwise there (a fold; in 3D
  // it looks as fine as the first), the third has its corners on a line in
  // 3D.
  TriangleMesh level;
  level.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5, 0.5, 0)};
  level.triangles = {{0, 1, 2}, {0, 3, 2}, {0, 4, 2}, {0, 2, 3}};
  const scm::Vec2 uv[5] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.4, 0.6}};
  const scm::FoldCount f = scm::count_folds(level, [&](std::size_t t, int k) { return uv[level.triangles[t][k]]; });
  CHECK(f.turned_over == 1);
  CHECK(f.zero_area == 1);
  CHECK(f.total() == 2);
}
