#include "core/triangle_grid.h"

#include <cmath>
#include <cstddef>

namespace scm {

namespace {

bool finite(const Vec2& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

}  // namespace

TriangleGrid2D::TriangleGrid2D(const std::vector<Vec2>& points, const std::vector<Triangle>& triangles,
                               double triangles_per_cell) {
  std::vector<char> usable(triangles.size(), 0);
  bool first = true;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    if (!finite(points[tri[0]]) || !finite(points[tri[1]]) || !finite(points[tri[2]])) continue;
    usable[t] = 1;
    for (int v : tri) {
      if (first) min_ = max_ = points[v], first = false;
      min_.minimize(points[v]);
      max_.maximize(points[v]);
    }
  }
  if (first) return;  // no usable triangle: an empty grid
  const Vec2 ext = max_ - min_;
  const double area = std::max(ext[0] * ext[1], 1e-300);
  cell_ = std::sqrt(triangles_per_cell * area / static_cast<double>(std::max<std::size_t>(triangles.size(), 1)));
  if (!(cell_ > 0.0)) cell_ = 1.0;
  nx_ = std::clamp(static_cast<int>(ext[0] / cell_) + 1, 1, 4096);
  ny_ = std::clamp(static_cast<int>(ext[1] / cell_) + 1, 1, 4096);
  cell_ = std::max(ext[0] / nx_, ext[1] / ny_) * (1.0 + 1e-12);
  if (!(cell_ > 0.0)) cell_ = 1.0;

  auto for_each_cell = [&](std::size_t t, auto&& fn) {
    const Triangle& tri = triangles[t];
    Vec2 lo = points[tri[0]], hi = points[tri[0]];
    for (int k = 1; k < 3; ++k) {
      lo.minimize(points[tri[k]]);
      hi.maximize(points[tri[k]]);
    }
    for (int y = cell_y(lo[1]); y <= cell_y(hi[1]); ++y)
      for (int x = cell_x(lo[0]); x <= cell_x(hi[0]); ++x) fn(y * nx_ + x);
  };
  std::vector<int> counts(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (usable[t]) for_each_cell(t, [&](int c) { ++counts[c + 1]; });
  for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
  start_ = counts;
  triangles_.assign(counts.back(), -1);
  std::vector<int> fill(counts.begin(), counts.end() - 1);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (usable[t]) for_each_cell(t, [&](int c) { triangles_[fill[c]++] = static_cast<int>(t); });
}

}  // namespace scm
