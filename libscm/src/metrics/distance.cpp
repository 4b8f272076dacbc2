// Surface distances: an AABB tree over triangles, exact point-to-triangle
// distance, and area-uniform sampling. See scm/metrics/distance.h.
#include "scm/metrics/distance.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace scm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Closest point on a triangle

// Closest point to p on the segment [a, b]; a zero-length segment is its point.
Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.sqrnorm();
  if (!(len2 > 0.0)) return a;
  const double t = std::clamp(OpenMesh::dot(p - a, ab) / len2, 0.0, 1.0);
  return a + ab * t;
}

// The triangle as the tree stores it: corners, unit normal, the original
// index, and whether it is too close to collinear for the region walk.
struct StoredTriangle {
  Vec3 a, b, c;
  Vec3 unit_normal;  // zero for a degenerate triangle
  int index = -1;
  bool degenerate = false;
};

// Collinear (or with coincident corners) up to rounding: |ab x ac|^2 is tiny
// against the squared edge lengths. The region walk below divides by
// |ab x ac|^2 and by the squared edge lengths, so such triangles take the
// three-segment path instead; for them the two give the same answer anyway.
bool is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, bc = c - b;
  const double l2 = std::max({ab.sqrnorm(), ac.sqrnorm(), bc.sqrnorm()});
  const double n2 = OpenMesh::cross(ab, ac).sqrnorm();
  constexpr double eps = 64.0 * std::numeric_limits<double>::epsilon();
  return !(n2 > eps * eps * l2 * l2);
}

StoredTriangle stored_triangle(const Vec3& a, const Vec3& b, const Vec3& c, int index) {
  StoredTriangle s;
  s.a = a;
  s.b = b;
  s.c = c;
  s.index = index;
  s.degenerate = is_degenerate(a, b, c);
  if (!s.degenerate) s.unit_normal = OpenMesh::cross(b - a, c - a).normalized();
  return s;
}

// Clamps to [0, 1], mapping NaN to 0.
double unit(double t) { return t > 0.0 ? (t < 1.0 ? t : 1.0) : 0.0; }

struct Closest {
  Vec3 point;
  double sqr_distance;
};

Closest at(const Vec3& p, const Vec3& q) { return {q, (p - q).sqrnorm()}; }

// The nearest of the three edges: exact for a segment or point "triangle".
Closest closest_on_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Closest best = at(p, closest_point_on_segment(p, a, b));
  for (const Closest& q : {at(p, closest_point_on_segment(p, b, c)), at(p, closest_point_on_segment(p, c, a))})
    if (q.sqr_distance < best.sqr_distance) best = q;
  return best;
}

// Closest point by the Voronoi regions of the triangle's corners, edges and
// face (the classic derivation, e.g. Ericson, Real-Time Collision Detection,
// Sec. 5.1.5): test the corner regions, then the edge regions via the signed
// barycentric areas, else project onto the plane.
Closest closest_on_triangle(const Vec3& p, const StoredTriangle& t) {
  const Vec3& a = t.a;
  const Vec3& b = t.b;
  const Vec3& c = t.c;
  if (t.degenerate) return closest_on_edges(p, a, b, c);

  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = OpenMesh::dot(ab, ap), d2 = OpenMesh::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return at(p, a);  // corner a

  const Vec3 bp = p - b;
  const double d3 = OpenMesh::dot(ab, bp), d4 = OpenMesh::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return at(p, b);  // corner b

  // The edge parameters are clamped: far from a small triangle the
  // differences of large dot products lose digits and could step outside.
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return at(p, a + ab * unit(d1 / (d1 - d3)));  // edge ab

  const Vec3 cp = p - c;
  const double d5 = OpenMesh::dot(ab, cp), d6 = OpenMesh::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return at(p, c);  // corner c

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return at(p, a + ac * unit(d2 / (d2 - d6)));  // edge ac

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)  // edge bc
    return at(p, b + (c - b) * unit((d4 - d3) / ((d4 - d3) + (d5 - d6))));

  // Face: va + vb + vc = |ab x ac|^2 > 0 in exact arithmetic; if rounding
  // says otherwise the triangle is too thin to tell its face from its edges.
  const double area2 = va + vb + vc;
  if (!(area2 > 0.0)) return closest_on_edges(p, a, b, c);
  const double inv = 1.0 / area2;
  // The distance is the height over the plane, not |p - q|: a point on the
  // surface then measures exactly 0 instead of the rounding of q.
  const double h = OpenMesh::dot(ap, t.unit_normal);
  return {a + ab * (vb * inv) + ac * (vc * inv), h * h};
}

