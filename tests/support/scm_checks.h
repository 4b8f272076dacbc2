// Properties every subdivision-connectivity hierarchy must have, as Catch
// checks shared by the unit and integration tests.
#pragma once

#include "scm/refine/hierarchy.h"

namespace scm::test {

/// level_mesh(level) is a crack-free manifold: every vertex of the level
/// used, every directed edge once (consistently oriented), every edge in
/// one or two triangles, no T-junction (no edge of the mesh has a midpoint
/// vertex on this level), neighbouring triangles at most one level apart,
/// and the hierarchy's boundary flags on exactly the boundary edges' ends.
/// With `disk`, also Euler characteristic 1 and a single boundary loop.
void check_crack_free(const ScmHierarchy& h, int level, bool disk = true);

/// hierarchy_from_masks(base, adaptivity_masks(h)) with h's positions gives
/// h again, bit for bit, level by level.
void check_rebuilds_from_masks(const ScmHierarchy& h);

}  // namespace scm::test
