#include "scm/refine/hierarchy.h"

#include "scm/core/error.h"
#include "scm/core/geometry.h"
#include "topology/adjacency.h"

#include <algorithm>
#include <cassert>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>

namespace scm {

namespace {

// Bit j of a triangle's boundary bits: its edge (t[j], t[j+1]) lies on the
// boundary of the surface.
using EdgeBits = unsigned char;

constexpr int kNext[3] = {1, 2, 0}, kPrevious[3] = {2, 0, 1};  // (k + 1) % 3, (k + 2) % 3


// The midpoint vertex of every split edge over all levels. One map serves
// all levels because a vertex pair is an edge of exactly one level: every
// edge of a level-l triangle, l >= 1, has an endpoint that is new on level
// l, and base edges join base vertices.
using MidpointMap = std::unordered_map<std::uint64_t, int>;

MidpointMap midpoints_up_to(const ScmHierarchy& h, int level) {
  MidpointMap m;
  for (int l = 1; l <= level; ++l) {
    const ScmLevel& L = h.levels[l];
    for (std::size_t i = 0; i < L.parent_edge.size(); ++i)
      m.emplace(undirected_edge_key(L.parent_edge[i][0], L.parent_edge[i][1]),
                static_cast<int>(L.first_new_vertex + i));
  }
  return m;
}

std::string where(int level, std::size_t t) {
  return "level " + std::to_string(level) + " triangle " + std::to_string(t);
}

// Appends the level made by red-splitting the triangles of the finest level
// whose `refined` flag is set; `bits` are the boundary bits of the finest
// level and become those of the new one.
void append_level(ScmHierarchy& h, std::vector<EdgeBits>& bits) {
  const ScmLevel& coarse = h.levels.back();
  ScmLevel fine;
  fine.first_new_vertex = coarse.n_vertices;
  std::vector<EdgeBits> fine_bits;
  MidpointMap midpoint;
  const std::size_t n_refined = static_cast<std::size_t>(std::count(coarse.refined.begin(), coarse.refined.end(), 1));
  midpoint.reserve(3 * n_refined);  // at most three new vertices per refined triangle
  h.positions.reserve(h.positions.size() + 3 * n_refined);
  h.on_boundary.reserve(h.on_boundary.size() + 3 * n_refined);
  fine.triangles.reserve(kChildrenPerTriangle * n_refined);
  fine_bits.reserve(kChildrenPerTriangle * n_refined);
  int next = static_cast<int>(coarse.n_vertices);
  auto vertex_on = [&](int a, int b, bool boundary) {
    auto [it, inserted] = midpoint.emplace(undirected_edge_key(a, b), next);
    if (inserted) {
      fine.parent_edge.push_back({std::min(a, b), std::max(a, b)});
      h.positions.push_back((h.positions[a] + h.positions[b]) * 0.5);
      h.on_boundary.push_back(boundary ? 1 : 0);
      ++next;
    }
    return it->second;
  };
  for (std::size_t t = 0; t < coarse.triangles.size(); ++t) {
    if (!coarse.refined[t]) continue;
    const auto [a, b, c] = coarse.triangles[t];
    const int ab = vertex_on(a, b, bits[t] & 1), bc = vertex_on(b, c, bits[t] & 2), ca = vertex_on(c, a, bits[t] & 4);
    const Triangle children[kChildrenPerTriangle] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
    for (int k = 0; k < kChildrenPerTriangle; ++k) {
      fine.triangles.push_back(children[k]);
      fine_bits.push_back(child_boundary_edges(bits[t], k));
    }
  }
  fine.n_vertices = static_cast<std::size_t>(next);
  fine.refined.assign(fine.triangles.size(), 0);
  h.levels.push_back(std::move(fine));
  bits = std::move(fine_bits);
}

// Boundary bits of the finest level, propagated from the base.
std::vector<EdgeBits> finest_boundary_bits(const ScmHierarchy& h) {
  std::vector<EdgeBits> bits = boundary_edges(h.levels[0].triangles);
  for (int l = 1; l <= h.finest_level(); ++l) {
    const std::vector<unsigned char>& refined = h.levels[l - 1].refined;
    std::vector<EdgeBits> next;
    next.reserve(h.levels[l].triangles.size());
    for (std::size_t t = 0; t < refined.size(); ++t)
      if (refined[t])
        for (int k = 0; k < kChildrenPerTriangle; ++k) next.push_back(child_boundary_edges(bits[t], k));
    bits = std::move(next);
  }
  return bits;
}

void check_base(const TriangleMesh& base) {
  const std::size_t nv = base.points.size();
  std::unordered_map<std::uint64_t, std::size_t> directed;
  directed.reserve(base.triangles.size() * 3);
  std::map<std::array<int, 3>, std::size_t> by_vertices;
  for (std::size_t f = 0; f < base.triangles.size(); ++f) {
    const Triangle& t = base.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= nv)
        throw Error(ErrorCode::InvalidTopology, "base triangle " + std::to_string(f) + " names vertex " +
                                                    std::to_string(t[k]) + ", but there are " + std::to_string(nv) +
                                                    " base vertices");
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      throw Error(ErrorCode::InvalidTopology, "base triangle " + std::to_string(f) + " repeats a vertex");
    // Two triangles on the same three vertices (a two-triangle "pillow")
    // pass the directed-edge test below but share all their edges: their
    // children would overlap.
    std::array<int, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    const auto [same, fresh] = by_vertices.emplace(sorted, f);
    if (!fresh)
      throw Error(ErrorCode::InvalidTopology, "base triangles " + std::to_string(same->second) + " and " +
                                                  std::to_string(f) + " have the same three vertices");
    for (int k = 0; k < 3; ++k) {
      const auto [it, inserted] = directed.emplace(directed_edge_key(t[k], t[(k + 1) % 3]), f);
      if (!inserted)
        throw Error(ErrorCode::InvalidTopology,
                    "base triangles " + std::to_string(it->second) + " and " + std::to_string(f) + " both use edge " +
                        std::to_string(t[k]) + "->" + std::to_string(t[(k + 1) % 3]) +
                        " in the same direction: the base mesh is non-manifold or inconsistently oriented");
    }
  }
}

}  // namespace

