// scm-make-corpus: writes libscm's own test corpus and checks what it wrote.
//
//   scm-make-corpus <corpus-dir>        (from the source tree: corpus/)
//
// Writes the good meshes (<dir>/*.obj) and the hostile inputs (<dir>/bad/*),
// then reads every OBJ back from disk, analyses it (counts, boundary loops,
// Euler characteristic, manifoldness, orientation, angles, angle defects) and
// prints a Markdown table of the results. Each file's intended property is
// checked; any mismatch is an error.
//
// Determinism: all randomness comes from the splitmix64 generator below with
// fixed seeds (no <random> distributions, no unordered containers in the output
// path, no std::shuffle), so re-running gives byte-identical files with the
// same C library math functions. The FNV-1a hash printed per file makes a
// difference visible at once.
//
// Standard library only: the generator does not depend on libscm, so it builds
// and runs even when the library does not.
//
// Exit codes: 0 success, 1 usage, 2 cannot write a file, 3 a self-check failed.

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Limits every good mesh must meet (checked after writing).
constexpr double kMinAngleDegrees = 15.0;
constexpr std::uintmax_t kMaxFileBytes = 300 * 1024;

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct CheckError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------
// Random numbers: splitmix64 (Steele, Lea, Flood 2014), our own so that the
// sequence does not depend on the standard library.
// ---------------------------------------------------------------------------

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n > 0); the tiny modulo bias does not matter here.
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }

 private:
  std::uint64_t state_;
};

template <typename T>
void shuffle(std::vector<T>& items, SplitMix64& rng) {  // Fisher-Yates
  for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[rng.below(i)]);
}

// ---------------------------------------------------------------------------
// Geometry basics
// ---------------------------------------------------------------------------

struct V2 {
  double x = 0, y = 0;
};
V2 operator+(V2 a, V2 b) { return {a.x + b.x, a.y + b.y}; }
V2 operator-(V2 a, V2 b) { return {a.x - b.x, a.y - b.y}; }
V2 operator*(double s, V2 a) { return {s * a.x, s * a.y}; }
double dot(V2 a, V2 b) { return a.x * b.x + a.y * b.y; }
double cross(V2 a, V2 b) { return a.x * b.y - a.y * b.x; }
double norm(V2 a) { return std::sqrt(dot(a, a)); }

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }

