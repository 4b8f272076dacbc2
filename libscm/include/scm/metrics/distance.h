// Distances between two surfaces: exact point-to-triangle distance against a
// bounding-volume hierarchy, evaluated on area-uniform samples plus vertices.
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace scm {

/// Nearest-triangle queries on a fixed triangle mesh (an AABB tree, median
/// split, exact point-to-triangle distance; zero-area triangles are measured
/// as the segments they are). The mesh is copied: it may go away afterwards.
/// Errors, here and in every function below: Error(InvalidTopology) for a
/// triangle index outside the points, Error(InvalidGeometry) for a NaN/Inf
/// coordinate of a vertex some triangle uses (unused points are ignored).
class TriangleDistanceIndex {
 public:
  explicit TriangleDistanceIndex(const TriangleMesh& mesh);
  ~TriangleDistanceIndex();
  TriangleDistanceIndex(TriangleDistanceIndex&&) noexcept;
  TriangleDistanceIndex& operator=(TriangleDistanceIndex&&) noexcept;

  /// Euclidean distance from p to the nearest point of the mesh; optionally
  /// the index of the nearest triangle and the nearest point itself. An
  /// index over no triangles answers +infinity, triangle -1.
  double distance(const Vec3& p, int* nearest_triangle = nullptr, Vec3* nearest_point = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct DistanceOptions {
  /// Area-uniform random samples per surface (on top of its vertices); none
  /// are drawn from a surface of zero area.
  std::size_t samples = 100000;
  /// Fixed seed: the same meshes give the same figures run after run.
  std::uint64_t seed = 1;
  /// Also measure at every vertex some triangle uses (the vertex set holds
  /// the extreme points of piecewise-linear surfaces more often than random
  /// samples do).
  bool include_vertices = true;
};

/// Distances measured from the samples of one surface to the other surface.
struct OneSidedDistance {
  double max = 0.0;  ///< one-sided Hausdorff distance
  double mean = 0.0;
  double rms = 0.0;
  std::size_t n_samples = 0;
};

/// Symmetric figures; absolute, with `diagonal` (of the bounding box of `a`,
/// the reference) to express them relative, as the paper does.
struct SurfaceDistance {
  OneSidedDistance a_to_b;
  OneSidedDistance b_to_a;
  double hausdorff = 0.0;  ///< max of the two one-sided maxima
  double mean = 0.0;       ///< sample-weighted mean of both directions
  double rms = 0.0;        ///< sample-weighted RMS of both directions
  double diagonal = 0.0;   ///< bounding-box diagonal of `a` (the reference)
};

/// One-sided distance from samples of `from` to the surface `to`.
/// Throws Error(InvalidArgument) if `to` has no triangles.
OneSidedDistance one_sided_distance(const TriangleMesh& from, const TriangleMesh& to,
                                    const DistanceOptions& options = {});

/// Symmetric distance between `a` (the reference, e.g. the input) and `b`.
/// Throws Error(InvalidArgument) if either has no triangles.
SurfaceDistance surface_distance(const TriangleMesh& a, const TriangleMesh& b, const DistanceOptions& options = {});

/// Largest distance from any vertex of `from` to the surface `to`, e.g. to
/// check that every remesh vertex lies on the input surface. Only vertices
/// some triangle uses count (0 if none). Throws Error(InvalidArgument) if
/// `to` has no triangles.
double max_vertex_distance(const TriangleMesh& from, const TriangleMesh& to);

/// The reference side of repeated comparisons, e.g. the input against every
/// level of a remesh: its AABB tree and its samples are made once instead of
/// once per comparison. compare(b) equals surface_distance(reference, b) with
/// the same options, exactly. Throws Error(InvalidArgument) if the reference
/// has no triangles.
class DistanceReference {
 public:
  explicit DistanceReference(const TriangleMesh& reference, const DistanceOptions& options = {});
  ~DistanceReference();
  DistanceReference(DistanceReference&&) noexcept;
  DistanceReference& operator=(DistanceReference&&) noexcept;

  /// Symmetric distance between the reference and `other`.
  SurfaceDistance compare(const TriangleMesh& other) const;
  /// max_vertex_distance(from, reference).
  double max_vertex_distance(const TriangleMesh& from) const;
  double diagonal() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Bounding-box diagonal of the vertices of `mesh` (0 for an empty mesh).
double bbox_diagonal(const TriangleMesh& mesh);

/// Exact distance from p to the triangle (a, b, c), computed exactly as
/// TriangleDistanceIndex measures each triangle (so a bound checked with it
/// holds, to the last bit, for the index's figure too).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// A point of a mesh by triangle and barycentric weights of its corners.
struct SurfaceSample {
  int triangle = -1;
  std::array<double, 3> weight{};
};

/// The area-uniform samples the distances above draw from `mesh` with
/// options.samples and options.seed, as triangle + weights (vertices not
/// included). surface_sample_point turns one into the very point the
/// distances measure from.
std::vector<SurfaceSample> sample_surface_locations(const TriangleMesh& mesh, std::size_t samples, std::uint64_t seed);
Vec3 surface_sample_point(const TriangleMesh& mesh, const SurfaceSample& s);

}  // namespace scm
