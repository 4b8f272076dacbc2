#include "scm/param/param_domain.h"
#include "scm/core/geometry.h"
#include "scm/topology/boundary.h"
#include "topology/adjacency.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace scm {

namespace {

/// Closest point to p on segment [a, b], as the parameter t in [0, 1].
double closest_on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.sqrnorm();
  if (len2 <= 0.0) return 0.0;
  return std::clamp(dot(p - a, d) / len2, 0.0, 1.0);
}

}  // namespace

struct ParamDomain::Impl {
  TriangleMesh surface;
  std::vector<Vec2> uv;
  std::vector<std::array<int, 3>> neighbors;       // across the edge opposite corner k
  std::vector<std::pair<int, int>> vertex_corner;  // (triangle, corner) of each vertex
  std::vector<int> loop;                           // boundary vertices, domain on the left
  std::vector<int> loop_triangle;                  // triangle of boundary edge loop[i] -> loop[i+1]
  std::vector<int> loop_corner;                    // corner of loop[i] in that triangle
  std::vector<double> arclength;                   // cumulative, size loop.size() + 1
  double area3d = 0.0;
  double area_param = 0.0;

  // Uniform grid over the parameter bounding box: cell -> triangles overlapping it.
  Vec2 grid_min, grid_max;
  int grid_nx = 1, grid_ny = 1;
  double cell = 1.0;
  std::vector<int> cell_start, cell_triangles;

  std::array<double, 3> barycentric(int t, const Vec2& p) const {
    const Triangle& tri = surface.triangles[t];
    const Vec2 &a = uv[tri[0]], &b = uv[tri[1]], &c = uv[tri[2]];
    const double area = signed_area2(a, b, c);
    return {signed_area2(p, b, c) / area, signed_area2(a, p, c) / area, signed_area2(a, b, p) / area};
  }

  void build_grid() {
    grid_min = grid_max = uv.empty() ? Vec2(0, 0) : uv[0];
    for (const Vec2& p : uv) {
      grid_min.minimize(p);
      grid_max.maximize(p);
    }
    const std::size_t n = surface.triangles.size();
    const Vec2 ext = grid_max - grid_min;
    // About two triangles per cell on average keeps both memory and the
    // per-query candidate list small.
    const double area = std::max(ext[0] * ext[1], 1e-300);
    cell = std::sqrt(2.0 * area / std::max<std::size_t>(n, 1));
    if (!(cell > 0.0)) cell = 1.0;
    grid_nx = std::clamp(static_cast<int>(ext[0] / cell) + 1, 1, 4096);
    grid_ny = std::clamp(static_cast<int>(ext[1] / cell) + 1, 1, 4096);
    cell = std::max(ext[0] / grid_nx, ext[1] / grid_ny) * (1.0 + 1e-12);
    if (!(cell > 0.0)) cell = 1.0;
    std::vector<int> counts(static_cast<std::size_t>(grid_nx) * grid_ny + 1, 0);
    auto for_each_cell = [&](int t, auto&& fn) {
      const Triangle& tri = surface.triangles[t];
      Vec2 lo = uv[tri[0]], hi = uv[tri[0]];
      for (int k = 1; k < 3; ++k) {
        lo.minimize(uv[tri[k]]);
        hi.maximize(uv[tri[k]]);
      }
      const int x0 = cell_x(lo[0]), x1 = cell_x(hi[0]);
      const int y0 = cell_y(lo[1]), y1 = cell_y(hi[1]);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) fn(y * grid_nx + x);
    };
    for (std::size_t t = 0; t < n; ++t) for_each_cell(static_cast<int>(t), [&](int c) { ++counts[c + 1]; });
    for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
    cell_start = counts;
    cell_triangles.assign(counts.back(), -1);
    std::vector<int> fill(counts.begin(), counts.end() - 1);
    for (std::size_t t = 0; t < n; ++t)
      for_each_cell(static_cast<int>(t), [&](int c) { cell_triangles[fill[c]++] = static_cast<int>(t); });
  }

  int cell_x(double x) const { return std::clamp(static_cast<int>((x - grid_min[0]) / cell), 0, grid_nx - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>((y - grid_min[1]) / cell), 0, grid_ny - 1); }

  Location make_location(int t, std::array<double, 3> w) const {
    // Clamp tiny negative round-off and renormalise so lifting is a convex
    // combination: the lifted point is on the input triangle, exactly.
    double sum = 0.0;
    for (double& x : w) {
      x = std::max(0.0, x);
      sum += x;
    }
    if (!(sum > 0.0)) w = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    else
      for (double& x : w) x /= sum;
    Location l;
    l.triangle = t;
    l.bary = w;
    return l;
  }

  /// Nearest point of the domain to p, over the boundary edges (p is outside).
  Location nearest_on_boundary(const Vec2& p) const {
    double best = std::numeric_limits<double>::infinity();
    Location result;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      const double t = closest_on_segment(p, uv[a], uv[b]);
      const Vec2 q = uv[a] * (1.0 - t) + uv[b] * t;
      const double d = (q - p).sqrnorm();
      if (d < best) {
        best = d;
        result = edge_location(loop_triangle[i], loop_corner[i], t);
      }
    }
    return result;
  }

  /// The point a*(1-t) + b*t on the edge from corner `ka` to the next corner of triangle tri.
  Location edge_location(int tri, int ka, double t) const {
    std::array<double, 3> w{0.0, 0.0, 0.0};
    w[ka] = 1.0 - t;
    w[(ka + 1) % 3] = t;
    return make_location(tri, w);
  }
};