// The vertices some triangle uses, ascending, after checking that every
// index is in range and every such vertex finite. An unreferenced point is no
// part of the surface: it is neither checked nor measured.
std::vector<int> checked_vertices(const TriangleMesh& mesh, const std::string& what) {
  std::vector<char> used(mesh.points.size(), 0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int v : mesh.triangles[f]) {
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
        throw Error(ErrorCode::InvalidTopology, what + ": triangle " + std::to_string(f) + " names vertex " +
                                                    std::to_string(v) + ", but there are " +
                                                    std::to_string(mesh.points.size()) + " vertices");
      used[v] = 1;
    }
  std::vector<int> out;
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (!used[v]) continue;
    const Vec3& p = mesh.points[v];
    // NaN would break nth_element's ordering and every box test after it.
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(ErrorCode::InvalidGeometry, what + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

// ---------------------------------------------------------------------------
// The tree

struct Box {
  Vec3 lo{kInf, kInf, kInf};
  Vec3 hi{-kInf, -kInf, -kInf};

  void extend(const Vec3& p) {
    lo.minimize(p);
    hi.maximize(p);
  }
  void extend(const Box& b) {
    lo.minimize(b.lo);
    hi.maximize(b.hi);
  }
  // Squared distance from p to the box (0 inside).
  double sqr_distance(const Vec3& p) const {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
      d2 += e * e;
    }
    return d2;
  }
};

// Flat, depth-first node array: an inner node's first child is the next
// node and its second child is node `first_or_second`; a leaf holds the
// triangles [first_or_second, first_or_second + count) of the tree-ordered
// triangle array, so a subtree's triangles are contiguous in memory.
struct Node {
  Box box;
  int first_or_second = 0;
  int count = 0;  // 0 for inner nodes
};

// Few triangles per leaf: a leaf test is a handful of dot products, cheaper
// than descending one more level and testing two more boxes.
constexpr int kLeafSize = 4;

}  // namespace

struct TriangleDistanceIndex::Impl {
  std::vector<StoredTriangle> triangles;  // in tree (leaf) order
  std::vector<Node> nodes;

  void build(std::vector<int>& order, const std::vector<Vec3>& centroids, const std::vector<Box>& boxes, int begin,
             int end);
};

// Median split along the longest axis of the centroids' box: balanced depth
// (log2 n) whatever the triangle distribution, and O(n log n) with
// nth_element.
void TriangleDistanceIndex::Impl::build(std::vector<int>& order, const std::vector<Vec3>& centroids,
                                        const std::vector<Box>& boxes, int begin, int end) {
  const int node_index = static_cast<int>(nodes.size());
  nodes.emplace_back();
  Box box, centroid_box;
  for (int i = begin; i < end; ++i) {
    box.extend(boxes[order[i]]);
    centroid_box.extend(centroids[order[i]]);
  }
  nodes[node_index].box = box;

  if (end - begin <= kLeafSize) {
    nodes[node_index].first_or_second = begin;
    nodes[node_index].count = end - begin;
    return;
  }
  const Vec3 extent = centroid_box.hi - centroid_box.lo;
  int axis = 0;
  if (extent[1] > extent[axis]) axis = 1;
  if (extent[2] > extent[axis]) axis = 2;
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](int x, int y) { return centroids[x][axis] < centroids[y][axis]; });
  build(order, centroids, boxes, begin, mid);
  nodes[node_index].first_or_second = static_cast<int>(nodes.size());
  build(order, centroids, boxes, mid, end);
}

