#include "topology/adjacency.h"
#include "scm/core/error.h"
#include "scm/topology/boundary.h"

#include <catch2/catch.hpp>

#include <vector>

using namespace scm;

namespace {

std::vector<int> row(const Csr& c, std::size_t r) { return std::vector<int>(c.row_begin(r), c.row_end(r)); }

using Rows = std::vector<std::vector<int>>;
Rows rows(const Csr& c) {
  Rows out;
  for (std::size_t r = 0; r < c.rows(); ++r) out.push_back(row(c, r));
  return out;
}

using Neighbors = std::vector<std::array<int, 3>>;

std::vector<int> loop_of(std::size_t nv, const std::vector<Triangle>& triangles) {
  TriangleMesh m;
  m.points.assign(nv, Vec3(0, 0, 0));
  m.triangles = triangles;
  return boundary_loop(m);
}

}  // namespace

TEST_CASE("adjacency: one triangle", "[topology][adjacency]") {
  const std::vector<Triangle> tris = {{0, 1, 2}};
  CHECK(vertex_count(tris) == 3u);
  const Csr star = vertex_triangles(3, tris);
  CHECK(star.offset == std::vector<int>{0, 1, 2, 3});
  CHECK(rows(star) == Rows{{0}, {0}, {0}});
  CHECK(rows(vertex_neighbors(tris, star)) == Rows{{1, 2}, {0, 2}, {0, 1}});
  const Csr out = outgoing_halfedges(3, tris);
  CHECK(rows(out) == Rows{{0}, {1}, {2}});
  CHECK(find_halfedge(tris, out, 1, 2) == 1);
  CHECK(find_halfedge(tris, out, 2, 1) == -1);
  CHECK(find_halfedge(tris, out, 7, 1) == -1);  // no such vertex
  const std::vector<int> twins = halfedge_twins(tris, out);
  CHECK(twins == std::vector<int>{-1, -1, -1});
  CHECK(triangle_neighbors(twins) == Neighbors{{-1, -1, -1}});
  CHECK(boundary_halfedges(twins) == std::vector<int>{0, 1, 2});
  CHECK(loop_of(3, tris) == std::vector<int>{0, 1, 2});
}

TEST_CASE("adjacency: two triangles sharing an edge", "[topology][adjacency]") {
  const std::vector<Triangle> tris = {{0, 1, 2}, {2, 1, 3}};
  const Csr star = vertex_triangles(4, tris);
  CHECK(rows(star) == Rows{{0}, {0, 1}, {0, 1}, {1}});
  CHECK(rows(vertex_neighbors(tris, star)) == Rows{{1, 2}, {0, 2, 3}, {0, 1, 3}, {1, 2}});
  const Csr out = outgoing_halfedges(4, tris);
  CHECK(rows(out) == Rows{{0}, {1, 4}, {2, 3}, {5}});
  const std::vector<int> twins = halfedge_twins(tris, out);
  CHECK(twins == std::vector<int>{-1, 3, -1, 1, -1, -1});
  CHECK(triangle_neighbors(twins) == Neighbors{{-1, 1, -1}, {0, -1, -1}});
  CHECK(boundary_halfedges(twins) == std::vector<int>{0, 2, 4, 5});
  CHECK(loop_of(4, tris) == std::vector<int>{0, 1, 3, 2});
}

TEST_CASE("adjacency: a fan keeps triangle order, not angular order", "[topology][adjacency]") {
  // An open fan around vertex 0, its triangles listed out of angular order.
  const std::vector<Triangle> tris = {{0, 3, 4}, {0, 1, 2}, {0, 2, 3}};
  const Csr star = vertex_triangles(5, tris);
  CHECK(rows(star) == Rows{{0, 1, 2}, {1}, {1, 2}, {0, 2}, {0}});
  const Csr ring = vertex_neighbors(tris, star);
  CHECK(ring.offset == std::vector<int>{0, 4, 6, 9, 12, 14});
  CHECK(rows(ring) == Rows{{1, 2, 3, 4}, {0, 2}, {0, 1, 3}, {0, 2, 4}, {0, 3}});
  const std::vector<int> twins = halfedge_twins(tris, outgoing_halfedges(5, tris));
  CHECK(twins == std::vector<int>{8, -1, -1, -1, -1, 6, 5, -1, 0});
  CHECK(triangle_neighbors(twins) == Neighbors{{2, -1, -1}, {-1, -1, 2}, {1, -1, 0}});
  CHECK(boundary_halfedges(twins) == std::vector<int>{1, 2, 3, 4, 7});
  CHECK(loop_of(5, tris) == std::vector<int>{0, 1, 2, 3, 4});
}