/// Angle at the origin between a and b in radians, accurate also near 0 and pi.
double angle_between(V3 a, V3 b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

using Tri = std::array<int, 3>;

/// A triangle mesh in 3D: what gets written.
struct Mesh3 {
  std::vector<V3> points;
  std::vector<Tri> tris;
};

/// A planar triangulation; `fixed` marks boundary vertices (never moved).
struct Mesh2 {
  std::vector<V2> points;
  std::vector<Tri> tris;
  std::vector<char> fixed;
};

/// > 0 iff d lies inside the circumcircle of the counter-clockwise triangle abc.
double incircle(V2 a, V2 b, V2 c, V2 d) {
  const double adx = a.x - d.x, ady = a.y - d.y;
  const double bdx = b.x - d.x, bdy = b.y - d.y;
  const double cdx = c.x - d.x, cdy = c.y - d.y;
  const double ad = adx * adx + ady * ady, bd = bdx * bdx + bdy * bdy, cd = cdx * cdx + cdy * cdy;
  return adx * (bdy * cd - bd * cdy) - ady * (bdx * cd - bd * cdx) + ad * (bdx * cdy - bdy * cdx);
}

double signed_area(V2 a, V2 b, V2 c) { return 0.5 * cross(b - a, c - a); }

bool inside_polygon(V2 p, const std::vector<V2>& poly) {  // crossing number
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const V2 a = poly[j], b = poly[i];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double distance_to_segment(V2 p, V2 a, V2 b) {
  const V2 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm(p - (a + t * ab));
}

double distance_to_polygon(V2 p, const std::vector<V2>& poly) {
  double d = INFINITY;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    d = std::min(d, distance_to_segment(p, poly[j], poly[i]));
  return d;
}

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// ---------------------------------------------------------------------------
// Planar meshing: Bowyer-Watson Delaunay of boundary samples plus a jittered
// triangular lattice, cut to the polygon, then a few rounds of Laplacian
// relaxation with Delaunay edge flips, then random flips that keep every
// angle above 28 degrees. The result is irregular (interior valences 3..10,
// no lattice directions survive) but well shaped.
// ---------------------------------------------------------------------------

/// Delaunay triangulation of `points`, inserted in `order`. Naive O(n^2)
/// Bowyer-Watson: plenty for the few thousand points of this corpus.
std::vector<Tri> delaunay(const std::vector<V2>& points, const std::vector<int>& order) {
  const int n = static_cast<int>(points.size());
  std::vector<V2> p = points;
  V2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  for (const V2& q : points) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  }
  const V2 c = 0.5 * (lo + hi);
  const double m = 100.0 * std::max(hi.x - lo.x, hi.y - lo.y);
  p.push_back(c + V2{0.0, 2.0 * m});  // a counter-clockwise super triangle
  p.push_back(c + V2{-std::sqrt(3.0) * m, -m});
  p.push_back(c + V2{std::sqrt(3.0) * m, -m});
  std::vector<Tri> tris = {{n, n + 1, n + 2}};

  std::vector<std::size_t> bad;
  std::vector<std::pair<int, int>> edges, rim;
  for (int v : order) {
    bad.clear();
    for (std::size_t t = 0; t < tris.size(); ++t)
      if (incircle(p[tris[t][0]], p[tris[t][1]], p[tris[t][2]], p[v]) > 0.0) bad.push_back(t);
    if (bad.empty()) throw CheckError("delaunay: point " + std::to_string(v) + " is in no circumcircle");
    edges.clear();
    for (std::size_t t : bad)
      for (int i = 0; i < 3; ++i) edges.emplace_back(tris[t][i], tris[t][(i + 1) % 3]);
    rim.clear();
    for (const auto& e : edges) {
      const bool shared = std::any_of(edges.begin(), edges.end(), [&](const std::pair<int, int>& f) {
        return f.first == e.second && f.second == e.first;
      });
      if (!shared) rim.push_back(e);
    }
    for (auto it = bad.rbegin(); it != bad.rend(); ++it) {  // descending: swap-remove is safe
      tris[*it] = tris.back();
      tris.pop_back();
    }
    for (const auto& e : rim) tris.push_back({e.first, e.second, v});
  }
  std::vector<Tri> out;
  for (const Tri& t : tris)
    if (t[0] < n && t[1] < n && t[2] < n) out.push_back(t);
  return out;
}

/// Flips interior edges until the triangulation is Delaunay. Returns the number of flips.
int delaunay_flips(Mesh2& m) {
  int total = 0;
  for (int pass = 0; pass < 1000; ++pass) {
    std::map<std::uint64_t, int> corner_of;  // directed edge -> 3*tri + local index of its tail
    for (std::size_t t = 0; t < m.tris.size(); ++t)
      for (int i = 0; i < 3; ++i) corner_of[edge_key(m.tris[t][i], m.tris[t][(i + 1) % 3])] = int(3 * t) + i;
    std::vector<char> touched(m.tris.size(), 0);
    int flips = 0;
    for (std::size_t t = 0; t < m.tris.size(); ++t) {
      for (int i = 0; i < 3 && !touched[t]; ++i) {
        const int a = m.tris[t][i], b = m.tris[t][(i + 1) % 3], c = m.tris[t][(i + 2) % 3];
        if (a > b) continue;  // each interior edge once
        const auto it = corner_of.find(edge_key(b, a));
        if (it == corner_of.end()) continue;  // boundary edge: never flipped
        const int u = it->second / 3, j = it->second % 3;
        if (touched[u]) continue;
        const int d = m.tris[u][(j + 2) % 3];
        const double l2 = dot(m.points[b] - m.points[a], m.points[b] - m.points[a]);
        if (incircle(m.points[a], m.points[b], m.points[c], m.points[d]) <= 1e-12 * l2 * l2) continue;
        if (signed_area(m.points[a], m.points[d], m.points[c]) <= 0.0 ||
            signed_area(m.points[d], m.points[b], m.points[c]) <= 0.0)
          continue;
        m.tris[t] = {a, d, c};
        m.tris[u] = {d, b, c};
        touched[t] = touched[u] = 1;
        ++flips;
      }
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

/// Smallest interior angle of a planar triangle in radians.
double min_angle(V2 a, V2 b, V2 c) {
  auto at = [](V2 p, V2 q, V2 r) { return std::atan2(std::fabs(cross(q - p, r - p)), dot(q - p, r - p)); };
  return std::min({at(a, b, c), at(b, c, a), at(c, a, b)});
}

/// Flips interior edges at random (each with `probability`, in random
/// order) where both new triangles keep all angles above `min_degrees`:
/// breaks up the valence-6 regularity that Delaunay relaxation leaves.
int random_flips(Mesh2& m, double probability, double min_degrees, SplitMix64& rng) {
  std::map<std::uint64_t, int> corner_of;
  for (std::size_t t = 0; t < m.tris.size(); ++t)
    for (int i = 0; i < 3; ++i) corner_of[edge_key(m.tris[t][i], m.tris[t][(i + 1) % 3])] = int(3 * t) + i;
  std::vector<char> touched(m.tris.size(), 0);
  std::vector<int> corners(3 * m.tris.size());
  for (std::size_t k = 0; k < corners.size(); ++k) corners[k] = int(k);
  shuffle(corners, rng);
  int flips = 0;
  for (int k : corners) {
    const int t = k / 3, i = k % 3;
    const int a = m.tris[t][i], b = m.tris[t][(i + 1) % 3], c = m.tris[t][(i + 2) % 3];
    if (a > b || touched[t] || rng.uniform() >= probability) continue;
    const auto it = corner_of.find(edge_key(b, a));
    if (it == corner_of.end()) continue;
    const int u = it->second / 3, j = it->second % 3;
    if (touched[u]) continue;
    const int d = m.tris[u][(j + 2) % 3];
    const V2 pa = m.points[a], pb = m.points[b], pc = m.points[c], pd = m.points[d];
    if (signed_area(pa, pd, pc) <= 0.0 || signed_area(pd, pb, pc) <= 0.0) continue;
    if (std::min(min_angle(pa, pd, pc), min_angle(pd, pb, pc)) < min_degrees * kDeg) continue;
    m.tris[t] = {a, d, c};
    m.tris[u] = {d, b, c};
    touched[t] = touched[u] = 1;
    ++flips;
  }
  return flips;
}

/// Damped umbrella smoothing of the free vertices; a move that would invert
/// an incident triangle is skipped.
void smooth(Mesh2& m, double lambda) {
  const std::size_t n = m.points.size();
  std::vector<std::vector<int>> ring(n), faces(n);
  for (std::size_t t = 0; t < m.tris.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      ring[m.tris[t][i]].push_back(m.tris[t][(i + 1) % 3]);
      faces[m.tris[t][i]].push_back(static_cast<int>(t));
    }
  std::vector<V2> target = m.points;
  for (std::size_t v = 0; v < n; ++v) {
    if (m.fixed[v] || ring[v].empty()) continue;
    V2 sum;
    for (int w : ring[v]) sum = sum + m.points[w];  // interior vertex: each neighbour once
    target[v] = m.points[v] + lambda * ((1.0 / ring[v].size()) * sum - m.points[v]);
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (m.fixed[v]) continue;
    const V2 old = m.points[v];
    m.points[v] = target[v];
    for (int t : faces[v]) {
      const Tri& f = m.tris[t];
      if (signed_area(m.points[f[0]], m.points[f[1]], m.points[f[2]]) <= 0.0) {
        m.points[v] = old;
        break;
      }
    }
  }
}

/// Triangulates the simple counter-clockwise polygon `outline` (its vertices
/// are the boundary samples, kept exactly; spacing at most h) with interior
/// points from a triangular lattice of spacing h, rotated and jittered by
/// `jitter`*h. Lattice points closer than 0.6 h to the outline are dropped:
/// no point then lies in the diametral circle of an outline edge, so every
/// outline edge is a Delaunay edge (checked at the end).
Mesh2 mesh_polygon(const std::vector<V2>& outline, double h, double jitter, int relax_rounds, SplitMix64& rng) {
  V2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
  for (const V2& q : outline) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  }
  const double beta = rng.uniform(0.0, kPi / 3.0);  // lattice rotation
  const V2 e1 = h * V2{std::cos(beta), std::sin(beta)};
  const V2 e2 = h * V2{std::cos(beta + kPi / 3.0), std::sin(beta + kPi / 3.0)};
  const V2 c = 0.5 * (lo + hi);
  const double radius = 0.5 * norm(hi - lo);
  const int k = static_cast<int>(std::ceil(2.0 * radius / h)) + 2;

  Mesh2 m;
  for (int j = -k; j <= k; ++j)
    for (int i = -k; i <= k; ++i) {
      V2 offset;
      do offset = V2{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
      while (dot(offset, offset) > 1.0);
      const V2 q = c + double(i) * e1 + double(j) * e2 + (jitter * h) * offset;
      if (!inside_polygon(q, outline) || distance_to_polygon(q, outline) < 0.6 * h) continue;
      m.points.push_back(q);
    }
  const int n_interior = static_cast<int>(m.points.size());
  m.points.insert(m.points.end(), outline.begin(), outline.end());
  m.fixed.assign(m.points.size(), 0);
  std::fill(m.fixed.begin() + n_interior, m.fixed.end(), 1);

  // Interior points first: then no triangle of three (possibly cocircular)
  // boundary samples is ever tested against a fourth one.
  std::vector<int> interior(n_interior), boundary(outline.size());
  for (int i = 0; i < n_interior; ++i) interior[i] = i;
  for (std::size_t i = 0; i < outline.size(); ++i) boundary[i] = n_interior + static_cast<int>(i);
  shuffle(interior, rng);
  shuffle(boundary, rng);
  std::vector<int> order = interior;
  order.insert(order.end(), boundary.begin(), boundary.end());

  for (const Tri& t : delaunay(m.points, order)) {
    const V2 centroid = (1.0 / 3.0) * (m.points[t[0]] + m.points[t[1]] + m.points[t[2]]);
    if (inside_polygon(centroid, outline)) m.tris.push_back(t);
  }
  for (int round = 0; round < relax_rounds; ++round) {
    delaunay_flips(m);
    smooth(m, 0.5);
  }
  delaunay_flips(m);
  random_flips(m, 0.3, 28.0, rng);

  // The polygon's edges must all be boundary edges of the triangulation.
  std::map<std::uint64_t, int> directed;
  for (const Tri& t : m.tris)
    for (int i = 0; i < 3; ++i) ++directed[edge_key(t[i], t[(i + 1) % 3])];
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const int a = n_interior + static_cast<int>(i);
    const int b = n_interior + static_cast<int>((i + 1) % outline.size());
    if (directed.count(edge_key(a, b)) != 1 || directed.count(edge_key(b, a)) != 0)
      throw CheckError("mesh_polygon: outline edge " + std::to_string(i) + " is not a boundary edge");
  }
  return m;
}

/// Samples a closed polyline of corners with at most `h` between samples;
/// corners are kept exactly.
std::vector<V2> sample_outline(const std::vector<V2>& corners, double h) {
  std::vector<V2> out;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const V2 a = corners[i], b = corners[(i + 1) % corners.size()];
    const int n = std::max(1, static_cast<int>(std::ceil(norm(b - a) / h)));
    for (int k = 0; k < n; ++k) out.push_back(a + (double(k) / n) * (b - a));
  }
  return out;
}

/// Rotates each triangle so its smallest index comes first (orientation kept)
/// and sorts the triangles: a tidy, deterministic face order.
void canonical_face_order(std::vector<Tri>& tris) {
  for (Tri& t : tris) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(tris.begin(), tris.end());
}

// ---------------------------------------------------------------------------
// Ruled strips: exactly developable meshes on cylinders and cones. A
// triangle whose three corners lie on two neighbouring rulings lies in the
// plane of those rulings, so the mesh is a union of flat strips hinged along
// rulings: every interior vertex has angle sum 2*pi up to rounding and the
// mesh unrolls isometrically into the plane. (Vertices of a triangulation
// placed on the smooth surface at random would not: their angle sums differ
// from 2*pi by O(h^2), and the minimal MIPS energy would exceed 2.)
// ---------------------------------------------------------------------------

/// Triangulates the strip between two rulings given as vertex indices sorted
/// by their parameter along the ruling (`left` at the smaller angle). Every
/// strip triangulation is a monotone path from (0, 0) to (|left|-1,
/// |right|-1), each step adding one triangle; dynamic programming picks the
/// path whose smallest angle is largest. Triangles come out counter-clockwise
/// in (angle, ruling parameter) coordinates.
void zip_strip(const std::vector<V3>& points, const std::vector<int>& left, const std::vector<int>& right,
               std::vector<Tri>& tris) {
  auto quality = [&](int a, int b, int c) {
    const V3 pa = points[a], pb = points[b], pc = points[c];
    return std::min(
        {angle_between(pb - pa, pc - pa), angle_between(pc - pb, pa - pb), angle_between(pa - pc, pb - pc)});
  };
  const std::size_t nl = left.size(), nr = right.size();
  // best[i][j]: largest smallest angle of a triangulation of the part below
  // the edge left[i]-right[j]; from_left[i][j]: its last step advanced left.
  std::vector<std::vector<double>> best(nl, std::vector<double>(nr, -1.0));
  std::vector<std::vector<char>> from_left(nl, std::vector<char>(nr, 0));
  best[0][0] = INFINITY;
  for (std::size_t i = 0; i < nl; ++i)
    for (std::size_t j = 0; j < nr; ++j) {
      if (i > 0) {
        const double q = std::min(best[i - 1][j], quality(left[i - 1], right[j], left[i]));
        if (q > best[i][j]) best[i][j] = q, from_left[i][j] = 1;
      }
      if (j > 0) {
        const double q = std::min(best[i][j - 1], quality(left[i], right[j - 1], right[j]));
        if (q > best[i][j]) best[i][j] = q, from_left[i][j] = 0;
      }
    }
  std::vector<Tri> strip;
  for (std::size_t i = nl - 1, j = nr - 1; i > 0 || j > 0;) {
    if (from_left[i][j]) {
      strip.push_back({left[i - 1], right[j], left[i]});
      --i;
    } else {
      strip.push_back({left[i], right[j - 1], right[j]});
      --j;
    }
  }
  tris.insert(tris.end(), strip.rbegin(), strip.rend());
}

/// Random flips inside the strips (each interior edge between two rulings
/// with `probability`, in random order) where both new triangles keep all
/// angles above `min_degrees`. The two triangles of such an edge lie in one
/// strip plane, so the mesh stays exactly developable; edges along a ruling
/// are never flipped.
int random_strip_flips(Mesh3& m, const std::vector<int>& ruling_of, double probability, double min_degrees,
                       SplitMix64& rng) {
  auto smallest_angle = [&](int a, int b, int c) {
    const V3 pa = m.points[a], pb = m.points[b], pc = m.points[c];
    return std::min(
        {angle_between(pb - pa, pc - pa), angle_between(pc - pb, pa - pb), angle_between(pa - pc, pb - pc)});
  };
  auto normal = [&](int a, int b, int c) { return cross(m.points[b] - m.points[a], m.points[c] - m.points[a]); };
  std::map<std::uint64_t, int> corner_of;
  for (std::size_t t = 0; t < m.tris.size(); ++t)
    for (int i = 0; i < 3; ++i) corner_of[edge_key(m.tris[t][i], m.tris[t][(i + 1) % 3])] = int(3 * t) + i;
  std::vector<char> touched(m.tris.size(), 0);
  std::vector<int> corners(3 * m.tris.size());
  for (std::size_t k = 0; k < corners.size(); ++k) corners[k] = int(k);
  shuffle(corners, rng);
  int flips = 0;
  for (int k : corners) {
    const int t = k / 3, i = k % 3;
    const int a = m.tris[t][i], b = m.tris[t][(i + 1) % 3], c = m.tris[t][(i + 2) % 3];
    if (a > b || touched[t] || ruling_of[a] == ruling_of[b] || rng.uniform() >= probability) continue;
    const auto it = corner_of.find(edge_key(b, a));
    if (it == corner_of.end()) continue;
    const int u = it->second / 3, j = it->second % 3;
    if (touched[u]) continue;
    const int d = m.tris[u][(j + 2) % 3];
    const V3 n = normal(a, b, c);
    if (dot(normal(a, d, c), n) <= 0.0 || dot(normal(d, b, c), n) <= 0.0) continue;  // quad not convex
    if (std::min(smallest_angle(a, d, c), smallest_angle(d, b, c)) < min_degrees * kDeg) continue;
    m.tris[t] = {a, d, c};
    m.tris[u] = {d, b, c};
    touched[t] = touched[u] = 1;
    ++flips;
  }
  return flips;
}

/// Parameters along one ruling: both ends exactly, interior ones near
/// (k + offset) * step with jitter, none closer than 0.4 step to an end.
std::vector<double> ruling_parameters(double lo, double hi, int steps, double offset, double jitter, SplitMix64& rng) {
  const double step = (hi - lo) / steps;
  std::vector<double> t = {lo};
  for (int k = 0; k <= steps; ++k) {
    const double s = lo + (k + offset + rng.uniform(-jitter, jitter)) * step;
    if (s > lo + 0.4 * step && s < hi - 0.4 * step) t.push_back(s);
  }
  t.push_back(hi);
  std::sort(t.begin(), t.end());
  return t;
}

/// A ruled patch: rulings at angles spread evenly over [angle_lo, angle_hi]
/// and jittered (the two end rulings exact), each with the parameters of
/// ruling_parameters(t_lo, t_hi, rows +- 1, random offset); `place(angle, t)`
/// gives the point. Strips zipped, then a few random in-strip flips.
Mesh3 ruled_patch(int columns, int rows, double angle_lo, double angle_hi, double t_lo, double t_hi,
                  const std::function<V3(double, double)>& place, SplitMix64& rng) {
  Mesh3 m;
  std::vector<std::vector<int>> rulings;
  std::vector<int> ruling_of;
  for (int c = 0; c <= columns; ++c) {
    const double jitter = (c == 0 || c == columns) ? 0.0 : rng.uniform(-0.2, 0.2);
    const double angle = angle_lo + (angle_hi - angle_lo) * (c + jitter) / columns;
    const int steps = rows - 1 + static_cast<int>(rng.below(3));
    const double offset = rng.uniform();
    std::vector<int> ruling;
    for (double t : ruling_parameters(t_lo, t_hi, steps, offset, 0.2, rng)) {
      ruling.push_back(static_cast<int>(m.points.size()));
      ruling_of.push_back(c);
      m.points.push_back(place(angle, t));
    }
    rulings.push_back(std::move(ruling));
  }
  for (int c = 0; c < columns; ++c) zip_strip(m.points, rulings[c], rulings[c + 1], m.tris);
  random_strip_flips(m, ruling_of, 0.3, 26.0, rng);
  return m;
}

/// Cylinder of radius 1 around the z axis, 200 degrees of it (centred on
/// +x), 0 <= z <= 2: 57 rulings, about 27 vertices on each.
Mesh3 make_cylinder_patch() {
  SplitMix64 rng(0x43594C494E444552ull);  // "CYLINDER"
  const double span = 200.0 * kDeg;
  return ruled_patch(
      56, 27, -0.5 * span, 0.5 * span, 0.0, 2.0,
      [](double theta, double z) {
        return V3{std::cos(theta), std::sin(theta), z};
      },
      rng);
}

/// Cone with apex at the origin opening towards +z, half-angle 35 degrees;
/// 240 degrees around the axis (centred on +x), slant distance 1..2.5.
/// Parameters along the rulings are spaced evenly in log(slant), so the
/// triangles are similar at all distances from the apex. The planar
/// development is an annular sector of 240 * sin(35) = 138 degrees, radii 1..2.5.
Mesh3 make_cone_patch() {
  SplitMix64 rng(0x434F4E45ull);  // "CONE"
  const double alpha = 35.0 * kDeg, span = 240.0 * kDeg, s0 = 1.0, s1 = 2.5;
  const double t0 = std::log(s0), t1 = std::log(s1);
  return ruled_patch(
      56, 18, -0.5 * span, 0.5 * span, t0, t1,
      [&](double psi, double t) {
        const double s = t == t0 ? s0 : t == t1 ? s1 : std::exp(t);  // ends exact
        return s * V3{std::sin(alpha) * std::cos(psi), std::sin(alpha) * std::sin(psi), std::cos(alpha)};
      },
      rng);
}

// ---------------------------------------------------------------------------
// The other good meshes
// ---------------------------------------------------------------------------

/// Spherical cap of the unit sphere, polar angle up to 75 degrees (150 degrees
/// opening): a Delaunay disk of radius tan(37.5 deg) mapped by the inverse
/// stereographic projection from the south pole (conformal, so the planar
/// triangles keep their angles).
Mesh3 make_hemisphere_cap() {
  SplitMix64 rng(0x48454D4953504845ull);  // "HEMISPHE"
  const double rho = std::tan(0.5 * 75.0 * kDeg);
  const double h = 0.0315;
  const int n_boundary = static_cast<int>(std::ceil(2.0 * kPi * rho / h));
  std::vector<V2> outline;
  for (int k = 0; k < n_boundary; ++k) {
    const double phi = 2.0 * kPi * k / n_boundary;
    outline.push_back({rho * std::cos(phi), rho * std::sin(phi)});
  }
  const Mesh2 disk = mesh_polygon(outline, h, 0.35, 2, rng);
  Mesh3 m;
  for (const V2& q : disk.points) {
    const double r2 = dot(q, q), s = 1.0 / (1.0 + r2);
    m.points.push_back({2.0 * q.x * s, 2.0 * q.y * s, (1.0 - r2) * s});
  }
  m.tris = disk.tris;
  canonical_face_order(m.tris);
  return m;
}

/// The scan-like terrain: Gaussian hills and a hollow on low-frequency waves.
double terrain(double x, double y) {
  auto bump = [&](double cx, double cy, double sx, double sy) {
    const double dx = (x - cx) / sx, dy = (y - cy) / sy;
    return std::exp(-0.5 * (dx * dx + dy * dy));
  };
  return 17.0 * bump(30.0, 32.0, 17.0, 14.0) + 11.0 * bump(78.0, 18.0, 11.0, 9.0) +
         10.0 * bump(30.0, 82.0, 10.0, 12.0) - 7.5 * bump(88.0, 45.0, 9.0, 8.0) +
         3.0 * std::sin(2.0 * kPi * x / 60.0 + 0.4) * std::sin(2.0 * kPi * y / 45.0 + 1.1) +
         1.4 * std::sin(2.0 * kPi * (0.8 * x + 0.6 * y) / 23.0) + 0.05 * x - 0.04 * y;
}

/// Snaps to a multiple of 1/32: such numbers print in few digits under
/// %.17g, which keeps the 8.5k-triangle file under 300 KB.
double snap(double v) { return std::round(v * 32.0) / 32.0; }

/// Terrain over a hexagon with five convex corners of 66..107 degrees and one
/// reflex corner of 265 degrees (side about 100 units).
Mesh3 make_heightfield_corners() {
  SplitMix64 rng(0x5445525241494E21ull);  // "TERRAIN!"
  const std::vector<V2> corners = {{0, 0}, {95, -5}, {110, 60}, {60, 50}, {45, 100}, {-10, 75}};
  const double h = 1.5;
  const Mesh2 plane = mesh_polygon(sample_outline(corners, h), h, 0.35, 2, rng);
  Mesh3 m;
  for (const V2& q : plane.points) {
    const double x = snap(q.x), y = snap(q.y);
    m.points.push_back({x, y, snap(terrain(x, y))});
  }
  m.tris = plane.tris;
  canonical_face_order(m.tris);
  return m;
}

/// 4 x 4 squares on [0,1]^2 (coordinates k/4, exact in binary), the diagonal
/// of square (i, j) chosen by the parity of i + j: interior valences 4 and 8.
Mesh3 make_tiny_square() {
  Mesh3 m;
  const int n = 4;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.points.push_back({double(i) / n, double(j) / n, 0.0});
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        m.tris.push_back({a, b, c});
        m.tris.push_back({a, c, d});
      } else {
        m.tris.push_back({a, b, d});
        m.tris.push_back({b, c, d});
      }
    }
  return m;
}

