// Textures through the remesh. A remesh triangle may straddle a UV seam of
// the input, so the input's texture coordinates cannot be interpolated onto
// it. The remesh has its own seamless, low-distortion parametrization, the
// MIPS domain: each chart's domain is laid out in [0, 1]^2 with a gutter,
// every remesh vertex gets its domain position there as TEXCOORD_0, and new
// textures are filled texel by texel by sampling the input surface point the
// texel maps to (input triangle, barycentrics, the input's UV there, the
// input texture, bilinear). Every level of the hierarchy shares them.
#pragma once

#include "scm/core/material.h"
#include "scm/core/mesh.h"
#include "scm/core/progress.h"
#include "scm/param/param_domain.h"

#include <vector>

namespace scm {

struct BakeOptions {
  int size = 1024;   ///< width and height of every baked texture, texels (16 .. 8192)
  int gutter = 4;    ///< texels of margin around each chart, filled from its border (mip-map safe)
  ProgressCallback progress;
};

/// One chart of a remesh: the parameter domain of its input triangles and
/// where its remesh vertices lie in it.
struct BakeChart {
  const ParamDomain* domain = nullptr;
  /// Per remesh vertex of the chart (RefinedRemesh::locations).
  const std::vector<Location>* locations = nullptr;
  /// Remesh triangles to cover, indices into *locations: the union of every
  /// level's triangles, so that each level finds texels under all of it.
  std::vector<Triangle> triangles;
  /// Input face (RawMesh::faces index) of each triangle of
  /// domain->surface(); empty: the same index (a disk remeshed whole).
  std::vector<int> input_faces;
};

struct BakedTextures {
  /// Per chart, per remesh vertex: its atlas position in [0, 1]^2.
  std::vector<std::vector<Vec2>> texcoords;
  /// The input's first material with every texture slot it uses re-baked
  /// onto TEXCOORD_0, its factors carried; images: the baked textures.
  Material material;
  std::vector<Image> images;
};

/// Throws Error(InvalidArgument) for options out of range.
void check_bake_options(const BakeOptions& options);

/// Bakes the textures of `input`'s materials (base colour, metallic-
/// roughness, normal, occlusion, emissive, where present) for the charts.
/// Normal maps are re-expressed in the tangent frames of the new
/// coordinates. Throws Error(InvalidArgument) when the input has no
/// textured material or its per-corner texture coordinates are missing.
BakedTextures bake_textures(const RawMesh& input, const std::vector<BakeChart>& charts, const BakeOptions& options = {});

/// The input's colour at a surface point: the base colour factor times the
/// base colour texture at the interpolated texture coordinates (bilinear,
/// with the texture's wrap modes), times COLOR_0 where present; RGBA as
/// stored (sRGB for the texture part), each in [0, 1]. For fidelity checks.
Vec4 input_base_color(const RawMesh& input, int face, const std::array<double, 3>& bary);

/// Bilinear sample of an image at texture coordinates uv (glTF convention:
/// (0, 0) top left), wrap modes applied; RGBA in [0, 1].
Vec4 sample_bilinear(const Image& image, Vec2 uv, TextureWrap wrap_s, TextureWrap wrap_t);

}  // namespace scm
