// Refinement of the base mesh in the parameter domain (paper Sec. 5.2-5.4):
// the options and the result shared by uniform refinement (every triangle
// 1-to-4 split, level by level) and adaptive refinement (only where the
// remesh is farther from the input than a bound, red-green closed and
// balanced), and the one call that picks between them.
#pragma once

#include "scm/base/base_mesh.h"
#include "scm/core/progress.h"
#include "scm/param/param_domain.h"
#include "scm/refine/hierarchy.h"
#include "scm/refine/smoothing.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scm {

/// Where adaptive refinement checks its bound. Each input point is measured
/// against the remesh triangle its parameter position lies in.
enum class ErrorCheck {
  /// At the input vertices only: eq. (3) of the paper. A remesh triangle
  /// can still cut a corner between them.
  Vertices,
  /// At the input vertices and at area-uniform samples of the input.
  Samples,
  /// Also where the input's edges cross the remesh's edges in the domain.
  /// The distance to a triangle is convex, so over the part of an input
  /// triangle that lies in one remesh triangle it peaks at a corner of that
  /// part: an input vertex, a remesh vertex (on the input) or such a
  /// crossing. With them the bound holds at every point of the input that
  /// is within it of its own remesh triangle's lifted triangle, not only at
  /// samples. Two kinds of points fall outside that argument: those in the
  /// thin margin between the remesh's boundary chords and the input
  /// boundary, and those that miss their own triangle only sideways (a
  /// parametrization that is not an isometry shifts a lifted triangle
  /// sideways against the input under it, even on a plane) and pass against
  /// a neighbouring triangle instead. On a disk, the input triangles they
  /// lie in are then certified in 3D once every point passes (on a chart of
  /// an atlas, those not touching the chart's boundary: the rest is partly
  /// nearer the neighbouring chart's remesh): a branch and
  /// bound over parts of each triangle (convexity against one remesh
  /// triangle, the 1-Lipschitz distance otherwise) refines the leaves where
  /// a part cannot be shown within the bound, so the bound holds at every
  /// point of the input, except for the parts RefinedRemesh::
  /// uncertified_parts counts (a work budget per round, a cap on rounds,
  /// and bounds below about 1/2000 of the input's edge length, where parts
  /// stay larger than the bound).
  Crossings,
};

const char* to_string(ErrorCheck c);
/// "vertices", "samples" or "crossings"; throws Error(InvalidArgument) otherwise.
ErrorCheck parse_error_check(const std::string& name);

struct RefineOptions {
  /// Uniform refinement: the number of 1-to-4 levels above the base mesh;
  /// level m has F0 * 4^m triangles.
  int levels = 4;

  /// Adaptive refinement (Sec. 5.4) instead of uniform: refine until every
  /// point of the input is within max_error of the remesh, or max_level.
  bool adaptive = false;
  /// The bound, absolute (in the input's units). 0 refines every triangle
  /// that any sample of the input is off.
  double max_error = 0.0;
  /// Adaptive: no triangle is refined beyond this level.
  int max_level = 16;
  /// Adaptive: where the bound is checked (see ErrorCheck).
  ErrorCheck error_check = ErrorCheck::Crossings;
  /// Adaptive, Samples and Crossings: this many area-uniform samples of the
  /// input, drawn exactly as the metrics module draws them with this seed
  /// (metrics/distance.h), so that its one-sided input-to-remesh Hausdorff
  /// distance with up to this many samples and the same seed is within the
  /// bound by construction.
  std::size_t error_samples = 100000;
  std::uint64_t error_seed = 1;
  /// Adaptive: judge each triangle by the symmetric distance, the way a
  /// level of detail is judged: also by the exact distance of its own
  /// points (edge midpoints and centroid) from the input, not only by how
  /// far the input's points are from it. error_bound then covers both.
  bool symmetric = false;
  /// Adaptive, a budget instead of a bound: about this many triangles in the
  /// finest level mesh (green halves counted), within target_tolerance of
  /// it. The bound is then what refine() finds: it searches the bound whose
  /// remesh comes closest below the budget, and refines the rest of the way
  /// leaf by leaf, worst first (those last leaves are not smoothed). Implies
  /// symmetric; the error check is at most ErrorCheck::Samples (a budget
  /// certifies nothing). max_error is ignored. At most 0.7 max_triangles.
  std::size_t target_triangles = 0;
  double target_tolerance = 0.02;
  /// The largest remesh: uniform, the finest level's triangles, refused
  /// before refining (check_uniform_size); adaptive, the red triangles
  /// built (about 120 bytes each in the refinement), refused when reached.
  /// A whole run takes about 300 bytes and 20 us per finest triangle.
  std::size_t max_triangles = std::size_t{1} << 20;
  /// How the messages of a request over max_triangles name the limit to
  /// raise; empty: max_triangles itself. remesh() sets it when its memory
  /// limit (RemeshOptions::max_memory_bytes) lowered max_triangles.
  std::string limit_name;

