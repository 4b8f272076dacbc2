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
struct RawMesh {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> faces;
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