std::vector<unsigned char> boundary_edges(const std::vector<Triangle>& triangles) {
  const std::vector<int> twins = halfedge_twins(triangles, outgoing_halfedges(vertex_count(triangles), triangles));
  std::vector<unsigned char> bits(triangles.size(), 0);
  for (int h : boundary_halfedges(twins)) bits[halfedge_triangle(h)] |= 1u << halfedge_edge(h);
  return bits;
}

unsigned char child_boundary_edges(unsigned char parent, int child) {
  // Child 0 keeps parts of edges 0 and 2, child 1 of edges 0 and 1, child 2
  // of edges 1 and 2, the middle child none (kChildrenPerTriangle).
  static constexpr unsigned char kKept[kChildrenPerTriangle] = {0b101, 0b011, 0b110, 0b000};
  return parent & kKept[child];
}

bool ScmHierarchy::is_uniform() const {
  for (int l = 0; l < finest_level(); ++l)
    if (std::find(levels[l].refined.begin(), levels[l].refined.end(), 0) != levels[l].refined.end()) return false;
  return true;
}

namespace {

// Calls emit(vertices, k, t, green_half) for every triangle of level_mesh(level),
// in its order (hierarchy.h). A leaf's closure comes from its level's
// green_splits where they are known, else from a map of the midpoints.
template <class Emit>
void for_each_leaf(const ScmHierarchy& h, int level, Emit emit) {
  MidpointMap mid;  // built only if some level's closure is unknown
  bool have_mid = false;
  for (int k = 0; k <= level; ++k) {
    const ScmLevel& L = h.levels[k];
    const bool closed = k < level;  // a leaf below the level may be split green
    const std::vector<std::array<int, 3>>* greens = closed && L.green_splits ? &*L.green_splits : nullptr;
    if (closed && !greens && !have_mid) mid = midpoints_up_to(h, level), have_mid = true;
    std::size_t next_green = 0;
    for (std::size_t t = 0; t < L.triangles.size(); ++t) {
      if (closed && L.refined[t]) continue;
      const Triangle& v = L.triangles[t];
      int split_edge = -1, m = -1;
      if (greens) {
        if (next_green < greens->size() && (*greens)[next_green][0] == static_cast<int>(t)) {
          split_edge = (*greens)[next_green][1];
          m = (*greens)[next_green][2];
          ++next_green;
        }
      } else if (closed) {
        for (int j = 0; j < 3; ++j) {
          const auto it = mid.find(undirected_edge_key(v[j], v[(j + 1) % 3]));
          if (it == mid.end()) continue;
          if (split_edge >= 0)
            throw Error(ErrorCode::InvalidTopology,
                        where(k, t) + " is not refined but two of its edges are split (closure rule)");
          split_edge = j;
          m = it->second;
        }
      }
      if (split_edge < 0) {
        emit(v, k, static_cast<int>(t), -1);
      } else {
        const int a = v[split_edge], b = v[(split_edge + 1) % 3], c = v[(split_edge + 2) % 3];
        emit(Triangle{a, m, c}, k, static_cast<int>(t), 0);
        emit(Triangle{m, b, c}, k, static_cast<int>(t), 1);
      }
    }
  }
}

}  // namespace

