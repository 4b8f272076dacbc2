// The boundary of a validated disk as one oriented loop.
#pragma once

#include "scm/core/mesh.h"

#include <vector>

namespace scm {

/// The boundary loop of a validated disk, oriented so the surface lies to
/// its left (counter-clockwise in a valid parametrization), starting at its
/// smallest vertex index. Every stage that walks the boundary (the circle
/// of the fixed-boundary maps, the arc length of ParamDomain) uses this one
/// order. Throws Error(InvalidTopology) if there is no single boundary loop.
std::vector<int> boundary_loop(const TriangleMesh& disk);

}  // namespace scm
