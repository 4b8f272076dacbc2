// The certified Hausdorff bound of the tests (support/certified_distance.h)
// on cases whose answer is known, and against dense sampling.
#include <catch2/catch.hpp>

#include "scm/metrics/distance.h"
#include "support/certified_distance.h"

#include <algorithm>
#include <cmath>

using scm::TriangleMesh;
using scm::Vec3;

namespace {

// The square [0, 1]^2 at height z, split into n x n x 2 triangles, with the
// height bumped by f.
template <class F>
TriangleMesh grid(int n, F height) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      m.points.push_back(Vec3(x, y, height(x, y)));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  return m;
}

}  // namespace

TEST_CASE("certified Hausdorff: two parallel squares are their offset apart", "[support]") {
  const TriangleMesh a = grid(3, [](double, double) { return 0.0; });
  const TriangleMesh b = grid(5, [](double, double) { return 0.1; });
  // A threshold below the distance: a corner beyond it is found at once.
  const scm::test::CertifiedDistance below = scm::test::certified_hausdorff(a, b, 0.05);
  CHECK(below.lower == Approx(0.1).epsilon(1e-12));
  CHECK(below.upper >= below.lower);
  // Above it: certified within the threshold, and never below the truth.
  for (double threshold : {0.1001, 0.2}) {
    const scm::test::CertifiedDistance d = scm::test::certified_hausdorff(a, b, threshold);
    CHECK(d.lower == Approx(0.1).epsilon(1e-12));
    CHECK(d.upper >= 0.1 * (1 - 1e-12));
    CHECK(d.upper <= threshold);
  }
}

TEST_CASE("certified Hausdorff: a square against one small triangle is its farthest corner's distance",
          "[support]") {
  const TriangleMesh square = grid(1, [](double, double) { return 0.0; });
  TriangleMesh corner;
  corner.points = {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0)};
  corner.triangles = {{0, 1, 2}};
  // The farthest point of the square from that triangle is (1, 1): its
  // distance to the hypotenuse from (0.1, 0) to (0, 0.1).
  const double exact = std::hypot(1.0 - 0.05, 1.0 - 0.05);
  const scm::test::CertifiedDistance below = scm::test::certified_hausdorff(square, corner, exact * 0.99);
  CHECK(below.lower == Approx(exact).epsilon(1e-12));  // a violation is found, at the corner
  const scm::test::CertifiedDistance above = scm::test::certified_hausdorff(square, corner, exact * 1.01);
  CHECK(above.upper >= exact * (1 - 1e-12));
  CHECK(above.upper <= exact * 1.01);
}

TEST_CASE("certified Hausdorff: the bound holds against dense samples of a curved surface", "[support]") {
  // A coarse flat square against a fine bumped one: the farthest points lie
  // inside triangles, where no vertex of either mesh is.
  const TriangleMesh flat = grid(2, [](double, double) { return 0.0; });
  const TriangleMesh bumped = grid(40, [](double x, double y) { return 0.05 * std::sin(7 * x) * std::cos(5 * y); });
  const double sampled = scm::one_sided_distance(flat, bumped, scm::DistanceOptions{200000, 3, true}).max;
  for (double threshold : {sampled * 0.5, sampled, sampled * 1.5}) {
    const scm::test::CertifiedDistance d = scm::test::certified_hausdorff(flat, bumped, threshold);
    CHECK(d.upper >= sampled * (1 - 1e-12));
    CHECK(d.lower <= d.upper);
    if (threshold > sampled * 1.2) CHECK(d.upper <= threshold);  // certified within a generous threshold
  }
}