std::vector<LeafTriangle> ScmHierarchy::leaf_triangles(int level) const {
  assert(level >= 0 && level <= finest_level());
  std::vector<LeafTriangle> out;
  for_each_leaf(*this, level, [&](const Triangle& v, int k, int t, int half) { out.push_back({v, k, t, half}); });
  return out;
}

TriangleMesh ScmHierarchy::level_mesh(int level) const {
  assert(level >= 0 && level <= finest_level());
  TriangleMesh m;
  m.points.assign(positions.begin(), positions.begin() + static_cast<std::ptrdiff_t>(levels[level].n_vertices));
  if (level == 0 || is_uniform()) {
    m.triangles = levels[level].triangles;
    return m;
  }
  for_each_leaf(*this, level, [&](const Triangle& v, int, int, int) { m.triangles.push_back(v); });
  return m;
}

std::optional<LevelMeshView> ScmHierarchy::level_view(int level) const {
  assert(level >= 0 && level <= finest_level());
  if (level > 0 && !is_uniform()) return std::nullopt;
  const ScmLevel& L = levels[level];
  return LevelMeshView{positions.data(), L.n_vertices, L.triangles.data(), L.triangles.size()};
}

std::vector<int> parent_triangles(const ScmHierarchy& h, int level) {
  assert(level >= 1 && level <= h.finest_level());
  const std::vector<unsigned char>& refined = h.levels[level - 1].refined;
  std::vector<int> parents;
  parents.reserve(h.levels[level].triangles.size());
  for (std::size_t t = 0; t < refined.size(); ++t)
    if (refined[t]) parents.insert(parents.end(), kChildrenPerTriangle, static_cast<int>(t));
  return parents;
}

ScmHierarchy make_hierarchy(const TriangleMesh& base, const std::vector<char>& on_boundary) {
  ScmHierarchy h;
  h.positions = base.points;
  h.on_boundary = on_boundary;
  ScmLevel L;
  L.n_vertices = base.points.size();
  L.first_new_vertex = 0;
  L.triangles = base.triangles;
  L.refined.assign(base.triangles.size(), 0);
  h.levels.push_back(std::move(L));
  return h;
}

