#include "scm/base/corners.h"

#include <algorithm>
#include <cmath>

namespace scm {

namespace {

constexpr double kDegree = 180.0 / 3.14159265358979323846;

double angle_deg(const Vec3& u, const Vec3& v) {
  const double nu = u.norm(), nv = v.norm();
  if (!(nu > 0.0) || !(nv > 0.0)) return 180.0;
  return std::atan2(cross(u, v).norm(), dot(u, v)) * kDegree;
}

/// Distance between two arc lengths around a loop of length L.
double loop_distance(double a, double b, double L) {
  const double d = std::fmod(std::abs(a - b), L);
  return std::min(d, L - d);
}

}  // namespace

std::vector<double> boundary_angles(const ParamDomain& domain, double delta) {
  const std::vector<int>& loop = domain.boundary_loop();
  const std::size_t n = loop.size();
  const auto& points = domain.surface().points;
  const double L = domain.boundary_length();
  delta = std::min(delta, 0.25 * L);
  std::vector<double> out(n, 180.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& b = points[loop[i]];
    Vec3 before, after;
    if (delta > 0.0) {
      const double s = domain.boundary_arclength(i);
      before = domain.boundary_point(s - delta).position;
      after = domain.boundary_point(s + delta).position;
    } else {
      before = points[loop[(i + n - 1) % n]];
      after = points[loop[(i + 1) % n]];
    }
    out[i] = angle_deg(before - b, after - b);
  }
  return out;
}

std::vector<BoundaryCorner> corner_candidates(const ParamDomain& domain, double threshold_deg, double delta,
                                              double suppression) {
  const std::vector<double> angles = boundary_angles(domain, delta);
  std::vector<BoundaryCorner> sharp;
  for (std::size_t i = 0; i < angles.size(); ++i)
    if (angles[i] < threshold_deg) sharp.push_back({i, domain.boundary_arclength(i), angles[i]});
  std::stable_sort(sharp.begin(), sharp.end(),
                   [](const BoundaryCorner& a, const BoundaryCorner& b) { return a.angle_deg < b.angle_deg; });
  // Non-maximum suppression, sharpest first. The candidate count is small
  // after thresholding in practice, but a jagged boundary can give a few
  // hundred: quadratic is fine.
  const double L = domain.boundary_length();
  std::vector<BoundaryCorner> kept;
  for (const BoundaryCorner& c : sharp) {
    bool suppressed = false;
    for (const BoundaryCorner& k : kept)
      if (loop_distance(c.s, k.s, L) < suppression) {
        suppressed = true;
        break;
      }
    if (!suppressed) kept.push_back(c);
  }
  return kept;
}

std::vector<BoundaryCorner> select_corners(const std::vector<BoundaryCorner>& candidates, int max_count, double min_gap,
                                           double boundary_length) {
  std::vector<BoundaryCorner> sorted = candidates;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const BoundaryCorner& a, const BoundaryCorner& b) { return a.angle_deg < b.angle_deg; });
  std::vector<BoundaryCorner> out;
  for (const BoundaryCorner& c : sorted) {
    if (static_cast<int>(out.size()) >= max_count) break;
    bool too_close = false;
    for (const BoundaryCorner& k : out)
      if (loop_distance(c.s, k.s, boundary_length) < min_gap) {
        too_close = true;
        break;
      }
    if (!too_close) out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const BoundaryCorner& a, const BoundaryCorner& b) { return a.s < b.s; });
  return out;
}

}  // namespace scm
