// Least-squares conformal map (Lévy, Petitjean, Ray, Maillot 2002): the
// free-boundary linear map that best satisfies the Cauchy-Riemann equations
// per triangle, with two boundary vertices pinned. A start for MIPS whose
// boundary already has about its final shape: from a circle, the boundary of
// a chart must travel far, and Gauss-Seidel sweeps move it slowly (thousands
// of sweeps on the coarsest level of a multilevel solve).
#pragma once

#include "scm/core/mesh.h"

#include <vector>

namespace scm {

/// Parameter positions for every vertex of a validated disk (unreferenced
/// points get (0, 0)), in 3D units: the two pinned vertices, the boundary
/// loop's first vertex and the boundary vertex farthest from it in 3D, keep
/// their 3D distance. The map is not guaranteed to embed (a strongly curved
/// disk can fold): callers check count_flipped_triangles() and fall back to
/// a fixed-boundary embedding. Returns an empty vector if the sparse solve
/// fails.
std::vector<Vec2> least_squares_conformal_map(const TriangleMesh& disk);

}  // namespace scm