void split_finest_level(ScmHierarchy& h) {
  std::vector<EdgeBits> bits = finest_boundary_bits(h);
  std::fill(h.levels.back().refined.begin(), h.levels.back().refined.end(), 1);
  h.levels.back().green_splits.emplace();  // every triangle refined: none closed green
  append_level(h, bits);
}

HierarchyBuilder::HierarchyBuilder(const TriangleMesh& base) {
  check_base(base);
  // The only lookup: who is across each base edge (no one: a boundary
  // edge). Every finer level's neighbours follow from its parents'
  // (add_level).
  const std::vector<int> twins = halfedge_twins(base.triangles, outgoing_halfedges(base.points.size(), base.triangles));
  bits_.assign(base.triangles.size(), 0);
  for (int h : boundary_halfedges(twins)) bits_[halfedge_triangle(h)] |= 1u << halfedge_edge(h);
  std::vector<char> on_boundary(base.points.size(), 0);
  for (std::size_t f = 0; f < base.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (bits_[f] & (1u << k)) on_boundary[base.triangles[f][k]] = on_boundary[base.triangles[f][(k + 1) % 3]] = 1;
  h_ = make_hierarchy(base, on_boundary);
  twin_.assign(base.triangles.size(), {-1, -1, -1});
  twin_edge_.assign(base.triangles.size(), {-1, -1, -1});
  for (std::size_t t = 0; t < base.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int h = twins[3 * t + k];
      if (h < 0) continue;
      twin_[t][k] = halfedge_triangle(h);
      twin_edge_[t][k] = static_cast<signed char>(halfedge_edge(h));
    }
}

void HierarchyBuilder::add_level(const std::vector<unsigned char>& mask) {
  const int l = h_.finest_level();
  if (neighbours_level_ < l) derive_finest_neighbours();
  const ScmLevel& L = h_.levels[l];
  const std::size_t n = L.triangles.size();
  if (mask.size() != n)
    throw Error(ErrorCode::InvalidTopology, "adaptivity mask of level " + std::to_string(l) + " has " +
                                                std::to_string(mask.size()) + " entries for " + std::to_string(n) +
                                                " triangles");
  std::size_t n_refined = 0;
  for (std::size_t t = 0; t < n; ++t) {
    if (mask[t] > 1)
      throw Error(ErrorCode::InvalidTopology,
                  "adaptivity mask of " + where(l, t) + " is " + std::to_string(mask[t]) + ", not 0 or 1");
    n_refined += mask[t];
  }
  if (n_refined == 0)
    throw Error(ErrorCode::InvalidTopology, "adaptivity mask of level " + std::to_string(l) +
                                                " refines no triangle: level " + std::to_string(l + 1) +
                                                " would be empty");

  // Balance and closure, checked before the hierarchy is touched
  // (check_balanced's two rules, for what this level changes): an
  // unrefined triangle with two refined neighbours; a refined triangle with
  // an edge that is neither on the boundary nor shared with a triangle of
  // its own level, i.e. that faces a coarser, unrefined one, whose edge it
  // would split a second time. On the way, the new vertices are counted:
  // one per edge of a refined triangle, unless an earlier refined triangle
  // shares it.
  std::size_t n_new = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle& v = L.triangles[t];
    if (!mask[t]) {
      int n_split = 0;
      for (int k = 0; k < 3; ++k) n_split += twin_[t][k] >= 0 && mask[twin_[t][k]] ? 1 : 0;
      if (n_split > 1)
        throw Error(ErrorCode::InvalidTopology, where(l, t) + " is not refined but " + std::to_string(n_split) +
                                                    " of its edges are split: the closure rule needs it refined");
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int q = twin_[t][k];
      if (q < 0 && !(bits_[t] & (1u << k)))
        throw Error(ErrorCode::InvalidTopology,
                    where(l, t) + " is refined, but across its edge " + std::to_string(v[k]) + "-" +
                        std::to_string(v[(k + 1) % 3]) + " lies an unrefined triangle a level coarser, whose edge " +
                        "would be split twice (unbalanced: neighbouring triangles may differ by one level only)");
      n_new += q >= 0 && mask[q] && static_cast<std::size_t>(q) < t ? 0 : 1;
    }
  }

  // The edge of the neighbour across edge k of t that is that edge reversed.
  auto twin_edge = [&](int t, int k) { return static_cast<int>(twin_edge_[t][k]); };

  // The new vertices, numbered as append_level does (hierarchy.h): by
  // first appearance over the refined triangles in order, edges (a,b),
  // (b,c), (c,a); an edge shared with an earlier refined triangle has its
  // vertex already.
  // Every array is sized up front and filled through plain pointers: a
  // decoder spends much of its time here, and push_back's reloads of the
  // vector ends were most of it.
  ScmLevel fine;
  fine.first_new_vertex = L.n_vertices;
  fine.n_vertices = L.n_vertices + n_new;
  const std::size_t n_fine = kChildrenPerTriangle * n_refined;
  fine.triangles.resize(n_fine);
  fine.parent_edge.resize(n_new);
  h_.positions.resize(fine.n_vertices);
  h_.on_boundary.resize(fine.n_vertices);
  std::vector<int> side(n_new);
  std::vector<unsigned char> side_edge(n_new);
  std::vector<int> first_child(n, -1);
  Triangle* const first = fine.triangles.data();
  Triangle* child = first;
  // The midpoint vertex of edge j of a refined triangle, read off its
  // children (kChildrenPerTriangle): m_ab and m_ca are corners 1 and 2 of
  // child 0, m_bc corner 2 of child 1.
  auto midpoint_of = [&](int q, int j) {
    const Triangle* c = first + first_child[q];
    return j == 1 ? c[1][2] : c[0][j == 0 ? 1 : 2];
  };
  Vec3* position = h_.positions.data();
  char* on_boundary = h_.on_boundary.data() + L.n_vertices;
  std::array<int, 2>* parent_edge = fine.parent_edge.data();
  const Triangle* coarse = L.triangles.data();
  // The butterfly's far points (across_), each read by up to six stencils.
  std::unique_ptr<std::array<int, 3>[]> across(new std::array<int, 3>[n]);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const int q = twin_[t][k];
      across[t][k] = q < 0 ? -1 : coarse[q][kPrevious[twin_edge_[t][k]]];
    }
  int next = static_cast<int>(L.n_vertices);
  int children = 0;
  for (std::size_t t = 0; t < n; ++t) {
    if (!mask[t]) continue;
    const int ti = static_cast<int>(t);
    const Triangle& v = coarse[t];
    int mid[3];
    for (int k = 0; k < 3; ++k) {
      const int q = twin_[t][k];
      if (q >= 0 && mask[q] && q < ti) {
        mid[k] = midpoint_of(q, twin_edge(ti, k));
        continue;
      }
      const int a = v[k], b = v[kNext[k]];
      side[next - L.n_vertices] = ti;
      side_edge[next - L.n_vertices] = static_cast<unsigned char>(k);
      *parent_edge++ = {std::min(a, b), std::max(a, b)};
      position[next] = (position[a] + position[b]) * 0.5;
      *on_boundary++ = (bits_[t] >> k) & 1u ? 1 : 0;
      mid[k] = next++;
    }
    const auto [a, b, c] = v;
    const int ab = mid[0], bc = mid[1], ca = mid[2];
    first_child[t] = children;
    child[0] = {a, ab, ca}, child[1] = {ab, b, bc}, child[2] = {ca, bc, c}, child[3] = {ab, bc, ca};
    child += kChildrenPerTriangle;
    children += kChildrenPerTriangle;
  }
  assert(static_cast<std::size_t>(next) == fine.n_vertices && static_cast<std::size_t>(children) == n_fine);
  // The closure of this level's unrefined triangles (at most one split edge
  // each, checked above): what level_mesh would otherwise look up by hashing.
  std::vector<std::array<int, 3>> greens;
  for (std::size_t t = 0; t < n; ++t) {
    if (mask[t]) continue;
    for (int k = 0; k < 3; ++k) {
      const int q = twin_[t][k];
      if (q >= 0 && mask[q])
        greens.push_back({static_cast<int>(t), k, midpoint_of(q, twin_edge(static_cast<int>(t), k))});
    }
  }
  fine.refined.assign(n_fine, 0);
  h_.levels.back().refined = mask;
  h_.levels.back().green_splits = std::move(greens);
  h_.levels.push_back(std::move(fine));
  // The neighbours stay those of this level, for the stencils of the new
  // vertices; the new level's follow from them if a finer one is added.
  first_child_ = std::move(first_child);
  across_ = std::move(across);
  side_ = std::move(side);
  side_edge_ = std::move(side_edge);
}

