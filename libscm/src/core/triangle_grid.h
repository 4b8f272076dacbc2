// A uniform grid over the bounding boxes of planar triangles: the candidate
// lists for point location in a parameter domain.
#pragma once

#include "scm/core/mesh.h"

#include <algorithm>
#include <vector>

namespace scm {

class TriangleGrid2D {
 public:
  TriangleGrid2D() = default;
  /// About `triangles_per_cell` triangles per cell on average (capped at
  /// 4096 x 4096 cells). Triangles with a non-finite corner are left out.
  TriangleGrid2D(const std::vector<Vec2>& points, const std::vector<Triangle>& triangles,
                 double triangles_per_cell = 2.0);

  /// Calls f(t) for every triangle whose bounding box overlaps a cell at
  /// ring distance r (Chebyshev, in cells) from the cell of p, clamped into
  /// the grid; r = 0 is that cell itself. A triangle overlapping several
  /// cells of the ring is reported once per cell. Returns false when the
  /// ring has no cell inside the grid (every larger ring is empty too).
  template <class F>
  bool for_each_in_ring(const Vec2& p, int r, F&& f) const {
    if (nx_ == 0) return false;
    const int cx = cell_x(p[0]), cy = cell_y(p[1]);
    const int x0 = cx - r, x1 = cx + r, y0 = cy - r, y1 = cy + r;
    bool any = false;
    auto visit = [&](int x, int y) {
      any = true;
      const int c = y * nx_ + x;
      for (int i = start_[c]; i < start_[c + 1]; ++i) f(triangles_[i]);
    };
    for (int y = std::max(y0, 0); y <= std::min(y1, ny_ - 1); ++y) {
      if (y == y0 || y == y1) {
        for (int x = std::max(x0, 0); x <= std::min(x1, nx_ - 1); ++x) visit(x, y);
      } else {
        if (x0 >= 0) visit(x0, y);
        if (x1 < nx_ && x1 != x0) visit(x1, y);
      }
    }
    return any;
  }

 private:
  int cell_x(double x) const { return std::clamp(static_cast<int>((x - min_[0]) / cell_), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>((y - min_[1]) / cell_), 0, ny_ - 1); }

  Vec2 min_{0, 0}, max_{0, 0};
  int nx_ = 0, ny_ = 0;
  double cell_ = 1.0;
  std::vector<int> start_, triangles_;
};

}  // namespace scm
