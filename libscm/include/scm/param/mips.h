// Most isometric parametrization (MIPS, Hormann & Greiner; paper Sec. 4).
//
// Minimises kappa = sum_j kappa_F(A_j) with, per triangle (paper eq. 1),
//
//   kappa_F(A_j) = (cot a0 |l0|^2 + cot a1 |l1|^2 + cot a2 |l2|^2) / (2 area(t_j)),
//
// a_k the angles of the 3D triangle T_j and l_k the parameter edges opposite
// them. kappa_F = sigma1/sigma2 + sigma2/sigma1 >= 2, with equality exactly
// when the triangle is mapped by a similarity; it is scale invariant.
//
// The minimisation is the paper's Gauss-Seidel scheme: sweeps over all
// vertices, boundary vertices included (a free boundary), each moved by a few
// Newton steps on its local energy kappa_i, with a line search that keeps
// every incident triangle positively oriented. The local energy grows to
// infinity where a triangle degenerates, and the step length is bounded so
// that no triangle area crosses zero: a valid start stays valid, no triangle
// ever flips.
#pragma once

#include "scm/core/mesh.h"
#include "scm/core/progress.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace scm {

struct MipsOptions {
  /// Stop when one sweep lowers the total energy by less than this fraction.
  double relative_tolerance = 1e-6;
  /// Hard cap on Gauss-Seidel sweeps (a free boundary that must travel far,
  /// like the claws of a planar outline started on a circle, needs many).
  int max_sweeps = 20000;
  /// Newton steps per vertex visit; the paper finds the local optimum in
  /// "two or three", but one step per visit converges faster per second.
  int newton_steps = 1;
  /// Optimise the boundary vertices too (the point of MIPS, Sec. 4).
  bool free_boundary = true;
  /// Stop after this many seconds (0 = no limit); the result stays valid.
  double time_limit_seconds = 0.0;
  /// Seed of the vertex visiting order (the paper picks vertices at random).
  std::uint64_t seed = 1;
  ProgressCallback progress;
};

struct MipsResult {
  double initial_mean_energy = 0.0;  ///< mean eq. (1) per triangle before
  double mean_energy = 0.0;          ///< after; 2 for an isometry (up to scale)
  int sweeps = 0;
  bool converged = false;  ///< relative_tolerance reached
  double seconds = 0.0;
  /// Multiresolution runs only (mips_multilevel.h); a single-level run leaves
  /// levels = 1 and the vectors empty.
  int levels = 1;                   ///< hierarchy levels, finest included
  std::vector<int> level_sweeps;    ///< sweeps per level, [0] = finest
  std::vector<int> level_vertices;  ///< vertices per level, [0] = finest
  /// MipsMultilevelOptions::keep_going stopped the run above the finest level.
  bool stopped = false;
};

/// Runs MIPS on `uv` in place. Precondition: `uv` is a valid embedding (no
/// flipped or degenerate triangle; checked, throws Error(NumericalFailure))
/// and no 3D triangle of `disk` is degenerate (validated input).
MipsResult mips_optimize(const TriangleMesh& disk, std::vector<Vec2>& uv, const MipsOptions& options = {});

/// Mean of eq. (1) over all triangles; +inf if any parameter triangle is
/// flipped or degenerate.
double mips_mean_energy(const TriangleMesh& disk, const std::vector<Vec2>& uv);

/// Number of triangles with non-positive signed area in the parameter domain.
std::size_t count_flipped_triangles(const TriangleMesh& disk, const std::vector<Vec2>& uv);

/// Number of pairs of non-adjacent boundary edges that cross in the
/// parameter domain: a global overlap of the free boundary (paper, Fig. 5).
std::size_t count_boundary_crossings(const TriangleMesh& disk, const std::vector<Vec2>& uv);

}  // namespace scm