void HierarchyBuilder::derive_finest_neighbours() {
  const int l = h_.finest_level();
  const std::vector<unsigned char>& mask = h_.levels[l - 1].refined;
  const std::size_t n = mask.size(), n_fine = h_.levels[l].triangles.size();
  std::vector<EdgeBits> fine_bits(n_fine);
  std::vector<std::array<int, 3>> fine_twin(n_fine);
  std::vector<std::array<signed char, 3>> fine_twin_edge(n_fine);
  for (std::size_t t = 0; t < n; ++t) {
    if (!mask[t]) continue;
    const int first = first_child_[t];
    for (int k = 0; k < kChildrenPerTriangle; ++k) fine_bits[first + k] = child_boundary_edges(bits_[t], k);
    // Siblings: the middle child's edges 2, 0, 1 face children 0, 1, 2.
    fine_twin[first] = {-1, first + 3, -1};
    fine_twin[first + 1] = {-1, -1, first + 3};
    fine_twin[first + 2] = {first + 3, -1, -1};
    fine_twin[first + 3] = {first + 1, first + 2, first};
    fine_twin_edge[first] = {-1, 2, -1};
    fine_twin_edge[first + 1] = {-1, -1, 0};
    fine_twin_edge[first + 2] = {1, -1, -1};
    fine_twin_edge[first + 3] = {2, 0, 1};
    // Across the parents' edges: the first half of edge j (child j, its
    // edge j) faces the second half of the neighbour's edge (child j'+1,
    // edge j'), and the second half (child j+1, edge j) the first (child
    // j', edge j').
    for (int j = 0; j < 3; ++j) {
      const int q = twin_[t][j];
      if (q < 0 || !mask[q]) continue;
      const int jq = twin_edge_[t][j];
      fine_twin[first + j][j] = first_child_[q] + (jq + 1) % 3;
      fine_twin[first + (j + 1) % 3][j] = first_child_[q] + jq;
      fine_twin_edge[first + j][j] = fine_twin_edge[first + (j + 1) % 3][j] = static_cast<signed char>(jq);
    }
  }
  bits_ = std::move(fine_bits);
  twin_ = std::move(fine_twin);
  twin_edge_ = std::move(fine_twin_edge);
  neighbours_level_ = l;
}

