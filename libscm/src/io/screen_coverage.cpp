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

}  // namespace scm
