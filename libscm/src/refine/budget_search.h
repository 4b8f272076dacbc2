// The search behind RefineOptions::target_triangles: the error bound whose
// adaptive refinement comes closest to a triangle budget, for a disk's one
// refinement and for an atlas's charts together.
#pragma once

#include <functional>

namespace scm {

struct BudgetSearch {
  double bound = 0.0;      ///< the best bound at or below the budget (within tolerance above it counts too)
  double triangles = 0.0;  ///< what it gave
  bool within = false;     ///< |triangles - target| <= tolerance
  int runs = 0;
};

/// Calls triangles_at(bound) for a sequence of bounds: from 1% of
/// `diagonal`, by factors of 4 until the budget is bracketed, then
/// interpolating in log-log (the count falls about as a power of the
/// bound), until a count is within `tolerance` triangles of `target` or the
/// bracket closes (the count jumps over the budget there). triangles_at
/// returns the finest level mesh's triangle count of that bound's remesh.
BudgetSearch search_bound_for_budget(double target, double tolerance, double diagonal,
                                     const std::function<double(double bound)>& triangles_at);

}  // namespace scm
