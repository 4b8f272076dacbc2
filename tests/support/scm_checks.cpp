#include "support/scm_checks.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

namespace scm::test {

void check_crack_free(const ScmHierarchy& h, int level, bool disk) {
  INFO("level " << level);
  const TriangleMesh m = h.level_mesh(level);
  const std::vector<LeafTriangle> leaves = h.leaf_triangles(level);
  REQUIRE(leaves.size() == m.triangles.size());
  const std::size_t nv = h.levels[level].n_vertices;
  REQUIRE(m.points.size() == nv);

  std::vector<char> used(nv, 0);
  std::map<std::pair<int, int>, int> directed;  // a -> b: the triangle that has it
  std::size_t repeated = 0;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const Triangle& t = m.triangles[f];
    REQUIRE((t[0] != t[1] && t[1] != t[2] && t[2] != t[0]));
    for (int k = 0; k < 3; ++k) {
      REQUIRE((t[k] >= 0 && static_cast<std::size_t>(t[k]) < nv));
      used[t[k]] = 1;
      if (!directed.emplace(std::make_pair(t[k], t[(k + 1) % 3]), static_cast<int>(f)).second) ++repeated;
    }
  }
  CHECK(repeated == 0);  // manifold and consistently oriented
  CHECK(std::count(used.begin(), used.end(), 0) == 0);

  // No T-junction: no edge of the mesh is split by a vertex of this level.
  std::set<std::pair<int, int>> split;
  for (int l = 1; l <= level; ++l)
    for (const auto& e : h.levels[l].parent_edge) split.insert({e[0], e[1]});
  std::size_t t_junctions = 0, unbalanced = 0, boundary_flag_mismatch = 0;
  std::vector<char> on_boundary_edge(nv, 0);
  std::size_t boundary_edges = 0;
  std::map<int, int> next_on_boundary;
  for (const auto& [e, f] : directed) {
    if (split.count(std::minmax(e.first, e.second))) ++t_junctions;
    const auto twin = directed.find({e.second, e.first});
    if (twin == directed.end()) {
      ++boundary_edges;
      on_boundary_edge[e.first] = on_boundary_edge[e.second] = 1;
      next_on_boundary[e.first] = e.second;
    } else if (std::abs(leaves[f].level - leaves[twin->second].level) > 1) {
      ++unbalanced;
    }
  }
  CHECK(t_junctions == 0);
  CHECK(unbalanced == 0);
  for (std::size_t v = 0; v < nv; ++v)
    if (static_cast<bool>(h.on_boundary[v]) != static_cast<bool>(on_boundary_edge[v])) ++boundary_flag_mismatch;
  CHECK(boundary_flag_mismatch == 0);

  if (disk) {
    const long n_edges = static_cast<long>(directed.size() + boundary_edges) / 2;
    CHECK(static_cast<long>(nv) - n_edges + static_cast<long>(m.triangles.size()) == 1);
    REQUIRE(!next_on_boundary.empty());
    // One loop: following boundary edges from one visits them all.
    std::size_t steps = 0;
    const int first = next_on_boundary.begin()->first;
    int v = first;
    do {
      const auto it = next_on_boundary.find(v);
      if (it == next_on_boundary.end()) break;
      v = it->second;
      ++steps;
    } while (v != first && steps <= boundary_edges);
    CHECK(steps == boundary_edges);
  }
}

void check_rebuilds_from_masks(const ScmHierarchy& h) {
  TriangleMesh base = h.level_mesh(0);
  ScmHierarchy r = hierarchy_from_masks(base, adaptivity_masks(h));
  REQUIRE(r.finest_level() == h.finest_level());
  REQUIRE(r.positions.size() == h.positions.size());
  CHECK(r.on_boundary == h.on_boundary);
  for (int l = 0; l <= h.finest_level(); ++l) {
    INFO("level " << l);
    const ScmLevel &a = h.levels[l], &b = r.levels[l];
    CHECK(a.n_vertices == b.n_vertices);
    CHECK(a.first_new_vertex == b.first_new_vertex);
    CHECK(a.triangles == b.triangles);
    CHECK(a.refined == b.refined);
    CHECK(a.parent_edge == b.parent_edge);
  }
  r.positions = h.positions;
  for (int l = 0; l <= h.finest_level(); ++l) {
    const TriangleMesh x = h.level_mesh(l), y = r.level_mesh(l);
    CHECK(x.triangles == y.triangles);
    CHECK(x.points == y.points);
  }
}

}  // namespace scm::test
