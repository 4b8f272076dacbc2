#include "scm/refine/adaptive_refine.h"

#include "core/triangle_grid.h"
#include "refine/budget_search.h"
#include "scm/core/error.h"
#include "scm/core/geometry.h"
#include "scm/metrics/distance.h"
#include "topology/adjacency.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>

namespace scm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// How far inside triangle t the point q is: its smallest barycentric
// coordinate (>= 0 inside; the same test holds for a triangle inverted by a
// fold), -inf for a degenerate triangle.
double depth_inside(const std::vector<Vec2>& uv, const Triangle& t, const Vec2& q) {
  const Vec2 &a = uv[t[0]], &b = uv[t[1]], &c = uv[t[2]];
  const double area = signed_area2(a, b, c);
  if (area == 0.0 || !std::isfinite(area)) return -kInf;
  const double w0 = signed_area2(q, b, c) / area, w1 = signed_area2(a, q, c) / area;
  return std::min({w0, w1, 1.0 - w0 - w1});
}


// The red triangles built so far, as a forest over the base triangles, with
// the vertices they use. Vertex and triangle ids are creation order; the
// result is renumbered into the hierarchy's canonical order at the end.
struct Forest {
  struct Red {
    Triangle v;
    int level = 0;
    int parent = -1;
    int first_child = -1;        // its four children are consecutive; -1: a leaf
    unsigned char boundary = 0;  // bit k: edge (v[k], v[k+1]) on the surface boundary
  };
  std::vector<Red> red;
  std::unordered_map<std::uint64_t, int> owner;     // directed edge -> the red triangle that has it
  std::unordered_map<std::uint64_t, int> midpoint;  // undirected edge -> its midpoint vertex
  std::vector<Location> location;
  std::vector<double> boundary_s;
  std::vector<char> on_boundary;

  // Per red triangle: split, or given a new split edge, since the error
  // check last looked (its points need to be placed again).
  std::vector<char> changed;

  const ParamDomain* domain = nullptr;
  std::size_t max_triangles = 0;
  std::string limit_name;  // triangle_limit_name
  int n_base = 0;  // the base triangles are red triangles 0 .. n_base-1

  bool leaf(int t) const { return red[t].first_child < 0; }

  // The leaf below red triangle t that the domain point q lies deepest
  // inside of, each step into the child it is farthest inside of; t = -1
  // starts from the base triangle it is deepest in. `uv`: the vertices'
  // parameter positions.
  int leaf_under(int t, const Vec2& q, const std::vector<Vec2>& uv) const {
    auto best_of = [&](int first, int count) {
      int best = first;
      double depth = -kInf;
      for (int k = first; k < first + count; ++k) {
        const double d = depth_inside(uv, red[k].v, q);
        if (d > depth) best = k, depth = d;
      }
      return best;
    };
    if (t < 0) t = best_of(0, n_base);
    while (!leaf(t)) t = best_of(red[t].first_child, kChildrenPerTriangle);
    return t;
  }

  int add_red(const Triangle& v, int level, int parent, unsigned char boundary) {
    const int id = static_cast<int>(red.size());
    red.push_back({v, level, parent, -1, boundary});
    changed.push_back(1);
    for (int k = 0; k < 3; ++k) owner[directed_edge_key(v[k], v[(k + 1) % 3])] = id;
    return id;
  }

  int find_midpoint(int a, int b) const {
    const auto it = midpoint.find(undirected_edge_key(a, b));
    return it == midpoint.end() ? -1 : it->second;
  }

  int n_split_edges(int t) const {
    int n = 0;
    for (int k = 0; k < 3; ++k) n += find_midpoint(red[t].v[k], red[t].v[(k + 1) % 3]) >= 0 ? 1 : 0;
    return n;
  }

  // The leaf a level coarser across edge k of t, whose edge contains t's
  // edge k as one half (t's edge has no neighbour on t's own level).
  int coarser_neighbour(int t, int k) const {
    const int a = red[t].v[k], b = red[t].v[(k + 1) % 3];
    const Red& p = red[red[t].parent];
    for (int j = 0; j < 3; ++j) {
      const int pa = p.v[j], pb = p.v[(j + 1) % 3];
      const int m = find_midpoint(pa, pb);
      if ((a == pa && b == m) || (a == m && b == pb)) return owner.at(directed_edge_key(pb, pa));
    }
    throw Error(ErrorCode::NumericalFailure, "adaptive refinement: edge without a parent edge (internal error)");
  }

  int make_midpoint(int t, int k) {
    const int a = red[t].v[k], b = red[t].v[(k + 1) % 3];
    const int existing = find_midpoint(a, b);
    if (existing >= 0) return existing;
    const int m = static_cast<int>(location.size());
    if (red[t].boundary & (1u << k)) {
      const BoundaryPoint bp = border_midpoint(*domain, boundary_s[a], boundary_s[b]);
      location.push_back(bp.location);
      boundary_s.push_back(bp.s);
      on_boundary.push_back(1);
    } else {
      location.push_back(interior_midpoint(*domain, location[a], location[b]));
      boundary_s.push_back(-1.0);
      on_boundary.push_back(0);
    }
    midpoint.emplace(undirected_edge_key(a, b), m);
    // The neighbour across the edge, if any, is now green-split.
    const auto across = owner.find(directed_edge_key(b, a));
    if (across != owner.end()) changed[across->second] = 1;
    return m;
  }

  // The red split of leaf t, its neighbours on t's level must exist.
  void split_now(int t) {
    if (red.size() + kChildrenPerTriangle > max_triangles)
      throw Error(ErrorCode::InvalidArgument,
                  "adaptive refinement needs more than " + std::to_string(max_triangles) +
                      " triangles: raise the error bound, lower the maximum level, or raise " + limit_name);
    const int ab = make_midpoint(t, 0), bc = make_midpoint(t, 1), ca = make_midpoint(t, 2);
    const auto [a, b, c] = red[t].v;
    const Triangle children[kChildrenPerTriangle] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
    const int level = red[t].level + 1;
    const unsigned char bits = red[t].boundary;
    const int first = static_cast<int>(red.size());
    for (int k = 0; k < kChildrenPerTriangle; ++k) add_red(children[k], level, t, child_boundary_edges(bits, k));
    red[t].first_child = first;
    changed[t] = 1;
  }

