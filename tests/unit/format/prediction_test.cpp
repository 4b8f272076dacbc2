// The predictors of the .scm format on surfaces where the answer is known.
#include "format/prediction.h"
#include "scm/refine/hierarchy.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

using namespace scm;

namespace {

// A cubic height field: the butterfly (w = 1/16) reproduces cubics on a
// regular grid, the midpoint only planes.
double cubic(double u, double v) { return u * u * u - 2.0 * u * u * v + 0.5 * v * v * v + u * v - 0.3 * u; }

// Uniform refinement of a regular grid, the parameter of every new vertex
// at the midpoint of its parent edge's, lifted onto the cubic: per level,
// the largest butterfly and midpoint errors over the new vertices whose
// stencil is complete, and how many those are.
struct LevelErrors {
  std::size_t complete = 0, incomplete = 0;
  double butterfly = 0.0, midpoint = 0.0;
  bool incomplete_are_midpoints = true;
  bool stencils_are_coarser = true;
};

std::vector<LevelErrors> refine_cubic(int levels) {
  TriangleMesh base = test::grid_mesh(6, 6);
  std::vector<Vec2> uv;
  for (Vec3& p : base.points) uv.push_back(Vec2(p[0], p[1])), p[2] = cubic(p[0], p[1]);
  HierarchyBuilder builder(base);
  std::vector<LevelErrors> out;
  for (int l = 1; l <= levels; ++l) {
    builder.add_level(std::vector<unsigned char>(builder.hierarchy().levels.back().triangles.size(), 1));
    ScmHierarchy& h = builder.hierarchy();
    const ScmLevel& L = h.levels.back();
    LevelErrors e;
    for (std::size_t i = 0; i < L.parent_edge.size(); ++i) {
      const auto [a, b] = L.parent_edge[i];
      const Vec2 m = (uv[a] + uv[b]) * 0.5;
      uv.push_back(m);
      h.positions[L.first_new_vertex + i] = Vec3(m[0], m[1], cubic(m[0], m[1]));
    }
    for (std::size_t i = 0; i < L.parent_edge.size(); ++i) {
      const std::array<int, 6> st = builder.new_vertex_stencil(i);
      const Vec3& truth = h.positions[L.first_new_vertex + i];
      const Vec3 bf = predict_new_vertex(h.positions, L.parent_edge[i], st, ScmPredictor::Butterfly);
      const Vec3 mid = predict_new_vertex(h.positions, L.parent_edge[i], st, ScmPredictor::Midpoint);
      bool complete = true;
      for (const int v : st) {
        complete = complete && v >= 0;
        if (v >= static_cast<int>(L.first_new_vertex)) e.stencils_are_coarser = false;
      }
      if (complete) {
        ++e.complete;
        e.butterfly = std::max(e.butterfly, (bf - truth).norm());
        e.midpoint = std::max(e.midpoint, (mid - truth).norm());
      } else {
        ++e.incomplete;
        if (bf != mid) e.incomplete_are_midpoints = false;
      }
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace

TEST_CASE("The butterfly predictor reproduces a cubic surface where its stencil is complete", "[format]") {
  const std::vector<LevelErrors> levels = refine_cubic(3);
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const LevelErrors& e = levels[l];
    INFO("level " << l + 1 << ": " << e.complete << " complete stencils, " << e.incomplete << " incomplete");
    CHECK(e.stencils_are_coarser);
    CHECK(e.incomplete_are_midpoints);
    // Only edges next to the boundary lack wings: past level 1 (a 6 x 6
    // grid, where that is half the edges) most stencils are complete.
    CHECK(e.complete > (l == 0 ? e.incomplete / 2 : e.incomplete));
    CHECK(e.butterfly < 1e-13);
    CHECK(e.midpoint > 1e-4);  // a cubic is not a plane: the midpoint misses it
  }
}

TEST_CASE("Butterfly stencils stop at coarser leaves of an adaptive level", "[format]") {
  TriangleMesh base = test::grid_mesh(4, 4);
  HierarchyBuilder builder(base);
  std::vector<unsigned char> mask(base.triangles.size(), 0);
  mask[10] = 1;  // one refined triangle: its neighbours stay a level coarser
  builder.add_level(mask);
  // Then its middle child (slot 3), whose neighbours are its siblings.
  std::vector<unsigned char> middle(builder.hierarchy().levels.back().triangles.size(), 0);
  middle[3] = 1;
  builder.add_level(middle);
  const ScmLevel& finest = builder.hierarchy().levels.back();
  REQUIRE(finest.parent_edge.size() == 3);
  std::size_t missing = 0;
  for (std::size_t i = 0; i < finest.parent_edge.size(); ++i)
    for (const int v : builder.new_vertex_stencil(i)) {
      CHECK(v < static_cast<int>(finest.first_new_vertex));
      missing += v < 0 ? 1 : 0;
    }
  // Each sibling's far wings lie across the parent's edges, where the
  // neighbours were not refined: no level-1 triangle is there.
  CHECK(missing == 6);
}

TEST_CASE("Predictions computed in bulk are the single-vertex predictions bit for bit", "[format]") {
  TriangleMesh base = test::grid_mesh(7, 6);
  for (Vec3& p : base.points) p[2] = cubic(p[0], p[1]) + 0.01 * std::sin(37.0 * p[0] * p[1]);
  HierarchyBuilder builder(base);
  builder.add_level(std::vector<unsigned char>(base.triangles.size(), 1));
  const ScmHierarchy& h = builder.hierarchy();
  const ScmLevel& L = h.levels[1];
  std::vector<NewVertexNeighbours> nb(L.parent_edge.size());
  builder.new_vertex_neighbours(0, nb.size(), nb.data());
  std::size_t complete = 0;
  for (const NewVertexNeighbours& n : nb) complete += *std::min_element(n.stencil.begin(), n.stencil.end()) >= 0;
  CHECK(complete > 0);                     // butterflies inside,
  CHECK(complete < L.parent_edge.size());  // midpoints at the boundary
  for (ScmPredictor predictor : {ScmPredictor::Butterfly, ScmPredictor::Midpoint}) {
    std::vector<Vec3> bulk(nb.size());
    predict_new_vertices(h.positions, nb.size(), L.parent_edge.data(), nb.data(), predictor, bulk.data());
    for (std::size_t i = 0; i < nb.size(); ++i)
      CHECK(bulk[i] == predict_new_vertex(h.positions, L.parent_edge[i], builder.new_vertex_stencil(i), predictor));
  }
}

TEST_CASE("Frames computed in bulk are the single-vertex frames bit for bit", "[format]") {
  TriangleMesh base = test::grid_mesh(5, 4);
  for (Vec3& p : base.points) p[2] = cubic(p[0], p[1]);
  HierarchyBuilder builder(base);
  builder.add_level(std::vector<unsigned char>(base.triangles.size(), 1));
  ScmHierarchy& h = builder.hierarchy();
  const ScmLevel& coarse = h.levels[0];
  const ScmLevel& L = h.levels[1];
  std::vector<std::array<int, 2>> sides, edges = L.parent_edge;
  for (std::size_t i = 0; i < edges.size(); ++i) sides.push_back(builder.new_vertex_sides(i));
  // Degenerate ones too: no side (no normal), a zero-length edge, a normal
  // parallel to the edge, a huge and a tiny normal.
  std::vector<Vec3> p = h.positions;
  p.push_back(Vec3(0.3, 0.3, 0.3));
  const int same = static_cast<int>(p.size()) - 1;
  sides.push_back({-1, -1}), edges.push_back({0, 1});
  sides.push_back(sides[0]), edges.push_back({same, same});
  p.push_back(Vec3(1e-300, 0, 0)), p.push_back(Vec3(0, 1e-300, 0)), p.push_back(Vec3(0, 0, 1e300));
  const int k = static_cast<int>(p.size()) - 3;
  std::vector<Triangle> triangles = coarse.triangles;
  triangles.push_back({same, k, k + 1});
  triangles.push_back({same, k + 1, k + 2});
  sides.push_back({static_cast<int>(triangles.size()) - 2, -1}), edges.push_back({0, 1});
  sides.push_back({static_cast<int>(triangles.size()) - 1, -1}), edges.push_back({same, k + 2});
  // More than one block of the bulk loop (256), so that its seams are crossed.
  while (sides.size() < 700) {
    sides.push_back(sides[sides.size() % L.parent_edge.size()]);
    edges.push_back(edges[edges.size() % L.parent_edge.size()]);
  }
  std::vector<NewVertexNeighbours> neighbours;
  for (const std::array<int, 2>& side : sides) neighbours.push_back({side, {-1, -1, -1, -1, -1, -1}});
  std::vector<CoefficientFrame> bulk(edges.size());
  coefficient_frames(p, triangles, edges.size(), neighbours.data(), edges.data(), bulk.data());
  REQUIRE(bulk.size() == edges.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const CoefficientFrame one = coefficient_frame(p, triangles, sides[i], edges[i]);
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) {
        // Bitwise: NaN frames (never used: positions are finite) compare by bits too.
        std::uint64_t x, y;
        std::memcpy(&x, &one[a][c], 8);
        std::memcpy(&y, &bulk[i][a][c], 8);
        differ += x != y ? 1 : 0;
      }
  }
  CHECK(differ == 0);
}
