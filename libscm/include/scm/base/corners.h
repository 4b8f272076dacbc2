// Corners of the input boundary: the "extraordinary vertices" the base mesh
// must interpolate (paper, Sec. 5.1). The paper thresholds the angle between
// consecutive boundary edges; here the angle is measured at a chosen scale
// (between the boundary points an arc length delta before and after the
// vertex), so that saw-toothed scan boundaries do not produce a corner at
// every edge, followed by non-maximum suppression and a spread-out selection.
#pragma once

#include "scm/param/param_domain.h"

#include <cstddef>
#include <vector>

namespace scm {

/// A boundary vertex of the input picked as a corner.
struct BoundaryCorner {
  std::size_t loop_index = 0;  ///< index into ParamDomain::boundary_loop()
  double s = 0.0;              ///< its arc length
  double angle_deg = 180.0;    ///< the scale angle at it (180 = straight)
};

/// Per boundary vertex (in loop order), the 3D angle in degrees between
/// B(s - delta) - B_i and B(s + delta) - B_i, B(s) being the boundary point at
/// arc length s. delta = 0 takes the adjacent boundary vertices instead (the
/// paper's per-edge angle); delta is capped at a quarter of the boundary length.
/// A zero-length direction gives 180 (no evidence of a corner).
std::vector<double> boundary_angles(const ParamDomain& domain, double delta);

/// Boundary vertices whose angle is below `threshold_deg`, after non-maximum
/// suppression: of two candidates closer than `suppression` (arc length,
/// around the loop) only the sharper survives. Sharpest first; ties by loop order.
std::vector<BoundaryCorner> corner_candidates(const ParamDomain& domain, double threshold_deg, double delta,
                                              double suppression);

/// At most `max_count` of the candidates, taken sharpest first and skipping any
/// candidate closer than `min_gap` (arc length, around a loop of length
/// `boundary_length`) to one already taken. Sorted by arc length.
std::vector<BoundaryCorner> select_corners(const std::vector<BoundaryCorner>& candidates, int max_count, double min_gap,
                                           double boundary_length);

}  // namespace scm
