#include "scm/topology/boundary.h"
#include "scm/core/error.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace scm;

TEST_CASE("boundary_loop: one counter-clockwise loop from the smallest boundary index", "[topology]") {
  const TriangleMesh grid = test::grid_mesh(4, 3);
  const std::vector<int> loop = boundary_loop(grid);
  CHECK(loop.size() == 2u * (4 + 3));
  CHECK(loop.front() == *std::min_element(loop.begin(), loop.end()));
  double area = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3 &a = grid.points[loop[i]], &b = grid.points[loop[(i + 1) % loop.size()]];
    area += 0.5 * (a[0] * b[1] - a[1] * b[0]);
    CHECK((b - a).norm() == Approx(0.25).margin(0.1));  // consecutive: one grid edge apart
  }
  CHECK(area == Approx(1.0));  // the surface lies to the left
}

TEST_CASE("boundary_loop refuses closed surfaces and several loops", "[topology]") {
  TriangleMesh tetra;
  tetra.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tetra.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  CHECK_THROWS_AS(boundary_loop(tetra), Error);
  TriangleMesh two = test::grid_mesh(1, 1);
  const std::size_t n = two.points.size();
  for (std::size_t i = 0; i < n; ++i) two.points.push_back(two.points[i] + Vec3(5, 0, 0));
  two.triangles.push_back({4, 5, 6});
  two.triangles.push_back({4, 6, 7});
  CHECK_THROWS_AS(boundary_loop(two), Error);
}