  /// Smoothing after every split (and of the base mesh's interior vertices).
  SmoothingOptions smoothing;
  bool smooth = true;
  ProgressCallback progress;
};

/// The triangle limit as the messages name it: options.limit_name, or
/// "the limit (scm-remesh --max-triangles)".
std::string triangle_limit_name(const RefineOptions& options);

struct RefineLevelStats {
  std::size_t n_vertices = 0;
  std::size_t n_triangles = 0;  ///< triangles of the level mesh (leaves plus green halves)
  std::size_t n_red = 0;        ///< red triangles of this level (hierarchy.h)
  std::size_t n_refined = 0;    ///< of those, red-split into the next level
  std::size_t n_green = 0;      ///< leaves of the level mesh that are green-split
  SmoothingStats smoothing;
  double seconds = 0.0;
};

/// The remesh in the parameter domain and on the surface.
struct RefinedRemesh {
  ScmHierarchy hierarchy;                ///< positions = lifted 3D points of the finest level
  std::vector<Location> locations;       ///< per vertex: where it lies in the input
  std::vector<double> boundary_s;        ///< per vertex: arc length on the input boundary, or -1
  std::vector<RefineLevelStats> levels;  ///< per level, levels[0] = base

  // Adaptive refinement only (error_samples == 0 for uniform):
  /// The largest distance of any checked input point (vertex or sample) to
  /// the remesh triangle it lies in: an upper bound of the one-sided
  /// Hausdorff distance input -> remesh over those points. With
  /// RefineOptions::symmetric (a budget), also of the remesh's checked
  /// points (each triangle's edge midpoints and centroid) from the input.
  double error_bound = 0.0;
  std::size_t error_samples = 0;    ///< points checked (input vertices + samples)
  std::size_t error_crossings = 0;  ///< edge crossings checked (ErrorCheck::Crossings) on the final mesh
  /// Red triangles left above the bound because they reached max_level.
  std::size_t over_bound_at_max_level = 0;
  /// ErrorCheck::Crossings: rounds of certification (each refines what it
  /// could not certify; through charts the most any chart took) and the
  /// parts of input triangles the last round left unproven (work budget,
  /// round cap, or a bound below the parts' size; summed over the charts).
  /// 0 on a disk: the bound holds everywhere; through charts the input
  /// triangles at a chart's boundary stand on their checked points only.
  int certify_rounds = 0;
  std::size_t uncertified_parts = 0;
  /// RefineOptions::target_triangles: the bound the search settled on, and
  /// how many refinements it ran.
  double budget_bound = 0.0;
  int budget_searches = 0;
};

/// The counts of level `level` of `h` (vertices, red, refined and green
/// triangles, triangles of the level mesh); smoothing and seconds are left 0.
RefineLevelStats level_counts(const ScmHierarchy& h, int level);

/// The options each refinement of a budget's search runs with (options.
/// target_triangles > 0): adaptive, symmetric, no budget of its own, no
/// progress, and the error check at most ErrorCheck::Samples.
RefineOptions budget_run_options(const RefineOptions& options);

/// Throws Error(InvalidArgument), with the triangles and an estimate of the
/// memory and time they take, when uniform refinement of `base_triangles`
/// to options.levels would exceed options.max_triangles. `estimated`: the
/// count is a lower estimate made before the base mesh exists (the message
/// says so).
void check_uniform_size(std::size_t base_triangles, const RefineOptions& options, bool estimated = false);

/// Throws Error(InvalidArgument) when options are out of range: uniform
/// levels outside [0, 12] or more than 2^30 triangles on the finest level
/// (indices are int); adaptive max_level outside [0, 20], a negative or
/// non-finite max_error, or max_triangles above 2^30; smoothing omega
/// outside (0, 1].
void check_refine_options(const RefineOptions& options, std::size_t base_triangles = 1);

/// Uniform or adaptive refinement of `base` (refine_uniform.h,
/// refine_adaptive.h), as options.adaptive says.
RefinedRemesh refine(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options = {});

/// Where the vertex that splits the edge a -> b goes before smoothing
/// (Sec. 5.2): on a boundary edge, the point of the input boundary halfway
/// between them by 3D arc length (border adaption, which keeps boundary
/// vertices equidistant level after level; a -> b must run along the loop,
/// as the edges of counter-clockwise triangles do); inside, the parameter
/// midpoint, found by walking from a so it stays on a's sheet (or from b,
/// where a concave boundary is in the way). A midpoint outside the domain
/// (the edge spans a notch of the boundary) goes to the nearest point of
/// the domain.
BoundaryPoint border_midpoint(const ParamDomain& domain, double s_from, double s_to);
Location interior_midpoint(const ParamDomain& domain, const Location& a, const Location& b);

}  // namespace scm
