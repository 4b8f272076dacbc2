// A chain of levels of detail: which levels (default_lod_levels) and their
// MSFT_screencoverage from error bounds (the derivation: docs/lod-chains.md).
#include "scm/core/error.h"
#include "scm/io/gltf_write.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace scm {

std::vector<double> screen_coverage_from_errors(const std::vector<double>& errors, double diagonal,
                                                const ScreenCoverageOptions& options) {
  auto invalid = [](const std::string& message) { throw Error(ErrorCode::InvalidArgument, message); };
  if (errors.empty()) invalid("screen_coverage_from_errors: no levels");
  if (!std::isfinite(diagonal) || diagonal <= 0) invalid("screen_coverage_from_errors: the diagonal must be > 0");
  if (!std::isfinite(options.screen_height_px) || options.screen_height_px <= 0)
    invalid("screen_coverage_from_errors: screen_height_px must be > 0");
  if (!std::isfinite(options.tolerated_px) || options.tolerated_px <= 0)
    invalid("screen_coverage_from_errors: tolerated_px must be > 0");
  if (!std::isfinite(options.cull_below_px) || options.cull_below_px < 0 ||
      options.cull_below_px > options.screen_height_px)
    invalid("screen_coverage_from_errors: cull_below_px must be in [0, screen_height_px]");
  std::vector<double> monotone(errors.size());
  double running = 0;
  for (std::size_t l = 0; l < errors.size(); ++l) {
    if (!std::isfinite(errors[l]) || errors[l] < 0)
      invalid("screen_coverage_from_errors: level " + std::to_string(l) + " has a negative or non-finite error");
    running = std::max(running, errors[l]);
    monotone[l] = running;
  }
  const double cull = options.cull_below_px / options.screen_height_px;
  std::vector<double> coverage(errors.size());
  for (std::size_t l = 0; l + 1 < errors.size(); ++l) {
    // Level l + 1 shows e / d * c * H pixels of error at coverage c: it is
    // good while c <= tolerated * d / (e * H). An exact level is good everywhere.
    const double e = monotone[l + 1];
    const double c = e > 0 ? options.tolerated_px * diagonal / (e * options.screen_height_px) : 1.0;
    coverage[l] = std::clamp(c, cull, 1.0);
  }
  coverage.back() = cull;
  return coverage;
}

std::vector<int> default_lod_levels(const std::vector<std::size_t>& level_triangles, std::size_t max_lods) {
  std::vector<int> out;
  if (level_triangles.empty() || max_lods == 0) return out;
  out.push_back(static_cast<int>(level_triangles.size()) - 1);
  while (out.size() < max_lods) {
    int level = -1;
    for (int l = out.back() - 1; l >= 0 && level < 0; --l)
      if (2 * level_triangles[l] <= level_triangles[out.back()]) level = l;
    if (level < 0) break;
    out.push_back(level);
  }
  return out;
}

}  // namespace scm
