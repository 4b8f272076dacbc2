#include "scm/refine/hierarchy.h"
#include "scm/core/error.h"
#include "support/scm_checks.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <string>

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
  const std::vector<int> parents = parent_triangles(h, 1);
  REQUIRE(parents.size() == L1.triangles.size());
  for (std::size_t t = 0; t < L1.triangles.size(); ++t) {
    const int parent = parents[t];
    CHECK(parent == static_cast<int>(t / 4));
    const std::size_t k = t % kChildrenPerTriangle;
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
  const long chi =
      static_cast<long>(fine.n_vertices) - static_cast<long>(uses.size()) + static_cast<long>(fine.triangles.size());
  CHECK(chi == 1);
  // level_mesh(l) uses exactly the vertices of that level.
  for (int l = 0; l <= h.finest_level(); ++l) {
    const TriangleMesh m = h.level_mesh(l);
    CHECK(m.points.size() == h.levels[l].n_vertices);
    for (const Triangle& t : m.triangles)
      for (int v : t) CHECK(v < static_cast<int>(m.points.size()));
  }
}

// ---------------------------------------------------------------------------
// Adaptive hierarchies: masks, red-green closure, balance.

namespace {

// The base triangles that share an edge with base triangle t.
std::vector<int> edge_neighbours(const TriangleMesh& base, int t) {
  std::vector<int> out;
  const Triangle& a = base.triangles[t];
  for (int u = 0; u < static_cast<int>(base.triangles.size()); ++u) {
    if (u == t) continue;
    int shared = 0;
    for (int x : a)
      for (int y : base.triangles[u]) shared += x == y ? 1 : 0;
    if (shared == 2) out.push_back(u);
  }
  return out;
}

double total_area(const TriangleMesh& m) {
  double a = 0.0;
  for (const Triangle& t : m.triangles)
    a += 0.5 * cross(m.points[t[1]] - m.points[t[0]], m.points[t[2]] - m.points[t[0]]).norm();
  return a;
}

// A base triangle with three edge neighbours (none of its edges on the boundary).
int interior_triangle(const TriangleMesh& base) {
  for (int t = 0; t < static_cast<int>(base.triangles.size()); ++t)
    if (edge_neighbours(base, t).size() == 3) return t;
  return -1;
}

}  // namespace

TEST_CASE("A uniform hierarchy rebuilds from its masks exactly", "[refine]") {
  const TriangleMesh base = test::grid_mesh(3, 2);
  ScmHierarchy h = hierarchy_from_masks(base, {});
  for (int l = 1; l <= 3; ++l) split_finest_level(h);
  CHECK(h.is_uniform());
  for (int l = 0; l <= h.finest_level(); ++l) {
    const TriangleMesh m = h.level_mesh(l);
    CHECK(m.triangles == h.levels[l].triangles);
    test::check_crack_free(h, l);
    // The view without a copy is the same mesh.
    const std::optional<LevelMeshView> v = h.level_view(l);
    REQUIRE(v.has_value());
    CHECK(std::vector<Vec3>(v->points, v->points + v->n_points) == m.points);
    CHECK(std::vector<Triangle>(v->triangles, v->triangles + v->n_triangles) == m.triangles);
  }
  test::check_rebuilds_from_masks(h);
}

TEST_CASE("One red split is closed by green halves in its neighbours", "[refine]") {
  const TriangleMesh base = test::grid_mesh(3, 3);  // 18 triangles
  const int t = interior_triangle(base);
  REQUIRE(t >= 0);
  std::vector<unsigned char> mask(base.triangles.size(), 0);
  mask[t] = 1;
  const ScmHierarchy h = hierarchy_from_masks(base, {mask});
  CHECK_FALSE(h.is_uniform());
  REQUIRE(h.finest_level() == 1);
  CHECK(h.levels[1].triangles.size() == 4u);
  CHECK(h.levels[1].n_vertices == base.points.size() + 3);
  // 4 children, 3 neighbours in two green halves each, the other 14 as they are.
  const std::vector<LeafTriangle> leaves = h.leaf_triangles(1);
  CHECK(leaves.size() == 4u + 3 * 2 + (base.triangles.size() - 4));
  std::size_t green = 0;
  for (const LeafTriangle& l : leaves) green += l.green_half >= 0 ? 1 : 0;
  CHECK(green == 6u);
  test::check_crack_free(h, 0);
  test::check_crack_free(h, 1);
  // The level mesh covers the base exactly (planar, midpoints on the edges).
  CHECK(total_area(h.level_mesh(1)) == Approx(total_area(base)).epsilon(1e-12));
  test::check_rebuilds_from_masks(h);
  // An adaptive level has no view: its green halves are made by level_mesh.
  CHECK(h.level_view(0).has_value());
  CHECK_FALSE(h.level_view(1).has_value());
}