  // Red-splits t and whatever balance and closure then require: first every
  // coarser neighbour (a level-l triangle may only be split where its
  // neighbours are on level l too), then every neighbour left with two
  // split edges. A work stack, not recursion: closure can run a long way.
  void refine(int t0) {
    std::vector<int> stack{t0};
    while (!stack.empty()) {
      const int t = stack.back();
      if (!leaf(t)) {
        stack.pop_back();
        continue;
      }
      bool ready = true;
      for (int k = 0; k < 3; ++k) {
        if (red[t].boundary & (1u << k)) continue;
        if (owner.count(directed_edge_key(red[t].v[(k + 1) % 3], red[t].v[k]))) continue;
        stack.push_back(coarser_neighbour(t, k));
        ready = false;
      }
      if (!ready) continue;
      stack.pop_back();
      split_now(t);
      for (int k = 0; k < 3; ++k) {
        const auto it = owner.find(directed_edge_key(red[t].v[(k + 1) % 3], red[t].v[k]));
        if (it != owner.end() && leaf(it->second) && n_split_edges(it->second) >= 2) stack.push_back(it->second);
      }
    }
  }
};

// A triangle of the current crack-free mesh: a leaf, or one green half of one.
struct Piece {
  Triangle v;
  int red = 0;
  bool green = false;
};

std::vector<Piece> leaf_pieces(const Forest& f) {
  std::vector<Piece> out;
  for (int t = 0; t < static_cast<int>(f.red.size()); ++t) {
    if (!f.leaf(t)) continue;
    const Triangle& v = f.red[t].v;
    int split_edge = -1, m = -1;
    for (int j = 0; j < 3; ++j) {
      const int mj = f.find_midpoint(v[j], v[(j + 1) % 3]);
      if (mj >= 0) split_edge = j, m = mj;
    }
    if (split_edge < 0) {
      out.push_back({v, t, false});
    } else {
      const int a = v[split_edge], b = v[(split_edge + 1) % 3], c = v[(split_edge + 2) % 3];
      out.push_back({{a, m, c}, t, true});
      out.push_back({{m, b, c}, t, true});
    }
  }
  return out;
}

// The input points the bound is checked at: where they are in the
// parameter domain and on the surface.
struct CheckPoints {
  std::vector<Vec2> uv;
  std::vector<Vec3> position;
  std::vector<int> triangle;  // the input triangle of a sample; -1 - v for input vertex v
};

CheckPoints check_points(const ParamDomain& domain, std::size_t samples, std::uint64_t seed) {
  const TriangleMesh& input = domain.surface();
  const std::vector<Vec2>& uv = domain.uv();
  CheckPoints c;
  // The order does not matter for the bound; the metrics module measures
  // samples first, then vertices, from the same generator.
  for (const SurfaceSample& s : sample_surface_locations(input, samples, seed)) {
    const Triangle& t = input.triangles[s.triangle];
    c.uv.push_back(uv[t[0]] * s.weight[0] + uv[t[1]] * s.weight[1] + uv[t[2]] * s.weight[2]);
    c.position.push_back(surface_sample_point(input, s));
    c.triangle.push_back(s.triangle);
  }
  for (std::size_t v = 0; v < input.points.size(); ++v) {
    c.uv.push_back(uv[v]);
    c.position.push_back(input.points[v]);
    c.triangle.push_back(-1 - static_cast<int>(v));
  }
  return c;
}

// Calls f(x, t, u) for every point x of the input where the straight
// parameter segment from `from` to p1 crosses an edge of the input (between
// its triangles t and u; u = -1 on the boundary), walking the input
// triangles along it from from's triangle (so it stays on that sheet). The
// walk ends at p1 or where the segment leaves the domain.
template <class F>
void for_each_input_edge_crossing(const ParamDomain& domain, const Location& from, const Vec2& p1, F&& f) {
  const TriangleMesh& input = domain.surface();
  const std::vector<Vec2>& uv = domain.uv();
  const Vec2 p0 = domain.uv(from);
  int t = from.triangle;
  int entered_through = -1;  // corner opposite the edge the walk came in by
  double lambda = 0.0;       // how far along the segment the walk is
  for (int step = 0; step < 4096 && t >= 0; ++step) {
    const Triangle& tri = input.triangles[t];
    const Vec2 &A = uv[tri[0]], &B = uv[tri[1]], &C = uv[tri[2]];
    const double area = signed_area2(A, B, C);
    // Barycentric coordinates of both ends: affine along the segment.
    const double w0[3] = {signed_area2(p0, B, C) / area, signed_area2(A, p0, C) / area, signed_area2(A, B, p0) / area};
    const double w1[3] = {signed_area2(p1, B, C) / area, signed_area2(A, p1, C) / area, signed_area2(A, B, p1) / area};
    // Leave through the edge whose coordinate reaches 0 first beyond here.
    int exit = -1;
    double exit_lambda = 1.0;
    for (int j = 0; j < 3; ++j) {
      if (j == entered_through || !(w1[j] < w0[j]) || w1[j] >= 0.0) continue;
      const double l = w0[j] / (w0[j] - w1[j]);
      if (l >= lambda - 1e-12 && l < exit_lambda) exit = j, exit_lambda = l;
    }
    if (exit < 0) return;  // p1 is in this triangle
    lambda = exit_lambda;
    double w[3], sum = 0.0;
    for (int j = 0; j < 3; ++j) {
      w[j] = j == exit ? 0.0 : std::max(0.0, w0[j] + lambda * (w1[j] - w0[j]));
      sum += w[j];
    }
    const int next = domain.neighbor(t, exit);
    if (sum > 0.0)
      f((input.points[tri[0]] * w[0] + input.points[tri[1]] * w[1] + input.points[tri[2]] * w[2]) / sum, t, next);
    if (next < 0) return;  // the segment leaves the domain
    entered_through = -1;
    for (int j = 0; j < 3; ++j)
      if (domain.neighbor(next, j) == t) entered_through = j;
    t = next;
  }
}

// The check points and where each one is: the red leaf whose piece it was
// assigned to, and its distance to that piece.
class BoundCheck {
 public:
  BoundCheck(const ParamDomain& domain, std::size_t samples, std::uint64_t seed)
      : uncovered(domain.surface().triangles.size(), 0),
        beside_own_chord(domain.surface().triangles.size(), 0),
        points_(check_points(domain, samples, seed)),
        red_(points_.uv.size(), -1),
        distance_(points_.uv.size(), 0.0),
        outside_(points_.uv.size(), 1),
        input_star_(vertex_triangles(domain.surface().points.size(), domain.surface().triangles)) {}

  std::size_t size() const { return points_.uv.size(); }

