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
  /// the fraction of the screen height below which a viewer may switch to
  /// the next coarser level. Ignored for a single mesh and for the last level.
  double screen_coverage = 0.0;
  std::string name;  ///< node and mesh name; empty: "LOD<n>"
};

struct GltfWriteOptions {
  /// KHR_mesh_quantization: positions as normalized int16 (or int8 with
  /// position_bits <= 8) with the dequantization in the node's transform,
  /// texture coordinates as normalized uint16, normals as normalized int8.
  bool quantize = false;
  /// KHR_draco_mesh_compression (required extension: no uncompressed
  /// fallback) with the bits below.
  bool draco = false;
  int position_bits = 14, texcoord_bits = 12, normal_bits = 10, color_bits = 8;
  int draco_speed = 5;  ///< Draco's encoding speed, 0 (smallest) .. 10 (fastest)
  std::string generator = "libscm";
};

/// Checks GltfWriteOptions: bits in [1, 30] (Draco) / the quantization's
/// ranges, speed in [0, 10], not quantize and draco together. Throws
/// Error(InvalidArgument) saying what to change.
void check_gltf_write_options(const GltfWriteOptions& options);

/// Writes one glTF asset, .gltf (with a .bin beside it, named after the
/// file) or .glb by extension. One level: one node with one mesh. Several:
/// the first (finest) is the scene's node and carries MSFT_lod naming the
/// others, finest to coarsest, with MSFT_screencoverage in its extras, so a
/// viewer without the extension shows LOD0. `material` and `images` (any
/// image referenced by the material is embedded as PNG) apply to every
/// level; without a material the meshes get glTF's default. Atomic (a
/// failed write leaves nothing behind). Throws Error(Io), or
/// Error(InvalidArgument) for an empty chain, attributes of the wrong size
/// or options out of range.
void write_gltf(const std::string& path, const std::vector<LodMesh>& levels, const Material* material,
                const std::vector<Image>& images, const GltfWriteOptions& options = {});

/// Writes a Draco bit-stream (.drc) of one mesh with its attributes, at the
/// bits of `options` (draco and quantize are ignored). Throws Error(Io), or
/// Error(InvalidArgument) as write_gltf.
void write_drc(const std::string& path, const LodMesh& level, const GltfWriteOptions& options = {});

/// Writes an OBJ whose faces refer to texture coordinates and normals, with
/// `NAME.mtl` beside it (Kd from the base colour factor, map_Kd, map_Bump /
/// norm, map_Ke for the present textures) and each image used as
/// `NAME_<slot>.png`. Every file atomically. Throws Error(Io).
void write_obj_textured(const std::string& path, const LodMesh& level, const Material& material,
                        const std::vector<Image>& images);

}  // namespace scm
