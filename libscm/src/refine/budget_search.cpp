#include "refine/budget_search.h"

#include <algorithm>
#include <cmath>

namespace scm {

BudgetSearch search_bound_for_budget(double target, double tolerance, double diagonal,
                                     const std::function<double(double bound)>& triangles_at) {
  BudgetSearch best;
  bool have_best = false;
  double lo_e = 0.0, lo_n = 0.0;  // a bound that gave too many triangles
  double hi_e = 0.0, hi_n = 0.0;  // and one that gave too few
  double e = 0.01 * diagonal;
  for (int step = 0; step < 24; ++step) {
    const double n = triangles_at(e);
    ++best.runs;
    if (n <= target + tolerance && (!have_best || n > best.triangles)) {
      have_best = true;
      best.bound = e, best.triangles = n;
      best.within = std::abs(n - target) <= tolerance;
    }
    if (best.within) break;
    if (n > target) lo_e = e, lo_n = n;
    else hi_e = e, hi_n = n;
    if (lo_e > 0.0 && hi_e > 0.0) {
      if (hi_e / lo_e < 1.0005) break;
      const double t = (std::log(target) - std::log(hi_n)) / (std::log(lo_n) - std::log(hi_n));
      e = std::exp(std::log(hi_e) + std::clamp(t, 0.1, 0.9) * (std::log(lo_e) - std::log(hi_e)));
    } else {
      e = lo_e > 0.0 ? e * 4.0 : e / 4.0;
      // The base mesh alone is over budget, or max_level caps the count.
      if (e > 4.0 * diagonal || e < 1e-9 * diagonal) break;
    }
  }
  if (!have_best) best.bound = hi_e > 0.0 ? hi_e : 4.0 * diagonal;
  return best;
}

}  // namespace scm
