#include "scm/refine/uniform_refine.h"

#include "scm/core/error.h"

#include <chrono>

namespace scm {

RefinedRemesh refine_uniform(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options) {
  RefineOptions uniform = options;
  uniform.adaptive = false;
  check_refine_options(uniform, base.triangles.size());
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
  base_stats.n_triangles = base_stats.n_red = base.triangles.size();
  out.levels.push_back(base_stats);

  for (int level = 1; level <= options.levels; ++level) {
    const auto start = Clock::now();
    report(options.progress, "refine level " + std::to_string(level), 0.0);
    split_finest_level(out.hierarchy);
    out.levels.back().n_refined = out.levels.back().n_red;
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
          out.locations[m] = interior_midpoint(domain, out.locations[a], out.locations[b]);
        }
      }
    }
    RefineLevelStats stats;
    stats.n_vertices = fine.n_vertices;
    stats.n_triangles = stats.n_red = fine.triangles.size();
    if (options.smooth) {
      std::vector<char> movable(fine.n_vertices);
      for (std::size_t v = 0; v < fine.n_vertices; ++v) movable[v] = h.on_boundary[v] ? 0 : 1;
      std::vector<Triangle> coarser;
      for (int k = 0; k < level; ++k)
        coarser.insert(coarser.end(), h.levels[k].triangles.begin(), h.levels[k].triangles.end());
      SmoothingOptions eq2_only = options.smoothing;
      eq2_only.surface_candidate = false;  // adaptive levels only (smoothing.h)
      stats.smoothing = smooth_density_weighted(domain, fine.triangles, out.locations, movable, eq2_only, {}, coarser);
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
