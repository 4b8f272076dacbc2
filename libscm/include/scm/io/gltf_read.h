// glTF 2.0 (.gltf with external, embedded or data-URI buffers; .glb) and
// standalone Draco (.drc) input. A glTF asset stores its surface split at UV
// and normal seams and per primitive, so the surface's topology is found by
// welding equal positions, while every face corner keeps its own texture
// coordinates, normal and colour (RawMesh's per-corner arrays). Materials
// and their images come along, decoded to RGBA8.
#pragma once

#include "scm/core/mesh.h"

#include <string>
#include <vector>

namespace scm {

struct GltfReadOptions {
  /// Which mesh: empty takes every mesh the default scene's nodes use; else a
  /// mesh name, or a decimal index into the asset's meshes.
  std::string mesh;
  /// Which primitive of the chosen mesh(es): -1 takes all.
  int primitive = -1;
  /// Positions in the world space of the default scene (every node's
  /// transform applied, instances repeated); false keeps each mesh in its
  /// own space and ignores nodes (each selected mesh taken once).
  bool apply_transforms = true;
  /// Merge corners with exactly equal positions (after transforms) into one
  /// vertex. false keeps the vertices as stored (each primitive apart).
  bool weld = true;
};

/// What the reader took, for the tools to say.
struct GltfReadReport {
  /// One line per primitive taken, e.g. "mesh 0 'LOD3spShape' primitive 0:
  /// 4212 triangles, material 0 'blinn3-fx', node 'LOD3sp'".
  std::vector<std::string> taken;
  std::size_t stored_vertices = 0;  ///< vertices as stored, over the primitives taken
  std::size_t welded_vertices = 0;  ///< after welding (= stored without it)
};

/// Reads a .gltf or .glb file. Triangles, triangle strips and fans (these
/// two converted to triangles); indexed or not, every index and attribute
/// component type glTF allows (normalized integers, KHR_mesh_quantization),
/// sparse accessors, primitives compressed with KHR_draco_mesh_compression
/// (decoded with the Draco library). Points and lines are refused by name,
/// so is a selection that takes no triangle. Faces keep the primitives'
/// order; a face whose corners weld to a repeated vertex is kept (validation
/// names it). TEXCOORD_n, NORMAL and COLOR_0 become per-corner arrays;
/// normals and tangents are transformed with the node (inverse transpose).
/// Throws Error(Io) naming the file and what is wrong (unreadable, not
/// glTF, a buffer missing or short, an accessor out of range, an extension
/// it requires that is not supported, a selection that does not exist).
RawMesh read_gltf(const std::string& path, const GltfReadOptions& options = {}, GltfReadReport* report = nullptr);

/// Reads a Draco bit-stream (.drc, as draco_encoder writes): a triangle
/// mesh (a point cloud is refused by name), with its texture coordinates,
/// normals and colours as per-corner attributes; welded by position unless
/// `weld` is false. Throws Error(Io).
RawMesh read_drc(const std::string& path, bool weld = true, GltfReadReport* report = nullptr);

}  // namespace scm
