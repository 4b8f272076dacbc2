// The subdivision-connectivity hierarchy S^0, ..., S^m (paper Sec. 3, 5.4)
// as a first-class data structure: the base mesh plus, per level, the
// triangles that level refines, the vertices it adds (each with its parent
// edge) and its triangles (in the order of their parents, four each), so
// that any level can be extracted and serialized.
//
// Naming (the finite-element one, used everywhere in this project and in
// format-spec/; the paper uses the opposite colours):
//   * a RED split is the regular 1-to-4 split of a triangle at its three
//     edge midpoints; red splits are recorded, per level, in the
//     adaptivity mask `ScmLevel::refined`;
//   * a GREEN split is the temporary bisection of an unrefined triangle from
//     the midpoint of one edge to the opposite corner. It closes the
//     T-junction a red-split neighbour leaves. Green splits are never
//     stored: they follow from the masks by the closure rule below, and a
//     green-split triangle that is refined later is red-split as a whole.
//
// Levels. The red triangles of level 0 are the base mesh; those of level
// l+1 are the four children of every refined red triangle of level l, in
// the order of their parents, each parent's children in the order of
// kChildrenPerTriangle: triangle t of level l+1 is child t % 4 of the
// (t / 4)-th refined triangle of level l (parent_triangles). A uniform
// hierarchy refines every triangle.
//
// Vertex numbering is interpolatory and nested: level l uses the vertices
// [0, n_vertices(l)); level l+1 appends one vertex per edge of a refined
// triangle of level l, numbered in order of first appearance when the
// refined triangles are scanned in order and each one's edges as (a,b),
// (b,c), (c,a). Every vertex has one 3D position, its final one.
//
// The mesh of level l (level_mesh) is the crack-free mesh made of the red
// triangles of levels <= l that are leaves there (not refined, or of level
// l), with the closure rule applied to each leaf t of a level k < l:
//   * no edge of t has a midpoint vertex of level k+1: t as it is;
//   * exactly one edge (t[j], t[j+1]) has one, m: the two green halves
//     (t[j], m, t[j+2]) and (m, t[j+1], t[j+2]), in this order;
//   * two or three edges have one: not allowed (the masks are inconsistent;
//     such a triangle must be refined itself).
// Leaves are listed level by level, each level in triangle order.
//
// Balance: two leaves that share (part of) an edge differ by at most one
// level, so no edge of a leaf carries more than one midpoint vertex.
//
// Nothing here assumes a disk: the base mesh may be any manifold, oriented
// triangle mesh with or without boundary.
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace scm {

/// Children of a triangle (a, b, c) with edge midpoints m_ab, m_bc, m_ca, in
/// this order: (a, m_ab, m_ca), (m_ab, b, m_bc), (m_ca, m_bc, c),
/// (m_ab, m_bc, m_ca). Orientation is inherited.
constexpr int kChildrenPerTriangle = 4;

struct ScmLevel {
  std::size_t n_vertices = 0;        ///< vertices [0, n_vertices) exist on this level
  std::size_t first_new_vertex = 0;  ///< vertices [first_new_vertex, n_vertices) are new here
  /// The red triangles of this level (the base mesh on level 0).
  std::vector<Triangle> triangles;
  /// The adaptivity mask: per triangle, 1 if it is red-split into four
  /// triangles of the next level. All zero on the finest level.
  std::vector<unsigned char> refined;
  /// Per new vertex (index - first_new_vertex): the endpoints of the coarser
  /// edge it splits, smaller index first. Empty on the base level.
  std::vector<std::array<int, 2>> parent_edge;
  /// The closure this level's unrefined triangles get from the next level,
  /// when the builder of the hierarchy knew it (HierarchyBuilder,
  /// split_finest_level): {triangle, edge j, midpoint vertex} for every one
  /// whose edge (t[j], t[j+1]) the next level splits, in triangle order.
  /// nullopt: unknown, and level_mesh finds it by the edges' midpoints.
  /// Code that changes `refined` by hand must reset it.
  std::optional<std::vector<std::array<int, 3>>> green_splits;
};

/// A triangle of a level mesh and where it comes from.
struct LeafTriangle {
  Triangle vertices;
  int level = 0;        ///< the red triangle's level
  int red = 0;          ///< its index in levels[level].triangles
  int green_half = -1;  ///< -1: the red triangle itself; 0 or 1: that green half of it
};

/// A level mesh as the hierarchy already holds it, without a copy: the
/// first n_points of ScmHierarchy::positions (vertex numbering is nested)
/// and the red triangles of the level.
struct LevelMeshView {
  const Vec3* points = nullptr;
  std::size_t n_points = 0;
  const Triangle* triangles = nullptr;
  std::size_t n_triangles = 0;
};

struct ScmHierarchy {
  std::vector<Vec3> positions;    ///< final position of every vertex of the finest level
  std::vector<ScmLevel> levels;   ///< levels[0] is the base mesh S^0
  std::vector<char> on_boundary;  ///< per vertex: on the boundary of the surface

  int finest_level() const { return static_cast<int>(levels.size()) - 1; }
  /// True when every triangle of every level but the finest is refined.
  bool is_uniform() const;
  /// The crack-free mesh of level l (see the closure rule above), with
  /// vertices [0, n_vertices(l)).
  TriangleMesh level_mesh(int level) const;
  /// level_mesh(level) without a copy, where it is made of red triangles
  /// alone: level 0, and every level of a uniform hierarchy; nullopt for the
  /// others (an adaptive level needs its closure: level_mesh). Valid while
  /// the hierarchy is unchanged.
  std::optional<LevelMeshView> level_view(int level) const;
  /// The triangles of level_mesh(level), with their red triangle.
  std::vector<LeafTriangle> leaf_triangles(int level) const;
};

/// Per triangle of level `level` >= 1, the refined triangle of level - 1 it
/// lies in (it is child t % kChildrenPerTriangle of it).
std::vector<int> parent_triangles(const ScmHierarchy& h, int level);

/// Appends level l+1 = the 1-to-4 split of every triangle of the finest
/// level of `h` (marks them all refined). New positions are the edge
/// midpoints (the caller moves them).
void split_finest_level(ScmHierarchy& h);

/// Per triangle, bit k set when its edge (t[k], t[k+1]) lies on the
/// boundary: no triangle has the reverse edge.
std::vector<unsigned char> boundary_edges(const std::vector<Triangle>& triangles);

/// The boundary bits of child `child` (0..3) of a red-split triangle whose
/// bits are `parent`: the parts of the parent's boundary edges it keeps.
unsigned char child_boundary_edges(unsigned char parent, int child);

/// A hierarchy with only the base level.
ScmHierarchy make_hierarchy(const TriangleMesh& base, const std::vector<char>& on_boundary);

/// Rebuilds the hierarchy of a base mesh and its adaptivity masks: masks[l]
/// has one entry per red triangle of level l (1 = refined), for the levels
/// 0..masks.size()-1; the finest level, masks.size(), refines nothing. The
/// numbering is the one described above, so this reproduces a hierarchy
/// from its masks exactly. Positions are the base positions followed by edge
/// midpoints. A vertex is on the boundary if it is a base vertex on a
/// boundary edge of the base mesh or the midpoint of a boundary edge.
///
/// Throws Error(InvalidTopology) naming the first offence when the base
/// mesh is not a manifold oriented triangle mesh over its vertices, when a
/// mask has the wrong length, when the last mask refines nothing at all
/// (an empty level), or when the masks are not balanced and closed: an
/// unrefined triangle with two or three split edges, or an edge of a leaf
/// that carries a midpoint of a midpoint.
ScmHierarchy hierarchy_from_masks(const TriangleMesh& base, const std::vector<std::vector<unsigned char>>& masks);

/// Where a new vertex of the finest level sits among the red triangles of
/// the level below: what the .scm file's predictor and local frame read
/// (format/prediction.h).
struct NewVertexNeighbours {
  /// The red triangles on both sides of its parent edge, refined or not (the
  /// second is -1 on the boundary or where that side is a coarser leaf).
  std::array<int, 2> sides;
  /// The butterfly stencil {c, d, e1, e2, e3, e4}: on parent edge (a, b) of
  /// red triangle (a, b, c) (the first refined one that has it) and its
  /// neighbour (b, a, d), e1, e2 are the far corners of the triangles
  /// across (b, c) and (c, a), and e3, e4 those across the other two edges
  /// of (b, a, d); -1 where no triangle of that level is (the boundary, or
  /// a coarser leaf).
  std::array<int, 6> stencil;
};

/// hierarchy_from_masks one level at a time, as a streaming decoder needs
/// it: each add_level checks the mask and what it changes (balance, the
/// closure rule) before it appends the level, so after a refused mask the
/// hierarchy is still the valid one of the levels before.
class HierarchyBuilder {
 public:
  /// Throws like hierarchy_from_masks for a base mesh it refuses.
  explicit HierarchyBuilder(const TriangleMesh& base);
  /// Appends the level that `mask` (one entry per red triangle of the
  /// finest level) makes; throws Error(InvalidTopology) naming the offence.
  void add_level(const std::vector<unsigned char>& mask);
  const ScmHierarchy& hierarchy() const { return h_; }
  ScmHierarchy& hierarchy() { return h_; }
  ScmHierarchy take() { return std::move(h_); }
  /// The neighbours in the level below of new vertices first .. first +
  /// count - 1 of the finest level (index - first_new_vertex), into `out`.
  /// They are found from where each vertex was numbered, a block at a time
  /// as a decoder asks for them: between numbering and positions it keeps
  /// five bytes per new vertex, not a stencil.
  void new_vertex_neighbours(std::size_t first, std::size_t count, NewVertexNeighbours* out) const;
  std::array<int, 2> new_vertex_sides(std::size_t i) const;
  std::array<int, 6> new_vertex_stencil(std::size_t i) const;

 private:
  void derive_finest_neighbours();

  ScmHierarchy h_;
  // Per red triangle of level neighbours_level_ (the finest one, or the one
  // below it right after add_level: a decoder that stops at the finest
  // level never pays for its neighbours): which of its edges are on the
  // boundary (bit k: edge (v[k], v[k+1])), the triangle of the same level
  // across each edge (-1: boundary, or a coarser triangle), and which edge
  // of that triangle it is.
  int neighbours_level_ = 0;
  std::vector<unsigned char> bits_;
  std::vector<std::array<int, 3>> twin_;
  std::vector<std::array<signed char, 3>> twin_edge_;
  // Per red triangle of the level below the finest, its first child (-1:
  // not refined), and per edge the corner of the triangle across it that is
  // off that edge (-1: none of that level): the butterfly's far points.
  std::vector<int> first_child_;
  std::unique_ptr<std::array<int, 3>[]> across_;
  // Per new vertex of the finest level, the red triangle of the level below
  // and the edge it was numbered on.
  std::vector<int> side_;
  std::vector<unsigned char> side_edge_;
};

/// Levels 0..finest of `h` as a hierarchy of their own (the new finest
/// level refines nothing; positions and boundary flags of its vertices). Throws
/// Error(InvalidArgument) for a level `h` does not have.
ScmHierarchy coarsest_levels(const ScmHierarchy& h, int finest);

/// The masks of `h`, levels 0..finest-1 (the input of hierarchy_from_masks).
std::vector<std::vector<unsigned char>> adaptivity_masks(const ScmHierarchy& h);

/// Checks the invariants hierarchy_from_masks relies on (balance and the
/// closure rule) on an existing hierarchy; throws like hierarchy_from_masks.
void check_balanced(const ScmHierarchy& h);

}  // namespace scm
