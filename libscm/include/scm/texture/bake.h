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
#include "scm/refine/refine.h"

#include <array>
#include <cstdint>
#include <vector>

namespace scm {

struct BakeOptions {
  /// Width and height of every baked texture, texels (16 .. 8192). 1024: the
  /// smallest size at which Duck_front.glb (512 x 512 input) stays within
  /// mean 2 / p99 12 (8-bit units) with margin for uniform and adaptive
  /// remeshes alike (docs/design/texture_baking.md has the table). An input
  /// with finer textures needs a larger size.
  int size = 1024;
  int gutter = 4;   ///< texels of margin around each chart, filled from its border (0 .. 64)
  int threads = 2;  ///< worker threads over texel rows (1 .. 64); the result does not depend on it
  ProgressCallback progress;
};

/// One chart of a remesh: the parameter domain of its input triangles and
/// where its remesh vertices lie in it.
struct BakeChart {
  const ParamDomain* domain = nullptr;
  /// Per remesh vertex of the chart (RefinedRemesh::locations).
  const std::vector<Location>* locations = nullptr;
  /// Remesh triangles to cover, indices into *locations: the union of every
  /// level's triangles, so that each level finds texels under all of it. A
  /// texel is baked for the first triangle that covers it (its walk starts
  /// at a corner of that triangle: list small triangles first).
  std::vector<Triangle> triangles;
  /// Input face (RawMesh::faces index) of each triangle of
  /// domain->surface(); empty: the same index (a disk remeshed whole).
  std::vector<int> input_faces;
};

/// What a texel of the baked textures holds (BakedTextures::coverage).
enum class TexelState : std::uint8_t {
  Empty = 0,   ///< under no triangle and beyond the gutter: a neutral colour
  Baked = 1,   ///< sampled from the input (a bilinear lookup inside a triangle may read it)
  Gutter = 2,  ///< filled by dilation from the baked texels around it
};

struct BakedTextures {
  /// Per chart, per remesh vertex: its atlas position in [0, 1]^2.
  std::vector<std::vector<Vec2>> texcoords;
  /// The material of the input's first face with every texture slot its
  /// faces use re-baked onto TEXCOORD_0 (ClampToEdge). A slot's factors (and
  /// normal scale, occlusion strength) are carried when every material the
  /// faces use has the same ones; when they differ they are multiplied into
  /// the baked texels and set to neutral (1, or 1 1 1 for emissive).
  Material material;
  /// The baked textures; two slots whose bakes are identical (an
  /// occlusion-roughness-metallic image) share one.
  std::vector<Image> images;
  /// Per texel (row-major from the top, size * size), the same for every image.
  std::vector<TexelState> coverage;
};

/// The chart of a whole-disk remesh: its domain, the locations of its
/// vertices and the union of the triangles of every level (each once,
/// finest level first: the first triangle that covers a texel bakes it).
/// The result points into `domain` and `remesh`, which must outlive it.
BakeChart bake_chart(const ParamDomain& domain, const RefinedRemesh& remesh);

/// Throws Error(InvalidArgument) for options out of range.
void check_bake_options(const BakeOptions& options);

/// Bakes the textures of `input`'s materials (base colour, metallic-
/// roughness, normal, occlusion, emissive, where present) for the charts.
/// Normal maps are re-expressed in the tangent frames of the new
/// coordinates. Texture coordinates are per corner (corner_texcoords[set]),
/// or per vertex (texcoords) for set 0. Throws Error(InvalidArgument) when
/// the input has no textured material, a slot's texture coordinates or
/// image are missing, or the charts do not fit in the texture.
BakedTextures bake_textures(const RawMesh& input, const std::vector<BakeChart>& charts,
                            const BakeOptions& options = {});

/// The input's colour at a surface point of input face `face`: the base
/// colour factor times the base colour texture at the interpolated texture
/// coordinates (bilinear, with the texture's wrap modes), times COLOR_0
/// where present. The product is taken in linear light as glTF defines it
/// and returned sRGB-encoded like the texture (so with factor 1 and no
/// COLOR_0 it is the texture's value as stored); alpha is linear. Each
/// component in [0, 1]. For fidelity checks.
Vec4 input_base_color(const RawMesh& input, int face, const std::array<double, 3>& bary);

/// Bilinear sample of an image at texture coordinates uv (glTF convention:
/// (0, 0) top left), wrap modes applied; RGBA in [0, 1].
Vec4 sample_bilinear(const Image& image, Vec2 uv, TextureWrap wrap_s, TextureWrap wrap_t);

}  // namespace scm