  /// Places the points again and measures them: all of them (after
  /// smoothing moved vertices), or those whose leaf changed since the last
  /// update and those outside every piece. Afterwards red_error[t] is the
  /// largest distance of a point of leaf t (0: none) and max_error the
  /// largest of all.
  void update(Forest& f, bool all, bool with_crossings, bool symmetric, double bound);

  std::vector<double> red_error;
  double max_error = 0.0;
  std::size_t crossings = 0;  ///< input-edge / piece-edge crossings checked in the last update
  /// Per input triangle, over all updates so far: a point of it passed
  /// against a piece other than its own (a sideways miss) or lay outside
  /// every piece, where the convexity argument does not reach
  /// (uncertified_leaves certifies those).
  std::vector<char> uncovered;
  /// Given (a chart's refinement): whether the remesh boundary edge from
  /// vertex a to b lies on the surface's own boundary, not on a seam...
  std::function<bool(int a, int b)> own_boundary_chord;
  /// ...and per input triangle, over all updates: crossed by such an edge.
  /// Between that chord and the boundary curve lies input that no piece
  /// covers, which the random points can miss.
  std::vector<char> beside_own_chord;

 private:
  // The point's input triangle, or every triangle around it if it is an
  // input vertex (CheckPoints::triangle), is uncovered.
  void mark_uncovered(int triangle_or_vertex) {
    if (triangle_or_vertex >= 0) {
      uncovered[triangle_or_vertex] = 1;
      return;
    }
    const int v = -1 - triangle_or_vertex;
    for (const int* t = input_star_.row_begin(v); t != input_star_.row_end(v); ++t) uncovered[*t] = 1;
  }

  CheckPoints points_;
  std::vector<int> red_;
  std::vector<double> distance_;
  std::vector<char> outside_;
  Csr input_star_;                                      // the input triangles around each input vertex
  std::unique_ptr<TriangleDistanceIndex> input_index_;  // symmetric: made at the first update
  std::vector<double> remesh_side_;  // symmetric: per red leaf, its pieces' farthest point from the input
};

