// How faithfully a bake reproduces the input's colour: the baked base colour
// (sampled at the new texture coordinates) against the input's own
// (input_base_color) at the same surface point, at every remesh vertex and
// at random points of the finest level. The same surface point: a remesh
// vertex's is its location; a point inside a remesh triangle is the input
// point of its interpolated parameter position (walked from a corner).
#pragma once

#include "scm/core/mesh.h"
#include "scm/texture/bake.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace scm {

struct FidelityOptions {
  std::size_t samples = 100000;  ///< random points on the finest level, uniform by 3D area
  std::uint64_t seed = 1;
};

/// Absolute differences in 8-bit units (0 .. 255); per point the largest of
/// the R, G and B differences.
struct BakeFidelity {
  double mean = 0.0;
  double p99 = 0.0;  ///< 99th percentile
  double max = 0.0;
  std::size_t points = 0;  ///< remesh vertices + samples
};

/// `chart` and `texcoords` as baked (BakedTextures::texcoords of that
/// chart), `finest` the triangles of the finest level and `positions` the 3D
/// remesh vertices (for the area weights). COLOR_0 of the input multiplies
/// both sides alike: what is measured is the texture. Throws
/// Error(InvalidArgument) when the baked material has no base colour
/// texture or the sizes do not match.
BakeFidelity measure_bake_fidelity(const RawMesh& input, const BakeChart& chart, const std::vector<Triangle>& finest,
                                   const std::vector<Vec3>& positions, const std::vector<Vec2>& texcoords,
                                   const BakedTextures& baked, const FidelityOptions& options = {});

}  // namespace scm
