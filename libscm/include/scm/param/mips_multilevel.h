// Multiresolution MIPS: the paper's Sec. 4 notes that MIPS "can be
// significantly accelerated by a multiresolution approach" (Hormann, Greiner,
// Campagna 1999). Gauss-Seidel sweeps (mips_optimize) remove high-frequency
// distortion fast but need thousands of sweeps for the low frequencies; a
// coarse-to-fine hierarchy solves those on small meshes.
//
//  1. Coarsening (progressive-mesh style, on index arrays). Each level removes
//     an independent set of interior vertices (no two adjacent), each by a
//     half-edge collapse v -> u onto a ring neighbour u. A collapse is taken
//     only if it keeps a manifold disk (link condition on the current
//     connectivity: v and u share exactly the two opposite vertices l, r) and
//     its new 3D triangles are well shaped (minimum angle not below
//     min(min_angle_degrees, worst angle of v's star); normals turn by at most
//     max_normal_turn_degrees). Boundary vertices are never removed, so the
//     free boundary keeps its shape and its vertices on every level.
//     Because the set is independent, every triangle of a level holds at most
//     one removed vertex: the star of each removed vertex consists of coarse
//     vertices only.
//  2. The coarsest mesh gets a mean-value embedding (fixed_boundary.h), or
//     optionally the least-squares conformal map (conformal.h), and MIPS to
//     convergence.
//  3. Prolongation, level by level: each removed vertex v is put inside the
//     kernel of its star polygon (first guesses: v's 3D point in barycentric
//     coordinates of the coarse triangle around u it projects to best, the
//     centroid of its ring; fallback: u + eps * bisector of the cone at u that
//     v's fan fills, eps halved until every triangle of the star is
//     counter-clockwise, which always succeeds because the coarse triangles
//     at u were). Then capped MIPS sweeps on that level; the finest level runs
//     with the caller's MipsOptions.
//
// The result never contains a flipped triangle: every step that moves a
// vertex keeps all its triangles positively oriented.
#pragma once

#include "scm/core/mesh.h"
#include "scm/param/mips.h"

#include <functional>
#include <utility>
#include <vector>

namespace scm {

/// Looks at a coarser level's solved map (`level` >= 1; 0 is the finest) on
/// that level's own mesh (compact: its vertices only, the boundary whole);
/// false stops the run there. A caller that only needs a verdict on the map
/// stops early when the coarse map already settles it: a boundary that
/// overlaps itself in several places, or an area distortion far over a
/// limit, mostly stays so on the finer levels, where nearly all of the
/// sweeps are (the segmentation's thresholds: chart/segment.cpp).
using MipsLevelCheck =
    std::function<bool(int level, const TriangleMesh& level_mesh, const std::vector<Vec2>& level_uv)>;

struct MipsMultilevelOptions {
  /// MIPS on the finest level (the input mesh): the accuracy of the result.
  /// Its time_limit_seconds is one deadline for all levels together.
  MipsOptions finest;
  /// Intermediate levels: sweeps there are cheap, and every one saves work
  /// on the next finer level (1e-5 left 5x more sweeps on the finest level
  /// of igea_front and face than 1e-6).
  double level_relative_tolerance = 1e-6;
  /// Sweep cap per intermediate level (rarely reached: 4-30 sweeps are typical).
  int level_max_sweeps = 100;
  /// The coarsest mesh is small but sets the global shape (a planar outline
  /// unfolds from the circle here): converge it.
  double coarsest_relative_tolerance = 1e-6;
  int coarsest_max_sweeps = 5000;
  /// Start the coarsest level from the least-squares conformal map
  /// (conformal.h) instead of the mean-value embedding on a circle, when it
  /// has no flipped triangle and no boundary crossing: its boundary has about
  /// the final shape already, where from the circle the sweeps must carry it
  /// there (1,700-3,000 of them on the coarsest level of a lionstatue chart,
  /// 30-100 from the conformal map).
  bool conformal_start = false;
  /// Stop coarsening when at most max(this, number of boundary vertices)
  /// interior vertices are left...
  int coarsest_interior_vertices = 200;
  /// ...or when a level removes less than this fraction of its interior vertices.
  double min_removed_fraction = 0.05;
  /// Hard cap on the number of levels (finest included).
  int max_levels = 40;
  /// A collapse may not create a 3D triangle with a smaller angle than
  /// min(this, the smallest angle of the star it replaces): coarse levels of
  /// slivers would give MIPS meaningless energies.
  double min_angle_degrees = 15.0;
  /// A collapse may not turn the normal of a triangle by more than this.
  double max_normal_turn_degrees = 60.0;
  /// Called after each coarser level (none: run to the finest).
  MipsLevelCheck keep_going;
};

/// One level of the hierarchy: its triangles (indices into the input mesh's
/// points) and the collapses (removed vertex v, target u) that turn it into
/// the next coarser level.
struct MipsLevel {
  std::vector<Triangle> triangles;
  std::vector<std::pair<int, int>> collapses;
};

/// levels[0] is the input mesh, levels.back() the coarsest (no collapses).
struct MipsHierarchy {
  std::vector<MipsLevel> levels;
};

/// Step 1 alone (exposed for tests and diagnostics). Precondition: `disk` is
/// a validated disk (require_disk) with non-degenerate triangles.
MipsHierarchy build_mips_hierarchy(const TriangleMesh& disk, const MipsMultilevelOptions& options = {});

/// Multiresolution free-boundary MIPS. `uv` is output only: it is resized to
/// one position per point of `disk` and overwritten (unreferenced points get
/// (0, 0)). The result has no flipped triangle. The MipsResult fields:
/// initial_mean_energy is that of the prolonged start of the finest level,
/// sweeps/converged those of the finest level, levels/level_sweeps/
/// level_vertices describe every level (index 0 = finest). If keep_going
/// stopped the run, MipsResult::stopped is set, mean_energy is +inf and `uv`
/// holds only the stopped level's vertices (the others are (0, 0)): not a
/// map of `disk`, so the promise of no flipped triangle does not hold.
/// Throws Error(InvalidArgument) for options out of range and
/// Error(NumericalFailure) if no valid embedding of a level can be found
/// (round-off on degenerate input; not observed on validated disks).
MipsResult mips_optimize_multilevel(const TriangleMesh& disk, std::vector<Vec2>& uv,
                                    const MipsMultilevelOptions& options = {});

}  // namespace scm
