// Small geometric and combinatorial helpers every stage needs.
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace scm {

/// z of the 2D cross product: > 0 when b is counter-clockwise of a.
inline double cross2(const Vec2& a, const Vec2& b) { return a[0] * b[1] - a[1] * b[0]; }

/// Twice the signed area of the planar triangle (a, b, c): > 0 when counter-clockwise.
inline double signed_area2(const Vec2& a, const Vec2& b, const Vec2& c) { return cross2(b - a, c - a); }

/// A hash key for the directed edge a -> b (vertex indices are non-negative ints).
inline std::uint64_t directed_edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

/// A hash key for the undirected edge {a, b}.
inline std::uint64_t undirected_edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return directed_edge_key(a, b);
}

/// The axis-aligned box of `points`: {minimum, maximum}; both 0 when empty.
inline std::array<Vec3, 2> bounding_box(const std::vector<Vec3>& points) {
  Vec3 lo = points.empty() ? Vec3(0, 0, 0) : points[0], hi = lo;
  for (const Vec3& p : points) lo.minimize(p), hi.maximize(p);
  return {lo, hi};
}

}  // namespace scm
