// Adjacency of an indexed triangle mesh, as plain arrays: the one place the
// library derives who touches whom from a std::vector<Triangle>.
//
// Conventions shared by every function here:
//  * Halfedge h = 3 * t + k is the directed side t[k] -> t[(k + 1) % 3] of
//    triangle t ("edge k of t"); halfedge_triangle(h) = h / 3 and
//    halfedge_edge(h) = h % 3.
//  * Every order is fixed and documented, because callers sum or sweep in
//    it and the remesher's output depends on that order.
//  * Vertex indices must lie in [0, n_vertices); the builders throw
//    Error(InvalidTopology) otherwise. vertex_count() gives the smallest
//    n_vertices that holds every index.
//  * Inputs need not be manifold or consistently oriented: where a directed
//    edge occurs more than once, lookups return its first occurrence (the
//    lowest halfedge id).
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstddef>
#include <vector>

namespace scm {

/// Compressed rows: row r holds items[offset[r]] .. items[offset[r + 1] - 1].
struct Csr {
  std::vector<int> offset;  ///< size rows() + 1, offset[0] == 0
  std::vector<int> items;

  std::size_t rows() const { return offset.empty() ? 0 : offset.size() - 1; }
  int row_size(std::size_t r) const { return offset[r + 1] - offset[r]; }
  const int* row_begin(std::size_t r) const { return items.data() + offset[r]; }
  const int* row_end(std::size_t r) const { return items.data() + offset[r + 1]; }
};

inline int halfedge_triangle(int h) { return h / 3; }
inline int halfedge_edge(int h) { return h % 3; }

/// 1 + the largest vertex index of the triangles (0 for none). Throws
/// Error(InvalidTopology) on a negative index.
std::size_t vertex_count(const std::vector<Triangle>& triangles);

/// Row v: the triangles with a corner at v, in ascending triangle order; a
/// triangle that names v at several corners is listed once per corner.
Csr vertex_triangles(std::size_t n_vertices, const std::vector<Triangle>& triangles);

/// Row v: the distinct vertices other than v of the triangles of v, in
/// ascending vertex order. `vertex_tris` is vertex_triangles() of the same
/// mesh (the one-ring needs both, so it is built once).
Csr vertex_neighbors(const std::vector<Triangle>& triangles, const Csr& vertex_tris);

/// Row a: the halfedges leaving vertex a (a == t[k] for h = 3t + k), in
/// ascending halfedge order. The directed-edge lookup of find_halfedge().
Csr outgoing_halfedges(std::size_t n_vertices, const std::vector<Triangle>& triangles);

/// The first (lowest) halfedge a -> b, or -1 if no triangle has it.
/// `outgoing` is outgoing_halfedges() of `triangles`.
int find_halfedge(const std::vector<Triangle>& triangles, const Csr& outgoing, int a, int b);

/// twin[h] for every halfedge h = a -> b: the first halfedge b -> a, or -1
/// where there is none (a boundary edge, in an oriented manifold). Size
/// 3 * triangles.size().
std::vector<int> halfedge_twins(const std::vector<Triangle>& triangles, const Csr& outgoing);

/// The triangle across edge k (t[k] -> t[k+1]) of each triangle t: the
/// triangle of twin[3t + k], -1 where there is none.
std::vector<std::array<int, 3>> triangle_neighbors(const std::vector<int>& twins);

/// The halfedges without a twin, in ascending halfedge order (triangle by
/// triangle, edge k = 0, 1, 2 within one): the boundary of an oriented
/// manifold, the surface on each one's left.
std::vector<int> boundary_halfedges(const std::vector<int>& twins);

}  // namespace scm
