// Conservative rasterization of a triangle onto texels: every texel whose
// square, grown by `margin` texels on each side, overlaps the triangle.
// With margin 1 these are all the texels a bilinear lookup anywhere inside
// the triangle reads (texel centres within one texel of the lookup point).
#pragma once

#include "scm/core/mesh.h"

#include <algorithm>
#include <cmath>

namespace scm::texture {

/// Calls visit(x, y) for each covered texel (x, y) of a size x size image.
/// a, b, c are in texel coordinates (texel (x, y) covers [x, x+1] x [y, y+1]).
/// Degenerate (zero-area) triangles cover nothing.
template <typename Visit>
void rasterize_conservative(Vec2 a, Vec2 b, Vec2 c, double margin, int size, Visit&& visit) {
  double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  if (!(std::abs(area2) > 1e-12)) return;
  if (area2 < 0) std::swap(b, c);  // counter-clockwise in (x, y)
  const Vec2 v[3] = {a, b, c};
  // Edge i from v[i] to v[i+1]: inside where n . (p - v[i]) >= 0; the grown
  // square at centre p overlaps the half-plane where that is >= -(h |nx| + h |ny|).
  const double h = 0.5 + margin;
  double nx[3], ny[3], off[3];
  for (int i = 0; i < 3; ++i) {
    const Vec2& p = v[i];
    const Vec2& q = v[(i + 1) % 3];
    nx[i] = -(q[1] - p[1]);
    ny[i] = q[0] - p[0];
    off[i] = h * (std::abs(nx[i]) + std::abs(ny[i])) - (nx[i] * p[0] + ny[i] * p[1]);
  }
  const double lo_x = std::min({a[0], b[0], c[0]}) - h, hi_x = std::max({a[0], b[0], c[0]}) + h;
  const double lo_y = std::min({a[1], b[1], c[1]}) - h, hi_y = std::max({a[1], b[1], c[1]}) + h;
  const int x0 = std::max(0, static_cast<int>(std::floor(lo_x - 0.5))),
            x1 = std::min(size - 1, static_cast<int>(std::ceil(hi_x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo_y - 0.5))),
            y1 = std::min(size - 1, static_cast<int>(std::ceil(hi_y)));
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      bool in = true;
      for (int i = 0; i < 3 && in; ++i) in = nx[i] * px + ny[i] * py + off[i] >= 0.0;
      if (in) visit(x, y);
    }
  }
}

}  // namespace scm::texture