void BoundCheck::update(Forest& f, bool all, bool with_crossings, bool symmetric, double bound) {
  const std::size_t nv = f.location.size();
  std::vector<Vec2> uv(nv);
  std::vector<Vec3> pos(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    uv[v] = f.domain->uv(f.location[v]);
    pos[v] = f.domain->lift(f.location[v]);
  }
  auto inside = [&](const Triangle& t, const Vec2& q) { return depth_inside(uv, t, q); };
  auto distance_to = [&](const Triangle& t, const Vec3& x) {
    return point_triangle_distance(x, pos[t[0]], pos[t[1]], pos[t[2]]);
  };
  constexpr double kTolerance = -1e-12;  // barycentric round-off on shared edges
  // The pieces, where each leaf's pieces start, and who is across each edge.
  const std::vector<Piece> pieces = leaf_pieces(f);
  std::vector<int> first_piece(f.red.size(), -1);
  std::unordered_map<std::uint64_t, int> piece_with_edge;
  piece_with_edge.reserve(3 * pieces.size());
  for (int p = static_cast<int>(pieces.size()) - 1; p >= 0; --p) {
    first_piece[pieces[p].red] = p;
    const Triangle& v = pieces[p].v;
    for (int k = 0; k < 3; ++k) piece_with_edge[directed_edge_key(v[k], v[(k + 1) % 3])] = p;
  }
  // A leaf's piece that contains q best: itself, or one of its green halves.
  auto piece_of_leaf = [&](int t, const Vec2& q) {
    const int p = first_piece[t];
    if (!pieces[p].green) return p;
    return inside(pieces[p].v, q) >= inside(pieces[p + 1].v, q) ? p : p + 1;
  };
  // A visibility walk over the pieces from p towards q: a few steps where
  // smoothing or border adaption moved the point across a leaf's edge.
  // Returns the containing piece, or -1 when the walk leaves the mesh or
  // runs long.
  auto walk = [&](int p, const Vec2& q) {
    for (int step = 0; step < 64; ++step) {
      const Triangle& v = pieces[p].v;
      const Vec2 &a = uv[v[0]], &b = uv[v[1]], &c = uv[v[2]];
      const double area = signed_area2(a, b, c);
      if (!(area > 0.0)) return -1;  // inverted or degenerate: no direction to go
      const double w[3] = {signed_area2(q, b, c) / area, signed_area2(a, q, c) / area, signed_area2(a, b, q) / area};
      int exit = 0;
      for (int k = 1; k < 3; ++k)
        if (w[k] < w[exit]) exit = k;
      if (w[exit] >= kTolerance) return p;
      // Out through the edge opposite corner `exit`.
      const auto it = piece_with_edge.find(directed_edge_key(v[(exit + 2) % 3], v[(exit + 1) % 3]));
      if (it == piece_with_edge.end()) return -1;
      p = it->second;
    }
    return -1;
  };
  // The grid over all pieces, made when the first point needs it.
  std::unique_ptr<TriangleGrid2D> grid;
  // The pieces around each vertex, made when the first point needs them.
  std::vector<int> star_start, star;
  // The distance of x from piece p, or, if that is over the bound but x is
  // within the bound of p's plane, from the nearest piece that shares a
  // vertex with p. Parametrizations are not isometric, so a lifted triangle
  // does not lie exactly over its part of the input: even on a plane, a
  // point near an edge of its own piece can be off that piece sideways, but
  // on its neighbour. The distance to the remesh is what the bound is
  // about; looking one ring further measures it, where the own piece alone
  // would ask to refine a flat region. A point off its piece's plane is not
  // helped: there the own piece's distance stands, which keeps the
  // crossings' guarantee (refine.h) wherever the surface is curved.
  auto near_distance = [&](int p, const Vec3& x, bool& sideways) {
    const Triangle& t = pieces[p].v;
    double d = distance_to(t, x);
    sideways = false;
    if (d <= bound) return d;
    // Only a sideways miss: the point must be within the bound of the
    // piece's plane.
    const Vec3 n = cross(pos[t[1]] - pos[t[0]], pos[t[2]] - pos[t[0]]);
    const double n_len = n.norm();
    if (!(n_len > 0.0) || std::abs(dot(x - pos[t[0]], n)) / n_len > bound) return d;
    if (star_start.empty()) {
      star_start.assign(nv + 1, 0);
      for (const Piece& q : pieces)
        for (int w : q.v) ++star_start[w + 1];
      for (std::size_t w = 0; w < nv; ++w) star_start[w + 1] += star_start[w];
      star.resize(star_start.back());
      std::vector<int> fill(star_start.begin(), star_start.end() - 1);
      for (std::size_t q = 0; q < pieces.size(); ++q)
        for (int w : pieces[q].v) star[fill[w]++] = static_cast<int>(q);
    }
    const double own = d;
    for (int w : pieces[p].v)
      for (int k = star_start[w]; k < star_start[w + 1]; ++k) d = std::min(d, distance_to(pieces[star[k]].v, x));
    sideways = d < own;
    return d;
  };

  for (std::size_t i = 0; i < points_.uv.size(); ++i) {
    const bool moved = red_[i] >= 0 && f.changed[red_[i]];
    if (!all && !outside_[i] && !moved) continue;
    const Vec2& q = points_.uv[i];
    const Vec3& x = points_.position[i];
    // First guess: the point's leaf if it still is one (after smoothing),
    // else down the forest from the base triangle (or from the point's
    // split leaf), each time into the child the point is farthest inside of.
    const int start = red_[i] >= 0 && !(outside_[i] && !moved) ? red_[i] : -1;
    const int t = f.leaf_under(start, q, uv);
    const int found = walk(piece_of_leaf(t, q), q);
    outside_[i] = found < 0 ? 1 : 0;
    int piece = found;
    bool sideways = false;
    double d = found >= 0 ? near_distance(found, x, sideways) : kInf;
    if (sideways || found < 0) mark_uncovered(points_.triangle[i]);
    if (found < 0) {
      // Outside the remesh polygon (between a chord and the curved input
      // boundary) or in a gap of a fold: the piece nearest in 3D among those
      // around q in the domain, in the cells of the first ring of the grid
      // that has any and the ring after it (any piece's distance bounds the
      // distance to the remesh).
      if (!grid) {
        std::vector<Triangle> tris(pieces.size());
        for (std::size_t p = 0; p < pieces.size(); ++p) tris[p] = pieces[p].v;
        grid = std::make_unique<TriangleGrid2D>(uv, tris);
      }
      int nearest = -1;
      double nearest_d = kInf;
      for (int r = 0, last = -1; last < 0 || r <= last; ++r) {
        bool any = false;
        if (!grid->for_each_in_ring(q, r, [&](int p) {
              any = true;
              const double dp = distance_to(pieces[p].v, x);
              if (dp < nearest_d) nearest_d = dp, nearest = p;
            }))
          break;
        if (any && last < 0) last = r + 1;
      }
      piece = nearest;
      d = nearest_d;
    }
    if (piece < 0) continue;  // no pieces at all
    red_[i] = pieces[piece].red;
    distance_[i] = d;
  }
  // The other way, remesh -> input (RefineOptions::symmetric): each piece's
  // edge midpoints and centroid, by their exact distance to the input. (The
  // input point of the same parameter position would bound it from above,
  // but loosely where the map shears: on camelhead at 1/8 of its triangles
  // the exact figure gives a 24% lower Hausdorff distance for as many
  // triangles.) The midpoints are where a split's new vertices go. Measured
  // again only for the leaves that changed, or all after smoothing.
  if (symmetric) {
    if (!input_index_) input_index_ = std::make_unique<TriangleDistanceIndex>(f.domain->surface());
    remesh_side_.resize(f.red.size(), -1.0);
    std::vector<char> fresh(f.red.size(), 0);
    constexpr double kPattern[4][3] = {{0.5, 0.5, 0.0}, {0.0, 0.5, 0.5}, {0.5, 0.0, 0.5}, {1.0 / 3, 1.0 / 3, 1.0 / 3}};
    for (const Piece& piece : pieces) {
      const int t = piece.red;
      if (!all && !f.changed[t] && remesh_side_[t] >= 0.0 && !fresh[t]) continue;
      if (!fresh[t]) remesh_side_[t] = 0.0, fresh[t] = 1;  // a green leaf's second half adds to its first
      const Triangle& v = piece.v;
      for (const auto& b : kPattern)
        remesh_side_[t] = std::max(remesh_side_[t], input_index_->distance(b[0] * pos[v[0]] + b[1] * pos[v[1]] +
                                                                          b[2] * pos[v[2]]));
    }
  }
  std::fill(f.changed.begin(), f.changed.end(), 0);

  red_error.assign(f.red.size(), 0.0);
  max_error = 0.0;
  auto blame = [&](int red, double d) {
    red_error[red] = std::max(red_error[red], d);
    max_error = std::max(max_error, d);
  };
  for (std::size_t i = 0; i < points_.uv.size(); ++i)
    if (red_[i] >= 0) blame(red_[i], distance_[i]);

  if (symmetric)
    for (const Piece& piece : pieces) blame(piece.red, remesh_side_[piece.red]);

  // Where the input's edges cross the pieces' edges in the domain. Over the
  // part of an input triangle inside one piece, the input is an affine
  // image of a convex polygon and the distance to the piece's flat triangle
  // a convex function, so its largest value is at a corner of the polygon:
  // an input vertex (a check point), a corner of the piece (distance 0, it
  // lies on the input) or such a crossing. With the crossings measured
  // against the pieces on both sides, the bound holds everywhere the pieces
  // cover the domain, not just at samples.
  crossings = 0;
  if (!with_crossings) return;
  const ParamDomain& domain = *f.domain;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const Triangle& v = pieces[p].v;
    for (int k = 0; k < 3; ++k) {
      const int a = v[k], b = v[(k + 1) % 3];
      const auto twin = piece_with_edge.find(directed_edge_key(b, a));
      if (twin != piece_with_edge.end() && a > b) continue;  // each shared edge once
      const int other = twin == piece_with_edge.end() ? -1 : twin->second;
      const bool own_chord = other < 0 && own_boundary_chord && own_boundary_chord(a, b);
      for_each_input_edge_crossing(domain, f.location[a], uv[b], [&](const Vec3& x, int t0, int t1) {
        ++crossings;
        if (own_chord) {
          beside_own_chord[t0] = 1;
          if (t1 >= 0) beside_own_chord[t1] = 1;
        }
        bool sideways = false, other_sideways = false;
        blame(pieces[p].red, near_distance(static_cast<int>(p), x, sideways));
        if (other >= 0) blame(pieces[other].red, near_distance(other, x, other_sideways));
        if (sideways || other_sideways) {
          uncovered[t0] = 1;
          if (t1 >= 0) uncovered[t1] = 1;
        }
      });
    }
  }
}

