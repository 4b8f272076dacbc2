// Least-squares placement of a level of detail against the surface it
// stands for. The remesh interpolates: every vertex lies on the input, so a
// coarse level's flat triangles cut chords through curved regions, inside on
// convex parts and outside on concave ones. A LOD shipped as a mesh of its
// own need not interpolate. Fitting moves its vertices (connectivity fixed)
// to minimise the squared distance both ways, the error a LOD is judged by:
//
//   E(x) = sum over input samples p  of w_p |M(x)(b_p) - p|^2      (input -> mesh)
//        + sum over mesh samples q   of w_q |M(x)(b_q) - c(q)|^2   (mesh -> input)
//        + lambda * sum over edges ij of w |(x_i - x_j) - (x0_i - x0_j)|^2
//
// where M(x)(b) is the point at barycentric b of the mesh with vertex
// positions x, b_p the nearest point of p on the mesh and c(q) the nearest
// point of q on the input. With the correspondences held, E is quadratic in
// x: one sparse symmetric solve (three right-hand sides) per round, then the
// correspondences are found again (an ICP iteration, Hoppe et al. 1993's
// E_dist with fixed projections). The edge term keeps the displacement
// smooth where samples are few. Weights are areas, so each direction counts
// by the surface it covers, independent of sample counts; each round
// reweights them towards the far points (FitOptions::far_weight).
//
// No triangle turns over: a triangle whose normal leaves the hemisphere of
// its interpolating normal pulls its vertices back towards their starting
// positions (halving the step) until none does.
#pragma once

#include "scm/core/mesh.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace scm {

struct FitOptions {
  /// Rounds of correspondence search and solve; the second to fourth gain
  /// most of what the correspondences' change is worth.
  int iterations = 4;
  /// Area-uniform samples of the input, drawn once for all rounds; 0: 8 per
  /// triangle of the mesh fitted, at least 20,000 and at most 1,000,000.
  std::size_t input_samples = 0;
  /// Weight of the edge term relative to the data terms (per unit area).
  double smoothness = 0.02;
  /// Each term's weight times (d / rms)^far_weight, d its distance at the
  /// round's correspondences: a fit between least squares
  /// (0) and the largest distance, since a LOD is judged by both. 0.5 gave
  /// 1-3% lower RMS distance on six corpus disks at 1/8 of their triangles,
  /// the Hausdorff distance -7% to +14%; 1 lowered the Hausdorff distance on
  /// three and raised it on three (docs/design/lod_budget.md).
  double far_weight = 0.5;
  std::uint64_t seed = 1;
};

struct FitStats {
  int iterations = 0;
  /// Vertices held short of their least-squares position so that no
  /// triangle turned over (counted over all rounds, each vertex once).
  std::size_t held_back_vertices = 0;
  /// The energy's data terms before and after, as an area-weighted RMS
  /// distance (both directions, at the correspondences of the first and of
  /// the last round).
  double rms_before = 0.0;
  double rms_after = 0.0;
};

/// `mesh` with its vertices moved to fit `surface` in the least-squares
/// sense above; triangles and vertex order are kept. Throws
/// Error(InvalidArgument) when either mesh has no triangles or an option is
/// out of range (iterations 0-100, smoothness and far_weight finite and in
/// [0, 1e6] and [0, 4], at most 10^8 samples), and Error(InvalidGeometry)
/// for non-finite coordinates.
TriangleMesh fit_to_surface(const TriangleMesh& mesh, const TriangleMesh& surface, const FitOptions& options = {},
                            FitStats* stats = nullptr);

}  // namespace scm