TEST_CASE("Masks that are not balanced and closed are refused with the reason", "[refine]") {
  const TriangleMesh base = test::grid_mesh(3, 3);
  const std::size_t n = base.triangles.size();
  const int t = interior_triangle(base);
  REQUIRE(t >= 0);
  auto refused_because = [&](const std::vector<std::vector<unsigned char>>& masks, const std::string& why) {
    try {
      hierarchy_from_masks(base, masks);
      FAIL("accepted masks that should be refused (" << why << ")");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::InvalidTopology);
      CHECK_THAT(e.what(), Catch::Contains(why));
    }
  };
  std::vector<unsigned char> one(n, 0);
  one[t] = 1;
  refused_because({std::vector<unsigned char>(n - 1, 1)}, "entries");          // wrong length
  refused_because({std::vector<unsigned char>(n, 0)}, "refines no triangle");  // an empty level
  std::vector<unsigned char> two = one;
  two[t] = 2;
  refused_because({two}, "not 0 or 1");
  // Two neighbours of t refined, t not: t would need two green splits.
  const std::vector<int> nb = edge_neighbours(base, t);
  std::vector<unsigned char> pair(n, 0);
  pair[nb[0]] = pair[nb[1]] = 1;
  refused_because({pair}, "closure rule needs it refined");
  // A child of t refined on level 1 next to an unrefined neighbour of t:
  // that neighbour's edge would be split twice.
  refused_because({one, {1, 0, 0, 0}}, "split twice");
  // A base mesh that is not manifold.
  TriangleMesh bad = base;
  bad.triangles.push_back(bad.triangles[0]);
  CHECK_THROWS_AS(hierarchy_from_masks(bad, {}), Error);
}

TEST_CASE("Closing a mask by hand gives a balanced two-level hierarchy", "[refine]") {
  // Refine t and all its neighbours on level 0, then the middle child of t
  // on level 1: balanced, since all its neighbours (t's other children) are
  // on level 1; each of them is closed by a green split.
  const TriangleMesh base = test::grid_mesh(3, 3);
  const int t = interior_triangle(base);
  std::vector<unsigned char> level0(base.triangles.size(), 0);
  level0[t] = 1;
  for (int u : edge_neighbours(base, t)) level0[u] = 1;
  ScmHierarchy probe = hierarchy_from_masks(base, {level0});
  std::vector<unsigned char> level1(probe.levels[1].triangles.size(), 0);
  const std::vector<int> parents = parent_triangles(probe, 1);
  for (std::size_t c = 0; c < level1.size(); ++c)
    if (parents[c] == t && c % kChildrenPerTriangle == 3) level1[c] = 1;  // the middle child
  const ScmHierarchy h = hierarchy_from_masks(base, {level0, level1});
  REQUIRE(h.finest_level() == 2);
  for (int l = 0; l <= 2; ++l) test::check_crack_free(h, l);
  CHECK(total_area(h.level_mesh(2)) == Approx(total_area(base)).epsilon(1e-12));
  test::check_rebuilds_from_masks(h);
}

TEST_CASE("Whatever masks the level-by-level builder accepts are balanced and closed", "[refine]") {
  // Random masks, three levels deep: the builder checks each level only for
  // what it changes; check_balanced then looks at the whole hierarchy.
  const TriangleMesh base = test::grid_mesh(4, 4);
  std::uint32_t state = 12345;
  auto next = [&]() { return state = state * 1664525u + 1013904223u; };
  int accepted = 0, refused = 0;
  std::size_t greens = 0;
  for (int trial = 0; trial < 300; ++trial) {
    HierarchyBuilder b(base);
    const unsigned threshold = 1 + next() % 9;  // refine with probability threshold/10
    for (int l = 0; l < 3; ++l) {
      std::vector<unsigned char> mask(b.hierarchy().levels.back().triangles.size());
      for (auto& m : mask) m = (next() >> 8) % 10 < threshold ? 1 : 0;
      if (std::count(mask.begin(), mask.end(), 1) == 0) mask[0] = 1;
      try {
        b.add_level(mask);
        ++accepted;
      } catch (const Error&) {
        ++refused;
        break;  // the hierarchy stays the one before the refused level
      }
    }
    CHECK_NOTHROW(check_balanced(b.hierarchy()));
    for (int l = 0; l <= b.hierarchy().finest_level(); ++l) test::check_crack_free(b.hierarchy(), l);
    // The closure the builder records is the one level_mesh finds from the
    // midpoints when it is not recorded.
    ScmHierarchy unrecorded = b.hierarchy();
    for (ScmLevel& L : unrecorded.levels) {
      greens += L.green_splits ? L.green_splits->size() : 0;
      L.green_splits.reset();
    }
    for (int l = 0; l <= b.hierarchy().finest_level(); ++l) {
      CHECK(b.hierarchy().level_mesh(l).triangles == unrecorded.level_mesh(l).triangles);
      const std::vector<LeafTriangle> x = b.hierarchy().leaf_triangles(l), y = unrecorded.leaf_triangles(l);
      REQUIRE(x.size() == y.size());
      for (std::size_t i = 0; i < x.size(); ++i)
        CHECK((x[i].vertices == y[i].vertices && x[i].level == y[i].level && x[i].red == y[i].red &&
               x[i].green_half == y[i].green_half));
    }
  }
  CHECK(accepted > 20);
  CHECK(refused > 50);
  CHECK(greens > 100);  // the recorded closures were exercised
}
