// The mesh types libscm works with: plain arrays, no halfedge structure.
//
//  * RawMesh      - a polygon soup exactly as a file stores it (no welding,
//                   no repair): validation runs on this and names what is wrong.
//  * TriangleMesh - indexed triangles: what passed validation, what every
//                   stage exchanges, and what a hierarchy level is.
// Points are OpenMesh's vectors (dot, cross, norm), so the PLY reader's
// values need no conversion.
#pragma once

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace scm {

using Vec3 = OpenMesh::Vec3d;
using Vec2 = OpenMesh::Vec2d;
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
  /// What the reader left out and why (e.g. texture coordinates with a UV
  /// seam). Never a reason to refuse the file: geometry is complete.
  std::vector<std::string> warnings;
};

/// Optional per-vertex attributes carried alongside a TriangleMesh's points
/// (kept apart from the mesh so that the geometric pipeline never sees
/// them). Each vector is empty or has one entry per point of the mesh it
/// belongs to, same order.
struct VertexAttributes {
  std::vector<Vec2> texcoords;
  std::vector<Vec3> normals;
  bool empty() const { return texcoords.empty() && normals.empty(); }
};

/// A plain indexed triangle mesh: the exchange type between pipeline stages
/// and the output of hierarchy level extraction.
struct TriangleMesh {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
};

}  // namespace scm
