// The one entry point of the remesher: a validated disk in, a
// subdivision-connectivity hierarchy out, following the pipeline of the
// paper (Labsik, Hormann, Greiner): parametrize (Sec. 4) -> base mesh (5.1)
// -> refine, uniformly or adaptively to an error bound, with border
// adaption and density-weighted smoothing (5.2-5.4)
// -> lift (5.3).
#pragma once

#include "scm/atlas/atlas.h"
#include "scm/base/base_mesh.h"
#include "scm/core/mesh.h"
#include "scm/core/progress.h"
#include "scm/metrics/quality.h"
#include "scm/param/param_domain.h"
#include "scm/param/parametrize.h"
#include "scm/refine/refine.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace scm {

/// The smallest base mesh a budget gets (RemeshOptions::budget_base_divisor).
inline constexpr int kMinBudgetBaseTriangles = 8;

struct RemeshOptions {
  ParametrizeOptions param;
  BaseMeshOptions base;
  RefineOptions refine;
  /// remesh_surface on anything but a disk: the charts and how the curves
  /// between them are sampled.
  AtlasOptions atlas;
  /// A disk with a triangle budget (refine.target_triangles): a base mesh of
  /// budget / budget_base_divisor triangles, at least kMinBudgetBaseTriangles
  /// and at most 1000, instead of base.target_triangles: about 2.5 levels of
  /// refinement above it on average, and a small budget is not spent on the
  /// base. A base that only follows the surface's size leaves the dyadic
  /// splits of a handful of triangles to spread the budget: at 1/8 of the
  /// input's triangles, 32 instead of 8 base triangles (then the default) took the
  /// fitted LOD's RMS distance from 1.75 to 1.47 times meshoptimizer's on
  /// camelhead, 0.94 to 0.80 on face, and its Hausdorff distance from 2.09 to
  /// 1.67 times on igea_front (docs/design/lod_budget.md). 0: leave
  /// base.target_triangles as it is (scm-remesh does so when --base-triangles
  /// is given).
  double budget_base_divisor = 32.0;
  /// Refuse a remesh with folds (metrics/quality.h: triangles turned over
  /// in their parameter domain, or without area) on any level: Error(
  /// NumericalFailure) with the counts. Off: RemeshResult::folds has them,
  /// and remesh_to_scm says so in a note. Folds come where an edge spans a
  /// notch of a free boundary or refinement squeezes vertices across a long
  /// thin or sharply pointed part of the domain; smoothing untangles most
  /// (SmoothingOptions::untangle_passes), not all: a few of the corpus's
  /// remeshes keep some, so refusing them is the caller's choice.
  bool refuse_folds = false;
  /// The memory a run may take, in bytes; 0: this machine's physical
  /// memory. A run's peak is estimated before it starts (about 16 MB, 400
  /// bytes per input triangle and 300 per finest remesh triangle, measured):
  /// an input that alone needs more is refused, and refine.max_triangles is
  /// lowered to what the rest allows (its messages then name this limit;
  /// through charts, it is the limit of all charts together).
  std::uint64_t max_memory_bytes = 0;
  /// The time a run may take, in seconds (0: no limit). The MIPS solver
  /// gets at most half of it (param.mips.time_limit_seconds, if lower,
  /// stays): stopped there, its map is valid and RemeshResult::notes says
  /// so. A run still going when the limit is reached stops at the next
  /// progress report on the calling thread (through charts: between the
  /// charts' stages, not within a chart's) with Error(NumericalFailure)
  /// naming the stage.
  double time_limit_seconds = 0.0;
  ProgressCallback progress;  ///< forwarded to every stage
};

/// The base mesh options remesh() builds a disk's base mesh with: options.
/// base, with the budget's size (budget_base_divisor) where there is one.
BaseMeshOptions base_options_for(const RemeshOptions& options);

struct RemeshTimings {
  double parametrize = 0.0, base_mesh = 0.0, refine = 0.0, total = 0.0;  ///< seconds
};

struct RemeshResult {
  Parametrization param;                ///< the parametrization of the input (uv per input vertex)
  BaseMesh base;                        ///< S^0 in the parameter domain as built; smoothing later moves its
                                        ///< interior vertices (remesh.locations has where they end up)
  RefinedRemesh remesh;                 ///< the hierarchy and where each vertex lies in the input
  std::unique_ptr<ParamDomain> domain;  ///< M_Omega, for lifting further points
  RemeshTimings timings;
  /// Set when remesh_surface went through charts (the surface is not a
  /// disk): every chart's parametrization, domain, base mesh and remesh;
  /// the merged remesh is moved to `remesh` (atlas->remesh is left empty).
  /// Then `domain` is null, `base`
  /// holds only the merged base triangles and `param` sums up the charts'
  /// maps (mean_energy: the worst chart's; seconds: all of them).
  std::unique_ptr<AtlasRemesh> atlas;
  /// Per level, base first: its folds (count_folds against the input).
  std::vector<FoldCount> folds;
  /// What a solver left unfinished, for the tools to say: the MIPS map
  /// stopped at its sweep cap or time limit before converging; smoothing
  /// stopped at its iteration cap with vertices still moving far (more than
  /// ten times its tolerance per iteration).
  std::vector<std::string> notes;
};

/// Remeshes a validated topological disk (see topology/validate.h:
/// require_disk). Throws Error(NumericalFailure) when the parametrization is
/// unusable (e.g. a harmonic map with flipped triangles) or the remesh
/// folds (RemeshOptions::refuse_folds), and
/// Error(InvalidArgument) for options out of range.
RemeshResult remesh(const TriangleMesh& disk, const RemeshOptions& options = {});

/// Remeshes any manifold, consistently oriented surface (topology/validate.h:
/// require_manifold): a disk as remesh() does, anything else (closed, with
/// holes, of any genus, in several components) through disk charts merged
/// along their shared boundaries (atlas/atlas.h), into one watertight
/// hierarchy. Throws as remesh() and remesh_atlas() do.
RemeshResult remesh_surface(const TriangleMesh& surface, const RemeshOptions& options = {});

/// Draws the parameter domain of a remesh as SVG (io/svg.h): its outline,
/// the input's edges when there are at most 20,000 triangles, level 2 (or
/// the finest, if lower; an adaptive remesh: its finest) and the base mesh
/// where smoothing left it, all in the plane. `input` is the disk that was
/// remeshed. Throws Error(Io), and Error(InvalidArgument) for a remesh made
/// through charts (it has one domain per chart, not one).
void write_param_svg(const std::string& path, const RemeshResult& result, const TriangleMesh& input);

}  // namespace scm