TEST_CASE("adjacency: a 3x3-vertex grid and its boundary loop", "[topology][adjacency]") {
  // v = i + 3 j; each quad (a, a+1, a+4, a+3) split along a -> a+4.
  const std::vector<Triangle> tris = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4},
                                      {3, 4, 7}, {3, 7, 6}, {4, 5, 8}, {4, 8, 7}};
  const Csr star = vertex_triangles(9, tris);
  CHECK(rows(star) == Rows{{0, 1}, {0, 2, 3}, {2}, {1, 4, 5}, {0, 1, 3, 4, 6, 7}, {2, 3, 6}, {5}, {4, 5, 7}, {6, 7}});
  const Csr ring = vertex_neighbors(tris, star);
  CHECK(row(ring, 4) == std::vector<int>{0, 1, 3, 5, 7, 8});
  CHECK(row(ring, 0) == std::vector<int>{1, 3, 4});
  CHECK(row(ring, 8) == std::vector<int>{4, 5, 7});
  CHECK(ring.items.size() == 32u);  // twice the 16 edges
  const Csr out = outgoing_halfedges(9, tris);
  CHECK(row(out, 4) == std::vector<int>{2, 4, 11, 13, 18, 21});
  const std::vector<int> twins = halfedge_twins(tris, out);
  CHECK(twins ==
        std::vector<int>{-1, 11, 3, 2, 12, -1, -1, -1, 9, 8, 18, 1, 4, 23, 15, 14, -1, -1, 10, -1, 21, 20, -1, 13});
  CHECK(triangle_neighbors(twins) ==
        Neighbors{{-1, 3, 1}, {0, 4, -1}, {-1, -1, 3}, {2, 6, 0}, {1, 7, 5}, {4, -1, -1}, {3, -1, 7}, {6, -1, 4}});
  CHECK(boundary_halfedges(twins) == std::vector<int>{0, 5, 6, 7, 16, 17, 19, 22});
  CHECK(loop_of(9, tris) == std::vector<int>{0, 1, 2, 5, 8, 7, 6, 3});
}

TEST_CASE("adjacency: inconsistent and non-manifold input", "[topology][adjacency]") {
  SECTION("an edge used twice in the same direction has no twin") {
    const std::vector<Triangle> tris = {{0, 1, 2}, {0, 1, 3}};
    const Csr out = outgoing_halfedges(4, tris);
    CHECK(find_halfedge(tris, out, 0, 1) == 0);  // the first of two
    const std::vector<int> twins = halfedge_twins(tris, out);
    CHECK(twins == std::vector<int>{-1, -1, -1, -1, -1, -1});
    CHECK(boundary_halfedges(twins).size() == 6u);
    CHECK(rows(vertex_neighbors(tris, vertex_triangles(4, tris))) == Rows{{1, 2, 3}, {0, 2, 3}, {0, 1}, {0, 1}});
  }
  SECTION("an edge of three triangles: every 2->1 pairs with the one 1->2") {
    const std::vector<Triangle> tris = {{0, 1, 2}, {2, 1, 3}, {2, 1, 4}};
    const std::vector<int> twins = halfedge_twins(tris, outgoing_halfedges(5, tris));
    CHECK(twins[1] == 3);  // 1->2 finds the first 2->1
    CHECK(twins[3] == 1);
    CHECK(twins[6] == 1);  // not an involution here
    CHECK(triangle_neighbors(twins) == Neighbors{{-1, 1, -1}, {0, -1, -1}, {0, -1, -1}});
  }
  SECTION("a triangle naming a vertex twice is listed once per corner") {
    const std::vector<Triangle> tris = {{0, 0, 1}};
    const Csr star = vertex_triangles(2, tris);
    CHECK(rows(star) == Rows{{0, 0}, {0}});
    CHECK(rows(vertex_neighbors(tris, star)) == Rows{{1}, {0}});
  }
  SECTION("indices out of range are refused") {
    const std::vector<Triangle> tris = {{0, 1, 5}};
    CHECK(vertex_count(tris) == 6u);
    CHECK_THROWS_AS(vertex_triangles(3, tris), Error);
    CHECK_THROWS_AS(outgoing_halfedges(3, tris), Error);
    const std::vector<Triangle> negative = {{0, -1, 2}};
    CHECK_THROWS_AS(vertex_count(negative), Error);
  }
}
