// Per-corner attributes back to per-vertex ones: one vertex per distinct
// (position, attributes) tuple, as a glTF writer needs them.
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"

#include <map>
#include <string>
#include <vector>

namespace scm {

namespace {

// A corner's vertex and attribute values: the key of its output vertex.
struct CornerKey {
  std::vector<double> values;
  bool operator<(const CornerKey& o) const { return values < o.values; }
};

}  // namespace

TriangleMesh triangles_with_attributes(const RawMesh& raw, VertexAttributes& attributes) {
  std::size_t corners = 0;
  for (const std::vector<int>& f : raw.faces) corners += f.size();
  auto check = [&](std::size_t n, std::size_t want, const char* what) {
    if (n != 0 && n != want)
      throw Error(ErrorCode::InvalidArgument, std::string("triangles_with_attributes: ") + std::to_string(n) + " " +
                                                  what + " where " + std::to_string(want) + " are needed");
  };
  check(raw.texcoords.size(), raw.points.size(), "per-vertex texture coordinates");
  check(raw.normals.size(), raw.points.size(), "per-vertex normals");
  const std::vector<Vec2>* corner_uv = raw.corner_texcoords.empty() ? nullptr : &raw.corner_texcoords[0];
  if (corner_uv) check(corner_uv->size(), corners, "per-corner texture coordinates");
  check(raw.corner_normals.size(), corners, "per-corner normals");
  check(raw.corner_colors.size(), corners, "per-corner colours");
  const bool uv = corner_uv || !raw.texcoords.empty();
  const bool normals = !raw.corner_normals.empty() || !raw.normals.empty();
  const bool colors = !raw.corner_colors.empty();

  TriangleMesh mesh;
  attributes = {};
  std::map<CornerKey, int> vertex_of;
  auto vertex = [&](int v, std::size_t c) {
    if (v < 0 || static_cast<std::size_t>(v) >= raw.points.size())
      throw Error(ErrorCode::InvalidArgument, "triangles_with_attributes: a face refers to vertex " +
                                                  std::to_string(v) + " of " + std::to_string(raw.points.size()));
    const Vec2 t = corner_uv ? (*corner_uv)[c] : uv ? raw.texcoords[v] : Vec2(0, 0);
    const Vec3 n = !raw.corner_normals.empty() ? raw.corner_normals[c] : normals ? raw.normals[v] : Vec3(0, 0, 0);
    const Vec4 col = colors ? raw.corner_colors[c] : Vec4(0, 0, 0, 0);
    CornerKey key{{static_cast<double>(v), t[0], t[1], n[0], n[1], n[2], col[0], col[1], col[2], col[3]}};
    auto [it, fresh] = vertex_of.emplace(std::move(key), static_cast<int>(mesh.points.size()));
    if (fresh) {
      mesh.points.push_back(raw.points[v]);
      if (uv) attributes.texcoords.push_back(t);
      if (normals) attributes.normals.push_back(n);
      if (colors) attributes.colors.push_back(col);
    }
    return it->second;
  };
  std::size_t c = 0;
  for (const std::vector<int>& f : raw.faces) {
    std::vector<int> ids;
    for (std::size_t k = 0; k < f.size(); ++k) ids.push_back(vertex(f[k], c + k));
    for (std::size_t k = 1; k + 1 < ids.size(); ++k) mesh.triangles.push_back({ids[0], ids[k], ids[k + 1]});
    c += f.size();
  }
  return mesh;
}

}  // namespace scm
