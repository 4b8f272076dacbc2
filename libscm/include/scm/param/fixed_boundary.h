// Linear, fixed-boundary parametrizations (the initial embeddings of the
// paper's Sec. 4, refs [3, 4, 5]): the boundary is fixed on a circle, spaced
// by 3D arc length, and every interior vertex is a weighted average of its
// neighbours. One sparse linear solve (Eigen).
#pragma once

#include "scm/core/mesh.h"
#include "scm/topology/boundary.h"

#include <vector>

namespace scm {

enum class EmbeddingWeights {
  Uniform,    ///< Tutte: all neighbours weigh 1. Convex combination: always a valid embedding.
  Cotangent,  ///< discrete harmonic (Pinkall-Polthier, Eck et al.): weights can be negative, so
              ///< triangles may flip on meshes with obtuse angles.
  MeanValue   ///< Floater's mean-value weights: positive, so always valid, and close to harmonic.
};

/// Parameter positions for every vertex of a validated disk: boundary on the
/// unit circle (counter-clockwise, by 3D arc length from the boundary loop's
/// first vertex), interior from the linear system of the chosen weights.
/// Throws Error(NumericalFailure) if the sparse solve fails.
std::vector<Vec2> fixed_boundary_embedding(const TriangleMesh& disk, EmbeddingWeights weights);

}  // namespace scm
