#include "scm/refine/refine.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cstdio>
#include "scm/refine/adaptive_refine.h"
#include "scm/refine/uniform_refine.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace scm {

const char* to_string(ErrorCheck c) {
  switch (c) {
    case ErrorCheck::Vertices: return "vertices";
    case ErrorCheck::Samples: return "samples";
    case ErrorCheck::Crossings: return "crossings";
  }
  return "?";
}

ErrorCheck parse_error_check(const std::string& name) {
  for (ErrorCheck c : {ErrorCheck::Vertices, ErrorCheck::Samples, ErrorCheck::Crossings})
    if (name == to_string(c)) return c;
  throw Error(ErrorCode::InvalidArgument, "unknown error check '" + name + "': use vertices, samples or crossings");
}

void check_refine_options(const RefineOptions& options, std::size_t base_triangles) {
  if (options.adaptive || options.target_triangles > 0) {
    // The guard counts red triangles, leaves and their parents alike: about
    // 4/3 of the leaves, plus the search's tries above the budget.
    if (static_cast<double>(options.target_triangles) > 0.7 * static_cast<double>(options.max_triangles))
      throw Error(ErrorCode::InvalidArgument,
                  "a budget of " + std::to_string(options.target_triangles) + " triangles is more than " +
                      std::to_string(static_cast<std::size_t>(0.7 * static_cast<double>(options.max_triangles))) +
                      ", 0.7 times the red triangles allowed by " + triangle_limit_name(options));
    if (!(options.target_tolerance >= 0.0 && options.target_tolerance < 1.0))
      throw Error(ErrorCode::InvalidArgument, "the budget's tolerance must be in [0, 1)");
    if (options.max_level < 0 || options.max_level > 20)
      throw Error(ErrorCode::InvalidArgument, "max level must be in [0, 20], got " + std::to_string(options.max_level));
    if (!(options.max_error >= 0.0) || !std::isfinite(options.max_error))
      throw Error(ErrorCode::InvalidArgument, "max error must be a finite distance >= 0");
    if (options.max_triangles > (std::size_t{1} << 30))
      throw Error(ErrorCode::InvalidArgument, "max triangles must be at most 2^30 (indices are int)");
  } else {
    if (options.levels < 0 || options.levels > 12)
      throw Error(ErrorCode::InvalidArgument,
                  "levels must be in [0, 12] (level 12 has 16.7 million triangles per base triangle), got " +
                      std::to_string(options.levels));
    // Vertex and triangle indices are int: F0 * 4^m triangles must fit.
    if ((static_cast<std::uint64_t>(base_triangles) << (2 * options.levels)) > (1ull << 30))
      throw Error(ErrorCode::InvalidArgument, std::to_string(base_triangles) + " base triangles refined to level " +
                                                  std::to_string(options.levels) +
                                                  " exceed 2^30 triangles: use fewer levels");
    check_uniform_size(base_triangles, options, base_triangles <= 1);
  }
  const SmoothingOptions& s = options.smoothing;
  if (!(s.omega > 0.0 && s.omega <= 1.0) || s.max_iterations < 0 || !(s.tolerance >= 0.0))
    throw Error(ErrorCode::InvalidArgument,
                "smoothing options: omega in (0, 1], max_iterations >= 0 and tolerance >= 0 are required");
}

std::string triangle_limit_name(const RefineOptions& options) {
  return options.limit_name.empty() ? "the limit (scm-remesh --max-triangles)" : options.limit_name;
}

void check_uniform_size(std::size_t base_triangles, const RefineOptions& options, bool estimated) {
  const std::uint64_t finest = static_cast<std::uint64_t>(base_triangles) << (2 * std::min(options.levels, 15));
  if (finest <= options.max_triangles) return;
  // About 300 bytes and 20 us per finest triangle, measured with scm-remesh
  // writing a .scm (2 base triangles to level 9: 157 MB, 12 s).
  const double mb = 300.0 * static_cast<double>(finest) / 1e6, seconds = 2e-5 * static_cast<double>(finest);
  char estimate[96];
  std::snprintf(estimate, sizeof estimate, "about %.0f MB and %.0f s", mb, seconds);
  throw Error(ErrorCode::InvalidArgument,
              "level " + std::to_string(options.levels) + " of " + (estimated ? "at least about " : "") +
                  std::to_string(base_triangles) + " base triangles has " + std::to_string(finest) + " triangles (" +
                  estimate + "), more than the limit of " + std::to_string(options.max_triangles) +
                  ": ask for fewer levels, or raise " + triangle_limit_name(options));
}

RefineOptions budget_run_options(const RefineOptions& options) {
  RefineOptions o = options;
  o.adaptive = true;
  o.symmetric = true;
  o.target_triangles = 0;
  o.progress = nullptr;                                                             // one report for the whole search
  if (o.error_check == ErrorCheck::Crossings) o.error_check = ErrorCheck::Samples;  // a budget certifies nothing
  return o;
}

RefineLevelStats level_counts(const ScmHierarchy& h, int level) {
  RefineLevelStats s;
  const ScmLevel& L = h.levels[level];
  s.n_vertices = L.n_vertices;
  s.n_red = L.triangles.size();
  s.n_refined = static_cast<std::size_t>(std::count(L.refined.begin(), L.refined.end(), 1));
  for (const LeafTriangle& t : h.leaf_triangles(level)) {
    ++s.n_triangles;
    s.n_green += t.green_half == 0 ? 1 : 0;
  }
  return s;
}

RefinedRemesh refine(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options) {
  return options.adaptive || options.target_triangles > 0 ? refine_adaptive(domain, base, options)
                                                          : refine_uniform(domain, base, options);
}

BoundaryPoint border_midpoint(const ParamDomain& domain, double s_from, double s_to) {
  return domain.boundary_point(s_from + 0.5 * domain.boundary_forward_distance(s_from, s_to));
}

Location interior_midpoint(const ParamDomain& domain, const Location& a, const Location& b) {
  const Vec2 target = (domain.uv(a) + domain.uv(b)) * 0.5;
  bool clamped = false;
  const Location from_a = domain.walk(target, a, &clamped);
  if (!clamped) return from_a;
  // Near a concave stretch of the boundary the straight way from a can leave
  // the domain although the midpoint is inside: try from b. If the midpoint
  // is outside (the edge spans a notch), take the nearest point of the
  // domain to it: clamping where the walk from a left would put it next to
  // a, and repeated splits then pile vertices onto a.
  const Location from_b = domain.walk(target, b, &clamped);
  if (!clamped) return from_b;
  return domain.locate(target);
}

}  // namespace scm
