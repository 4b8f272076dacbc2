// glTF 2.0 (.gltf with external, embedded or data-URI buffers; .glb) and
// standalone Draco (.drc) input. A glTF asset stores its surface split at UV
// and normal seams and per primitive, so the surface's topology is found by
// welding equal positions, while every face corner keeps its own texture
// coordinates, normal and colour (RawMesh's per-corner arrays). Materials
// and their images come along, decoded to RGBA8.
#pragma once

#include "scm/core/mesh.h"
#include "scm/io/mesh_io.h"

#include <string>
#include <vector>

namespace scm {

struct GltfReadOptions {
  /// Which mesh: empty takes every mesh the default scene's nodes use; else
  /// every mesh of that name, or (when no mesh has it) the mesh of that
  /// decimal index. A chosen mesh the scene does not place is taken once in
  /// its own space, with a warning.
  std::string mesh;
  /// Which primitive of the chosen mesh(es): -1 takes all (meshes without
  /// that primitive are skipped; none having it is an error).
  int primitive = -1;
  /// Positions in the world space of the default scene (every node's
  /// transform applied, instances repeated); false keeps each mesh in its
  /// own space and ignores nodes (each selected mesh taken once).
  bool apply_transforms = true;
  /// Merge corners with exactly equal positions (after transforms) into one
  /// vertex, numbered in order of first appearance. false keeps the vertices
  /// as stored (each primitive apart, also vertices no triangle uses).
  bool weld = true;
  /// The largest input taken (the .gltf or .glb, each buffer or image
  /// file it names, and the vertices and faces read).
  ReadLimits limits;
};

/// What the reader took, for the tools to say.
struct GltfReadReport {
  /// One line per primitive taken (per instance), e.g. "mesh 0 'LOD3spShape'
  /// primitive 0: 4212 triangles, material 0 'blinn3-fx', node 2" (", Draco"
  /// after the material for a compressed one; "node 'name'" when it has one).
  std::vector<std::string> taken;
  std::size_t stored_vertices = 0;  ///< vertices as stored, over the primitives taken
  std::size_t welded_vertices = 0;  ///< after welding (= stored without it)
};

/// Reads a .gltf or .glb file (told apart by content, not extension; the
/// .bin and image files of a .gltf are looked up beside it). Triangles,
/// triangle strips and fans (these two converted to triangles, strips
/// keeping their alternating winding; their joints, triangles with a
/// repeated index, dropped); indexed or not, every index and attribute
/// component type glTF allows (normalized integers, KHR_mesh_quantization),
/// byteStride, sparse accessors, primitives compressed with
/// KHR_draco_mesh_compression (decoded with the Draco library; triangles
/// from the stream, attributes by the extension's ids, any others from
/// their accessors). Points and lines are refused by name when selected by
/// primitive index, or when nothing else is left; in a merge they are left
/// out with a warning. Faces keep the primitives' order; a face whose
/// corners weld to a repeated vertex is kept (validation names it).
/// Attributes: TEXCOORD_n, NORMAL and COLOR_0 (RGBA, alpha 1 for RGB)
/// become per-corner arrays (corner k of face f at 3 f + k); RawMesh's
/// per-vertex texcoords and normals stay empty. Normals are transformed with
/// the node (inverse transpose, renormalized); a mirroring node flips the
/// winding. Where only some primitives have an attribute, the others get
/// glTF's defaults (flat normals, white, UV 0) and a warning. TANGENT,
/// JOINTS_n, WEIGHTS_n, skins and morph targets are not applied.
/// Materials: RawMesh::materials is the asset's materials in its order
/// (face_materials holds glTF material indices), plus one default Material
/// appended when a primitive taken has none; RawMesh::images the images
/// their textures use, decoded to RGBA8 (16-bit PNGs reduced to 8 bits). A
/// texture whose image is missing or does not decode is left out with a
/// warning, as is every optional extension it does not support (e.g.
/// KHR_texture_transform).
/// Throws Error(Io) naming the file and what is wrong (unreadable, not
/// glTF, a truncated GLB, a buffer missing or short, an accessor or
/// bufferView out of range, an index naming no vertex, a cycle in the node
/// hierarchy, an extension it requires that is not supported, Draco data
/// in a build without Draco, a selection that does not exist); tinygltf's
/// own error text is included where it found the problem.
RawMesh read_gltf(const std::string& path, const GltfReadOptions& options = {}, GltfReadReport* report = nullptr);

/// Reads a Draco bit-stream (.drc, as draco_encoder writes): a triangle
/// mesh (a point cloud is refused by name), with its texture coordinates,
/// normals and first colour attribute as per-corner attributes (integer
/// colours normalized); welded by position unless `weld` is false. No
/// materials. Texture coordinates are taken to have OBJ's origin (bottom
/// left, as draco_encoder keeps it from an OBJ and write_drc writes it) and
/// turned to glTF's (v -> 1 - v). Throws Error(Io), also in a build without
/// Draco, and for a file or mesh over `limits`.
RawMesh read_drc(const std::string& path, bool weld = true, GltfReadReport* report = nullptr,
                 const ReadLimits& limits = {});

}  // namespace scm
