#include "scm/refine/uniform_refine.h"

#include "scm/core/error.h"

#include <chrono>
#include <cstdint>

namespace scm {

namespace {

/// Border adaption (Sec. 5.2): the new vertex of the boundary edge from -> to
/// goes to the point of the input boundary halfway between them by 3D arc
/// length, so boundary vertices stay equidistant level after level.
BoundaryPoint border_midpoint(const ParamDomain& domain, double s_from, double s_to) {
  return domain.boundary_point(s_from + 0.5 * domain.boundary_forward_distance(s_from, s_to));
}

}  // namespace

void check_refine_options(const RefineOptions& options, std::size_t base_triangles) {
  if (options.levels < 0 || options.levels > 12)
    throw Error(ErrorCode::InvalidArgument,
                "levels must be in [0, 12] (level 12 has 16.7 million triangles per base triangle), got " +
                    std::to_string(options.levels));
  // Vertex and triangle indices are int: F0 * 4^m triangles must fit.
  if (options.levels >= 0 && (static_cast<std::uint64_t>(base_triangles) << (2 * options.levels)) > (1ull << 30))
    throw Error(ErrorCode::InvalidArgument,
                std::to_string(base_triangles) + " base triangles refined to level " + std::to_string(options.levels) +
                    " exceed 2^30 triangles: use fewer levels");
  const SmoothingOptions& s = options.smoothing;
  if (!(s.omega > 0.0 && s.omega <= 1.0) || s.max_iterations < 0 || !(s.tolerance >= 0.0))
    throw Error(ErrorCode::InvalidArgument,
                "smoothing options: omega in (0, 1], max_iterations >= 0 and tolerance >= 0 are required");
}

RefinedRemesh refine_uniform(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options) {
  check_refine_options(options, base.triangles.size());
  using Clock = std::chrono::steady_clock;
  RefinedRemesh out;
  TriangleMesh base_mesh;
  base_mesh.triangles = base.triangles;
  std::vector<char> on_boundary(base.uv.size());
  for (std::size_t v = 0; v < base.uv.size(); ++v) {
    base_mesh.points.push_back(domain.lift(base.location[v]));
    on_boundary[v] = base.boundary_s[v] >= 0.0 ? 1 : 0;
  }
  out.hierarchy = make_hierarchy(base_mesh, on_boundary);
  out.locations = base.location;
  out.boundary_s = base.boundary_s;
  RefineLevelStats base_stats;
  base_stats.n_vertices = base.uv.size();
  base_stats.n_triangles = base.triangles.size();
  out.levels.push_back(base_stats);

  for (int level = 1; level <= options.levels; ++level) {
    const auto start = Clock::now();
    report(options.progress, "refine level " + std::to_string(level), 0.0);
    split_finest_level(out.hierarchy);
    ScmHierarchy& h = out.hierarchy;
    const std::vector<Triangle>& coarse = h.levels[level - 1].triangles;
    const ScmLevel& fine = h.levels.back();
    out.locations.resize(fine.n_vertices);
    out.boundary_s.resize(fine.n_vertices, -1.0);
    std::vector<char> placed(fine.n_vertices, 0);
    for (std::size_t t = 0; t < coarse.size(); ++t) {
      // The midpoints of coarse triangle t's edges (a,b), (b,c), (c,a): see
      // the child order in hierarchy.h.
      const Triangle& c0 = fine.triangles[4 * t];
      const Triangle& c1 = fine.triangles[4 * t + 1];
      const int mid[3] = {c0[1], c1[2], c0[2]};
      for (int k = 0; k < 3; ++k) {
        const int m = mid[k];
        if (placed[m]) continue;
        placed[m] = 1;
        const int a = coarse[t][k], b = coarse[t][(k + 1) % 3];
        if (h.on_boundary[m]) {
          // Triangles are counter-clockwise, so a -> b runs along the loop.
          const BoundaryPoint bp = border_midpoint(domain, out.boundary_s[a], out.boundary_s[b]);
          out.locations[m] = bp.location;
          out.boundary_s[m] = bp.s;
        } else {
          const Vec2 uv_mid = (domain.uv(out.locations[a]) + domain.uv(out.locations[b])) * 0.5;
          out.locations[m] = domain.walk(uv_mid, out.locations[a]);
        }
      }
    }
    RefineLevelStats stats;
    stats.n_vertices = fine.n_vertices;
    stats.n_triangles = fine.triangles.size();
    if (options.smooth) {
      std::vector<char> movable(fine.n_vertices);
      for (std::size_t v = 0; v < fine.n_vertices; ++v) movable[v] = h.on_boundary[v] ? 0 : 1;
      stats.smoothing = smooth_density_weighted(domain, fine.triangles, out.locations, movable, options.smoothing);
    }
    stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    out.levels.push_back(stats);
    report(options.progress, "refine level " + std::to_string(level), 1.0);
  }
  // Lifting (Sec. 5.3): every vertex, at every level, is a barycentric
  // combination of the corners of its input triangle: on the surface.
  for (std::size_t v = 0; v < out.locations.size(); ++v) out.hierarchy.positions[v] = domain.lift(out.locations[v]);
  return out;
}

}  // namespace scm
