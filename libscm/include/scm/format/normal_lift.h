// Normal lifting: a writer's vertex placement (format/scm_file.h) that moves
// each new vertex of a remesh to where the normal line of its prediction
// meets the input surface, as normal meshes do (Guskov, Vidimce, Sweldens,
// Schroeder 2000). The coder then stores one normal offset per vertex and
// two zero tangential residuals, instead of three residuals.
//
// The paper's remesh stays the guide: each vertex's guide is the remesh's
// vertex carried along with the moves of its parent edge's ends, and a
// vertex moves onto its normal line only where the point there lies close
// to its guide (so the sampling of the smoothing, eq. 2, is followed, not
// kept exactly), from level 2 on, and where no triangle of its level folds
// over. The other interior vertices go to the input point nearest their
// guide and cost three residuals. Boundary vertices stay on the input's
// boundary (where border adaption put them): they slide along it to where
// the plane through their prediction across the parent edge meets it,
// which saves the residual along the edge.
//
// An adaptive remesh's error bound does not carry over: its refinement was
// checked on the paper's vertices, and lifted ones can miss it.
//
// It works closed loop, on the predictions and frames the writer computes
// from the decoded coarser levels, so its decisions are on what a reader
// sees; the file it leads to is an ordinary position-coding-2 file.
#pragma once

#include "scm/core/mesh.h"
#include "scm/format/scm_file.h"
#include "scm/metrics/distance.h"

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace scm {

struct NormalLiftOptions {
  /// Levels below this keep the remesh's vertices: they are few, cost few
  /// bytes, and carry the shape that the finer levels follow.
  int first_level = 2;
  /// A vertex moves onto its normal line only if the point there is at most
  /// this fraction of its parent edge's length from its guide.
  double max_slide = 0.5;
  /// ... and its normal offset (from the prediction) is at most this
  /// fraction of the parent edge: a larger one means the coarser level has
  /// not resolved the surface there yet, and the line may cross it
  /// anywhere.
  double max_offset = 0.3;
  /// ... and if no triangle of its level turns its normal by more than this
  /// (degrees) from its parent triangle's, or over against the remesh's
  /// triangle; those triangles' new vertices go to the input points nearest
  /// their guides instead.
  double max_normal_turn_degrees = 60.0;
  /// Newton steps along the normal line, and how close to the surface (in
  /// grid steps of the normal residual) the point must end.
  /// A boundary vertex slides (at most max_slide) only along boundary that
  /// stays within this many grid steps of the straight slide.
  double boundary_tolerance_steps = 1.0;
  int max_iterations = 12;
  double surface_tolerance_steps = 1e-3;
};

/// What the placement did on one level.
struct NormalLiftLevel {
  std::size_t new_vertices = 0;
  std::size_t on_normal_line = 0;  ///< moved onto their normal lines
  std::size_t no_hit = 0;          ///< the line found no surface point near enough
  std::size_t too_far = 0;         ///< the point was beyond max_slide or max_offset
  std::size_t boundary = 0;        ///< on the boundary (kept, or slid along it)
  /// Of those: slid along the input's boundary to where the plane through
  /// the prediction across the parent edge meets it (no residual along the
  /// edge then).
  std::size_t boundary_slid = 0;
  std::size_t kept = 0;    ///< below first_level: kept
  std::size_t folded = 0;  ///< taken off the line because a triangle folded
};

/// Holds the input surface (a nearest-point index over it) for the
/// placements it hands out; it must outlive them.
class NormalLift {
 public:
  /// Throws Error(InvalidArgument) for a surface without triangles, and as
  /// TriangleDistanceIndex does for bad indices or non-finite points.
  explicit NormalLift(const TriangleMesh& surface, NormalLiftOptions options = {});
  ~NormalLift();
  NormalLift(const NormalLift&) = delete;
  NormalLift& operator=(const NormalLift&) = delete;

  /// For ScmEncodeOptions::place_new_vertices. Each call of the placement
  /// records its level's figures; an encode's level 1 starts them afresh
  /// (levels(): the latest encode's).
  ScmVertexPlacement placement();
  const std::vector<NormalLiftLevel>& levels() const { return levels_; }
  /// Per vertex of the last hierarchy placed: where it ended on the input
  /// (an input triangle and barycentric weights), for re-interpolating
  /// attributes; vertices that kept the remesh's position (base, level 1,
  /// boundary) have triangle -1.
  const std::vector<SurfaceSample>& moved() const { return moved_; }

 private:
  void place(const ScmNewVertices& level, std::vector<Vec3>& targets);
  /// Where the line p + t n, from t, meets the surface within `tolerance`
  /// (offset gets that t); nullopt if Newton's steps do not get there.
  std::optional<SurfaceSample> pierce(const Vec3& p, const Vec3& n, double t, double tolerance, double& offset) const;
  SurfaceSample sample_at(int triangle, const Vec3& q) const;
  /// The input point nearest x (into `nearest`) and where it lies.
  SurfaceSample nearest_sample(const Vec3& x, Vec3& nearest) const;
  /// The point of the boundary loop within `radius` of `guide` nearest it
  /// where the plane through `prediction` with normal `along` crosses it.
  std::optional<Vec3> slide_along_boundary(const Vec3& guide, const Vec3& prediction, const Vec3& along, double radius,
                                           double tolerance) const;

  TriangleMesh surface_;
  TriangleDistanceIndex index_;
  /// The surface's boundary loop (topology/boundary.h) and each point's
  /// place on it (-1: interior); empty when it has no single loop.
  std::vector<int> loop_;
  std::vector<int> loop_index_;
  NormalLiftOptions options_;
  std::vector<NormalLiftLevel> levels_;
  std::vector<SurfaceSample> moved_;
};

}  // namespace scm
