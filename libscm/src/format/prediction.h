// Internal. How the .scm file predicts a new vertex from the coarser
// levels, and the local frame its residual may be coded in
// (format-spec/README.md, "Predicting new vertices"). The encoder and the
// decoder call the same functions on the same decoded positions, so a
// lossless file round-trips bit for bit: the order of every floating-point
// operation below is part of the format.
#pragma once

#include "scm/core/mesh.h"
#include "scm/format/scm_encode.h"  // ScmPredictor, CoefficientFrame
#include "scm/refine/hierarchy.h"

#include <array>
#include <cstdint>
#include <vector>

namespace scm {

/// The prediction of the new vertex on `parent_edge` with butterfly stencil
/// `stencil` ({c, d, e1, e2, e3, e4}, -1 where absent), from `positions`
/// (which hold every vertex of the coarser levels).
Vec3 predict_new_vertex(const std::vector<Vec3>& positions, const std::array<int, 2>& parent_edge,
                        const std::array<int, 6>& stencil, ScmPredictor predictor);

/// predict_new_vertex for `count` new vertices at once (`parent_edges` and
/// `neighbours` per vertex, `predictions` out): the same doubles, bit for
/// bit, in one loop without a call per vertex (what a decoder runs).
void predict_new_vertices(const std::vector<Vec3>& positions, std::size_t count, const std::array<int, 2>* parent_edges,
                          const NewVertexNeighbours* neighbours, ScmPredictor predictor, Vec3* predictions);

/// The local frame of a new vertex (position coding 2): t1 along its parent
/// edge (a, b), n the normal of the coarser triangles on both sides of it
/// (the sum of their cross products, in either order), t2 = n x t1; the
/// global axes where that is degenerate. `sides` are those (up to two)
/// triangles of `coarse`, -1 for none.
CoefficientFrame coefficient_frame(const std::vector<Vec3>& positions, const std::vector<Triangle>& coarse,
                                   const std::array<int, 2>& sides, const std::array<int, 2>& parent_edge);

/// coefficient_frame for `count` new vertices at once (their sides are
/// neighbours[i].sides; `parent_edges` per vertex, `frames` out): the same
/// doubles, bit for bit, but the square roots and divisions run in a loop
/// the compiler vectorizes, which is what a decoder spends much of its time
/// on in position coding 2.
void coefficient_frames(const std::vector<Vec3>& positions, const std::vector<Triangle>& coarse, std::size_t count,
                        const NewVertexNeighbours* neighbours, const std::array<int, 2>* parent_edges,
                        CoefficientFrame* frames);

/// prediction + step * (r0 f0 + r1 f1 + r2 f2), in this order, per
/// coordinate. The r are the stored integer residuals, the tangential ones
/// times 2^tangent_shift (exact in binary64).
inline Vec3 from_frame(const Vec3& prediction, const CoefficientFrame& f, const double r[3], double step) {
  Vec3 out;
  for (int k = 0; k < 3; ++k) out[k] = prediction[k] + step * (r[0] * f[0][k] + r[1] * f[1][k] + r[2] * f[2][k]);
  return out;
}

/// The frame residuals as from_frame takes them: r0 and r1 (along and across
/// the parent edge) on a grid 2^tangent_shift times coarser than r2 (along
/// the normal).
inline void frame_residuals(const std::int32_t q[3], int tangent_shift, double r[3]) {
  const double scale = static_cast<double>(std::int64_t{1} << tangent_shift);
  r[0] = static_cast<double>(q[0]) * scale;
  r[1] = static_cast<double>(q[1]) * scale;
  r[2] = static_cast<double>(q[2]);
}

}  // namespace scm