ParamDomain::ParamDomain(const TriangleMesh& surface, std::vector<Vec2> uv) : impl_(new Impl) {
  Impl& d = *impl_;
  d.surface = surface;
  d.uv = std::move(uv);
  const std::size_t nv = d.surface.points.size(), nt = d.surface.triangles.size();
  if (d.uv.size() != nv)
    throw Error(ErrorCode::InvalidArgument, "ParamDomain: parametrization has " + std::to_string(d.uv.size()) +
                                                " positions for " + std::to_string(nv) + " vertices");
  std::size_t flipped = 0;
  int first_flipped = -1;
  for (std::size_t t = 0; t < nt; ++t) {
    const Triangle& tri = d.surface.triangles[t];
    const double a2 = signed_area2(d.uv[tri[0]], d.uv[tri[1]], d.uv[tri[2]]);
    if (!(a2 > 0.0)) {
      if (first_flipped < 0) first_flipped = static_cast<int>(t);
      ++flipped;
    }
    d.area_param += 0.5 * a2;
    const Vec3 &p0 = d.surface.points[tri[0]], &p1 = d.surface.points[tri[1]], &p2 = d.surface.points[tri[2]];
    d.area3d += 0.5 * cross(p1 - p0, p2 - p0).norm();
  }
  if (flipped > 0)
    throw Error(ErrorCode::NumericalFailure,
                std::to_string(flipped) +
                    " triangle(s) of the parametrization are flipped or degenerate (first: triangle " +
                    std::to_string(first_flipped) + "): it cannot be used for lifting");

  // Face adjacency and the boundary, from directed edges.
  const Csr outgoing = outgoing_halfedges(nv, d.surface.triangles);
  const std::vector<std::array<int, 3>> across = triangle_neighbors(halfedge_twins(d.surface.triangles, outgoing));
  d.neighbors.resize(nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) d.neighbors[t][(k + 2) % 3] = across[t][k];  // edge k is opposite corner k+2
  d.vertex_corner.assign(nv, {-1, -1});
  for (std::size_t v = 0; v < nv; ++v)
    if (outgoing.row_size(v) > 0) {
      const int h = *outgoing.row_begin(v);  // its first corner, in triangle order
      d.vertex_corner[v] = {halfedge_triangle(h), halfedge_edge(h)};
    }
  // The one loop order of the library (topology/boundary.h), with the
  // triangle and corner of each boundary edge loop[i] -> loop[i+1].
  d.loop = scm::boundary_loop(d.surface);
  for (std::size_t i = 0; i < d.loop.size(); ++i) {
    const int h = find_halfedge(d.surface.triangles, outgoing, d.loop[i], d.loop[(i + 1) % d.loop.size()]);
    d.loop_triangle.push_back(halfedge_triangle(h));
    d.loop_corner.push_back(halfedge_edge(h));
  }
  d.arclength.assign(d.loop.size() + 1, 0.0);
  for (std::size_t i = 0; i < d.loop.size(); ++i) {
    const Vec3& a = d.surface.points[d.loop[i]];
    const Vec3& b = d.surface.points[d.loop[(i + 1) % d.loop.size()]];
    d.arclength[i + 1] = d.arclength[i] + (b - a).norm();
  }
  d.build_grid();
}

ParamDomain::~ParamDomain() = default;
ParamDomain::ParamDomain(ParamDomain&&) noexcept = default;
ParamDomain& ParamDomain::operator=(ParamDomain&&) noexcept = default;

const TriangleMesh& ParamDomain::surface() const { return impl_->surface; }
const std::vector<Vec2>& ParamDomain::uv() const { return impl_->uv; }
int ParamDomain::neighbor(int t, int k) const { return impl_->neighbors[t][k]; }

Location ParamDomain::locate(const Vec2& p) const {
  const Impl& d = *impl_;
  const int c = d.cell_y(p[1]) * d.grid_nx + d.cell_x(p[0]);
  const bool inside_box =
      p[0] >= d.grid_min[0] && p[1] >= d.grid_min[1] && p[0] <= d.grid_max[0] && p[1] <= d.grid_max[1];
  if (inside_box) {
    int best = -1;
    double best_min = -std::numeric_limits<double>::infinity();
    std::array<double, 3> best_w{};
    for (int i = d.cell_start[c]; i < d.cell_start[c + 1]; ++i) {
      const int t = d.cell_triangles[i];
      const auto w = d.barycentric(t, p);
      const double m = std::min({w[0], w[1], w[2]});
      if (m >= 0.0) return d.make_location(t, w);
      if (m > best_min) {
        best_min = m;
        best = t;
        best_w = w;
      }
    }
    // Round-off on a shared edge: accept the least outside triangle.
    if (best >= 0 && best_min > -1e-12) return d.make_location(best, best_w);
  }
  return d.nearest_on_boundary(p);
}