// Smooths the vertices whose whole star is red triangles of level `fine`.
SmoothingStats smooth_fine_level(Forest& f, int fine, const SmoothingOptions& options) {
  const std::vector<Piece> pieces = leaf_pieces(f);
  std::vector<Triangle> tris(pieces.size());
  std::vector<double> scale(pieces.size());
  std::vector<char> movable(f.location.size());
  for (std::size_t v = 0; v < movable.size(); ++v) movable[v] = f.on_boundary[v] ? 0 : 1;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    tris[p] = pieces[p].v;
    const int level = f.red[pieces[p].red].level;
    // Area in units of a level-`fine` triangle: 4^(level - fine) of the red
    // triangle's, twice that for one green half of it.
    scale[p] = std::ldexp(pieces[p].green ? 2.0 : 1.0, 2 * (level - fine));
    if (pieces[p].green || level != fine)
      for (int v : tris[p]) movable[v] = 0;
  }
  // The refined red triangles are the coarser levels' meshes (with their
  // closures): a move must not fold them either.
  std::vector<Triangle> coarser;
  for (const Forest::Red& r : f.red)
    if (r.first_child >= 0) coarser.push_back(r.v);
  // No untangling passes here: their moves on a partial level kept
  // camel_b's refinement at 0.5% from meeting its bound (two triangles
  // over it at the maximum level).
  SmoothingOptions no_untangling = options;
  no_untangling.untangle_passes = 0;
  return smooth_density_weighted(*f.domain, tris, f.location, movable, no_untangling, scale, coarser);
}

// How often a part of an input triangle is split 1-to-4 before it blames a
// leaf (parts 1/4096 of the triangle across): a part must get smaller than
// the remesh triangles around it before one of them can hold all its
// corners, and on the deepest levels those are far smaller than the
// input's.
constexpr int kCertifyDepth = 12;
// ... and at most this many parts per input triangle are looked at: where a
// whole triangle lies within round-off of the bound, splitting would not
// end; its open parts are then settled as at the depth limit.
constexpr int kCertifyPartsPerTriangle = 2048;
// A part still unsettled then blames its leaf if a corner is farther than
// this fraction of the bound.
constexpr double kCertifyBlameFraction = 0.5;
// All parts of one round together: at most this many per input triangle on
// average (plus a fixed allowance); past it the rest stays uncertified, as
// it is on the atlas's charts (a smooth surface whose remesh is just inside
// the bound everywhere would otherwise be split without end).
constexpr std::size_t kCertifyPartsPerInputTriangle = 16;
constexpr std::size_t kCertifyPartsAllowance = std::size_t{1} << 20;

// The leaves to refine so that the bound holds at every point of the
// input triangles `which` marks, where the checked points cannot vouch for
// the rest (a point passed with a neighbour's piece where its own is too
// far, or lay outside every piece: the convexity argument of refine.h does
// not cover those). A branch and bound over those triangles: the
// distance to one piece of the remesh is convex, so over a part of an input
// triangle it peaks at a corner of the part (the pieces nearest to the
// part's corners and centroid are tried), and it is 1-Lipschitz. A part
// neither bound settles is split; one still open at the limits refines the
// leaf under its farthest corner (beyond the bound) or its centroid (within
// half of it), or else is counted as unproven.
struct Certification {
  std::vector<int> refine;       // leaves to split
  std::size_t at_max_level = 0;  // leaves over which a point beyond the bound was found, at max_level
  std::size_t uncertified = 0;   // parts left open (work budget, or within half the bound but unproven)
  double worst_found = 0.0;      // the farthest point found
};

Certification uncertified_leaves(const Forest& f, const std::vector<char>& which, double bound, int max_level) {
  const ParamDomain& domain = *f.domain;
  const TriangleMesh& input = domain.surface();
  const std::vector<Vec2>& input_uv = domain.uv();
  const std::vector<Piece> pieces = leaf_pieces(f);
  TriangleMesh remesh;
  remesh.points.resize(f.location.size());
  for (std::size_t v = 0; v < f.location.size(); ++v) remesh.points[v] = domain.lift(f.location[v]);
  for (const Piece& p : pieces) remesh.triangles.push_back(p.v);
  const TriangleDistanceIndex index(remesh);
  std::vector<Vec2> uv(f.location.size());
  for (std::size_t v = 0; v < uv.size(); ++v) uv[v] = domain.uv(f.location[v]);

  struct Part {
    std::array<Vec3, 3> w;  // barycentric coordinates of its corners in the input triangle
    int depth;
  };
  std::vector<char> blamed(f.red.size(), 0);
  Certification out;
  std::vector<Part> stack;
  std::size_t parts = 0;
  const std::size_t budget = kCertifyPartsPerInputTriangle * input.triangles.size() + kCertifyPartsAllowance;
  for (std::size_t t = 0; t < input.triangles.size(); ++t) {
    if (!which[t]) continue;
    if (parts >= budget) {
      ++out.uncertified;
      continue;
    }
    const Triangle& tri = input.triangles[t];
    auto point_at = [&](const Vec3& w) {
      return input.points[tri[0]] * w[0] + input.points[tri[1]] * w[1] + input.points[tri[2]] * w[2];
    };
    stack.push_back({{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, 0});
    for (int looked_at = 0; !stack.empty(); ++looked_at, ++parts) {
      const Part part = stack.back();
      stack.pop_back();
      const Vec3 corner[3] = {point_at(part.w[0]), point_at(part.w[1]), point_at(part.w[2])};
      const Vec3 centroid_w = (part.w[0] + part.w[1] + part.w[2]) / 3.0;
      int candidate[4];
      int farthest = 0;
      double farthest_corner = 0.0, centroid_distance = 0.0;
      const Vec3 centroid = point_at(centroid_w);
      for (int k = 0; k < 4; ++k) {
        const double d = index.distance(k < 3 ? corner[k] : centroid, &candidate[k]);
        if (k < 3 && d > farthest_corner) farthest_corner = d, farthest = k;
        if (k == 3) centroid_distance = d;
      }
      out.worst_found = std::max(out.worst_found, farthest_corner);
      // The distance to the remesh is 1-Lipschitz: a part is within its
      // centroid's distance plus its radius. Where remesh triangles are
      // small against the part, no single one holds all its corners, and
      // this is the bound that settles it.
      double radius = 0.0;
      for (const Vec3& x : corner) radius = std::max(radius, (x - centroid).norm());
      double upper = centroid_distance + radius;
      for (int c : candidate) {
        if (c < 0) continue;
        const Triangle& r = remesh.triangles[c];
        double worst = 0.0;
        for (const Vec3& x : corner)
          worst = std::max(worst,
                           point_triangle_distance(x, remesh.points[r[0]], remesh.points[r[1]], remesh.points[r[2]]));
        upper = std::min(upper, worst);
      }
      if (upper <= bound) continue;
      if (part.depth < kCertifyDepth && !(farthest_corner > bound) && looked_at < kCertifyPartsPerTriangle) {
        const Vec3 ab = (part.w[0] + part.w[1]) * 0.5, bc = (part.w[1] + part.w[2]) * 0.5,
                   ca = (part.w[2] + part.w[0]) * 0.5;
        const int d = part.depth + 1;
        stack.push_back({{part.w[0], ab, ca}, d});
        stack.push_back({{ab, part.w[1], bc}, d});
        stack.push_back({{ca, bc, part.w[2]}, d});
        stack.push_back({{ab, bc, ca}, d});
        continue;
      }
      // Out of splits: refine where the part comes near the bound (under its
      // farthest corner if that is beyond it, else under its centroid); a
      // part far inside it (a remesh that is exact, as on a plane, against a
      // bound below the part's size) stays unproven, and is counted.
      const bool violated = farthest_corner > bound;
      if (!violated && !(farthest_corner > kCertifyBlameFraction * bound)) {
        ++out.uncertified;
        continue;
      }
      const Vec3& w = violated ? part.w[farthest] : centroid_w;
      const Vec2 q = input_uv[tri[0]] * w[0] + input_uv[tri[1]] * w[1] + input_uv[tri[2]] * w[2];
      const int leaf = f.leaf_under(-1, q, uv);
      if (f.red[leaf].level >= max_level) {
        if (!violated) ++out.uncertified;
        // Only a point found beyond the bound counts as missing it there.
        else if (blamed[leaf] != 2) blamed[leaf] = 2, ++out.at_max_level;
        continue;
      }
      if (blamed[leaf]) continue;
      blamed[leaf] = 1;
      out.refine.push_back(leaf);
    }
  }
  return out;
}

}  // namespace