/// Torus (R = 2, r = 0.75) of 12 x 6 quads, outward oriented, with the two
/// triangles of quad (0, 0) removed: one boundary loop, genus 1, chi -1.
Mesh3 make_torus_with_hole() {
  const int n = 12, k = 6;
  const double big = 2.0, small = 0.75;
  Mesh3 m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const double phi = 2.0 * kPi * i / n, theta = 2.0 * kPi * j / k;
      const double rr = big + small * std::cos(theta);
      m.points.push_back({rr * std::cos(phi), rr * std::sin(phi), small * std::sin(theta)});
    }
  auto id = [&](int i, int j) { return (i % n) * k + (j % k); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      if (i == 0 && j == 0) continue;  // the hole
      m.tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// 3 x 3 unit squares (16 vertices, 18 triangles) with triangle 8 - the first
/// of the centre square, all of whose edges are interior - reversed.
Mesh3 make_flipped_face() {
  Mesh3 m;
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 3; ++i) m.points.push_back({double(i), double(j), 0.0});
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const int a = 4 * j + i;
      m.tris.push_back({a, a + 1, a + 5});
      m.tris.push_back({a, a + 5, a + 4});
    }
  std::swap(m.tris[8][1], m.tris[8][2]);
  return m;
}

// ---------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw WriteError("cannot write " + path.string());
}

