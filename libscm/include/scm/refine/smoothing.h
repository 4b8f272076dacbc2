// Density-weighted umbrella smoothing in the parameter domain (paper Sec.
// 5.3, eq. 2):
//
//   p_i <- (1 - w) p_i + w / (sum_j d_j) * sum_j d_j p_j,
//
// over the neighbours p_j of an interior vertex p_i, with the density d_j
// of a neighbour = the 3D area of the lifted triangles around it. Pulling
// p_i towards neighbours whose triangles are large in 3D shrinks those
// triangles, so the iteration equalises triangle sizes on the surface, which
// a scale-invariant parametrization such as MIPS leaves unequal. Densities
// are recomputed after every iteration; boundary vertices do not move. On
// adaptive levels a second target can compete with eq. (2), the neighbours'
// plain average on the surface (SmoothingOptions::surface_candidate).
#pragma once

#include "scm/core/mesh.h"
#include "scm/param/param_domain.h"

#include <cstddef>
#include <vector>

namespace scm {

struct SmoothingOptions {
  /// The relaxation factor w of eq. (2). 1 moves a vertex all the way to the
  /// weighted average; smaller values damp the iteration.
  double omega = 1.0;
  /// Iteration cap per level. Each level starts from the smoothed coarser
  /// level, so only short-wavelength errors are left and few sweeps suffice.
  int max_iterations = 40;
  /// Stop when no vertex moves by more than this fraction of the mean
  /// parameter edge length in one iteration.
  double tolerance = 1e-3;
  /// After smoothing, passes over the vertices whose star is still
  /// inverted, each moved to the best point of a small search over its
  /// ring (fewest inverted triangles, then the largest smallest one). 0: none.
  /// Uniform refinement only: on adaptive levels they cost the error bound.
  int untangle_passes = 8;
  /// Adaptive refinement only: every move also tries the plain average of
  /// the neighbours on the surface (their 3D positions, mapped back through
  /// the star's least-squares linear map) and keeps whichever of the two
  /// gives the vertex's star the larger smallest 3D angle. Eq. (2) evens out
  /// areas, not shapes, and a deep patch of an adaptive remesh inherits the
  /// shapes its coarse triangles got from the map. The charts of an atlas
  /// use it (AtlasOptions::surface_candidate): at 0.1%, with the base
  /// meshes' farthest_points_on_surface, the 5th-percentile smallest angle
  /// of spot, rocker-arm and human_neutral rises from 10.3, 11.3 and 6.2 to
  /// 21.0, 21.2 and 16.0 degrees. Off by default on a disk: alone it helps
  /// eight of the nine shared disks but leaves camelhead anywhere from 5.9
  /// to 19.2 degrees for bounds from 0.095% to 0.11%
  /// (docs/design/adaptive_angles.md).
  bool surface_candidate = false;
  /// The cautious variant: a surface move is a candidate only where its
  /// point ends nearer the neighbours' average than the vertex was (the
  /// star's linear map can be far off where the map shrinks a part by
  /// orders of magnitude). refine_adaptive with an error bound (not a
  /// triangle budget of its own) falls back to it, and then to eq. (2)
  /// alone, when a remesh leaves leaves over the bound at the maximum level
  /// (with the candidate on disks, hand_lowres at 0.1% had 22 of them,
  /// 0.25% from the input; cautious, it met the bound at 14.6 degrees, eq.
  /// (2) alone 6.4; camel_b at 0.5% needed eq. (2) alone).
  bool surface_candidate_must_approach = false;
};

struct SmoothingStats {
  int iterations = 0;
  double last_max_move = 0.0;      ///< relative to the mean parameter edge length
  std::size_t rejected_moves = 0;  ///< moves shortened or refused to keep triangles unflipped
  std::size_t clamped_moves = 0;   ///< moves shortened or refused because they left the domain
  std::size_t untangled_moves = 0;  ///< moves of the untangling passes
};

/// Smooths the interior vertices of `triangles` in place. `locations` holds
/// one Location per vertex (the remesh vertex's point in the input, see
/// ParamDomain); `movable[i]` says whether vertex i may move (interior).
/// Where a vertex's star is valid (all its triangles counter-clockwise in
/// the parameter domain), no move inverts one of them: such a move is
/// shortened or refused. Where the star is already tangled (border adaption
/// on a concave boundary can do that), a move is taken only if it leaves
/// fewer inverted triangles, and then it may also slide the vertex along the
/// domain boundary. Moves that would leave the domain are otherwise refused.
///
/// `density_scale`, if not empty, has one factor per triangle that its 3D
/// area is multiplied by before it counts towards the densities of its
/// corners. Adaptive refinement (Sec. 5.4) uses it to measure densities on a
/// common level: a triangle k levels coarser than the finest covers 4^k
/// finest ones, so its area is divided by 4^k.
///
/// `keep_valid`, if not empty, holds more triangles on the same vertices
/// (the coarser levels of a hierarchy): moves keep them as unflipped as
/// `triangles`, but they count towards no density. A level's vertices are
/// its coarser levels' too, so a move that is harmless on the fine level
/// could otherwise fold a coarse triangle over it.
SmoothingStats smooth_density_weighted(const ParamDomain& domain, const std::vector<Triangle>& triangles,
                                       std::vector<Location>& locations, const std::vector<char>& movable,
                                       const SmoothingOptions& options = {},
                                       const std::vector<double>& density_scale = {},
                                       const std::vector<Triangle>& keep_valid = {});

}  // namespace scm
