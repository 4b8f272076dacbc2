#include "refine/uniform_equivalent.h"

#include "scm/refine/uniform_refine.h"

#include <algorithm>

namespace scm {

UniformEquivalent uniform_equivalent(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options,
                                     double target, const DistanceOptions& distance, int max_level,
                                     std::size_t max_triangles) {
  UniformEquivalent out;
  RefineOptions uniform = options;
  uniform.adaptive = false;
  // Each level is its own uniform remesh: smoothing on level m also moves
  // the vertices of coarser levels, so level k of a deeper remesh is not
  // the uniform remesh of level k.
  // Within the caller's cap and the remesh's own limit: refine_uniform
  // refuses a level over options.max_triangles, and the comparison then
  // stops short (reached false) instead of failing the run.
  const std::size_t cap = std::min(max_triangles, options.max_triangles);
  for (int level = 0; level <= max_level; ++level) {
    if ((base.triangles.size() << (2 * level)) > cap) break;
    uniform.levels = level;
    const RefinedRemesh r = refine_uniform(domain, base, uniform);
    const TriangleMesh mesh = r.hierarchy.level_mesh(level);
    out.last_level_tried = level;
    out.triangles = mesh.triangles.size();
    out.input_to_remesh = one_sided_distance(domain.surface(), mesh, distance).max;
    if (out.input_to_remesh <= target) {
      out.level = level;
      break;
    }
  }
  return out;
}

}  // namespace scm
