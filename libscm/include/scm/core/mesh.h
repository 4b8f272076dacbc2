// The two mesh representations libscm works with.
//
//  * RawMesh  - a triangle soup exactly as a file stores it (no welding, no
//               repair). Validation runs on this, because OpenMesh's add_face
//               silently drops faces that would make the mesh non-manifold.
//  * Mesh     - an OpenMesh halfedge mesh with double precision points, built
//               only from a RawMesh that passed validation.
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace scm {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using TexCoord2D = OpenMesh::Vec2d;
};

/// The halfedge mesh used throughout the library.
using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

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

/// Converts a triangle soup into an OpenMesh mesh. Precondition: the soup
/// passed validate_disk()/validate_manifold() (asserted only in debug builds).
Mesh to_openmesh(const TriangleMesh& soup);

/// The indexed triangles of an OpenMesh mesh, vertex indices = handle indices.
TriangleMesh to_triangle_mesh(const Mesh& mesh);

}  // namespace scm