std::string format_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buffer;
}

/// OBJ text: comment lines, then `v x y z` (%.17g: every double round-trips)
/// and `f a b c` (1-based).
std::string obj_text(const Mesh3& m, const std::vector<std::string>& comments) {
  std::string s;
  for (const std::string& c : comments) s += "# " + c + "\n";
  for (const V3& p : m.points)
    s += "v " + format_number(p.x) + " " + format_number(p.y) + " " + format_number(p.z) + "\n";
  for (const Tri& t : m.tris)
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  return s;
}

void append_le32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

/// A binary little-endian PLY of the 2 x 2 square grid (9 vertices, 8
/// faces), cut after `keep` of its 212 body bytes.
std::string truncated_binary_ply(std::size_t keep) {
  std::string header =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment libscm corpus, bad input: the body is cut inside face 3 of 8\n"
      "element vertex 9\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "element face 8\n"
      "property list uchar int vertex_indices\n"
      "end_header\n";
  std::string body;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) {
      for (float f : {0.5f * i, 0.5f * j, 0.0f}) {
        std::uint32_t bits;
        std::memcpy(&bits, &f, sizeof bits);
        append_le32(body, bits);
      }
    }
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::uint32_t a = 3 * j + i;
      for (const std::array<std::uint32_t, 3>& t :
           {std::array<std::uint32_t, 3>{a, a + 1, a + 4}, std::array<std::uint32_t, 3>{a, a + 4, a + 3}}) {
        body.push_back(3);
        for (std::uint32_t v : t) append_le32(body, v);
      }
    }
  if (body.size() != 212) throw CheckError("truncated_binary_ply: body is not 212 bytes");
  return header + body.substr(0, keep);
}

