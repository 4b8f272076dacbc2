// Any manifold, oriented triangle mesh as one subdivision-connectivity
// hierarchy, the way the paper names in Sec. 7: segment the surface into
// disk charts (chart/charts.h), remesh every chart with the disk pipeline,
// and merge the charts along the vertices of their shared boundaries.
//
// What makes the merge watertight at every level:
//   * chart boundaries are cut into curves between corners
//     (chart/charts.h: ChartCurve); every curve is sampled once, by 3D arc
//     length, and both charts beside it get those samples as the fixed
//     boundary vertices of their base meshes
//     (base/base_mesh.h: build_base_mesh_with_boundary);
//   * border adaption places a new boundary vertex at the 3D arc-length
//     midpoint of its edge along the chart's boundary, which is the curve:
//     the same point from both sides, made one vertex in the merge;
//   * adaptive refinement splits a curve alike on both sides: a boundary
//     edge one chart splits, the other is made to split too
//     (refine/adaptive_refine.h: BoundarySplitRule), round after round until
//     no chart adds a split. So no leaf is green-split across a chart
//     boundary and balance holds there as inside a chart.
// The merged base mesh is the union of the chart base meshes with the
// curve samples made one vertex each; the hierarchy follows from it and the
// charts' masks (refine/hierarchy.h: hierarchy_from_masks), so the .scm
// format carries it as any other.
#pragma once

#include "scm/base/base_mesh.h"
#include "scm/chart/charts.h"
#include "scm/core/mesh.h"
#include "scm/core/progress.h"
#include "scm/param/param_domain.h"
#include "scm/param/parametrize.h"
#include "scm/refine/refine.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace scm {

struct AtlasOptions {
  ChartOptions charts;
  /// The charts' base meshes start their Steiner points from farthest points
  /// on the surface (BaseMeshOptions::farthest_points_on_surface): a chart's
  /// map can shrink a limb a hundredfold, and a domain start left
  /// human_neutral's feet without a base vertex. Uniform level 4 of the
  /// eight surfaces of other/ gains in angle and Hausdorff distance with it.
  bool farthest_points_on_surface = true;
  /// Adaptive charts smooth with SmoothingOptions::surface_candidate as
  /// well (set either to use it): the 5th-percentile smallest angle of the
  /// adaptive remeshes of other/ at 0.1% is 16.0 to 22.7 degrees with both
  /// options, 6.2 to 17.8 without.
  bool surface_candidate = true;
  /// The charts' MIPS maps, those the segmentation checks included, start
  /// their coarsest level from the least-squares conformal map
  /// (ParametrizeOptions::conformal_start; set either to use it). From the
  /// circle, the coarsest level took three quarters of the segmentation's
  /// time on lionstatue and bun_zipper, and its slower boundary failed
  /// merges that pass from the conformal start (lionstatue: 10 charts
  /// instead of 16). Disks keep the circle: from the conformal start their
  /// adaptive remeshes are no better (demosthenes p05 12.2 -> 10.2 degrees).
  bool conformal_start = true;
  /// Base triangles planned per chart on average: the base edge length is
  /// the one of equilateral triangles of this count times the number of
  /// charts covering the surface, and every curve is sampled at it. 16
  /// rather than 8 took the 5th-percentile smallest angle at level 4 of every
  /// mesh of the corpus' other/ to 15 degrees or more (bun_zipper 12.3 ->
  /// 16.7, lionstatue 13.5 -> 20.8; docs/design/atlas.md), at 1.5 to 2 times
  /// the triangles per level.
  double base_triangles_per_chart = 16.0;
  /// At least this many base edges on a curve between two corners. A curve
  /// gets at least two where another curve joins the same two corners (else
  /// the merged base mesh would have two edges between them), four when it
  /// is closed; a short curve between close corners is best one edge (two
  /// tiny ones make slivers).
  int min_curve_segments = 1;
  /// A curve between two charts that turns by more than this in 3D (the
  /// angle between the curve on either side, 180 = straight, measured 3
  /// edges away) gets a corner there: a cube's corner where two of its
  /// sides are one chart. 0: none.
  double curve_corner_angle_degrees = 120.0;
  /// The base edge length is shortened (by 10% steps) until every chart's
  /// area holds at least this many equilateral base triangles per sample on
  /// its boundary: room for Steiner points, so that a long, thin chart is
  /// not fanned into slivers.
  double min_chart_fill = 4.0;
  /// Adaptive refinement: at most this many rounds of making the charts
  /// split their shared curves alike (each round refines only the charts
  /// that have a split to catch up on).
  int max_consistency_rounds = 16;
  /// Charts parametrized, given base meshes and refined at once, and the
  /// segmentation's threads (1 .. 64; replaces charts.threads); the result
  /// does not depend on it.
  int threads = 2;
};

/// One chart as the disk pipeline remeshed it.
struct AtlasChart {
  ChartMesh mesh;  ///< the chart as a disk of its own, with its input faces and vertices
  Parametrization param;
  std::unique_ptr<ParamDomain> domain;
  BaseMesh base;          ///< with the curve samples as its boundary vertices
  RefinedRemesh remesh;   ///< the chart's own hierarchy, in chart-local vertex ids
  std::vector<int> atlas_vertex;  ///< per vertex of remesh.hierarchy: its index in the merged hierarchy
};

struct AtlasRemesh {
  Charts charts;
  std::vector<AtlasChart> chart;
  /// The merged remesh: one hierarchy for the whole surface; locations are
  /// in the triangles of the whole input; boundary_s is -1 everywhere (the
  /// input may have many boundary loops).
  RefinedRemesh remesh;
  std::vector<int> base_chart;  ///< per triangle of the merged base mesh: its chart
  std::size_t curve_samples = 0;      ///< base vertices on curves, corners included
  int sharp_turns = 0;                ///< curves cut at sharp turns (each at one or more corners)
  int chord_splits = 0;               ///< curve samples added because a chart's chord strayed or crossed
  int consistency_rounds = 0;         ///< adaptive: rounds until both sides of every curve split alike
  double budget_bound = 0.0;          ///< RefineOptions::target_triangles: the bound the search settled on
  int budget_searches = 0;            ///< and the refinements of all charts it ran
  double seconds_segment = 0.0, seconds_parametrize = 0.0, seconds_base = 0.0, seconds_refine = 0.0;
};

/// Remeshes `surface` (manifold, consistently oriented, any genus, boundary
/// loops and components; as require_manifold returns it) chart by chart and
/// merges the charts. Throws Error(InvalidTopology) for a surface the
/// segmentation refuses (naming the element), Error(NumericalFailure) when a
/// chart cannot be remeshed (the message names the chart), and
/// Error(InvalidArgument) for options out of range.
AtlasRemesh remesh_atlas(const TriangleMesh& surface, const ParametrizeOptions& param, const BaseMeshOptions& base,
                         const RefineOptions& refine, const AtlasOptions& options = {},
                         const ProgressCallback& progress = {});

}  // namespace scm
