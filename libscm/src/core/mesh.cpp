#include "scm/core/mesh.h"

#include <cassert>

namespace scm {

Mesh to_openmesh(const TriangleMesh& soup) {
  Mesh mesh;
  mesh.reserve(soup.points.size(), soup.points.size() + soup.triangles.size(), soup.triangles.size());
  std::vector<Mesh::VertexHandle> handles;
  handles.reserve(soup.points.size());
  for (const Vec3& p : soup.points) handles.push_back(mesh.add_vertex(p));
  for (const Triangle& t : soup.triangles) {
    [[maybe_unused]] Mesh::FaceHandle f = mesh.add_face(handles[t[0]], handles[t[1]], handles[t[2]]);
    assert(f.is_valid() && "to_openmesh: input was not validated as manifold");
  }
  return mesh;
}

TriangleMesh to_triangle_mesh(const Mesh& mesh) {
  TriangleMesh out;
  out.points.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) out.points.push_back(mesh.point(v));
  out.triangles.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Triangle t{};
    int k = 0;
    for (auto v : f.vertices()) t[k++] = v.idx();
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace scm
