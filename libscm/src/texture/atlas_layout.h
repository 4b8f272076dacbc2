// Where each chart's parameter domain goes in the texture: turned to the
// angle at which it fills its box best, its bounding box scaled uniformly
// (aspect kept) and packed into the square with a margin.
// All charts share one texel density per unit of 3D surface (each chart's
// parameter units are first converted to 3D units by sqrt(3D area / domain
// area)), so a chart gets texels in proportion to its surface area, not to
// the arbitrary scale of its parametrization. One chart is centred and as
// large as the margin allows; several are packed on shelves, tallest first,
// at the largest density for which they fit.
#pragma once

#include "scm/core/mesh.h"

#include <vector>

namespace scm::texture {

/// A chart's domain as the layout sees it.
struct ChartBox {
  double angle = 0;                                   ///< the domain is turned by this, counter-clockwise
  double u_min = 0, u_max = 0, v_min = 0, v_max = 0;  ///< bounding box of its turned parameter positions
  double surface_area = 1.0;                          ///< 3D area of its input triangles
  double param_area = 1.0;                            ///< area of its domain
};

/// The affine map of one chart from its domain to texel coordinates (x to
/// the right, y down from the top edge, texel (i, j) covering [i, i+1] x
/// [j, j+1]). v is flipped so that the texture shows the domain upright:
/// the domain's u is the image's right, its v the image's up. A turn is a
/// rotation, never a mirror, so tangent frames stay right-handed.
struct ChartPlacement {
  double cos = 1.0, sin = 0.0;  ///< the turn applied to the domain first
  double scale = 1.0;           ///< texels per domain unit
  double u_min = 0, v_max = 0;  ///< the domain corner that maps to (x0, y0)
  double x0 = 0, y0 = 0;
};

inline Vec2 turn(double cos, double sin, const Vec2& p) {
  return Vec2(cos * p[0] - sin * p[1], sin * p[0] + cos * p[1]);
}
inline Vec2 to_texels(const ChartPlacement& c, const Vec2& uv) {
  const Vec2 r = turn(c.cos, c.sin, uv);
  return Vec2(c.x0 + c.scale * (r[0] - c.u_min), c.y0 + c.scale * (c.v_max - r[1]));
}
inline Vec2 from_texels(const ChartPlacement& c, const Vec2& t) {
  return turn(c.cos, -c.sin, Vec2(c.u_min + (t[0] - c.x0) / c.scale, c.v_max - (t[1] - c.y0) / c.scale));
}

/// The box of `points` (all of a domain's parameter positions) turned by
/// the angle that makes it smallest: the smallest square side for a chart
/// that is alone in the texture (`alone`), else the smallest area. Tried:
/// every edge direction of `outline` (the boundary; a smallest-area box has
/// a side along an edge of the convex hull) and every half degree.
ChartBox best_turned_box(const std::vector<Vec2>& points, const std::vector<Vec2>& outline, bool alone);

/// Lays out the charts in a size x size texture with `margin` texels kept
/// free around every chart's box. Throws Error(InvalidArgument) when the
/// margin leaves no room, or a box is empty or not finite.
std::vector<ChartPlacement> layout_charts(const std::vector<ChartBox>& boxes, int size, double margin);

}  // namespace scm::texture