TriangleDistanceIndex::TriangleDistanceIndex(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  const int n = static_cast<int>(mesh.triangles.size());
  std::vector<Vec3> centroids(n);
  std::vector<Box> boxes(n);
  checked_vertices(mesh, "distance index");
  for (int f = 0; f < n; ++f) {
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) boxes[f].extend(mesh.points[t[k]]);
    centroids[f] = (mesh.points[t[0]] + mesh.points[t[1]] + mesh.points[t[2]]) / 3.0;
  }
  if (n == 0) return;

  std::vector<int> order(n);
  for (int f = 0; f < n; ++f) order[f] = f;
  impl_->nodes.reserve(2 * (n / kLeafSize + 1));
  impl_->build(order, centroids, boxes, 0, n);

  impl_->triangles.resize(n);
  for (int i = 0; i < n; ++i) {
    const Triangle& t = mesh.triangles[order[i]];
    impl_->triangles[i] = stored_triangle(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], order[i]);
  }
}

TriangleDistanceIndex::~TriangleDistanceIndex() = default;
TriangleDistanceIndex::TriangleDistanceIndex(TriangleDistanceIndex&&) noexcept = default;
TriangleDistanceIndex& TriangleDistanceIndex::operator=(TriangleDistanceIndex&&) noexcept = default;

double TriangleDistanceIndex::distance(const Vec3& p, int* nearest_triangle, Vec3* nearest_point) const {
  const std::vector<Node>& nodes = impl_->nodes;
  const std::vector<StoredTriangle>& tris = impl_->triangles;
  double best_d2 = kInf;
  int best_tri = -1;
  Vec3 best_point(kInf, kInf, kInf);
  if (nodes.empty()) {
    if (nearest_triangle) *nearest_triangle = -1;
    if (nearest_point) *nearest_point = best_point;
    return kInf;
  }

  // Nearest child first, the other one deferred with its box distance so it
  // is dropped on pop once a closer triangle has been found. A balanced tree
  // over at most 2^31 triangles is at most ~31 levels deep: one deferred
  // node per level.
  struct Pending {
    int node;
    double d2;
  };
  Pending stack[64];
  int top = 0;
  int current = 0;
  double current_d2 = nodes[0].box.sqr_distance(p);
  for (;;) {
    if (current_d2 < best_d2) {
      const Node& node = nodes[current];
      if (node.count > 0) {
        for (int i = node.first_or_second, e = i + node.count; i < e; ++i) {
          const Closest q = closest_on_triangle(p, tris[i]);
          if (q.sqr_distance < best_d2) {
            best_d2 = q.sqr_distance;
            best_tri = tris[i].index;
            best_point = q.point;
          }
        }
      } else {
        int near = current + 1, far = node.first_or_second;
        double near_d2 = nodes[near].box.sqr_distance(p);
        double far_d2 = nodes[far].box.sqr_distance(p);
        if (far_d2 < near_d2) std::swap(near, far), std::swap(near_d2, far_d2);
        assert(top < 64);
        if (far_d2 < best_d2) stack[top++] = {far, far_d2};
        current = near;
        current_d2 = near_d2;
        continue;
      }
    }
    if (top == 0) break;
    --top;
    current = stack[top].node;
    current_d2 = stack[top].d2;
  }

  if (nearest_triangle) *nearest_triangle = best_tri;
  if (nearest_point) *nearest_point = best_point;
  return std::sqrt(best_d2);
}

// ---------------------------------------------------------------------------
// Sampling and the figures