/// "OFF" and then random bytes with no digit, sign, dot or white space in
/// them, so that no reader can find counts there.
std::string garbage_off() {
  SplitMix64 rng(0x47415242414745ull);  // "GARBAGE"
  std::string s = "OFF\n";
  for (int i = 0; i < 240; ++i) {
    unsigned char b = static_cast<unsigned char>(rng.next() >> 56);
    if (std::isdigit(b) || std::isspace(b) || b == '+' || b == '-' || b == '.') b |= 0x80;
    s.push_back(static_cast<char>(b));
  }
  return s;
}

// The hand-written bad inputs. Indices in the comments are 0-based, as in
// libscm's messages.
const char* const kClosedOctahedron =
    "# closed_octahedron.obj - libscm corpus, bad input: a closed surface\n"
    "# (genus 0, no boundary loop, chi 2), outward oriented.\n"
    "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
    "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";

const char* const kAnnulusHole =
    "# annulus_hole.obj - libscm corpus, bad input: a square with a square hole\n"
    "# (2 boundary loops, chi 0).\n"
    "v 0 0 0\nv 3 0 0\nv 3 3 0\nv 0 3 0\n"
    "v 1 1 0\nv 2 1 0\nv 2 2 0\nv 1 2 0\n"
    "f 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

const char* const kNonmanifoldEdge =
    "# nonmanifold_edge.obj - libscm corpus, bad input: three triangles share\n"
    "# the edge between vertices 0 and 1.\n"
    "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\n"
    "f 1 2 3\nf 2 1 4\nf 1 2 5\n";

const char* const kBowtieVertex =
    "# bowtie_vertex.obj - libscm corpus, bad input: two disks of two triangles\n"
    "# each that touch only in vertex 0 (whose faces form 2 fans). Note: V - E + F\n"
    "# is 1 here, as for a disk.\n"
    "v 0 0 0\nv 1 -0.6 0\nv 1.2 0 0\nv 1 0.6 0\nv -1 0.6 0\nv -1.2 0 0\nv -1 -0.6 0\n"
    "f 1 2 3\nf 1 3 4\nf 1 5 6\nf 1 6 7\n";

const char* const kTwoComponents =
    "# two_components.obj - libscm corpus, bad input: two separate squares\n"
    "# (2 components, 2 boundary loops, chi 2).\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 3 0 0\nv 4 0 0\nv 4 1 0\nv 3 1 0\n"
    "f 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\n";

const char* const kNanVertex =
    "# nan_vertex.obj - libscm corpus, bad input: the 2 x 2 square grid with the\n"
    "# y coordinate of its centre vertex 4 not a number.\n"
    "v 0 0 0\nv 0.5 0 0\nv 1 0 0\nv 0 0.5 0\nv 0.5 nan 0\nv 1 0.5 0\nv 0 1 0\nv 0.5 1 0\nv 1 1 0\n"
    "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\nf 4 5 8\nf 4 8 7\nf 5 6 9\nf 5 9 8\n";

const char* const kInfVertex =
    "# inf_vertex.obj - libscm corpus, bad input: the 2 x 2 square grid with the\n"
    "# x coordinate of its centre vertex 4 infinite.\n"
    "v 0 0 0\nv 0.5 0 0\nv 1 0 0\nv 0 0.5 0\nv inf 0.5 0\nv 1 0.5 0\nv 0 1 0\nv 0.5 1 0\nv 1 1 0\n"
    "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\nf 4 5 8\nf 4 8 7\nf 5 6 9\nf 5 9 8\n";

