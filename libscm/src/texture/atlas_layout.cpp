#include "texture/atlas_layout.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace scm::texture {
namespace {

struct Extent {
  double w = 0, h = 0;  // the box in 3D units
  double density = 1;   // 3D units per domain unit
};

/// Shelf packing of the rectangles extent * s + 2 margin in `order`: the
/// top-left corner of each, or empty when they do not fit.
std::vector<Vec2> pack(const std::vector<Extent>& e, const std::vector<std::size_t>& order, double s, int size,
                       double margin) {
  std::vector<Vec2> corner(e.size());
  double x = 0, y = 0, shelf = 0;
  for (std::size_t i : order) {
    const double w = e[i].w * s + 2 * margin, h = e[i].h * s + 2 * margin;
    if (w > size) return {};
    if (x + w > size) {
      x = 0;
      y += shelf;
      shelf = 0;
    }
    if (y + h > size) return {};
    corner[i] = Vec2(x, y);
    x += w;
    shelf = std::max(shelf, h);
  }
  return corner;
}

ChartBox turned_box(const std::vector<Vec2>& points, double angle) {
  ChartBox b;
  b.angle = angle;
  b.u_min = b.v_min = std::numeric_limits<double>::infinity();
  b.u_max = b.v_max = -std::numeric_limits<double>::infinity();
  const double c = std::cos(angle), s = std::sin(angle);
  for (const Vec2& p : points) {
    const Vec2 r = turn(c, s, p);
    b.u_min = std::min(b.u_min, r[0]);
    b.u_max = std::max(b.u_max, r[0]);
    b.v_min = std::min(b.v_min, r[1]);
    b.v_max = std::max(b.v_max, r[1]);
  }
  return b;
}

}  // namespace

ChartBox best_turned_box(const std::vector<Vec2>& points, const std::vector<Vec2>& outline, bool alone) {
  auto cost = [alone](const ChartBox& b) {
    const double w = b.u_max - b.u_min, h = b.v_max - b.v_min;
    return alone ? std::max(w, h) : w * h;
  };
  std::vector<double> angles;
  for (int i = 0; i < 180; ++i) angles.push_back(i * M_PI / 360);
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Vec2 d = outline[(i + 1) % outline.size()] - outline[i];
    if (d.sqrnorm() > 0) angles.push_back(std::fmod(-std::atan2(d[1], d[0]) + 2 * M_PI, M_PI / 2));
  }
  // The outline decides the box's extent; the points only refine the winner.
  const std::vector<Vec2>& probe = outline.empty() ? points : outline;
  double best_angle = 0, best_cost = std::numeric_limits<double>::infinity();
  for (double a : angles) {
    const double c = cost(turned_box(probe, a));
    if (c < best_cost * (1 - 1e-12)) {
      best_cost = c;
      best_angle = a;
    }
  }
  return turned_box(points, best_angle);
}

std::vector<ChartPlacement> layout_charts(const std::vector<ChartBox>& boxes, int size, double margin) {
  const double room = size - 2 * margin;
  if (boxes.empty()) return {};
  if (room <= 1.0)
    throw Error(ErrorCode::InvalidArgument, "texture bake: a " + std::to_string(size) +
                                                " texture has no room inside a " + std::to_string(margin) +
                                                "-texel margin (raise size or lower gutter)");
  std::vector<Extent> e(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const ChartBox& b = boxes[i];
    const double w = b.u_max - b.u_min, h = b.v_max - b.v_min;
    if (!(w > 0 && h > 0 && std::isfinite(w) && std::isfinite(h) && b.surface_area > 0 && b.param_area > 0))
      throw Error(ErrorCode::InvalidArgument,
                  "texture bake: chart " + std::to_string(i) + " has an empty or non-finite parameter domain");
    e[i].density = std::sqrt(b.surface_area / b.param_area);
    e[i].w = w * e[i].density;
    e[i].h = h * e[i].density;
  }
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return e[a].h > e[b].h; });

  std::vector<ChartPlacement> out(boxes.size());
  auto place = [&](std::size_t i, double s, Vec2 corner, Vec2 centring) {
    out[i].cos = std::cos(boxes[i].angle);
    out[i].sin = std::sin(boxes[i].angle);
    out[i].scale = s * e[i].density;
    out[i].u_min = boxes[i].u_min;
    out[i].v_max = boxes[i].v_max;
    out[i].x0 = corner[0] + margin + centring[0];
    out[i].y0 = corner[1] + margin + centring[1];
  };
  if (boxes.size() == 1) {
    const double s = std::min(room / e[0].w, room / e[0].h);
    place(0, s, Vec2(0, 0), Vec2(0.5 * (room - e[0].w * s), 0.5 * (room - e[0].h * s)));
    return out;
  }
  // The largest density at which the shelves fit, by bisection: fitting is
  // monotone in it, and 60 halvings reach double precision.
  // Each chart must fit alone: that bounds the density from above.
  double lo = 0, hi = room / e[0].w;
  for (const Extent& x : e) hi = std::min(hi, std::min(room / x.w, room / x.h));
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pack(e, order, mid, size, margin).empty() ? hi : lo) = mid;
  }
  const std::vector<Vec2> corners = pack(e, order, lo, size, margin);
  if (corners.empty() || lo <= 0)
    throw Error(ErrorCode::InvalidArgument, "texture bake: " + std::to_string(boxes.size()) +
                                                " charts do not fit in a " + std::to_string(size) +
                                                " texture with their margins (raise size or lower gutter)");
  for (std::size_t i = 0; i < boxes.size(); ++i) place(i, lo, corners[i], Vec2(0, 0));
  return out;
}

}  // namespace scm::texture