namespace {

// A double uniform in [0, 1) from the top 53 bits: unlike
// std::uniform_real_distribution, whose algorithm the standard leaves open,
// this gives the same samples with every standard library.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Compensated (Neumaier) sum: 10^5..10^6 terms of similar size would
// otherwise lose a few digits, and the figures are compared across runs.
struct Sum {
  double sum = 0.0, compensation = 0.0;
  void add(double x) {
    const double t = sum + x;
    if (std::abs(sum) >= std::abs(x)) compensation += (sum - t) + x;
    else compensation += (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + compensation; }
};

struct Accumulator {
  double max = 0.0;
  Sum sum, sum2;
  std::size_t n = 0;
  void add(double d) {
    max = std::max(max, d);
    sum.add(d);
    sum2.add(d * d);
    ++n;
  }
};

std::vector<Vec3> sample_surface(const TriangleMesh& mesh, std::size_t samples, std::uint64_t seed) {
  std::vector<Vec3> out;
  const std::vector<SurfaceSample> at = sample_surface_locations(mesh, samples, seed);
  out.reserve(at.size());
  for (const SurfaceSample& s : at) out.push_back(surface_sample_point(mesh, s));
  return out;
}

// Morton key of p in `box` with 21 bits per axis: queries in this order hit
// the same tree nodes one after another (cache-friendly) instead of jumping
// across the mesh as random samples do.
std::uint64_t morton_key(const Vec3& p, const Box& box) {
  std::uint64_t key = 0;
  std::uint32_t q[3];
  for (int k = 0; k < 3; ++k) {
    const double extent = box.hi[k] - box.lo[k];
    const double t = extent > 0.0 ? (p[k] - box.lo[k]) / extent : 0.0;
    q[k] = static_cast<std::uint32_t>(std::clamp(t, 0.0, 1.0) * ((1u << 21) - 1));
  }
  for (int bit = 20; bit >= 0; --bit)
    for (int k = 0; k < 3; ++k) key = (key << 1) | ((q[k] >> bit) & 1u);
  return key;
}

OneSidedDistance finish(const Accumulator& acc) {
  OneSidedDistance out;
  out.n_samples = acc.n;
  if (acc.n == 0) return out;
  out.max = acc.max;
  out.mean = acc.sum.value() / static_cast<double>(acc.n);
  out.rms = std::sqrt(acc.sum2.value() / static_cast<double>(acc.n));
  return out;
}

/// The points one direction measures from: area-uniform samples of `from`,
/// plus its vertices, in Morton order (queries of nearby points then walk the
/// same tree nodes, about 30% faster than random order).
std::vector<Vec3> sample_points(const TriangleMesh& from, const DistanceOptions& options) {
  const std::vector<int> vertices = checked_vertices(from, "distance source mesh");
  std::vector<Vec3> points = sample_surface(from, options.samples, options.seed);
  if (options.include_vertices)
    for (int v : vertices) points.push_back(from.points[v]);

  Box box;
  for (const Vec3& p : points) box.extend(p);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    keyed[i] = {morton_key(points[i], box), static_cast<std::uint32_t>(i)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<Vec3> sorted;
  sorted.reserve(points.size());
  for (const auto& [key, i] : keyed) sorted.push_back(points[i]);
  return sorted;
}

Accumulator measure(const std::vector<Vec3>& points, const TriangleDistanceIndex& to) {
  Accumulator acc;
  for (const Vec3& p : points) acc.add(to.distance(p));
  return acc;
}

Accumulator measure(const TriangleMesh& from, const TriangleDistanceIndex& to, const DistanceOptions& options) {
  return measure(sample_points(from, options), to);
}

SurfaceDistance combine(const Accumulator& ab, const Accumulator& ba, double diagonal) {
  SurfaceDistance out;
  out.a_to_b = finish(ab);
  out.b_to_a = finish(ba);
  out.hausdorff = std::max(out.a_to_b.max, out.b_to_a.max);
  const std::size_t n = ab.n + ba.n;
  if (n > 0) {
    out.mean = (ab.sum.value() + ba.sum.value()) / static_cast<double>(n);
    out.rms = std::sqrt((ab.sum2.value() + ba.sum2.value()) / static_cast<double>(n));
  }
  out.diagonal = diagonal;
  return out;
}

double max_vertex_distance_to(const TriangleMesh& from, const TriangleDistanceIndex& to) {
  const std::vector<int> vertices = checked_vertices(from, "max_vertex_distance: source mesh");
  double worst = 0.0;
  for (int v : vertices) worst = std::max(worst, to.distance(from.points[v]));
  return worst;
}

void require_triangles(const TriangleMesh& mesh, const char* what) {
  if (mesh.triangles.empty())
    throw Error(ErrorCode::InvalidArgument, std::string(what) + " has no triangles to measure against");
}

}  // namespace

OneSidedDistance one_sided_distance(const TriangleMesh& from, const TriangleMesh& to, const DistanceOptions& options) {
  require_triangles(to, "one_sided_distance: target mesh");
  const TriangleDistanceIndex index(to);
  return finish(measure(from, index, options));
}

SurfaceDistance surface_distance(const TriangleMesh& a, const TriangleMesh& b, const DistanceOptions& options) {
  require_triangles(a, "surface_distance: mesh a");
  require_triangles(b, "surface_distance: mesh b");
  const TriangleDistanceIndex index_a(a), index_b(b);
  const Accumulator ab = measure(a, index_b, options);
  const Accumulator ba = measure(b, index_a, options);
  return combine(ab, ba, bbox_diagonal(a));
}

double max_vertex_distance(const TriangleMesh& from, const TriangleMesh& to) {
  require_triangles(to, "max_vertex_distance: target mesh");
  return max_vertex_distance_to(from, TriangleDistanceIndex(to));
}

struct DistanceReference::Impl {
  TriangleDistanceIndex index;
  std::vector<Vec3> points;  // the reference's samples, Morton-ordered
  DistanceOptions options;
  double diagonal;
  Impl(const TriangleMesh& reference, const DistanceOptions& o)
      : index(reference), points(sample_points(reference, o)), options(o), diagonal(bbox_diagonal(reference)) {}
};

DistanceReference::DistanceReference(const TriangleMesh& reference, const DistanceOptions& options) {
  require_triangles(reference, "DistanceReference: reference mesh");
  impl_ = std::make_unique<Impl>(reference, options);
}
DistanceReference::~DistanceReference() = default;
DistanceReference::DistanceReference(DistanceReference&&) noexcept = default;
DistanceReference& DistanceReference::operator=(DistanceReference&&) noexcept = default;

SurfaceDistance DistanceReference::compare(const TriangleMesh& other) const {
  require_triangles(other, "DistanceReference::compare: mesh");
  const TriangleDistanceIndex index_other(other);
  const Accumulator ab = measure(impl_->points, index_other);
  const Accumulator ba = measure(other, impl_->index, impl_->options);
  return combine(ab, ba, impl_->diagonal);
}

double DistanceReference::max_vertex_distance(const TriangleMesh& from) const {
  return max_vertex_distance_to(from, impl_->index);
}

double DistanceReference::diagonal() const { return impl_->diagonal; }

double bbox_diagonal(const TriangleMesh& mesh) {
  if (mesh.points.empty()) return 0.0;
  Box box;
  for (const Vec3& p : mesh.points) box.extend(p);
  return (box.hi - box.lo).norm();
}

// `samples` area-uniform points of `mesh` (none if its area is zero): a
// triangle with probability proportional to its area, then a uniform point
// in it by the square-root warp of two uniforms.
std::vector<SurfaceSample> sample_surface_locations(const TriangleMesh& mesh, std::size_t samples, std::uint64_t seed) {
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3& a = mesh.points[t[0]];
    total += 0.5 * OpenMesh::cross(mesh.points[t[1]] - a, mesh.points[t[2]] - a).norm();
    cumulative[f] = total;
  }
  std::vector<SurfaceSample> out;
  if (!(total > 0.0)) return out;
  out.reserve(samples);
  std::mt19937_64 rng(seed);
  for (std::size_t s = 0; s < samples; ++s) {
    const double r = uniform01(rng) * total;
    // upper_bound never picks a zero-area triangle (its cumulative value
    // equals its predecessor's); clamp against r rounding up to `total`.
    std::size_t f = std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin();
    f = std::min(f, cumulative.size() - 1);
    const double s1 = std::sqrt(uniform01(rng));
    const double r2 = uniform01(rng);
    out.push_back({static_cast<int>(f), {1.0 - s1, s1 * (1.0 - r2), s1 * r2}});
  }
  return out;
}

Vec3 surface_sample_point(const TriangleMesh& mesh, const SurfaceSample& s) {
  const Triangle& t = mesh.triangles[s.triangle];
  return mesh.points[t[0]] * s.weight[0] + mesh.points[t[1]] * s.weight[1] + mesh.points[t[2]] * s.weight[2];
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::sqrt(closest_on_triangle(p, stored_triangle(a, b, c, -1)).sqr_distance);
}

}  // namespace scm
