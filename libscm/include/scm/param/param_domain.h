// The planar mesh M_Omega of the paper (Sec. 3): the input triangles with
// their parameter positions p_i, and the two maps between the plane and the
// surface: point location + barycentric lifting F (Sec. 5.3), and the
// boundary polygon measured by 3D arc length (Sec. 5.1, 5.2).
//
// A position in the parameter domain is always carried together with the
// input triangle it lies in (a Location). That is what keeps lifting correct
// when a free-boundary parametrization overlaps itself globally (paper,
// Fig. 5): two surface points may share a parameter position, but never a
// (triangle, barycentric) pair. Locations are updated by walking across the
// input's triangle adjacency from the previous one, so a point does not jump
// to another "depth layer" (only a walk that exceeds its step bound falls
// back to the global grid, which cannot tell layers apart).
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace scm {

/// A point of the parameter domain: an input triangle and barycentric
/// coordinates (w0, w1, w2) in it, all >= 0 and summing to 1.
struct Location {
  int triangle = -1;
  std::array<double, 3> bary{{1.0 / 3, 1.0 / 3, 1.0 / 3}};
  bool valid() const { return triangle >= 0; }
};

/// A point on the input's boundary loop, by 3D arc length.
struct BoundaryPoint {
  double s = 0.0;     ///< arc length from boundary_loop()[0], in [0, boundary_length())
  int segment = 0;    ///< boundary edge loop[segment] -> loop[segment+1]
  double t = 0.0;     ///< position along that edge, in [0, 1]
  Location location;  ///< the same point as a Location (in the edge's triangle)
  Vec2 uv;
  Vec3 position;
};

class ParamDomain {
 public:
  /// `surface` must be a validated disk (topology/validate.h) and `uv` a
  /// parametrization with one entry per vertex in which no triangle is
  /// flipped or degenerate (checked: throws Error(NumericalFailure)).
  ParamDomain(const TriangleMesh& surface, std::vector<Vec2> uv);
  ~ParamDomain();
  ParamDomain(ParamDomain&&) noexcept;
  ParamDomain& operator=(ParamDomain&&) noexcept;

  const TriangleMesh& surface() const;
  const std::vector<Vec2>& uv() const;

  /// Input triangles adjacent to triangle t across the edge opposite corner k
  /// (-1 at the boundary).
  int neighbor(int t, int k) const;

  /// Global point location with a uniform grid over the parameter triangles.
  /// When several triangles contain p (global overlap) the first found is
  /// returned; when none does, the nearest point of the domain is returned
  /// (so the result is always valid).
  Location locate(const Vec2& p) const;

  /// Walks from `start` towards p across the triangle adjacency and returns
  /// the location of p in the same sheet of the domain. If the walk leaves
  /// the domain through a boundary edge, the result is the nearest point on
  /// that boundary edge (p clamped to the domain); `clamped` tells. A
  /// non-finite p returns `start` unchanged.
  Location walk(const Vec2& p, const Location& start, bool* clamped = nullptr) const;

  Vec2 uv(const Location& l) const;    ///< parameter position
  Vec3 lift(const Location& l) const;  ///< F: the surface point

  /// Vertex v of the input as a Location (in one of its triangles).
  Location vertex_location(int v) const;

  // ---- boundary polygon (oriented so the domain lies to its left) ----
  const std::vector<int>& boundary_loop() const;
  double boundary_length() const;  ///< total 3D arc length
  /// Arc length at boundary_loop()[i].
  double boundary_arclength(std::size_t loop_index) const;
  /// The boundary point at arc length s (taken modulo the length).
  BoundaryPoint boundary_point(double s) const;
  /// Arc length from a to b going forward along the loop, in [0, L).
  double boundary_forward_distance(double a, double b) const;

  double surface_area() const;  ///< 3D area of the input
  double param_area() const;    ///< signed area of the parameter mesh

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scm