void HierarchyBuilder::new_vertex_neighbours(std::size_t first, std::size_t count, NewVertexNeighbours* out) const {
  assert(first + count <= side_.size());
  const Triangle* coarse = h_.levels.size() >= 2 ? h_.levels[h_.levels.size() - 2].triangles.data() : nullptr;
  for (std::size_t i = 0; i < count; ++i) {
    const int t = side_[first + i], k = side_edge_[first + i];
    const int q = twin_[t][k];
    NewVertexNeighbours& nb = out[i];
    nb.sides = {t, q};
    nb.stencil = {coarse[t][kPrevious[k]], across_[t][k], across_[t][kNext[k]], across_[t][kPrevious[k]], -1, -1};
    if (q >= 0) {
      const int kq = twin_edge_[t][k];
      nb.stencil[4] = across_[q][kNext[kq]];
      nb.stencil[5] = across_[q][kPrevious[kq]];
    }
  }
}

std::array<int, 2> HierarchyBuilder::new_vertex_sides(std::size_t i) const {
  NewVertexNeighbours nb;
  new_vertex_neighbours(i, 1, &nb);
  return nb.sides;
}

std::array<int, 6> HierarchyBuilder::new_vertex_stencil(std::size_t i) const {
  NewVertexNeighbours nb;
  new_vertex_neighbours(i, 1, &nb);
  return nb.stencil;
}