const char* const kEmpty =
    "# empty.obj - libscm corpus, bad input: three vertices and no faces.\n"
    "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

const char* const kQuadFace =
    "# quad_face.obj - libscm corpus, bad input: face 0 is a quad (the other two\n"
    "# faces are triangles; together a 2 x 1 rectangle).\n"
    "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
    "f 1 2 5 4\nf 2 3 6\nf 2 6 5\n";

const char* const kDegenerateFace =
    "# degenerate_face.obj - libscm corpus, bad input: a disk (one boundary loop,\n"
    "# chi 1) whose face 2 has zero area: vertex 1 lies on the segment from\n"
    "# vertex 0 to vertex 2 (a T-junction sealed by a sliver).\n"
    "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 1 1 0\n"
    "f 1 2 4\nf 2 3 4\nf 1 3 2\n";

const char* const kBadIndex =
    "# bad_index.obj - libscm corpus, bad input: face 1 names vertex 9 (1-based)\n"
    "# but the file has 4 vertices.\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "f 1 2 3\nf 1 3 9\n";

const char* const kTruncatedPly =
    "ply\n"
    "format ascii 1.0\n"
    "comment libscm corpus, bad input: the header declares 8 faces, the body has 5\n"
    "element vertex 9\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "element face 8\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0\n0.5 0 0\n1 0 0\n0 0.5 0\n0.5 0.5 0\n1 0.5 0\n0 1 0\n0.5 1 0\n1 1 0\n"
    "3 0 1 4\n3 0 4 3\n3 1 2 5\n3 1 5 4\n3 3 4 7\n";

// ---------------------------------------------------------------------------
// Reading back and analysing
// ---------------------------------------------------------------------------

struct ObjData {
  std::vector<V3> points;
  std::vector<std::vector<long>> faces;  // 0-based, not range checked
};

/// A strict little OBJ reader for checking our own files: `v` and `f` lines
/// (strtod, so nan and inf parse), everything else ignored.
ObjData parse_obj(const std::string& text) {
  ObjData d;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") {
      std::array<double, 3> c{};
      for (double& x : c) {
        std::string token;
        ls >> token;
        char* end = nullptr;
        x = std::strtod(token.c_str(), &end);
        if (token.empty() || *end != '\0') throw CheckError("bad vertex line: " + line);
      }
      d.points.push_back({c[0], c[1], c[2]});
    } else if (key == "f") {
      std::vector<long> f;
      std::string token;
      while (ls >> token) f.push_back(std::strtol(token.c_str(), nullptr, 10) - 1);
      d.faces.push_back(std::move(f));
    }
  }
  return d;
}

struct Analysis {
  std::size_t points = 0, referenced = 0, faces = 0, edges = 0;
  std::size_t non_triangles = 0, bad_indices = 0, nonfinite = 0, degenerate = 0;
  std::size_t boundary_edges = 0, nonmanifold_edges = 0, misoriented_edges = 0, nonmanifold_vertices = 0;
  int boundary_loops = -1;  // -1: not defined (not manifold or not oriented)
  int components = 0;       // connected through shared vertices
  long chi = 0;
  int genus = -1;
  double min_angle = 180.0, max_angle = 0.0;  // degrees, over usable triangles
  double max_interior_defect = 0.0;           // max |2 pi - angle sum| over interior vertices
  double total_interior_defect = 0.0;         // sum of (2 pi - angle sum): discrete total curvature
};

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

Analysis analyze(const ObjData& d) {
  Analysis a;
  a.points = d.points.size();
  for (const V3& p : d.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) ++a.nonfinite;
  a.faces = d.faces.size();

  std::vector<Tri> tris;  // triangles with valid indices
  for (const auto& f : d.faces) {
    if (f.size() != 3) ++a.non_triangles;
    const bool valid = std::all_of(f.begin(), f.end(), [&](long v) { return v >= 0 && v < long(a.points); });
    if (!valid) ++a.bad_indices;
    if (f.size() == 3 && valid) tris.push_back({int(f[0]), int(f[1]), int(f[2])});
  }

  std::vector<char> used(a.points, 0);
  for (const Tri& t : tris)
    for (int v : t) used[v] = 1;
  a.referenced = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));

  double diag2 = 0.0;
  {
    V3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t v = 0; v < a.points; ++v) {
      const V3 p = d.points[v];
      if (!used[v] || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    if (a.referenced > 0) diag2 = dot(hi - lo, hi - lo);
  }

  std::map<std::uint64_t, int> directed, undirected;
  for (const Tri& t : tris)
    for (int i = 0; i < 3; ++i) {
      const int u = t[i], v = t[(i + 1) % 3];
      ++directed[edge_key(u, v)];
      ++undirected[edge_key(std::min(u, v), std::max(u, v))];
    }
  a.edges = undirected.size();
  for (const auto& [key, count] : undirected) {
    const int u = int(key >> 32), v = int(key & 0xFFFFFFFFu);
    if (count == 1) ++a.boundary_edges;
    if (count >= 3) ++a.nonmanifold_edges;
    if (count == 2) {
      const auto uv = directed.find(edge_key(u, v));
      if (uv == directed.end() || uv->second != 1) ++a.misoriented_edges;
    }
  }
  a.chi = long(a.referenced) - long(a.edges) + long(tris.size());

  // Components through shared vertices.
  {
    std::vector<int> parent(a.points);
    for (std::size_t v = 0; v < a.points; ++v) parent[v] = int(v);
    for (const Tri& t : tris) {
      parent[find_root(parent, t[1])] = find_root(parent, t[0]);
      parent[find_root(parent, t[2])] = find_root(parent, t[0]);
    }
    for (std::size_t v = 0; v < a.points; ++v)
      if (used[v] && find_root(parent, int(v)) == int(v)) ++a.components;
  }

  // Non-manifold vertices: the faces around a vertex, joined through the
  // edges at that vertex, must form a single fan.
  std::vector<std::vector<int>> vertex_faces(a.points);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int v : tris[t]) vertex_faces[v].push_back(int(t));
  for (std::size_t v = 0; v < a.points; ++v) {
    const auto& fs = vertex_faces[v];
    if (fs.empty()) continue;
    std::vector<int> parent(fs.size());
    for (std::size_t i = 0; i < fs.size(); ++i) parent[i] = int(i);
    std::map<int, int> first_with;  // other endpoint -> first local face using that edge
    for (std::size_t i = 0; i < fs.size(); ++i)
      for (int w : tris[fs[i]]) {
        if (w == int(v)) continue;
        const auto [it, inserted] = first_with.emplace(w, int(i));
        if (!inserted) parent[find_root(parent, int(i))] = find_root(parent, it->second);
      }
    int fans = 0;
    for (std::size_t i = 0; i < fs.size(); ++i)
      if (find_root(parent, int(i)) == int(i)) ++fans;
    if (fans > 1) ++a.nonmanifold_vertices;
  }

  // Boundary loops: follow the boundary half-edges (defined when manifold and oriented).
  if (a.nonmanifold_edges == 0 && a.nonmanifold_vertices == 0 && a.misoriented_edges == 0) {
    std::map<int, int> next;
    for (const auto& [key, count] : directed) {
      const int u = int(key >> 32), v = int(key & 0xFFFFFFFFu);
      if (directed.count(edge_key(v, u)) == 0) next[u] = v;
    }
    std::map<int, char> seen;
    a.boundary_loops = 0;
    for (const auto& [start, unused] : next) {
      if (seen[start]) continue;
      ++a.boundary_loops;
      for (int v = start; !seen[v]; v = next.at(v)) seen[v] = 1;
    }
    if (a.components == 1) a.genus = int((2 - a.boundary_loops - a.chi) / 2);
  }

  // Angles, degenerate faces and angle defects.
  std::vector<double> angle_sum(a.points, 0.0);
  std::vector<char> on_boundary(a.points, 0);
  for (const auto& [key, count] : undirected)
    if (count == 1) on_boundary[key >> 32] = on_boundary[key & 0xFFFFFFFFu] = 1;
  for (const Tri& t : tris) {
    const V3 p0 = d.points[t[0]], p1 = d.points[t[1]], p2 = d.points[t[2]];
    const double area = 0.5 * norm(cross(p1 - p0, p2 - p0));
    if (!(area > 1e-14 * diag2)) {  // also NaN
      ++a.degenerate;
      continue;
    }
    const double angles[3] = {angle_between(p1 - p0, p2 - p0), angle_between(p2 - p1, p0 - p1),
                              angle_between(p0 - p2, p1 - p2)};
    for (int i = 0; i < 3; ++i) {
      a.min_angle = std::min(a.min_angle, angles[i] / kDeg);
      a.max_angle = std::max(a.max_angle, angles[i] / kDeg);
      angle_sum[t[i]] += angles[i];
    }
  }
  for (std::size_t v = 0; v < a.points; ++v)
    if (used[v] && !on_boundary[v]) {
      const double defect = 2.0 * kPi - angle_sum[v];
      a.max_interior_defect = std::max(a.max_interior_defect, std::fabs(defect));
      a.total_interior_defect += defect;
    }
  return a;
}

