#include "base/polygon.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace scm {

double polygon_signed_area(const std::vector<Vec2>& poly) {
  double a2 = 0.0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % n];
    a2 += p[0] * q[1] - p[1] * q[0];
  }
  return 0.5 * a2;
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.sqrnorm();
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp(dot(p - a, d) / len2, 0.0, 1.0);
  return (a + d * t - p).norm();
}

double segment_segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  const double o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return 0.0;  // proper crossing
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

std::vector<std::pair<int, int>> polygon_self_intersections(const std::vector<Vec2>& poly, double tolerance,
                                                            std::size_t max_pairs) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(poly.size());
  if (n < 3) return {{0, 0}};
  for (int i = 0; i < n; ++i)
    if ((poly[(i + 1) % n] - poly[i]).sqrnorm() <= tolerance * tolerance) {
      out.emplace_back(i, i);
      if (out.size() >= max_pairs) return out;
    }
  if (!out.empty()) return out;

  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> box(n);
  for (int i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % n];
    box[i] = {std::min(a[0], b[0]) - tolerance, std::max(a[0], b[0]) + tolerance, std::min(a[1], b[1]) - tolerance,
              std::max(a[1], b[1]) + tolerance};
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return box[a].x0 < box[b].x0; });

  for (int oi = 0; oi < n; ++oi) {
    const int i = order[oi];
    for (int oj = oi + 1; oj < n && box[order[oj]].x0 <= box[i].x1; ++oj) {
      const int j = order[oj];
      if (box[j].y0 > box[i].y1 || box[i].y0 > box[j].y1) continue;
      const Vec2 &a = poly[i], &b = poly[(i + 1) % n];
      const Vec2 &c = poly[j], &d = poly[(j + 1) % n];
      bool bad = false;
      if ((i + 1) % n == j) {
        // Edge i ends where edge j starts: bad only if they fold back.
        bad = point_segment_distance(a, c, d) <= tolerance || point_segment_distance(d, a, b) <= tolerance;
      } else if ((j + 1) % n == i) {
        bad = point_segment_distance(c, a, b) <= tolerance || point_segment_distance(b, c, d) <= tolerance;
      } else {
        bad = segment_segment_distance(a, b, c, d) <= tolerance;
      }
      if (bad) {
        out.emplace_back(std::min(i, j), std::max(i, j));
        if (out.size() >= max_pairs) return out;
      }
    }
  }
  return out;
}

bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1])) {
      const double x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
      if (p[0] < x) inside = !inside;
    }
  }
  return inside;
}

double distance_to_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) best = std::min(best, point_segment_distance(p, poly[i], poly[(i + 1) % n]));
  return best;
}

namespace {

double planar_min_angle(const Vec2& a, const Vec2& b, const Vec2& c) {
  auto angle = [](const Vec2& o, const Vec2& u, const Vec2& v) {
    const Vec2 e = u - o, f = v - o;
    return std::atan2(std::abs(e[0] * f[1] - e[1] * f[0]), dot(e, f));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

}  // namespace

std::vector<Triangle> ear_clip(const std::vector<Vec2>& poly, const std::function<double(int, int, int)>& ear_quality,
                               double min_area2) {
  const int n = static_cast<int>(poly.size());
  if (n < 3)
    throw Error(ErrorCode::NumericalFailure, "ear_clip: a polygon needs at least 3 vertices, got " + std::to_string(n));
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  const double none = -std::numeric_limits<double>::infinity();
  auto quality = [&](int a, int b, int c) {
    return ear_quality ? ear_quality(a, b, c) : planar_min_angle(poly[a], poly[b], poly[c]);
  };
  auto ear_score = [&](int i) {
    const int a = prev[i], c = next[i];
    if (!(orient2d(poly[a], poly[i], poly[c]) > min_area2)) return none;
    for (int p = next[c]; p != a; p = next[p]) {
      const Vec2& q = poly[p];
      if (orient2d(poly[a], poly[i], q) >= -min_area2 && orient2d(poly[i], poly[c], q) >= -min_area2 &&
          orient2d(poly[c], poly[a], q) >= -min_area2)
        return none;
    }
    return quality(a, i, c);
  };

  std::vector<double> score(n, none);
  auto rescore_all = [&](int any_alive) {
    int i = any_alive;
    do {
      score[i] = ear_score(i);
      i = next[i];
    } while (i != any_alive);
  };
  rescore_all(0);

  std::vector<Triangle> out;
  out.reserve(n - 2);
  int remaining = n, start = 0;
  while (remaining > 3) {
    // Removing a vertex can turn vertices other than its two neighbours into
    // ears; small polygons are rescored in full every step, large ones only
    // when no cached ear is left.
    if (remaining <= 128) rescore_all(start);
    int best = -1;
    for (int pass = 0; pass < 2 && best < 0; ++pass) {
      int i = start;
      do {
        if (score[i] > none && (best < 0 || score[i] > score[best])) best = i;
        i = next[i];
      } while (i != start);
      if (best < 0 && pass == 0) rescore_all(start);
    }
    if (best < 0)
      throw Error(ErrorCode::NumericalFailure, "ear_clip: no ear left with " + std::to_string(remaining) +
                                                   " vertices: the polygon is not simple or is numerically degenerate");
    const int a = prev[best], c = next[best];
    out.push_back({a, best, c});
    next[a] = c;
    prev[c] = a;
    --remaining;
    start = a;
    score[a] = ear_score(a);
    score[c] = ear_score(c);
  }
  const int a = start, b = next[a], c = next[b];
  if (!(orient2d(poly[a], poly[b], poly[c]) > min_area2))
    throw Error(ErrorCode::NumericalFailure,
                "ear_clip: the last triangle is degenerate or clockwise: the polygon is not simple");
  out.push_back({a, b, c});
  return out;
}

}  // namespace scm
