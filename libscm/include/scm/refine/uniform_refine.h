// Uniform refinement of the base mesh in the parameter domain (paper Sec.
// 5.2-5.3): per level, a 1-to-4 midpoint split, border adaption (a new
// boundary vertex goes to the 3D arc-length midpoint of its edge's two ends
// on the input boundary), density-weighted smoothing of the interior
// vertices, and finally lifting every vertex to 3D by barycentric
// coordinates in its input triangle.
#pragma once

#include "scm/base/base_mesh.h"
#include "scm/core/progress.h"
#include "scm/lift/param_domain.h"
#include "scm/refine/hierarchy.h"
#include "scm/refine/smoothing.h"

#include <vector>

namespace scm {

struct RefineOptions {
  /// Number of 1-to-4 levels above the base mesh: level m has F0 * 4^m triangles.
  int levels = 4;
  /// Smoothing after every split (and of the base mesh's interior vertices).
  SmoothingOptions smoothing;
  bool smooth = true;
  ProgressCallback progress;
};

struct RefineLevelStats {
  std::size_t n_vertices = 0;
  std::size_t n_triangles = 0;
  SmoothingStats smoothing;
  double seconds = 0.0;
};

/// The remesh in the parameter domain and on the surface.
struct RefinedRemesh {
  ScmHierarchy hierarchy;            ///< positions = lifted 3D points of the finest level
  std::vector<Location> locations;   ///< per vertex: where it lies in the input
  std::vector<double> boundary_s;    ///< per vertex: arc length on the input boundary, or -1
  std::vector<RefineLevelStats> levels;  ///< per level, levels[0] = base
};

/// Throws Error(InvalidArgument) when options are out of range: levels
/// outside [0, 12], more than 2^30 triangles on the finest level (indices
/// are int), or smoothing omega outside (0, 1].
void check_refine_options(const RefineOptions& options, std::size_t base_triangles = 1);

/// Refines `base` uniformly to options.levels. Throws Error(InvalidArgument)
/// as check_refine_options does.
RefinedRemesh refine_uniform(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options = {});

}  // namespace scm
