// The predictors of the .scm format on surfaces where the answer is known.
#include "scm/format/prediction.h"
#include "scm/refine/hierarchy.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>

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
