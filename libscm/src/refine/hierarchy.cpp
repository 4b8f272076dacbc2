#include "scm/refine/hierarchy.h"
#include "scm/core/geometry.h"

#include <cassert>
#include <unordered_map>

namespace scm {

TriangleMesh ScmHierarchy::level_mesh(int level) const {
  assert(level >= 0 && level <= finest_level());
  const ScmLevel& L = levels[level];
  TriangleMesh m;
  m.points.assign(positions.begin(), positions.begin() + static_cast<std::ptrdiff_t>(L.n_vertices));
  m.triangles = L.triangles;
  return m;
}

ScmHierarchy make_hierarchy(const TriangleMesh& base, const std::vector<char>& on_boundary) {
  ScmHierarchy h;
  h.positions = base.points;
  h.on_boundary = on_boundary;
  ScmLevel L;
  L.n_vertices = base.points.size();
  L.first_new_vertex = 0;
  L.triangles = base.triangles;
  L.parent_triangle.assign(base.triangles.size(), -1);
  L.child_index.assign(base.triangles.size(), 0);
  h.levels.push_back(std::move(L));
  return h;
}

void split_finest_level(ScmHierarchy& h) {
  const ScmLevel& coarse = h.levels.back();
  ScmLevel fine;
  fine.first_new_vertex = coarse.n_vertices;
  std::unordered_map<std::uint64_t, int> midpoint;
  midpoint.reserve(coarse.triangles.size() * 2);
  // Edge -> number of triangles using it, to tell boundary edges.
  std::unordered_map<std::uint64_t, int> uses;
  uses.reserve(coarse.triangles.size() * 2);
  for (const Triangle& t : coarse.triangles)
    for (int k = 0; k < 3; ++k) ++uses[undirected_edge_key(t[k], t[(k + 1) % 3])];

  int next = static_cast<int>(coarse.n_vertices);
  auto vertex_on = [&](int a, int b) {
    auto [it, inserted] = midpoint.emplace(undirected_edge_key(a, b), next);
    if (inserted) {
      fine.parent_edge.push_back({std::min(a, b), std::max(a, b)});
      h.positions.push_back((h.positions[a] + h.positions[b]) * 0.5);
      h.on_boundary.push_back(uses[undirected_edge_key(a, b)] == 1 ? 1 : 0);
      ++next;
    }
    return it->second;
  };
  fine.triangles.reserve(coarse.triangles.size() * 4);
  for (std::size_t t = 0; t < coarse.triangles.size(); ++t) {
    const auto [a, b, c] = coarse.triangles[t];
    const int ab = vertex_on(a, b), bc = vertex_on(b, c), ca = vertex_on(c, a);
    const Triangle children[4] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
    for (int k = 0; k < 4; ++k) {
      fine.triangles.push_back(children[k]);
      fine.parent_triangle.push_back(static_cast<int>(t));
      fine.child_index.push_back(static_cast<unsigned char>(k));
    }
  }
  fine.n_vertices = static_cast<std::size_t>(next);
  h.levels.push_back(std::move(fine));
}

}  // namespace scm
