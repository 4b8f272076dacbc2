// glTF 2.0 (.gltf + .bin, .glb), Draco (.drc, KHR_draco_mesh_compression)
// and textured OBJ (+ .mtl + images) output of triangle meshes with
// per-vertex attributes, one mesh or a chain of levels of detail.
#pragma once

#include "scm/core/material.h"
#include "scm/core/mesh.h"

#include <string>
#include <vector>

namespace scm {

/// One level of detail to write.
struct LodMesh {
  TriangleMesh mesh;
  VertexAttributes attributes;  ///< each empty or one value per point
  /// MSFT_screencoverage of this level in a chain (see docs/lod-chains.md):
  /// the fraction of the screen height below which a viewer switches to the
  /// next coarser level; for the last level, the one below which nothing is
  /// drawn (0: always drawn). In [0, 1], not increasing along the chain
  /// (screen_coverage_from_errors gives such values). Ignored for a single mesh.
  double screen_coverage = 0.0;
  std::string name;  ///< node and mesh name; empty: "LOD<n>"
};

struct GltfWriteOptions {
  /// KHR_mesh_quantization (required): positions as int16 (or int8 with
  /// position_bits <= 8) on a grid of position_bits (2 .. 16) over the
  /// chain's bounding box, dequantized by the node's translation and uniform
  /// scale (the same for every level); texture coordinates as normalized
  /// uint16 when all lie in [0, 1], else float (normalized integers cannot
  /// hold them); normals and tangents as normalized int8; colours as
  /// normalized uint8 (color_bits <= 8) or uint16.
  bool quantize = false;
  /// KHR_draco_mesh_compression (required extension: no uncompressed
  /// fallback) with the bits below.
  bool draco = false;
  /// Draco's quantization bits per attribute (tangents take normal_bits);
  /// with quantize only position_bits and color_bits count, as above.
  int position_bits = 14, texcoord_bits = 12, normal_bits = 10, color_bits = 8;
  int draco_speed = 5;  ///< Draco's encoding speed, 0 (smallest) .. 10 (fastest)
  std::string generator = "libscm";
};

/// How screen_coverage_from_errors turns error bounds into MSFT_screencoverage.
struct ScreenCoverageOptions {
  double screen_height_px = 1080.0;  ///< the viewport height the chain is tuned for
  double tolerated_px = 1.0;         ///< the largest error, in pixels, a level may show
  /// The last level is not drawn below this many pixels of height (0: always drawn).
  double cull_below_px = 0.0;
};

/// MSFT_screencoverage values of a chain from each level's error bound
/// (`errors[l]`, a distance in the units of `diagonal`, the bounding-box
/// diagonal of the finest level). The object covers the fraction c of the
/// screen height when its diagonal spans c * screen_height_px pixels, so an
/// error e shows as e / diagonal * c * screen_height_px pixels; level l is
/// good while that is at most tolerated_px. Value l (where level l hands
/// over to l + 1) is therefore the largest coverage at which level l + 1 is
/// good, tolerated_px * diagonal / (errors[l + 1] * screen_height_px),
/// clamped to [c, 1] with c = cull_below_px / screen_height_px, the last value.
/// Errors are made non-decreasing first (a running maximum), so the values
/// never increase; errors[0] only takes part in that. Derivation:
/// docs/lod-chains.md. Throws Error(InvalidArgument) for no errors, a
/// negative or non-finite error, diagonal <= 0 or options out of range.
std::vector<double> screen_coverage_from_errors(const std::vector<double>& errors, double diagonal,
                                                const ScreenCoverageOptions& options = {});

/// The levels of a default chain of levels of detail, finest first, given
/// each level's triangle count (base first): LOD0 the finest level, each
/// next LOD the finest level with at most half the triangles of the one
/// before, up to `max_lods`. Uniform levels are each a quarter of the next,
/// so it takes them in turn; the coarser levels of an adaptive hierarchy
/// often hold nearly all its triangles (refinement stops early in most
/// places) and are skipped until the count has halved. Empty for no levels.
std::vector<int> default_lod_levels(const std::vector<std::size_t>& level_triangles, std::size_t max_lods = 4);

/// Checks GltfWriteOptions: bits in [1, 30] (Draco) / the quantization's
/// ranges, speed in [0, 10], not quantize and draco together. Throws
/// Error(InvalidArgument) saying what to change.
void check_gltf_write_options(const GltfWriteOptions& options);

/// Writes one glTF asset, .gltf (with a .bin beside it, named after the
/// file) or .glb by extension. One level: one node with one mesh. Several:
/// the first (finest) is the scene's node and carries MSFT_lod naming the
/// others, finest to coarsest, with MSFT_screencoverage in its extras, so a
/// viewer without the extension shows LOD0. `material` and `images` (any
/// image referenced by the material is embedded as PNG, in a bufferView of
/// the one buffer, also for .gltf) apply to every level; without a material
/// the meshes get glTF's default. A normal texture adds TANGENT (see
/// docs/lod-chains.md). Atomic (a failed write leaves nothing behind).
/// Throws Error(Io), Error(InvalidGeometry) for a non-finite point, or
/// Error(InvalidArgument) for an empty chain, a level without triangles,
/// attributes of the wrong size, coverages that increase along the chain,
/// a texture naming a missing image or a set other than TEXCOORD_0,
/// textures on a level without texture coordinates, or options out of range.
void write_gltf(const std::string& path, const std::vector<LodMesh>& levels, const Material* material,
                const std::vector<Image>& images, const GltfWriteOptions& options = {});

/// Writes a Draco bit-stream (.drc) of one mesh with its attributes, at the
/// bits of `options` (draco and quantize are ignored). Texture coordinates
/// are stored as (u, 1 - v), with the bottom-left origin of OBJ and PLY,
/// which is what draco_encoder makes of those files and draco_decoder gives
/// back to them (glTF's KHR_draco_mesh_compression keeps glTF's top-left
/// origin: write_gltf does not flip). Throws Error(Io), or
/// Error(InvalidArgument) as write_gltf, or for a build without Draco.
void write_drc(const std::string& path, const LodMesh& level, const GltfWriteOptions& options = {});

/// Writes an OBJ whose faces refer to texture coordinates and normals, with
/// `NAME.mtl` beside it and each image it uses as `NAME_<slot>.png`: Kd and
/// d from the base colour factor, Ke, Pr and Pm (MTL's PBR extension) from
/// the other factors, map_Kd (basecolor), map_Bump and norm (normal, with
/// -bm the normal scale), map_Ke (emissive), map_Pr and map_Pm (roughness
/// and metallic: the green and blue channels of glTF's metallic-roughness
/// texture, as grey images) for the present textures; `-clamp on` where a
/// texture clamps both ways. OBJ has no place for occlusion, mirrored
/// wrapping or vertex colours: they are left out. v is written as 1 - v
/// (OBJ's origin is the bottom-left corner). Every file atomically, the OBJ
/// last; a failure removes the files this call wrote. Throws Error(Io), or
/// Error(InvalidArgument) for a level write_gltf refuses, textures without
/// texture coordinates or a texture naming a missing image.
void write_obj_textured(const std::string& path, const LodMesh& level, const Material& material,
                        const std::vector<Image>& images);

}  // namespace scm