ScmHierarchy hierarchy_from_masks(const TriangleMesh& base, const std::vector<std::vector<unsigned char>>& masks) {
  HierarchyBuilder builder(base);
  for (const std::vector<unsigned char>& mask : masks) builder.add_level(mask);
  return builder.take();  // add_level checked balance and closure level by level
}

ScmHierarchy coarsest_levels(const ScmHierarchy& h, int finest) {
  if (finest < 0 || finest > h.finest_level())
    throw Error(ErrorCode::InvalidArgument, "level " + std::to_string(finest) + " is not a level of the hierarchy (0-" +
                                                std::to_string(h.finest_level()) + ")");
  ScmHierarchy out;
  out.levels.assign(h.levels.begin(), h.levels.begin() + finest + 1);
  ScmLevel& last = out.levels.back();
  std::fill(last.refined.begin(), last.refined.end(), 0);
  last.green_splits = std::vector<std::array<int, 3>>{};  // no finer level: no closure
  out.positions.assign(h.positions.begin(), h.positions.begin() + static_cast<std::ptrdiff_t>(last.n_vertices));
  if (!h.on_boundary.empty())
    out.on_boundary.assign(h.on_boundary.begin(), h.on_boundary.begin() + static_cast<std::ptrdiff_t>(last.n_vertices));
  return out;
}

std::vector<std::vector<unsigned char>> adaptivity_masks(const ScmHierarchy& h) {
  std::vector<std::vector<unsigned char>> masks;
  for (int l = 0; l < h.finest_level(); ++l) masks.push_back(h.levels[l].refined);
  return masks;
}

void check_balanced(const ScmHierarchy& h) {
  const int finest = h.finest_level();
  if (finest < 0) return;
  const MidpointMap mid = midpoints_up_to(h, finest);
  auto split = [&](int a, int b) {
    const auto it = mid.find(undirected_edge_key(a, b));
    return it == mid.end() ? -1 : it->second;
  };
  for (int k = 0; k <= finest; ++k) {
    const ScmLevel& L = h.levels[k];
    for (std::size_t t = 0; t < L.triangles.size(); ++t) {
      if (L.refined[t] && k == finest)
        throw Error(ErrorCode::InvalidTopology, where(k, t) + " is marked refined on the finest level");
      if (L.refined[t]) continue;
      // A leaf: at most one split edge, and that one split only once.
      const Triangle& v = L.triangles[t];
      int n_split = 0;
      for (int j = 0; j < 3; ++j) {
        const int a = v[j], b = v[(j + 1) % 3];
        const int m = split(a, b);
        if (m < 0) continue;
        ++n_split;
        if (split(a, m) >= 0 || split(m, b) >= 0)
          throw Error(ErrorCode::InvalidTopology,
                      where(k, t) + ": its edge " + std::to_string(a) + "-" + std::to_string(b) +
                          " is split twice, by triangles two levels finer (unbalanced: neighbouring "
                          "triangles may differ by one level only)");
      }
      if (n_split > 1)
        throw Error(ErrorCode::InvalidTopology, where(k, t) + " is not refined but " + std::to_string(n_split) +
                                                    " of its edges are split: the closure rule needs it refined");
    }
  }
}

}  // namespace scm
