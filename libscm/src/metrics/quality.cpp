// Triangle quality figures. See scm/metrics/quality.h.
#include "scm/metrics/quality.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace scm {

namespace {

constexpr double kMaxAspectRatio = 1e12;
constexpr double kRadToDeg = 180.0 / M_PI;

// Angle between u and v in degrees. atan2(|u x v|, u.v) stays accurate near
// 0 and 180 degrees, where acos of the normalised dot product loses half
// its digits.
double angle_deg(const Vec3& u, const Vec3& v) {
  return std::atan2(OpenMesh::cross(u, v).norm(), OpenMesh::dot(u, v)) * kRadToDeg;
}

struct TriangleFigures {
  double min_angle = 0.0, max_angle = 0.0, aspect = 0.0, area = 0.0;
};

TriangleFigures measure_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, bc = c - b, ca = a - c;
  TriangleFigures out;
  out.area = 0.5 * OpenMesh::cross(ab, -ca).norm();
  const double la = ab.norm(), lb = bc.norm(), lc = ca.norm();
  if (!(out.area > 0.0)) {
    // Zero area: a segment or a point. The header's convention: smallest
    // angle 0, and 180 as the largest (a flat triangle's angles are 0, 0, 180).
    out.min_angle = 0.0;
    out.max_angle = 180.0;
    out.aspect = kMaxAspectRatio;
    return out;
  }
  const double alpha = angle_deg(ab, -ca);
  const double beta = angle_deg(bc, -ab);
  const double gamma = 180.0 - alpha - beta;  // the third from the sum: one atan2 less
  out.min_angle = std::min({alpha, beta, gamma});
  out.max_angle = std::max({alpha, beta, gamma});
  // inradius r = 2A / perimeter, so longest / (2 sqrt(3) r) = longest *
  // perimeter / (4 sqrt(3) A).
  const double longest = std::max({la, lb, lc});
  const double aspect = longest * (la + lb + lc) / (4.0 * std::sqrt(3.0) * out.area);
  out.aspect = std::min(aspect, kMaxAspectRatio);
  return out;
}

// The q-quantile of `values` by linear interpolation between the order
// statistics at rank q (n - 1) (the common "type 7" definition). Reorders
// `values`.
double quantile(std::vector<double>& values, double q) {
  if (values.empty()) return 0.0;
  const double rank = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  std::nth_element(values.begin(), values.begin() + lo, values.end());
  const double v_lo = values[lo];
  if (lo + 1 >= values.size()) return v_lo;
  // The next order statistic is the minimum of what nth_element left above.
  const double v_hi = *std::min_element(values.begin() + lo + 1, values.end());
  return v_lo + (rank - static_cast<double>(lo)) * (v_hi - v_lo);
}

}  // namespace

double smallest_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) { return measure_triangle(a, b, c).min_angle; }

TriangleQuality triangle_quality(const TriangleMesh& mesh) {
  TriangleQuality out;
  const std::size_t n = mesh.triangles.size();
  out.n_triangles = n;
  for (std::size_t f = 0; f < n; ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
        throw Error(ErrorCode::InvalidTopology, "triangle_quality: triangle " + std::to_string(f) + " names vertex " +
                                                    std::to_string(v) + ", but there are " +
                                                    std::to_string(mesh.points.size()) + " vertices");
  if (n == 0) return out;

  std::vector<double> min_angles(n), areas(n);
  double aspect_sum = 0.0, min_angle_sum = 0.0;
  out.min_angle_deg = 180.0;
  out.max_angle_deg = 0.0;
  for (std::size_t f = 0; f < n; ++f) {
    const Triangle& t = mesh.triangles[f];
    const TriangleFigures q = measure_triangle(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
    min_angles[f] = q.min_angle;
    areas[f] = q.area;
    out.min_angle_deg = std::min(out.min_angle_deg, q.min_angle);
    out.max_angle_deg = std::max(out.max_angle_deg, q.max_angle);
    out.aspect_ratio_max = std::max(out.aspect_ratio_max, q.aspect);
    aspect_sum += q.aspect;
    min_angle_sum += q.min_angle;
  }
  const double dn = static_cast<double>(n);
  out.aspect_ratio_mean = aspect_sum / dn;
  out.min_angle_mean_deg = min_angle_sum / dn;

  // Two passes for the spread: a mesh of equal triangles gets exactly 0,
  // which the one-pass E[x^2] - E[x]^2 does not promise.
  double area_sum = 0.0;
  for (double a : areas) area_sum += a;
  out.area_mean = area_sum / dn;
  double dev2 = 0.0;
  for (double a : areas) dev2 += (a - out.area_mean) * (a - out.area_mean);
  out.area_std = std::sqrt(dev2 / dn);  // of the mesh itself, not an estimate: divide by n
  out.area_cv = out.area_mean > 0.0 ? out.area_std / out.area_mean : 0.0;

  out.min_angle_p05_deg = quantile(min_angles, 0.05);

  // Valence = distinct neighbours; an edge's multiplicity says whether it is
  // a boundary edge (one triangle). Sorting the corner pairs handles any
  // topology, non-manifold fans included, without a halfedge structure.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * n);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int u = t[k], v = t[(k + 1) % 3];
      if (u != v) edges.emplace_back(std::min(u, v), std::max(u, v));
    }
  std::sort(edges.begin(), edges.end());

  std::vector<int> valence(mesh.points.size(), 0);
  std::vector<char> used(mesh.points.size(), 0), boundary(mesh.points.size(), 0);
  for (const Triangle& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const auto [u, v] = edges[i];
    ++valence[u];
    ++valence[v];
    if (j - i == 1) boundary[u] = boundary[v] = 1;
    i = j;
  }
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (!used[v]) continue;  // not part of the surface
    (boundary[v] ? out.boundary_valence : out.interior_valence)[valence[v]] += 1;
  }
  return out;
}

FoldCount count_folds(const TriangleMesh& level, const CornerUv& uv) {
  FoldCount out;
  for (std::size_t i = 0; i < level.triangles.size(); ++i) {
    const Triangle& t = level.triangles[i];
    const Vec3 &a = level.points[t[0]], &b = level.points[t[1]], &c = level.points[t[2]];
    const double longest = std::max({(b - a).sqrnorm(), (c - b).sqrnorm(), (a - c).sqrnorm()});
    if (!(cross(b - a, c - a).norm() > 1e-10 * longest)) {
      ++out.zero_area;
      continue;
    }
    const Vec2 p0 = uv(i, 0), p1 = uv(i, 1), p2 = uv(i, 2);
    if (!((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]) > 0.0)) ++out.turned_over;
  }
  return out;
}

}  // namespace scm