Location ParamDomain::walk(const Vec2& p, const Location& start, bool* clamped) const {
  const Impl& d = *impl_;
  if (clamped) *clamped = false;
  if (!start.valid()) return locate(p);
  if (!std::isfinite(p[0]) || !std::isfinite(p[1])) return start;  // nowhere to go
  int t = start.triangle;
  int previous = -1;
  // A visibility walk can cycle on non-Delaunay meshes; a bound on the steps
  // with a fall-back to the grid keeps it total.
  const std::size_t max_steps =
      64 + 8 * static_cast<std::size_t>(std::sqrt(static_cast<double>(d.surface.triangles.size())));
  for (std::size_t step = 0; step < max_steps; ++step) {
    const auto w = d.barycentric(t, p);
    if (std::min({w[0], w[1], w[2]}) >= -1e-12) return d.make_location(t, w);
    // Leave through the edge p is farthest outside of, but never straight
    // back unless nothing else is left: that is how two-triangle cycles start.
    int exit = -1;
    for (int k = 0; k < 3; ++k)
      if (w[k] < -1e-12 && d.neighbors[t][k] != previous && (exit < 0 || w[k] < w[exit])) exit = k;
    if (exit < 0)
      for (int k = 0; k < 3; ++k)
        if (w[k] < -1e-12 && (exit < 0 || w[k] < w[exit])) exit = k;
    const int next = d.neighbors[t][exit];
    if (next < 0) {
      // Leaving the domain: clamp p onto this boundary edge, the edge from
      // corner exit+1 to corner exit+2.
      const Triangle& tri = d.surface.triangles[t];
      const int ka = (exit + 1) % 3;
      const double s = closest_on_segment(p, d.uv[tri[ka]], d.uv[tri[(ka + 1) % 3]]);
      if (clamped) *clamped = true;
      return d.edge_location(t, ka, s);
    }
    previous = t;
    t = next;
  }
  Location l = locate(p);
  if (clamped) *clamped = (this->uv(l) - p).sqrnorm() > 0.0;
  return l;
}

Vec2 ParamDomain::uv(const Location& l) const {
  const Triangle& tri = impl_->surface.triangles[l.triangle];
  return impl_->uv[tri[0]] * l.bary[0] + impl_->uv[tri[1]] * l.bary[1] + impl_->uv[tri[2]] * l.bary[2];
}

Vec3 ParamDomain::lift(const Location& l) const {
  const Triangle& tri = impl_->surface.triangles[l.triangle];
  const auto& P = impl_->surface.points;
  return P[tri[0]] * l.bary[0] + P[tri[1]] * l.bary[1] + P[tri[2]] * l.bary[2];
}

Location ParamDomain::vertex_location(int v) const {
  const auto [t, k] = impl_->vertex_corner[v];
  std::array<double, 3> w{0.0, 0.0, 0.0};
  w[k] = 1.0;
  Location l;
  l.triangle = t;
  l.bary = w;
  return l;
}

const std::vector<int>& ParamDomain::boundary_loop() const { return impl_->loop; }
double ParamDomain::boundary_length() const { return impl_->arclength.back(); }
double ParamDomain::boundary_arclength(std::size_t i) const { return impl_->arclength[i]; }

BoundaryPoint ParamDomain::boundary_point(double s) const {
  const Impl& d = *impl_;
  const double L = d.arclength.back();
  s = std::fmod(s, L);
  if (s < 0.0) s += L;
  if (s >= L) s = 0.0;  // -tiny + L rounds to L
  // The segment i with arclength[i] <= s < arclength[i+1].
  auto it = std::upper_bound(d.arclength.begin(), d.arclength.end(), s);
  std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - d.arclength.begin()) - 1));
  i = std::min(i, d.loop.size() - 1);
  const double len = d.arclength[i + 1] - d.arclength[i];
  const double t = len > 0.0 ? std::clamp((s - d.arclength[i]) / len, 0.0, 1.0) : 0.0;
  BoundaryPoint b;
  b.s = s;
  b.segment = static_cast<int>(i);
  b.t = t;
  b.location = d.edge_location(d.loop_triangle[i], d.loop_corner[i], t);
  b.uv = uv(b.location);
  b.position = lift(b.location);
  return b;
}

double ParamDomain::boundary_forward_distance(double a, double b) const {
  const double L = boundary_length();
  double d = std::fmod(b - a, L);
  if (d < 0.0) d += L;
  return d;
}

double ParamDomain::surface_area() const { return impl_->area3d; }
double ParamDomain::param_area() const { return impl_->area_param; }

}  // namespace scm