/// Fraction of triangles whose normal agrees with `outward` at their centroid.
double outward_fraction(const ObjData& d, const std::function<V3(V3)>& outward) {
  std::size_t good = 0;
  for (const auto& f : d.faces) {
    const V3 p0 = d.points[f[0]], p1 = d.points[f[1]], p2 = d.points[f[2]];
    if (dot(cross(p1 - p0, p2 - p0), outward((1.0 / 3.0) * (p0 + p1 + p2))) > 0.0) ++good;
  }
  return d.faces.empty() ? 0.0 : double(good) / double(d.faces.size());
}

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001B3ull;
  return h;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) throw CheckError("cannot read back " + path.string());
  return s.str();
}

// ---------------------------------------------------------------------------
// The corpus
// ---------------------------------------------------------------------------

struct GoodMesh {
  std::string name;
  Mesh3 mesh;
  std::vector<std::string> comments;
  std::function<V3(V3)> outward;  // expected normal direction at a point
  bool developable;               // interior angle sums must be 2 pi
};

struct Row {
  std::string file;
  std::uintmax_t bytes = 0;
  std::uint64_t hash = 0;
  bool parsed = false;
  Analysis a;
  double outward = -1.0;
};

std::vector<Row> g_rows;
std::vector<std::string> g_failures;

void expect(bool ok, const std::string& file, const std::string& what) {
  if (!ok) g_failures.push_back(file + ": " + what);
}

Row& record(const std::filesystem::path& dir, const std::string& file, const std::string& bytes) {
  write_bytes(dir / file, bytes);
  const std::string back = read_file(dir / file);
  Row row;
  row.file = file;
  row.bytes = std::filesystem::file_size(dir / file);
  row.hash = fnv1a64(back);
  expect(back == bytes, file, "read back differs from what was written");
  expect(row.bytes < kMaxFileBytes, file, "larger than 300 KB");
  if (file.size() > 4 && file.compare(file.size() - 4, 4, ".obj") == 0) {
    row.parsed = true;
    row.a = analyze(parse_obj(back));
  }
  g_rows.push_back(row);
  return g_rows.back();
}

void write_good(const std::filesystem::path& dir, const GoodMesh& g) {
  const std::string text = obj_text(g.mesh, g.comments);
  Row& row = record(dir, g.name, text);
  const ObjData back = parse_obj(text);
  bool same = back.points.size() == g.mesh.points.size();
  for (std::size_t i = 0; same && i < back.points.size(); ++i)
    same = back.points[i].x == g.mesh.points[i].x && back.points[i].y == g.mesh.points[i].y &&
           back.points[i].z == g.mesh.points[i].z;
  expect(same, g.name, "coordinates do not round-trip through %.17g");
  row.outward = outward_fraction(back, g.outward);
  const Analysis& a = row.a;
  expect(a.referenced == a.points, g.name, "unreferenced vertices");
  expect(a.non_triangles == 0 && a.bad_indices == 0 && a.nonfinite == 0 && a.degenerate == 0, g.name,
         "not a clean triangle mesh");
  expect(a.nonmanifold_edges == 0 && a.nonmanifold_vertices == 0 && a.misoriented_edges == 0, g.name,
         "not an oriented manifold");
  expect(a.components == 1 && a.boundary_loops == 1 && a.chi == 1, g.name, "not a topological disk");
  expect(a.min_angle > kMinAngleDegrees, g.name, "smallest angle below 15 degrees");
  expect(row.outward == 1.0, g.name, "some faces not oriented outwards / upwards");
  if (g.developable) expect(a.max_interior_defect < 1e-12, g.name, "not developable: angle sum != 2 pi");
}

