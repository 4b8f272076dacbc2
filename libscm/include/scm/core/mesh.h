// The mesh types libscm works with: plain arrays, no halfedge structure.
//
//  * RawMesh      - a polygon soup exactly as a file stores it (no welding,
//                   no repair): validation runs on this and names what is wrong.
//  * TriangleMesh - indexed triangles: what passed validation, what every
//                   stage exchanges, and what a hierarchy level is.
// Points are OpenMesh's vectors: its dot, cross and norm serve every stage.
#pragma once

#include "scm/core/material.h"

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scm {

using Vec3 = OpenMesh::Vec3d;
using Vec2 = OpenMesh::Vec2d;
using Vec4 = OpenMesh::Vec4d;  ///< an RGBA colour, linear, each component in [0, 1]
using Triangle = std::array<int, 3>;

/// A mesh as stored in a file: positions and faces by index, nothing merged.
/// Faces keep their original order and orientation; polygons with more than
/// three corners are kept as they are so that validation can name them.
/// Per-vertex attributes are optional: each is either empty (the file has
/// none, or they are not per-vertex, see io/mesh_io.h) or holds exactly one
/// value per point, in the same order.
struct RawMesh {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> faces;
  std::vector<Vec2> texcoords;  ///< per-vertex texture coordinates, or empty
  std::vector<Vec3> normals;    ///< per-vertex normals as stored (not normalized), or empty

  /// Per-corner attributes (glTF input, where vertices are welded by
  /// position but every corner keeps its own values across UV and normal
  /// seams). Corner k of face f is entry corner_offset(f) + k, i.e. 3 f + k
  /// when every face is a triangle. Each is empty or has one entry per
  /// corner. corner_texcoords[s] is the glTF set TEXCOORD_s.
  std::vector<std::vector<Vec2>> corner_texcoords;
  std::vector<Vec3> corner_normals;  ///< as stored (not normalized)
  std::vector<Vec4> corner_colors;   ///< COLOR_0 as linear RGBA (RGB inputs get alpha 1)

  /// Surface appearance (glTF input): the materials, the decoded images
  /// their textures refer to, and per face the index of its material
  /// (empty: every face uses materials[0], when there is one).
  std::vector<Material> materials;
  std::vector<Image> images;
  std::vector<int> face_materials;

  /// What the reader left out and why (e.g. texture coordinates with a UV
  /// seam). Never a reason to refuse the file: geometry is complete.
  std::vector<std::string> warnings;
};

/// The material most faces of `raw` use (its index into raw.materials), and
/// in `used`, when given, how many different materials the faces use; -1
/// without materials. A face index outside the materials counts for none.
int main_material(const RawMesh& raw, std::size_t* used = nullptr);

/// Index of the first corner of face f in RawMesh's per-corner arrays.
inline std::size_t corner_offset(const RawMesh& raw, std::size_t f) {
  std::size_t offset = 0;
  for (std::size_t i = 0; i < f; ++i) offset += raw.faces[i].size();
  return offset;
}

/// Optional per-vertex attributes carried alongside a TriangleMesh's points
/// (kept apart from the mesh so that the geometric pipeline never sees
/// them). Each vector is empty or has one entry per point of the mesh it
/// belongs to, same order.
struct VertexAttributes {
  std::vector<Vec2> texcoords;
  std::vector<Vec3> normals;
  std::vector<Vec4> colors;  ///< linear RGBA in [0, 1]
  bool empty() const { return texcoords.empty() && normals.empty() && colors.empty(); }
};

/// A plain indexed triangle mesh: the exchange type between pipeline stages
/// and the output of hierarchy level extraction.
struct TriangleMesh {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
};

}  // namespace scm
