// The base mesh S^0_Omega (paper, Sec. 5.1): boundary corners found by an
// angle threshold, extra boundary vertices at equal 3D arc length, and a
// triangulation of the parameter domain with Steiner points whose triangles
// are close to equilateral (in the domain, which MIPS maps nearly
// conformally; on a chart's fixed boundary, between the lifted corners) and
// cover about equal input area.
#pragma once

#include "scm/core/mesh.h"
#include "scm/param/param_domain.h"

#include <cstddef>
#include <vector>

namespace scm {

struct BaseMeshOptions {
  /// A boundary vertex is a corner when the 3D angle between the boundary
  /// on either side of it is below this (180 = straight). The corpus calls
  /// < 120 degrees sharp. Range [0, 180]; 0 = no corners.
  double corner_angle_deg = 120.0;
  /// The angle is measured between points this fraction of the boundary
  /// length away on either side, not between adjacent edges: scanned
  /// boundaries are saw-toothed at the edge scale (igea_front.ply has 103
  /// per-edge "corners"), and only corners at the scale of the base mesh
  /// should shape it. Of two corners closer than this, only the sharper one
  /// counts, and boundary chords whose arc is shorter than twice this are
  /// not split for straying (max_chord_deviation). Range [0, 0.25]; 0 = the
  /// paper's angle between adjacent edges. 0.01 rather than 0.02 lets the
  /// chords follow the claws and legs of very non-convex MIPS domains
  /// (level 5 Hausdorff: alligator.obj 0.66% -> 0.26%, camel_b.obj 4.3% ->
  /// 1.3%, at 17 and 39 base triangles) and changes nothing on the other
  /// corpus disks but mountain.obj, which improves slightly.
  double corner_scale = 0.01;
  /// Approximate number of base triangles wanted; corners, boundary chords
  /// that must be split and the Steiner points their spacing needs (up to 4
  /// times this many triangles) may force more. The paper uses 4 for a head
  /// and 10 for its Fig. 10. 32 rather than 8 gives every triangle a smaller
  /// part of the domain to stretch over, so fewer of their children are
  /// thin (uniform level 5 of alligator.obj: 5th-percentile smallest angle
  /// 6.7 -> 19.1 degrees). With the shape and spacing rules, adaptive
  /// remeshes to 0.1% get 5-18% fewer triangles on seven of the nine shared
  /// disks (5-8% more on the other two; docs/design/triangle_shapes.md).
  /// Range [1, 1000].
  int target_triangles = 32;
  /// At most this many corners are kept: the sharpest, none closer than half
  /// the planned boundary spacing to a sharper one; finer boundary detail is
  /// recovered by border adaption. Range [0, 1000].
  int max_corners = 8;
  /// Boundary chords (straight in the parameter domain) are split at the
  /// arc-length midpoint of their boundary arc while the arc strays from the
  /// chord by more than this times the chord's length (0.5 = a half disk) or
  /// the planned base edge length, whichever is shorter: border adaption
  /// later moves chord midpoints onto the arc, which must not fold the base
  /// triangle over. Chords that cross a part of the boundary other than
  /// their own arc, or each other, are always split. Range [1e-3, 1e3].
  double max_chord_deviation = 0.5;
  /// The same bound for an arc that runs on the inner side of its chord,
  /// i.e. where the chord leaves the domain (a concave stretch of the free
  /// MIPS boundary). It is much tighter: the part of a base triangle outside
  /// the domain gets remesh vertices that have no surface point to lift to,
  /// and clamping them onto the boundary makes slivers (measured on the
  /// planar alligator.obj, level 5: 0.5 gives a 5th-percentile min angle of
  /// 0.0 deg and 2.4% Hausdorff error, 0.15 gives 10.1 deg and 0.66%; 0.1
  /// is no better there and pushes camel_b.obj past 30 base triangles).
  /// Range [1e-3, 1e3].
  double max_chord_outside_deviation = 0.15;
  /// Start the Steiner points' Lloyd iterations from farthest points on the
  /// surface (squared parameter distance times the map's local area ratio,
  /// 3D area per parameter area), not
  /// in the domain. Lloyd moves points only locally, and where a map shrinks
  /// a part a hundredfold (the feet at the end of a chart's legs) the domain
  /// distance gives it no point and a fan of slivers. The charts of an atlas
  /// use it (AtlasOptions::farthest_points_on_surface). A disk does not: its
  /// uniform level 5 of hand_lowres falls from 16.3 to 13.7 degrees with it,
  /// and adaptive camel_b at 1% keeps leaves over the bound at level 16
  /// (docs/design/adaptive_angles.md).
  bool farthest_points_on_surface = false;
};

struct BaseMesh {
  std::vector<Vec2> uv;             ///< parameter positions of the base vertices
  std::vector<Location> location;   ///< the same points located in the input
  std::vector<Triangle> triangles;  ///< counter-clockwise in the parameter domain
  /// Per vertex: arc length of the boundary point it sits on, or -1 for an
  /// interior (Steiner) vertex.
  std::vector<double> boundary_s;
  std::vector<char> is_corner;  ///< per vertex: chosen as a corner
  /// Corners found (after the suppression within corner_scale), before
  /// max_corners and the spacing trimmed them.
  int n_corners_found = 0;
};

/// Throws Error(InvalidArgument) naming the first option outside its
/// documented range (build_base_mesh checks this too; call it to fail early).
void check_base_mesh_options(const BaseMeshOptions& options);

/// Builds the base mesh on a parametrized disk.
///
/// Vertices: the nb boundary vertices first, in loop order (the domain on
/// their left) with boundary_s increasing, then the ni Steiner points; the
/// triangles satisfy F = 2 ni + nb - 2, are counter-clockwise in the parameter
/// domain, and their boundary edges are exactly the chords between
/// consecutive boundary vertices. See base_mesh.cpp for the steps.
///
/// Throws Error(InvalidArgument) for options out of range (the message names
/// the option and its range) and Error(NumericalFailure) if no valid
/// triangulation could be made (e.g. the parametrization's boundary overlaps
/// itself, paper Fig. 5).
BaseMesh build_base_mesh(const ParamDomain& domain, const BaseMeshOptions& options = {});

/// The base mesh of one chart of a larger surface (atlas/atlas.h): the
/// boundary vertices are given, at the arc lengths `boundary_s` of the
/// domain's boundary (strictly increasing, in [0, boundary_length())),
/// because the neighbouring chart shares them; corners, the boundary count
/// and the chord splits of build_base_mesh are not chosen here. When chords
/// must be split first (they stray from their arc or cross, as
/// build_base_mesh would split them), their indices (chord i runs from
/// vertex i to the next) go to `split_chords` and the result is empty; the
/// caller splits them on both sides and calls again. Without
/// `split_chords` that case throws Error(NumericalFailure). Otherwise as
/// build_base_mesh, with options.target_triangles as the chart's target,
/// but shapes judged between the lifted corners and only the target's
/// Steiner points (docs/design/triangle_shapes.md: measured on charts).
/// The chords of `boundary_s` that build_base_mesh_with_boundary would ask
/// to split, without building anything (cheap: the chord tests alone).
std::vector<std::size_t> chords_to_split(const ParamDomain& domain, const std::vector<double>& boundary_s,
                                         const BaseMeshOptions& options = {});

/// How many boundary vertices chord splitting may reach before it gives up:
/// finer chords converge to the boundary polygon, which is simple unless
/// the map overlaps itself, and then the splits would never end.
/// `vertices`: the boundary vertices planned, `loop_vertices`: those of the
/// input boundary loop.
std::size_t chord_split_limit(std::size_t vertices, std::size_t loop_vertices);

BaseMesh build_base_mesh_with_boundary(const ParamDomain& domain, const std::vector<double>& boundary_s,
                                       const BaseMeshOptions& options = {},
                                       std::vector<std::size_t>* split_chords = nullptr);

}  // namespace scm
