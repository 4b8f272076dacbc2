// What adaptive refinement is measured against: the coarsest uniform remesh
// of the same base mesh that is as close to the input.
#pragma once

#include "scm/metrics/distance.h"
#include "scm/refine/refine.h"

#include <cstddef>

namespace scm {

struct UniformEquivalent {
  /// The coarsest uniform level whose one-sided Hausdorff distance input ->
  /// remesh is at most the target; -1 if none up to the cap is.
  int level = -1;
  std::size_t triangles = 0;     ///< its triangle count (the last level tried's when level is -1)
  double input_to_remesh = 0.0;  ///< its distance (the last level tried's when level is -1)
  int last_level_tried = -1;
};

/// Refines `base` uniformly with `options` (options.adaptive and
/// options.levels are ignored) to level 0, 1, 2, ... until the one-sided
/// distance from the domain's surface to the remesh, measured with
/// `distance`, is at most `target`; gives up after `max_level`, or before a
/// level that would exceed `max_triangles` or options.max_triangles.
UniformEquivalent uniform_equivalent(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options,
                                     double target, const DistanceOptions& distance, int max_level,
                                     std::size_t max_triangles = std::size_t{1} << 22);

}  // namespace scm
