#include "scm/remesh.h"

#include "scm/core/error.h"

#include <chrono>

namespace scm {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

RemeshResult remesh(const TriangleMesh& disk, const RemeshOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Options first: a typo should not cost a whole parametrization.
  check_base_mesh_options(options.base);
  check_refine_options(options.refine);
  RemeshResult result;

  auto t = std::chrono::steady_clock::now();
  ParametrizeOptions param_options = options.param;
  if (!param_options.mips.progress) param_options.mips.progress = options.progress;
  result.param = parametrize(disk, param_options);
  result.timings.parametrize = seconds_since(t);
  if (result.param.flipped_triangles > 0)
    throw Error(ErrorCode::NumericalFailure,
                std::string("the ") + to_string(result.param.method) + " parametrization flips " +
                    std::to_string(result.param.flipped_triangles) +
                    " triangle(s), so points cannot be lifted through it: use --param mips or --param uniform "
                    "(both are valid by construction)");

  t = std::chrono::steady_clock::now();
  report(options.progress, "base mesh", 0.0);
  result.domain = std::make_unique<ParamDomain>(disk, result.param.uv);
  result.base = build_base_mesh(*result.domain, options.base);
  result.timings.base_mesh = seconds_since(t);
  report(options.progress, "base mesh", 1.0);

  t = std::chrono::steady_clock::now();
  RefineOptions refine_options = options.refine;
  if (!refine_options.progress) refine_options.progress = options.progress;
  result.remesh = refine(*result.domain, result.base, refine_options);
  result.timings.refine = seconds_since(t);
  result.timings.total = seconds_since(start);
  return result;
}

}  // namespace scm
