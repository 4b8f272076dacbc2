// Triangle quality of a mesh in 3D: the figures the paper judges a remesh by
// (Sec. 3: "uniform size and aspect ratio") and Fig. 10 compares.
#pragma once

#include "scm/core/mesh.h"

#include <cstddef>
#include <functional>
#include <map>

namespace scm {

struct TriangleQuality {
  std::size_t n_triangles = 0;
  double min_angle_deg = 0.0;  ///< smallest angle over all triangles
  /// 5th percentile of the per-triangle smallest angle (linear interpolation
  /// between order statistics at rank 0.05 (n - 1)).
  double min_angle_p05_deg = 0.0;
  double min_angle_mean_deg = 0.0;  ///< mean of the per-triangle smallest angle
  double max_angle_deg = 0.0;       ///< largest angle over all triangles
  /// Aspect ratio = longest edge / (2 sqrt(3) inradius): 1 for equilateral.
  double aspect_ratio_mean = 0.0;
  double aspect_ratio_max = 0.0;
  double area_mean = 0.0;
  double area_std = 0.0;  ///< population standard deviation (over n)
  double area_cv = 0.0;   ///< area_std / area_mean (0 = all equal)
  /// Valence -> number of vertices, interior and boundary vertices apart.
  std::map<int, std::size_t> interior_valence;
  std::map<int, std::size_t> boundary_valence;
};

/// Quality figures of a triangle mesh (any topology; boundary vertices are
/// those on an edge used by one triangle; valence = distinct neighbours;
/// unused points are not counted). Degenerate (zero-area) triangles count
/// with smallest angle 0, largest 180, and their infinite aspect ratio is
/// clamped to 1e12. All figures are 0 for a mesh without triangles.
/// Throws Error(InvalidTopology) for a triangle index outside the points.
TriangleQuality triangle_quality(const TriangleMesh& mesh);

/// Triangles of a remesh that do not lie on their input as a surface should.
struct FoldCount {
  /// Turned over in the parameter domain (clockwise or flat there): the map
  /// folds, and the lifted triangle faces against its neighbours. Judged in
  /// the domain, not by 3D normals: a coarse triangle across a curved part
  /// may face any way against the input's normals at its corners.
  std::size_t turned_over = 0;
  /// No area in 3D: twice the area at most 1e-10 times the longest edge
  /// squared (corners on one point or one line).
  std::size_t zero_area = 0;
  std::size_t total() const { return turned_over + zero_area; }
};

/// The parameter position of corner k of triangle t (of the level being
/// judged), in the domain of the chart the triangle belongs to.
using CornerUv = std::function<Vec2(std::size_t t, int k)>;

/// Counts the folds of the triangles of `level` (3D positions) whose
/// corners lie at `uv` in their parameter domain.
FoldCount count_folds(const TriangleMesh& level, const CornerUv& uv);

/// The smallest angle of the triangle (a, b, c) in degrees, as
/// triangle_quality measures it (0 for a degenerate one).
double smallest_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace scm