// A bound that needs far more triangles than allowed is refused from the
// errors of an early level, not found out when the limit is hit (1e-9 of
// face.obj's diagonal took 18 s and 300 MB to get there). From level 2 on a
// leaf's distance falls about fourfold per split (chords of a smooth part go
// with h^2, a crease's with h but then only along a line), so a leaf err
// times the bound still needs about err / bound leaves; the estimate is
// refused only at four times the limit, since closure, balance and curved
// parts make it rough (on the corpus' disks at 1e-4 the level-2 estimate
// is 5 to 12 times below the triangles finally needed: it errs low).
namespace {

constexpr int kEstimateFromLevel = 2;

void refuse_hopeless_bound(const Forest& f, const std::vector<double>& red_error, const RefineOptions& options,
                           int level) {
  if (!(options.max_error > 0.0)) return;
  double estimate = 0.0;
  for (int t = 0; t < static_cast<int>(f.red.size()); ++t) {
    if (!f.leaf(t)) continue;
    const int levels_left = std::max(0, options.max_level - f.red[t].level);
    const double most = std::ldexp(1.0, 2 * std::min(levels_left, 30));
    estimate += std::clamp(red_error[t] / options.max_error, 1.0, most);
  }
  const double limit = static_cast<double>(f.max_triangles);
  if (estimate <= 4.0 * limit) return;
  char text[64];
  std::snprintf(text, sizeof text, "%.3g", estimate);
  throw Error(ErrorCode::InvalidArgument,
              "the error bound needs about " + std::string(text) +
                  " triangles (estimated from the distances at level " + std::to_string(level) +
                  "), more than the limit of " + std::to_string(f.max_triangles) +
                  ": raise the error bound, lower the maximum level, or raise " + triangle_limit_name(options));
}

}  // namespace

RefinedRemesh refine_adaptive(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options) {
  return refine_adaptive(domain, base, options, BoundarySplitRule());
}

namespace {

// The adaptive refinement; with `top_up` > 0, the leaves are then refined
// worst first (by their last measured error) until the level mesh has about
// `top_up` triangles.
RefinedRemesh refine_adaptive_to(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options,
                                 const BoundarySplitRule& must_split, const std::vector<char>& seam_vertices,
                                 std::size_t top_up);

}  // namespace

RefinedRemesh refine_adaptive(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options,
                              const BoundarySplitRule& must_split, const std::vector<char>& seam_vertices) {
  if (options.target_triangles == 0) {
    RefinedRemesh out = refine_adaptive_to(domain, base, options, must_split, seam_vertices, 0);
    // The smoothing's surface candidate can leave a part the refinement
    // cannot resolve down to max_level (smoothing.h): then the remesh is
    // made again with its cautious variant, then with eq. (2) alone, and the
    // first that meets the bound (else the one with the fewest leaves over
    // it) is kept.
    for (const bool cautious : {true, false}) {
      if (out.over_bound_at_max_level == 0 || !options.smooth || !options.smoothing.surface_candidate) break;
      if (cautious && options.smoothing.surface_candidate_must_approach) continue;
      RefineOptions fallback = options;
      fallback.smoothing.surface_candidate = cautious;  // the last try: eq. (2) alone
      fallback.smoothing.surface_candidate_must_approach = cautious;
      try {
        RefinedRemesh again = refine_adaptive_to(domain, base, fallback, must_split, seam_vertices, 0);
        if (again.over_bound_at_max_level < out.over_bound_at_max_level) out = std::move(again);
      } catch (const Error& e) {
        // A fallback over the triangle limit: the first remesh stands.
        if (e.code() != ErrorCode::InvalidArgument) throw;
      }
    }
    return out;
  }
  check_refine_options(options, base.triangles.size());
  // A budget: search the bound (budget_search.h), keeping the best remesh
  // at or below the budget; if none is within tolerance, go the rest of the
  // way worst first from its bound.
  RefineOptions o = budget_run_options(options);
  const double diagonal = bbox_diagonal(domain.surface()) > 0.0 ? bbox_diagonal(domain.surface()) : 1.0;
  const double target = static_cast<double>(options.target_triangles);
  RefinedRemesh best;
  double best_n = -1.0;
  int tried = 0;
  const BudgetSearch search =
      search_bound_for_budget(target, options.target_tolerance * target, diagonal, [&](double bound) {
        o.max_error = bound;
        // Most searches take 4 to 8 refinements.
        report(options.progress, "adaptive refinement: searching the bound for the budget",
               std::min(0.95, tried++ / 8.0));
        RefinedRemesh r;
        try {
          r = refine_adaptive_to(domain, base, o, must_split, seam_vertices, 0);
        } catch (const Error& e) {
          // A bound that needs more than max_triangles: over budget.
          if (e.code() != ErrorCode::InvalidArgument) throw;
          return 4.0 * static_cast<double>(options.max_triangles);
        }
        const double n = static_cast<double>(r.levels.back().n_triangles);
        if (n <= target * (1.0 + options.target_tolerance) && n > best_n) best_n = n, best = std::move(r);
        return n;
      });
  o.max_error = search.bound;
  int runs = search.runs;
  RefinedRemesh out;
  if (search.within) {
    out = std::move(best);
  } else {
    ++runs;
    out = refine_adaptive_to(domain, base, o, must_split, seam_vertices, options.target_triangles);
  }
  out.budget_bound = o.max_error;
  out.budget_searches = runs;
  return out;
}

