// Uniform refinement of the base mesh in the parameter domain (paper Sec.
// 5.2-5.3): per level, a 1-to-4 (red) split of every triangle, border
// adaption, density-weighted smoothing of the interior vertices, and
// finally lifting every vertex to 3D by barycentric coordinates in its
// input triangle.
#pragma once

#include "scm/refine/refine.h"

namespace scm {

/// Refines `base` uniformly to options.levels (options.adaptive is
/// ignored). Throws Error(InvalidArgument) as check_refine_options does.
RefinedRemesh refine_uniform(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options = {});

}  // namespace scm