void write_corpus(const std::filesystem::path& dir) {
  const auto up = [](V3) { return V3{0, 0, 1}; };
  const std::string tail = "generated by corpus/generator/make_corpus.cpp - do not edit, regenerate";

  std::vector<GoodMesh> good;
  good.push_back({"tiny_square.obj",
                  make_tiny_square(),
                  {"tiny_square.obj - libscm corpus: 4 x 4 squares on [0,1]^2, z = 0, diagonals",
                   "alternating by parity (interior valences 4 and 8); exact coordinates.", tail},
                  up,
                  true});
  good.push_back({"cylinder_patch.obj",
                  make_cylinder_patch(),
                  {"cylinder_patch.obj - libscm corpus: 200 degrees of the cylinder x^2 + y^2 = 1,",
                   "0 <= z <= 2, triangulated between neighbouring rulings: exactly developable",
                   "(every interior angle sum is 2 pi), so MIPS can reach energy 2 per triangle.", tail},
                  [](V3 p) {
                    return V3{p.x, p.y, 0};
                  },
                  true});
  good.push_back({"cone_patch.obj",
                  make_cone_patch(),
                  {"cone_patch.obj - libscm corpus: 240 degrees of a cone (apex at the origin,",
                   "half-angle 35 degrees, opening towards +z), slant distance 1..2.5, triangulated",
                   "between neighbouring rulings: exactly developable into an annular sector.", tail},
                  [](V3 p) {
                    return V3{p.x, p.y, -(p.x * p.x + p.y * p.y) / p.z};
                  },
                  true});
  good.push_back({"hemisphere_cap.obj",
                  make_hemisphere_cap(),
                  {"hemisphere_cap.obj - libscm corpus: the unit sphere up to 75 degrees from the",
                   "north pole (150 degrees opening); a jittered Delaunay disk mapped by the inverse",
                   "stereographic projection. Not developable.", tail},
                  [](V3 p) { return p; },
                  false});
  good.push_back({"heightfield_corners.obj",
                  make_heightfield_corners(),
                  {"heightfield_corners.obj - libscm corpus: scan-like terrain z = f(x, y) over a",
                   "hexagon with corners of 101, 100, 66, 265 (reflex), 82 and 107 degrees,",
                   "irregular Delaunay triangulation; coordinates are multiples of 1/32.", tail},
                  up,
                  false});
  for (const GoodMesh& g : good) write_good(dir, g);

  const std::filesystem::path bad_dir = dir / "bad";
  std::filesystem::create_directories(bad_dir);
  auto bad = [&](const std::string& file, const std::string& bytes) -> Row& { return record(bad_dir, file, bytes); };
  {
    const Analysis& a = bad("closed_octahedron.obj", kClosedOctahedron).a;
    expect(a.boundary_loops == 0 && a.chi == 2 && a.genus == 0, "closed_octahedron.obj", "not closed genus 0");
  }
  {
    const Analysis& a = bad("annulus_hole.obj", kAnnulusHole).a;
    expect(a.boundary_loops == 2 && a.chi == 0 && a.components == 1, "annulus_hole.obj", "not an annulus");
  }
  {
    const Analysis& a = bad("nonmanifold_edge.obj", kNonmanifoldEdge).a;
    expect(a.nonmanifold_edges == 1, "nonmanifold_edge.obj", "no non-manifold edge");
  }
  {
    const Analysis& a = bad("bowtie_vertex.obj", kBowtieVertex).a;
    expect(a.nonmanifold_vertices == 1 && a.nonmanifold_edges == 0 && a.components == 1 && a.chi == 1,
           "bowtie_vertex.obj", "not a single bow-tie vertex");
  }
  {
    const Mesh3 m = make_flipped_face();
    const Analysis& a =
        bad("flipped_face.obj", obj_text(m, {"flipped_face.obj - libscm corpus, bad input: 3 x 3 squares, face 8 "
                                             "(vertices 5 10 6, 0-based)",
                                             "is reversed, so its three edges are each used twice in the same "
                                             "direction.",
                                             tail}))
            .a;
    expect(a.misoriented_edges == 3 && a.nonmanifold_edges == 0 && a.chi == 1, "flipped_face.obj",
           "not exactly one flipped face");
  }
  {
    const Analysis& a = bad("two_components.obj", kTwoComponents).a;
    expect(a.components == 2 && a.boundary_loops == 2, "two_components.obj", "not two components");
  }
  {
    const Analysis& a = bad("nan_vertex.obj", kNanVertex).a;
    expect(a.nonfinite == 1 && std::isnan(parse_obj(kNanVertex).points[4].y), "nan_vertex.obj", "no NaN");
  }
  {
    const Analysis& a = bad("inf_vertex.obj", kInfVertex).a;
    expect(a.nonfinite == 1 && std::isinf(parse_obj(kInfVertex).points[4].x), "inf_vertex.obj", "no Inf");
  }
  {
    const Analysis& a = bad("empty.obj", kEmpty).a;
    expect(a.faces == 0 && a.points == 3, "empty.obj", "not empty");
  }
  {
    const Analysis& a = bad("quad_face.obj", kQuadFace).a;
    expect(a.non_triangles == 1, "quad_face.obj", "no quad");
  }
  {
    const Analysis& a = bad("degenerate_face.obj", kDegenerateFace).a;
    expect(a.degenerate == 1 && a.boundary_loops == 1 && a.chi == 1 && a.misoriented_edges == 0, "degenerate_face.obj",
           "not a disk with one degenerate face");
  }
  {
    const Analysis& a = bad("bad_index.obj", kBadIndex).a;
    expect(a.bad_indices == 1, "bad_index.obj", "no bad index");
  }
  {
    const Mesh3 m = make_torus_with_hole();
    const Analysis& a =
        bad("genus_one_with_boundary.obj",
            obj_text(m, {"genus_one_with_boundary.obj - libscm corpus, bad input: a torus (R 2, r 0.75, 12 x 6",
                         "quads) with one quad removed: one boundary loop, but chi -1 and genus 1.", tail}))
            .a;
    expect(a.boundary_loops == 1 && a.chi == -1 && a.genus == 1 && a.misoriented_edges == 0,
           "genus_one_with_boundary.obj", "not genus 1 with one boundary loop");
  }
  bad("truncated.ply", kTruncatedPly);
  bad("truncated_binary.ply", truncated_binary_ply(150));
  bad("garbage.off", garbage_off());
}

std::string fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

/// The results as a Markdown table (pasted into corpus/README.md).
void print_table() {
  const std::vector<std::string> header = {"file",  "V",         "F",         "E",          "loops", "chi",    "genus",
                                           "comp.", "min angle", "max angle", "max defect", "bytes", "fnv1a64"};
  auto print_row = [](const std::vector<std::string>& cells) {
    std::string line = "|";
    for (const std::string& c : cells) line += " " + c + " |";
    std::printf("%s\n", line.c_str());
  };
  print_row(header);
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const Row& r : g_rows) {
    const Analysis& a = r.a;
    const bool angles = r.parsed && a.min_angle <= a.max_angle;
    char hash[32], defect[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.hash));
    std::snprintf(defect, sizeof defect, "%.1e", a.max_interior_defect);
    auto count = [&](auto v) { return r.parsed ? std::to_string(v) : std::string("-"); };
    print_row({r.file, count(a.points), count(a.faces), count(a.edges),
               !r.parsed              ? "-"
               : a.boundary_loops < 0 ? "n/a"
                                      : std::to_string(a.boundary_loops),
               count(a.chi), r.parsed && a.genus >= 0 ? std::to_string(a.genus) : "-", count(a.components),
               angles ? fixed(a.min_angle, 1) : "-", angles ? fixed(a.max_angle, 1) : "-", angles ? defect : "-",
               std::to_string(r.bytes), hash});
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr,
                 "usage: %s <corpus-dir>\n  writes the libscm test corpus into <corpus-dir> and "
                 "<corpus-dir>/bad, then checks it\n",
                 argv[0]);
    return 1;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    write_corpus(dir);
  } catch (const WriteError& e) {
    std::fprintf(stderr, "scm-make-corpus: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scm-make-corpus: %s\n", e.what());
    return 3;
  }
  print_table();
  if (!g_failures.empty()) {
    for (const std::string& f : g_failures) std::fprintf(stderr, "scm-make-corpus: check failed: %s\n", f.c_str());
    return 3;
  }
  std::printf("\nall %zu files written and checked\n", g_rows.size());
  return 0;
}