namespace {

RefinedRemesh refine_adaptive_to(const ParamDomain& domain, const BaseMesh& base, const RefineOptions& options,
                                 const BoundarySplitRule& must_split, const std::vector<char>& seam_vertices,
                                 std::size_t top_up) {
  RefineOptions checked = options;
  checked.adaptive = true;
  check_refine_options(checked, base.triangles.size());
  using Clock = std::chrono::steady_clock;

  Forest f;
  f.domain = &domain;
  f.max_triangles = std::max(options.max_triangles, base.triangles.size());
  f.limit_name = triangle_limit_name(options);
  f.location = base.location;
  f.boundary_s = base.boundary_s;
  for (double s : base.boundary_s) f.on_boundary.push_back(s >= 0.0 ? 1 : 0);
  const std::vector<unsigned char> base_bits = boundary_edges(base.triangles);
  for (std::size_t t = 0; t < base.triangles.size(); ++t) f.add_red(base.triangles[t], 0, -1, base_bits[t]);
  f.n_base = static_cast<int>(base.triangles.size());

  report(options.progress, "adaptive refinement: sampling the input", 0.0);
  BoundCheck check(domain, options.error_check == ErrorCheck::Vertices ? 0 : options.error_samples, options.error_seed);
  std::vector<SmoothingStats> smoothing(options.max_level + 1);
  std::vector<double> level_seconds(options.max_level + 1, 0.0);

  RefinedRemesh out;
  std::size_t over_bound = 0;
  // Certification rounds (uncertified_leaves): each refines what failed; a
  // few suffice on the corpus, the cap keeps a pathological input finite.
  constexpr int kMaxCertifyRounds = 16;
  int certify_rounds = 0;
  // On a chart of an atlas (must_split given) an input triangle at the
  // chart's boundary is partly nearer the neighbouring chart's remesh than
  // this one's, so only the inner ones are certified; at the seams the
  // checked points stand. A seam triangle certified against one side alone
  // refines without end where both sides are just inside the bound. The
  // surface's own boundary has one side, and its triangles are certified
  // whatever their checked points say: a point between a boundary chord and
  // the boundary curve is in no piece, and the random points can miss that
  // sliver (bun_zipper had a point 0.11% from its 0.1% remesh there): the
  // triangles at that boundary and those its chords cross.
  std::vector<char> at_chart_boundary(domain.surface().triangles.size(), 0);
  std::vector<char> at_surface_boundary(domain.surface().triangles.size(), 0);
  if (must_split) {
    const std::size_t n_points = domain.surface().points.size();
    if (!seam_vertices.empty() && seam_vertices.size() != n_points)
      throw Error(ErrorCode::InvalidArgument, "refine_adaptive: seam_vertices has " +
                                                  std::to_string(seam_vertices.size()) + " entries for " +
                                                  std::to_string(n_points) + " vertices");
    const std::vector<int>& loop = domain.boundary_loop();
    std::vector<char> seam(n_points, 0), own(n_points, 0);
    for (int v : loop) {
      seam[v] = seam_vertices.empty() ? 1 : seam_vertices[v];
      own[v] = !seam[v];
    }
    for (std::size_t t = 0; t < at_chart_boundary.size(); ++t)
      for (int v : domain.surface().triangles[t]) {
        at_chart_boundary[t] |= seam[v];
        at_surface_boundary[t] |= own[v];
      }
    // A remesh boundary edge is on the surface's own boundary when every
    // loop vertex from the start of the loop edge it starts on to the end of
    // the one it ends on is (a seam's corner makes it a seam's).
    const double L = domain.boundary_length();
    const std::size_t n = loop.size();
    check.own_boundary_chord = [&f, &domain, &loop, seam, L, n](int a, int b) {
      const auto loop_edge_at = [&](double s) {
        std::size_t lo = 0, hi = n;  // the last i with arclength(i) <= s
        while (hi - lo > 1) {
          const std::size_t mid = (lo + hi) / 2;
          (domain.boundary_arclength(mid) <= s ? lo : hi) = mid;
        }
        return lo;
      };
      const double sa = f.boundary_s[a], sb = f.boundary_s[b];
      if (!(sa >= 0.0 && sa < L && sb >= 0.0 && sb < L)) return false;
      const std::size_t first = loop_edge_at(sa), last = (loop_edge_at(sb) + 1) % n;
      for (std::size_t i = first, steps = 0; steps <= n; i = (i + 1) % n, ++steps) {
        if (seam[loop[i]]) return false;
        if (i == last) return true;
      }
      return false;
    };
  }
  std::vector<char> to_certify;
  double certified_worst = 0.0;
  for (int level = 0;; ++level) {
    const auto level_start = Clock::now();
    report(options.progress, "adaptive refinement: level " + std::to_string(level), 0.0);
    bool split_any = false;
    // After smoothing every point is placed again; after splits, only the
    // points of the leaves that changed.
    for (bool all = true;; all = false) {
      check.update(f, all, options.error_check == ErrorCheck::Crossings, options.symmetric, options.max_error);
      if (all && level >= kEstimateFromLevel) refuse_hopeless_bound(f, check.red_error, options, level);
      std::vector<int> failing;
      over_bound = 0;
      for (int t = 0; t < static_cast<int>(f.red.size()); ++t) {
        if (!f.leaf(t) || !(check.red_error[t] > options.max_error)) continue;
        if (f.red[t].level >= options.max_level) ++over_bound;
        else if (f.red[t].level <= level) failing.push_back(t);
      }
      if (must_split)
        for (int t = 0; t < static_cast<int>(f.red.size()); ++t) {
          const Forest::Red& r = f.red[t];
          if (!r.boundary || !f.leaf(t) || r.level > level || r.level >= options.max_level ||
              check.red_error[t] > options.max_error)
            continue;
          for (int k = 0; k < 3; ++k)
            if ((r.boundary & (1u << k)) && must_split(f.boundary_s[r.v[k]], f.boundary_s[r.v[(k + 1) % 3]])) {
              failing.push_back(t);
              break;
            }
        }
      if (failing.empty()) break;
      for (int t : failing) f.refine(t);
      split_any = true;
    }
    if (!split_any || level >= options.max_level) {
      // Every checked point passes: certify the rest of the input, and
      // refine where that fails; the next level checks the new leaves (or
      // this one again, on the last level).
      bool refined = false;
      if (options.error_check == ErrorCheck::Crossings && options.max_error > 0.0) {
        ++certify_rounds;
        to_certify = check.uncovered;
        for (std::size_t t = 0; t < to_certify.size(); ++t)
          to_certify[t] =
              (to_certify[t] || at_surface_boundary[t] || check.beside_own_chord[t]) && !at_chart_boundary[t];
        const Certification c = uncertified_leaves(f, to_certify, options.max_error, options.max_level);
        over_bound += c.at_max_level;
        certified_worst = c.worst_found;
        // The last round allowed only reports what is left.
        const bool last = certify_rounds >= kMaxCertifyRounds;
        out.uncertified_parts = c.uncertified + (last ? c.refine.size() : 0);
        if (!last) {
          for (int t : c.refine) f.refine(t);
          refined = !c.refine.empty();
        }
      }
      if (!refined) break;
      if (level >= options.max_level) {
        --level;
        continue;
      }
    }
    if (options.smooth) smoothing[level + 1] = smooth_fine_level(f, level + 1, options.smoothing);
    level_seconds[level + 1] = std::chrono::duration<double>(Clock::now() - level_start).count();
    report(options.progress, "adaptive refinement: level " + std::to_string(level), 1.0);
  }

  if (top_up > 0) {
    // Leaf by leaf, worst first by the last check, in batches that shrink
    // as the count nears the budget (closure adds a few triangles each).
    std::vector<int> order;
    for (int t = 0; t < static_cast<int>(f.red.size()); ++t)
      if (f.leaf(t) && f.red[t].level < options.max_level && check.red_error[t] > 0.0) order.push_back(t);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return check.red_error[a] > check.red_error[b]; });
    // In batches of a sixteenth of what is left; for the last few
    // triangles one leaf at a time, and one whose balance and closure would
    // overshoot the tolerance is undone (from a copy) and passed over.
    const auto slack = static_cast<std::size_t>(options.target_tolerance * static_cast<double>(top_up));
    std::size_t count = leaf_pieces(f).size(), next = 0;
    while (count < top_up && next < order.size()) {
      const std::size_t batch = (top_up - count) / 16;
      if (batch >= 1) {
        for (std::size_t k = 0; k < batch && next < order.size(); ++next)
          if (f.leaf(order[next])) f.refine(order[next]), ++k;
        count = leaf_pieces(f).size();
        continue;
      }
      const int t = order[next++];
      if (!f.leaf(t)) continue;
      Forest before = f;
      f.refine(t);
      const std::size_t after = leaf_pieces(f).size();
      if (after > top_up + slack) f = std::move(before);
      else count = after;
    }
    check.update(f, false, options.error_check == ErrorCheck::Crossings, options.symmetric, options.max_error);
  }

  // The canonical hierarchy (hierarchy.h): the masks, level by level, from
  // the forest, then the numbering they imply.
  std::vector<std::vector<int>> level_red{{}};
  for (std::size_t t = 0; t < base.triangles.size(); ++t) level_red[0].push_back(static_cast<int>(t));
  std::vector<std::vector<unsigned char>> masks;
  for (;;) {
    std::vector<unsigned char> mask;
    std::vector<int> next;
    for (int t : level_red.back()) {
      mask.push_back(f.leaf(t) ? 0 : 1);
      if (!f.leaf(t))
        for (int k = 0; k < kChildrenPerTriangle; ++k) next.push_back(f.red[t].first_child + k);
    }
    if (next.empty()) break;
    masks.push_back(std::move(mask));
    level_red.push_back(std::move(next));
  }
  TriangleMesh base_mesh;
  base_mesh.triangles = base.triangles;
  for (const Location& l : base.location) base_mesh.points.push_back(domain.lift(l));
  out.hierarchy = hierarchy_from_masks(base_mesh, masks);
  ScmHierarchy& h = out.hierarchy;

  // Canonical vertex -> forest vertex: base vertices are the same; a new
  // vertex is the forest's midpoint of its parent edge.
  const std::size_t nv = h.positions.size();
  std::vector<int> forest_vertex(nv);
  for (std::size_t v = 0; v < base.uv.size(); ++v) forest_vertex[v] = static_cast<int>(v);
  for (int l = 1; l <= h.finest_level(); ++l) {
    const ScmLevel& L = h.levels[l];
    for (std::size_t i = 0; i < L.parent_edge.size(); ++i)
      forest_vertex[L.first_new_vertex + i] =
          f.find_midpoint(forest_vertex[L.parent_edge[i][0]], forest_vertex[L.parent_edge[i][1]]);
  }
  out.locations.resize(nv);
  out.boundary_s.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const int fv = forest_vertex[v];
    out.locations[v] = f.location[fv];
    out.boundary_s[v] = f.boundary_s[fv];
    // Lifting (Sec. 5.3): every vertex on its input triangle.
    h.positions[v] = domain.lift(f.location[fv]);
  }

  for (int l = 0; l <= h.finest_level(); ++l) {
    RefineLevelStats s = level_counts(h, l);
    if (l < static_cast<int>(smoothing.size())) {
      s.smoothing = smoothing[l];
      s.seconds = level_seconds[l];
    }
    out.levels.push_back(s);
  }
  // A point the certification found beyond the bound (at max_level) is
  // part of the measured bound too.
  out.error_bound = std::max(check.max_error, certified_worst);
  out.error_samples = check.size();
  out.error_crossings = check.crossings;
  out.over_bound_at_max_level = over_bound;
  out.certify_rounds = certify_rounds;
  return out;
}

}  // namespace

}  // namespace scm
