// Planar polygon predicates and ear clipping: the 2D geometry the base mesh
// (paper, Sec. 5.1) needs in the parameter domain. A polygon is a closed
// vertex loop, edge i running from poly[i] to poly[(i + 1) % n].
#pragma once

#include "scm/core/mesh.h"

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

namespace scm {

/// Twice the signed area of the triangle (a, b, c): > 0 when counter-clockwise.
/// Inline: the base mesh's sample binning calls it millions of times.
inline double orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/// Signed area of a polygon (> 0 when counter-clockwise).
double polygon_signed_area(const std::vector<Vec2>& poly);

/// Distance from p to the closed segment [a, b].
double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b);

/// Distance between the closed segments [a, b] and [c, d] (0 if they cross).
double segment_segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// Pairs (i, j), i < j, of polygon edges that violate simplicity: edges that
/// are not adjacent and come closer than `tolerance`, or adjacent edges that
/// fold back onto each other (the far end of one within `tolerance` of the
/// other). At most `max_pairs` pairs are returned. A polygon with fewer than
/// three vertices or a zero-length edge is reported as the pair (0, 0).
/// Sweeps the edges sorted by x, so it is fast when few edges overlap.
std::vector<std::pair<int, int>> polygon_self_intersections(const std::vector<Vec2>& poly, double tolerance = 0.0,
                                                            std::size_t max_pairs = 1 << 20);

/// Point in polygon by the crossing number (points on an edge may go either way).
bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& p);

/// Distance from p to the nearest polygon edge.
double distance_to_polygon(const std::vector<Vec2>& poly, const Vec2& p);

/// Triangulates a simple counter-clockwise polygon without new vertices by ear
/// clipping; the triangles index into `poly` and are counter-clockwise. Among
/// the current ears the one with the largest `ear_quality(prev, tip, next)` is
/// clipped first (default: the smallest angle of the ear in the plane), so the
/// result is a greedy max-min-angle triangulation. An ear must have a signed
/// area above `min_area2` (twice the area) and contain no other vertex in its
/// closed triangle. Throws Error(NumericalFailure) when no ear is left, which
/// only happens when the polygon is not simple or is numerically degenerate.
std::vector<Triangle> ear_clip(const std::vector<Vec2>& poly,
                               const std::function<double(int, int, int)>& ear_quality = {}, double min_area2 = 0.0);

}  // namespace scm
