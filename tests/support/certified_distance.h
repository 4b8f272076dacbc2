// A certified upper bound of the one-sided Hausdorff distance from one
// triangle mesh to another, independent of libscm's metrics: CGAL's AABB
// tree and point-triangle distance (Debian libcgal-dev), and a branch and
// bound over the triangles of `from`.
//
// For a triangle S of `from` and any triangle r of `to`, the distance to r
// is a convex function of the point, so its largest value over S is at a
// corner of S: max over S of d(p, to) <= min over r of max_i d(s_i, r).
// Trying as r the triangles nearest to S's corners and centroid gives an
// upper bound U(S); the corners' own distances give a lower bound. A
// triangle whose upper bound is above the threshold is split 1-to-4 until
// the bound falls below it, a corner is found above it (a violation), the
// two bounds meet, or the depth runs out.
#pragma once

#include "scm/core/mesh.h"

#include <cstddef>

namespace scm::test {

struct CertifiedDistance {
  double upper = 0.0;  ///< certified: no point of `from` is farther from `to`
  double lower = 0.0;  ///< attained: the farthest point found
  Vec3 farthest;       ///< where `lower` is attained
  std::size_t pieces = 0;  ///< sub-triangles evaluated
};

/// Splits only where the upper bound exceeds `threshold`, so `upper` is
/// sharp near the threshold and loose far below it.
CertifiedDistance certified_hausdorff(const TriangleMesh& from, const TriangleMesh& to, double threshold,
                                      int max_depth = 10);

}  // namespace scm::test
