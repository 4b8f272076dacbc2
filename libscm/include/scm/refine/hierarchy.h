// The subdivision-connectivity hierarchy S^0, ..., S^m (paper Sec. 3) as a
// first-class data structure: the base mesh plus, per level, the vertices it
// adds (each with its parent edge) and its triangles (each with its parent
// triangle), so that any level can be extracted and serialized.
//
// Vertex numbering is interpolatory and nested: level l uses the vertices
// [0, n_vertices(l)), level l+1 appends one vertex per edge of level l.
// Every vertex has one 3D position, its final one, so each coarser level is
// the finest mesh restricted to the coarser vertices (vertices on the input
// surface at every level).
//
// Nothing here assumes a disk: the base mesh may be any manifold triangle
// mesh with or without boundary.
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstddef>
#include <vector>

namespace scm {

/// Children of a triangle (a, b, c) with edge midpoints m_ab, m_bc, m_ca, in
/// this order: (a, m_ab, m_ca), (m_ab, b, m_bc), (m_ca, m_bc, c),
/// (m_ab, m_bc, m_ca). Orientation is inherited.
constexpr int kChildrenPerTriangle = 4;

struct ScmLevel {
  std::size_t n_vertices = 0;                ///< vertices [0, n_vertices) exist on this level
  std::size_t first_new_vertex = 0;          ///< vertices [first_new_vertex, n_vertices) are new here
  std::vector<Triangle> triangles;
  /// Per new vertex (index - first_new_vertex): the endpoints of the coarser
  /// edge it splits, smaller index first. Empty on the base level.
  std::vector<std::array<int, 2>> parent_edge;
  /// Per triangle: the triangle of the coarser level it lies in (-1 on the
  /// base level), and which child it is (0..3, see kChildrenPerTriangle).
  std::vector<int> parent_triangle;
  std::vector<unsigned char> child_index;
};

struct ScmHierarchy {
  std::vector<Vec3> positions;               ///< final position of every vertex of the finest level
  std::vector<ScmLevel> levels;              ///< levels[0] is the base mesh S^0
  std::vector<char> on_boundary;             ///< per vertex: on the boundary of the surface

  int finest_level() const { return static_cast<int>(levels.size()) - 1; }
  /// Level l as an indexed triangle mesh (vertices [0, n_vertices(l))).
  TriangleMesh level_mesh(int level) const;
};

/// Appends level l+1 = the 1-to-4 split of the finest level of `h`: one new
/// vertex per edge, numbered in order of first appearance when the
/// triangles are scanned in order and each triangle's edges as (a,b), (b,c),
/// (c,a). New positions are the edge midpoints (the caller moves them).
void split_finest_level(ScmHierarchy& h);

/// A hierarchy with only the base level.
ScmHierarchy make_hierarchy(const TriangleMesh& base, const std::vector<char>& on_boundary);

}  // namespace scm
