#include "scm/refine/hierarchy.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <map>
#include <set>

using namespace scm;

namespace {

std::map<std::pair<int, int>, int> edge_uses(const std::vector<Triangle>& tris) {
  std::map<std::pair<int, int>, int> uses;
  for (const Triangle& t : tris)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  return uses;
}

}  // namespace

TEST_CASE("1-to-4 splits give F0 * 4^m triangles with the documented numbering", "[refine]") {
  const TriangleMesh base = test::grid_mesh(2, 1);  // 4 triangles, 6 vertices, 9 edges
  std::vector<char> boundary(base.points.size(), 1);
  ScmHierarchy h = make_hierarchy(base, boundary);
  for (int l = 1; l <= 4; ++l) split_finest_level(h);
  REQUIRE(h.finest_level() == 4);
  for (int l = 0; l <= 4; ++l) {
    const ScmLevel& L = h.levels[l];
    CHECK(L.triangles.size() == 4u << (2 * l));
    // V = E0 new vertices per level: V_{l+1} = V_l + E_l.
    if (l > 0) CHECK(L.n_vertices == h.levels[l - 1].n_vertices + edge_uses(h.levels[l - 1].triangles).size());
    if (l > 0) CHECK(L.parent_edge.size() == L.n_vertices - L.first_new_vertex);
  }
  // Children and parents are consistent: child k of t shares corner k.
  const ScmLevel& L1 = h.levels[1];
  for (std::size_t t = 0; t < L1.triangles.size(); ++t) {
    const int parent = L1.parent_triangle[t];
    CHECK(parent == static_cast<int>(t / 4));
    const int k = L1.child_index[t];
    if (k < 3) CHECK(L1.triangles[t][k] == h.levels[0].triangles[parent][k]);
  }
  // Each new vertex sits at the midpoint of its parent edge (before smoothing).
  for (std::size_t v = L1.first_new_vertex; v < L1.n_vertices; ++v) {
    const auto e = L1.parent_edge[v - L1.first_new_vertex];
    CHECK((h.positions[v] - (h.positions[e[0]] + h.positions[e[1]]) * 0.5).norm() < 1e-15);
  }
}

TEST_CASE("Every interior vertex not from the base mesh has valence 6", "[refine]") {
  const TriangleMesh base = test::grid_mesh(3, 2);
  std::vector<char> boundary(base.points.size(), 0);
  ScmHierarchy h = make_hierarchy(base, boundary);
  for (int l = 1; l <= 3; ++l) split_finest_level(h);
  const ScmLevel& fine = h.levels.back();
  const auto uses = edge_uses(fine.triangles);
  std::vector<std::set<int>> ring(fine.n_vertices);
  std::vector<char> on_boundary(fine.n_vertices, 0);
  for (const auto& [e, n] : uses) {
    ring[e.first].insert(e.second);
    ring[e.second].insert(e.first);
    CHECK((n == 1 || n == 2));  // manifold
    if (n == 1) on_boundary[e.first] = on_boundary[e.second] = 1;
  }
  for (std::size_t v = base.points.size(); v < fine.n_vertices; ++v) {
    CHECK(static_cast<bool>(h.on_boundary[v]) == static_cast<bool>(on_boundary[v]));
    if (!on_boundary[v]) CHECK(ring[v].size() == 6u);
  }
  // Euler characteristic of a disk is kept.
  const long chi = static_cast<long>(fine.n_vertices) - static_cast<long>(uses.size()) +
                   static_cast<long>(fine.triangles.size());
  CHECK(chi == 1);
  // level_mesh(l) uses exactly the vertices of that level.
  for (int l = 0; l <= h.finest_level(); ++l) {
    const TriangleMesh m = h.level_mesh(l);
    CHECK(m.points.size() == h.levels[l].n_vertices);
    for (const Triangle& t : m.triangles)
      for (int v : t) CHECK(v < static_cast<int>(m.points.size()));
  }
}
