#include "support/certified_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <list>
#include <vector>

namespace scm::test {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using CgalTriangle = Kernel::Triangle_3;
using Iterator = std::vector<CgalTriangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point point(const Vec3& v) { return {v[0], v[1], v[2]}; }

struct Piece {
  std::array<Vec3, 3> corner;
  int depth = 0;
};

}  // namespace

CertifiedDistance certified_hausdorff(const TriangleMesh& from, const TriangleMesh& to, double threshold,
                                      int max_depth) {
  std::vector<CgalTriangle> triangles;
  triangles.reserve(to.triangles.size());
  for (const Triangle& t : to.triangles)
    triangles.emplace_back(point(to.points[t[0]]), point(to.points[t[1]]), point(to.points[t[2]]));
  CertifiedDistance result;
  if (triangles.empty()) {
    result.upper = result.lower = from.triangles.empty() ? 0.0 : std::numeric_limits<double>::infinity();
    return result;
  }
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();

  std::vector<Piece> stack;
  for (const Triangle& t : from.triangles) {
    stack.push_back({{from.points[t[0]], from.points[t[1]], from.points[t[2]]}, 0});
    while (!stack.empty()) {
      const Piece s = stack.back();
      stack.pop_back();
      ++result.pieces;
      // Candidates: the triangles of `to` nearest to the corners and the centroid.
      std::array<Iterator, 4> candidate;
      double corner_lower = 0.0;
      for (int k = 0; k < 4; ++k) {
        const Vec3 q = k < 3 ? s.corner[k] : (s.corner[0] + s.corner[1] + s.corner[2]) / 3.0;
        const auto nearest = tree.closest_point_and_primitive(point(q));
        candidate[k] = nearest.second;
        if (k < 3) {
          const double d = std::sqrt(CGAL::squared_distance(point(q), nearest.first));
          if (d > result.lower) result.lower = d, result.farthest = q;
          corner_lower = std::max(corner_lower, d);
        }
      }
      double upper = std::numeric_limits<double>::infinity();
      for (const Iterator& r : candidate) {
        double worst = 0.0;
        for (const Vec3& c : s.corner) worst = std::max(worst, std::sqrt(CGAL::squared_distance(point(c), *r)));
        upper = std::min(upper, worst);
      }
      const bool settled = upper <= threshold || corner_lower > threshold || s.depth >= max_depth ||
                           upper - corner_lower <= 1e-9 * threshold;
      if (settled) {
        result.upper = std::max(result.upper, upper);
        continue;
      }
      const Vec3 ab = (s.corner[0] + s.corner[1]) * 0.5, bc = (s.corner[1] + s.corner[2]) * 0.5,
                 ca = (s.corner[2] + s.corner[0]) * 0.5;
      const int d = s.depth + 1;
      stack.push_back({{s.corner[0], ab, ca}, d});
      stack.push_back({{ab, s.corner[1], bc}, d});
      stack.push_back({{ca, bc, s.corner[2]}, d});
      stack.push_back({{ab, bc, ca}, d});
    }
  }
  return result;
}

}  // namespace scm::test
