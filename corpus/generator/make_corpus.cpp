// scm-make-corpus: writes libscm's own test corpus and checks what it wrote.
//
//   scm-make-corpus <corpus-dir>        (from the source tree: corpus/)
//
// Writes the good meshes (<dir>/*.obj), the textured cap (<dir>/textured_cap.glb
// and its OBJ, MTL and PNG) and the hostile inputs (<dir>/bad/*), then reads
// every file back from disk, analyses every OBJ and the welded GLB surface
// (counts, boundary loops, Euler characteristic, manifoldness, orientation,
// angles, angle defects) and prints a Markdown table of the results. Each
// file's intended property is checked; any mismatch is an error.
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
#include <limits>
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
// The textured cap's PNG is stored uncompressed (256 x 256 x 4 bytes), so it
// and the GLB that embeds it get more room.
constexpr std::uintmax_t kMaxTexturedBytes = 400 * 1024;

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
// Bytes for glTF: PNG (stored deflate), base64, GLB containers, a JSON syntax
// check. Written here rather than taken from a library so the generator keeps
// depending on the standard library alone.
// ---------------------------------------------------------------------------

void append_be32(std::string& s, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
std::uint32_t read_be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s.at(at + i));
  return v;
}
std::uint32_t read_le32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s.at(at + i));
  return v;
}
void append_f32(std::string& s, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  append_le32(s, bits);
}
float read_f32(const std::string& s, std::size_t at) {
  const std::uint32_t bits = read_le32(s, at);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
void append_le16(std::string& s, std::uint16_t v) {
  s.push_back(static_cast<char>(v & 0xFF));
  s.push_back(static_cast<char>(v >> 8));
}
void pad_to_4(std::string& s, char with) {
  while (s.size() % 4 != 0) s.push_back(with);
}

/// %.9g: the shortest printf precision that round-trips every float.
std::string format_float(float v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v == 0.0f ? 0.0 : double(v));
  return buffer;
}

/// CRC-32 (ISO 3309, reflected polynomial 0xEDB88320) as PNG chunks use it.
std::uint32_t crc32(const std::string& bytes, std::size_t begin, std::size_t end) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = begin; i < end; ++i) c = table[(c ^ static_cast<unsigned char>(bytes[i])) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

/// Adler-32 (RFC 1950), the zlib stream's checksum of the uncompressed data.
std::uint32_t adler32(const std::string& bytes) {
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : bytes) {
    a = (a + c) % 65521u;
    b = (b + a) % 65521u;
  }
  return (b << 16) | a;
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // row-major, top row first
};

void append_png_chunk(std::string& png, const char* type, const std::string& data) {
  append_be32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png.size();
  png += type;
  png += data;
  append_be32(png, crc32(png, start, png.size()));  // over type and data
}

/// An RGBA8 PNG whose zlib stream holds stored (uncompressed) deflate blocks:
/// no compressor needed, and every decoder must accept it. Filter 0 per row.
std::string png_bytes(const Image& img) {
  std::string raw;
  for (int y = 0; y < img.height; ++y) {
    raw.push_back('\0');
    const auto row = img.rgba.begin() + std::ptrdiff_t(4) * img.width * y;
    raw.append(row, row + std::ptrdiff_t(4) * img.width);
  }
  std::string z = "\x78\x01";  // deflate, 32 KB window; 0x7801 is a multiple of 31
  for (std::size_t at = 0;;) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    const bool last = at + n == raw.size();
    z.push_back(last ? '\x01' : '\x00');  // BFINAL, BTYPE 00; the header ends byte-aligned
    append_le16(z, static_cast<std::uint16_t>(n));
    append_le16(z, static_cast<std::uint16_t>(~n & 0xFFFFu));
    z.append(raw, at, n);
    at += n;
    if (last) break;
  }
  append_be32(z, adler32(raw));
  std::string ihdr;
  append_be32(ihdr, static_cast<std::uint32_t>(img.width));
  append_be32(ihdr, static_cast<std::uint32_t>(img.height));
  ihdr += std::string("\x08\x06\x00\x00\x00", 5);  // 8 bits, RGBA, deflate, filter set 0, no interlace
  std::string png = "\x89PNG\r\n\x1a\n";
  append_png_chunk(png, "IHDR", ihdr);
  append_png_chunk(png, "IDAT", z);
  append_png_chunk(png, "IEND", "");
  return png;
}

/// Decodes what png_bytes writes (and only that): checks the signature, every
/// chunk's CRC, IHDR, the stored blocks' LEN/NLEN, the Adler-32 and the filter
/// bytes. Throws CheckError.
Image decode_stored_png(const std::string& png) {
  if (png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) throw CheckError("PNG: bad signature");
  Image img;
  std::string z;
  bool ended = false;
  for (std::size_t at = 8; !ended;) {
    const std::uint32_t n = read_be32(png, at);
    const std::string type = png.substr(at + 4, 4);
    if (at + 12 + n > png.size()) throw CheckError("PNG: chunk " + type + " runs past the end");
    if (crc32(png, at + 4, at + 8 + n) != read_be32(png, at + 8 + n)) throw CheckError("PNG: CRC of " + type);
    const std::string data = png.substr(at + 8, n);
    if (type == "IHDR") {
      img.width = int(read_be32(data, 0));
      img.height = int(read_be32(data, 4));
      if (data.substr(8) != std::string("\x08\x06\x00\x00\x00", 5)) throw CheckError("PNG: not 8-bit RGBA");
    } else if (type == "IDAT") {
      z += data;
    } else if (type == "IEND") {
      ended = true;
      if (at + 12 != png.size()) throw CheckError("PNG: bytes after IEND");
    }
    at += 12 + n;
  }
  if (z.size() < 6 || z[0] != '\x78' || z[1] != '\x01') throw CheckError("PNG: zlib header");
  std::string raw;
  for (std::size_t at = 2;;) {
    const unsigned char head = static_cast<unsigned char>(z.at(at));
    const std::size_t n = static_cast<unsigned char>(z.at(at + 1)) | static_cast<unsigned char>(z.at(at + 2)) << 8;
    const std::size_t nn = static_cast<unsigned char>(z.at(at + 3)) | static_cast<unsigned char>(z.at(at + 4)) << 8;
    if ((head & 6) != 0 || (n ^ nn) != 0xFFFF) throw CheckError("PNG: not a stored deflate block");
    raw.append(z, at + 5, n);
    at += 5 + n;
    if (head & 1) {
      if (at + 4 != z.size() || read_be32(z, at) != adler32(raw)) throw CheckError("PNG: Adler-32");
      break;
    }
  }
  const std::size_t row = 1 + std::size_t(4) * img.width;
  if (raw.size() != row * img.height) throw CheckError("PNG: wrong amount of image data");
  for (int y = 0; y < img.height; ++y) {
    if (raw[row * y] != '\0') throw CheckError("PNG: a row filter is not 0");
    img.rgba.insert(img.rgba.end(), raw.begin() + std::ptrdiff_t(row * y + 1),
                    raw.begin() + std::ptrdiff_t(row * (y + 1)));
  }
  return img;
}

std::string base64(const std::string& bytes) {
  static const char* const k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = 0;
    for (std::size_t j = 0; j < 3; ++j)
      v = (v << 8) | (i + j < bytes.size() ? static_cast<unsigned char>(bytes[i + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j) out.push_back(j <= bytes.size() - i ? k[(v >> (18 - 6 * j)) & 63] : '=');
  }
  return out;
}

std::string unbase64(const std::string& text) {
  std::string out;
  std::uint32_t v = 0;
  int bits = 0;
  for (char c : text) {
    const char* p = std::strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/", c);
    if (c == '=' || c == '\0' || p == nullptr) break;
    v = (v << 6) | std::uint32_t(p - "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/");
    if ((bits += 6) >= 8) out.push_back(static_cast<char>((v >> (bits -= 8)) & 0xFF));
  }
  return out;
}

/// The buffer of a .gltf whose only buffer is a base64 data URI (for checks).
std::string data_uri_buffer(const std::string& gltf) {
  const std::size_t at = gltf.find(";base64,");
  if (at == std::string::npos) throw CheckError("no data URI");
  return unbase64(gltf.substr(at + 8, gltf.find('"', at) - at - 8));
}

/// GLB container: 12-byte header, JSON chunk padded with spaces and BIN
/// chunk padded with zeros, each to a multiple of 4 bytes.
std::string glb_bytes(std::string json, std::string bin) {
  pad_to_4(json, ' ');
  pad_to_4(bin, '\0');
  std::string out = "glTF";
  append_le32(out, 2);
  append_le32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  append_le32(out, static_cast<std::uint32_t>(json.size()));
  out += "JSON";
  out += json;
  append_le32(out, static_cast<std::uint32_t>(bin.size()));
  out += std::string("BIN\0", 4);
  out += bin;
  return out;
}

/// Splits a GLB with a JSON and a BIN chunk, checking magic, version, the
/// header length and both chunk lengths against the bytes present.
std::pair<std::string, std::string> split_glb(const std::string& glb) {
  if (glb.size() < 28 || glb.compare(0, 4, "glTF") != 0 || read_le32(glb, 4) != 2) throw CheckError("GLB: bad header");
  if (read_le32(glb, 8) != glb.size()) throw CheckError("GLB: header length is not the file size");
  const std::size_t json_length = read_le32(glb, 12);
  if (glb.compare(16, 4, "JSON") != 0 || 20 + json_length + 8 > glb.size()) throw CheckError("GLB: JSON chunk");
  const std::size_t bin_at = 20 + json_length, bin_length = read_le32(glb, bin_at);
  if (glb.compare(bin_at + 4, 4, std::string("BIN\0", 4)) != 0 || bin_at + 8 + bin_length != glb.size())
    throw CheckError("GLB: BIN chunk");
  return {glb.substr(20, json_length), glb.substr(bin_at + 8)};
}

/// A structural JSON check, enough to tell the generator's .gltf texts and
/// GLB JSON chunks from json_garbage.gltf: brackets nest and close, strings
/// close and hold no control character, only white space after the end.
bool json_balanced(const std::string& text) {
  std::string open;  // the brackets still open
  bool in_string = false, started = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (in_string) {
      if (c < 0x20) return false;
      if (c == '\\') ++i;
      if (c == '"') in_string = false;
    } else if (started && open.empty() && !std::isspace(c)) {
      return false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      open.push_back(c == '{' ? '}' : ']');
      started = true;
    } else if (c == '}' || c == ']') {
      if (open.empty() || open.back() != char(c)) return false;
      open.pop_back();
    }
  }
  return started && open.empty() && !in_string;
}

// ---------------------------------------------------------------------------
// The textured cap: a spherical cap stored as glTF exporters store surfaces,
// split along a UV seam into two islands.
// ---------------------------------------------------------------------------

constexpr double kCapRadius = 0.8;                 // sphere radius
constexpr double kCapPolar = 60.0 * kDeg;          // polar angle of the rim (diagonal 2.0)
constexpr int kTexSize = 256;                      // texture width and height
constexpr int kIslandW = 74;                       // island width in texels (the height is 2 kIslandW)
constexpr int kIslandPad = 4;                      // texels of dilation around each island
const double kCapRho = std::tan(0.5 * kCapPolar);  // radius of the planar (stereographic) disk

/// Inverse stereographic projection from the south pole, scaled to the
/// sphere: conformal, so the planar triangles and UV islands keep their angles.
V3 cap_point(V2 q) {
  const double r2 = dot(q, q), s = 1.0 / (1.0 + r2);
  return kCapRadius * V3{2.0 * q.x * s, 2.0 * q.y * s, (1.0 - r2) * s};
}

/// Texel coordinates (x right, y down, 0..256) of planar point q in its island.
/// Island 0, the half x <= 0, stands upright on the left; island 1, x >= 0,
/// is turned 90 degrees counter-clockwise and lies on the right. Both keep the
/// orientation (no mirror), with the same scale.
V2 island_texel(int island, V2 q) {
  const double s = kIslandW / kCapRho;
  if (island == 0) return {10.0 + s * (q.x + kCapRho), 54.0 + s * (kCapRho - q.y)};
  return {100.0 + s * (kCapRho - q.y), 91.0 + s * (kCapRho - q.x)};
}

/// The inverse of island_texel.
V2 texel_plane(int island, V2 t) {
  const double s = kIslandW / kCapRho;
  if (island == 0) return {(t.x - 10.0) / s - kCapRho, kCapRho - (t.y - 54.0) / s};
  return {kCapRho - (t.y - 91.0) / s, kCapRho - (t.x - 100.0) / s};
}

/// 0.5 + 0.5 tanh(4 sin(2 pi t)): a square wave of period 1 with soft edges
/// (about 8% of the period wide), so it has a large but finite gradient.
double soft_square(double t) { return 0.5 + 0.5 * std::tanh(4.0 * std::sin(2.0 * kPi * t)); }

/// The texture's colour at surface point p (mesh space, before the node's
/// transform), components in [0, 1]: gradients at three scales.
V3 texture_colour(V3 p) {
  const double red = 0.1 + 0.8 * soft_square(p.x / 0.2);  // stripes across x, period 0.2
  const double green = 0.1 + 0.8 * (0.5 + 0.5 * std::tanh(4.0 * std::sin(2.0 * kPi * p.y / 0.4) *
                                                          std::sin(2.0 * kPi * p.z / 0.4)));  // checker in y, z
  const double rings = std::sin(2.0 * kPi * std::sqrt(p.x * p.x + p.y * p.y) / 0.08);         // fine, period 0.08
  const double blue = 0.5 + 0.3 * std::cos(2.0 * kPi * (p.x + p.y) / 1.6) + 0.15 * rings;
  return {red, green, blue};
}

std::uint8_t unit_byte(double v) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); }

/// The 256 x 256 texture: each texel whose centre maps into an island's half
/// disk gets texture_colour of its surface point; kIslandPad rounds of
/// dilation (mean of the filled 8-neighbours) pad the islands so bilinear
/// filtering at their edges stays on the surface's colours; the rest is grey.
Image make_cap_texture() {
  Image img{kTexSize, kTexSize, std::vector<std::uint8_t>(std::size_t(4) * kTexSize * kTexSize, 0)};
  std::vector<char> filled(std::size_t(kTexSize) * kTexSize, 0);
  for (int y = 0; y < kTexSize; ++y)
    for (int x = 0; x < kTexSize; ++x)
      for (int island = 0; island < 2; ++island) {
        const V2 q = texel_plane(island, {x + 0.5, y + 0.5});
        if (dot(q, q) > kCapRho * kCapRho || (island == 0 ? q.x > 0.0 : q.x < 0.0)) continue;
        const V3 c = texture_colour(cap_point(q));
        const std::size_t k = std::size_t(y) * kTexSize + x;
        img.rgba[4 * k] = unit_byte(c.x), img.rgba[4 * k + 1] = unit_byte(c.y), img.rgba[4 * k + 2] = unit_byte(c.z);
        img.rgba[4 * k + 3] = 255;
        filled[k] = 1;
      }
  for (int round = 0; round < kIslandPad; ++round) {
    const std::vector<char> before = filled;
    const std::vector<std::uint8_t> source = img.rgba;
    for (int y = 0; y < kTexSize; ++y)
      for (int x = 0; x < kTexSize; ++x) {
        const std::size_t k = std::size_t(y) * kTexSize + x;
        if (before[k]) continue;
        int n = 0, sum[3] = {0, 0, 0};
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u < 0 || v < 0 || u >= kTexSize || v >= kTexSize || !before[std::size_t(v) * kTexSize + u]) continue;
            for (int c = 0; c < 3; ++c) sum[c] += source[4 * (std::size_t(v) * kTexSize + u) + c];
            ++n;
          }
        if (n == 0) continue;
        for (int c = 0; c < 3; ++c) img.rgba[4 * k + c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
        img.rgba[4 * k + 3] = 255;
        filled[k] = 1;
      }
  }
  for (std::size_t k = 0; k < filled.size(); ++k)
    if (!filled[k]) img.rgba[4 * k] = img.rgba[4 * k + 1] = img.rgba[4 * k + 2] = 128, img.rgba[4 * k + 3] = 255;
  return img;
}

struct TexturedCap {
  std::vector<std::array<float, 3>> position, normal;  // split vertices: island 0, then island 1
  std::vector<std::array<float, 2>> uv;                // glTF convention: origin top left, v down
  std::vector<std::array<std::uint8_t, 4>> colour;
  std::vector<Tri> tris;
  std::size_t seam_vertices = 0;  // on the seam x = 0, stored once per island
};

/// Two half disks of the planar disk (radius kCapRho), meshed apart with
/// identical samples on the seam x = 0, mapped onto the sphere: the seam
/// positions come out bit-identical in both islands, with different UVs.
TexturedCap make_textured_cap() {
  SplitMix64 rng(0x5445585455524544ull);  // "TEXTURED"
  const double rho = kCapRho, h = 0.028;
  const int n_arc = static_cast<int>(std::ceil(kPi * rho / h)), n_seam = static_cast<int>(std::ceil(2.0 * rho / h));
  auto seam = [&](int k) { return V2{0.0, -rho + 2.0 * rho * k / n_seam}; };  // exact ends (0, -rho), (0, rho)
  auto arc = [&](double from, int k) {
    const double phi = from + kPi * k / n_arc;
    return V2{rho * std::cos(phi), rho * std::sin(phi)};
  };
  TexturedCap cap;
  cap.seam_vertices = std::size_t(n_seam) + 1;
  for (int island = 0; island < 2; ++island) {
    std::vector<V2> outline;  // counter-clockwise: seam end, arc, the other seam end, the seam
    outline.push_back(seam(island == 0 ? n_seam : 0));
    for (int k = 1; k < n_arc; ++k) outline.push_back(arc(island == 0 ? 0.5 * kPi : -0.5 * kPi, k));
    outline.push_back(seam(island == 0 ? 0 : n_seam));
    for (int k = 1; k < n_seam; ++k) outline.push_back(seam(island == 0 ? k : n_seam - k));
    Mesh2 half = mesh_polygon(outline, h, 0.35, 2, rng);
    canonical_face_order(half.tris);
    const int offset = static_cast<int>(cap.position.size());
    for (const V2& q : half.points) {
      const V3 p = cap_point(q), n = (1.0 / kCapRadius) * p;
      const V2 t = island_texel(island, q);
      cap.position.push_back({float(p.x), float(p.y), float(p.z)});
      cap.normal.push_back({float(n.x), float(n.y), float(n.z)});
      cap.uv.push_back({float(t.x / kTexSize), float(t.y / kTexSize)});
      cap.colour.push_back({unit_byte(0.5 + 0.5 * p.x / kCapRadius), unit_byte(0.5 + 0.5 * p.y / kCapRadius),
                            unit_byte(p.z / kCapRadius), 255});
    }
    for (const Tri& t : half.tris) cap.tris.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return cap;
}

/// Welds equal float positions (first occurrence order): `index` maps each
/// stored vertex to its welded one. The result feeds the OBJ analysis.
ObjData weld(const std::vector<std::array<float, 3>>& position, const std::vector<Tri>& tris,
             std::vector<int>* index = nullptr) {
  ObjData d;
  std::map<std::array<float, 3>, int> first;
  std::vector<int> to(position.size());
  for (std::size_t v = 0; v < position.size(); ++v) {
    const auto [it, inserted] = first.emplace(position[v], int(d.points.size()));
    if (inserted) d.points.push_back({position[v][0], position[v][1], position[v][2]});
    to[v] = it->second;
  }
  for (const Tri& t : tris) d.faces.push_back({to[t[0]], to[t[1]], to[t[2]]});
  if (index) *index = to;
  return d;
}

/// The node's transform: a rotation of 60 degrees about the axis (1, 2, 2) / 3
/// (quaternion x, y, z, w = sin 30 (1/3, 2/3, 2/3), cos 30), then a translation.
const double kCapRotation[4] = {0.5 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.86602540378443864676};
const double kCapTranslation[3] = {0.5, -0.25, 2.0};

std::string json_numbers(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? "," : "") + format_number(v[i]);
  return s + "]";
}

/// Where textured_cap.glb keeps what in its binary chunk (one bufferView each).
struct CapLayout {
  std::size_t offset[6] = {}, length[6] = {};  // positions, normals, uvs, colours, indices, PNG
};

std::string cap_glb(const TexturedCap& cap, const std::string& png, CapLayout& layout) {
  std::string bin, views;
  auto view = [&](int k, const std::string& bytes, int target) {
    pad_to_4(bin, '\0');
    layout.offset[k] = bin.size(), layout.length[k] = bytes.size();
    bin += bytes;
    views += std::string(k ? "," : "") + "\n  {\"buffer\":0,\"byteOffset\":" + std::to_string(layout.offset[k]) +
             ",\"byteLength\":" + std::to_string(bytes.size()) +
             (target ? ",\"target\":" + std::to_string(target) : std::string()) + "}";
  };
  std::string p, n, t, c, i;
  std::array<float, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t v = 0; v < cap.position.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      append_f32(p, cap.position[v][k]);
      append_f32(n, cap.normal[v][k]);
      lo[k] = std::min(lo[k], cap.position[v][k]), hi[k] = std::max(hi[k], cap.position[v][k]);
    }
    append_f32(t, cap.uv[v][0]), append_f32(t, cap.uv[v][1]);
    c.append(cap.colour[v].begin(), cap.colour[v].end());
  }
  for (const Tri& f : cap.tris)
    for (int v : f) append_le16(i, static_cast<std::uint16_t>(v));
  view(0, p, 34962), view(1, n, 34962), view(2, t, 34962), view(3, c, 34962), view(4, i, 34963), view(5, png, 0);
  const std::string nv = std::to_string(cap.position.size());
  auto accessor = [&](int k, int type, const std::string& rest) {
    return "\n  {\"bufferView\":" + std::to_string(k) + ",\"componentType\":" + std::to_string(type) + rest + "}";
  };
  const std::string json =
      "{\"asset\":{\"version\":\"2.0\",\"generator\":\"libscm corpus generator\"},\n"
      "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\n"
      "\"nodes\":[{\"name\":\"textured_cap\",\"mesh\":0,\"rotation\":" +
      json_numbers(kCapRotation, 4) + ",\"translation\":" + json_numbers(kCapTranslation, 3) +
      "}],\n"
      "\"meshes\":[{\"name\":\"textured_cap\",\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,"
      "\"TEXCOORD_0\":2,\"COLOR_0\":3},\"indices\":4,\"material\":0,\"mode\":4}]}],\n"
      "\"materials\":[{\"name\":\"cap\",\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0},"
      "\"baseColorFactor\":[1,1,1,1],\"metallicFactor\":0,\"roughnessFactor\":0.8}}],\n"
      "\"textures\":[{\"sampler\":0,\"source\":0}],\n"
      "\"samplers\":[{\"magFilter\":9729,\"minFilter\":9729,\"wrapS\":33071,\"wrapT\":33071}],\n"
      "\"images\":[{\"name\":\"textured_cap\",\"bufferView\":5,\"mimeType\":\"image/png\"}],\n"
      "\"accessors\":[" +
      accessor(0, 5126,
               ",\"count\":" + nv + ",\"type\":\"VEC3\",\"min\":[" + format_float(lo[0]) + "," + format_float(lo[1]) +
                   "," + format_float(lo[2]) + "],\"max\":[" + format_float(hi[0]) + "," + format_float(hi[1]) + "," +
                   format_float(hi[2]) + "]") +
      "," + accessor(1, 5126, ",\"count\":" + nv + ",\"type\":\"VEC3\"") + "," +
      accessor(2, 5126, ",\"count\":" + nv + ",\"type\":\"VEC2\"") + "," +
      accessor(3, 5121, ",\"normalized\":true,\"count\":" + nv + ",\"type\":\"VEC4\"") + "," +
      accessor(4, 5123, ",\"count\":" + std::to_string(3 * cap.tris.size()) + ",\"type\":\"SCALAR\"") +
      "],\n"
      "\"bufferViews\":[" +
      views +
      "],\n"
      "\"buffers\":[{\"byteLength\":" +
      std::to_string((bin.size() + 3) / 4 * 4) + "}]}\n";
  return glb_bytes(json, bin);
}

/// OBJ of the same surface: positions welded (one `v` per 3D point, with its
/// `vn`), texture coordinates split (one `vt` per stored vertex, v flipped:
/// OBJ's origin is bottom left), faces `v/vt/vn`.
std::string cap_obj(const TexturedCap& cap, const std::string& tail) {
  std::vector<int> to;
  const ObjData welded = weld(cap.position, cap.tris, &to);
  std::vector<int> first(welded.points.size(), -1);
  for (std::size_t v = 0; v < to.size(); ++v)
    if (first[to[v]] < 0) first[to[v]] = int(v);
  std::string s =
      "# textured_cap.obj - libscm corpus: the surface of textured_cap.glb (mesh space, without the\n"
      "# node's transform) with its UV seam: positions welded, texture coordinates split.\n# " +
      tail + "\nmtllib textured_cap.mtl\n";
  for (const V3& p : welded.points)
    s += "v " + format_float(float(p.x)) + " " + format_float(float(p.y)) + " " + format_float(float(p.z)) + "\n";
  for (const auto& t : cap.uv) s += "vt " + format_float(t[0]) + " " + format_float(float(1.0 - t[1])) + "\n";
  for (int v : first) {
    const auto& n = cap.normal[v];
    s += "vn " + format_float(n[0]) + " " + format_float(n[1]) + " " + format_float(n[2]) + "\n";
  }
  s += "usemtl cap\n";
  for (const Tri& t : cap.tris) {
    s += "f";
    for (int v : t)
      s += " " + std::to_string(to[v] + 1) + "/" + std::to_string(v + 1) + "/" + std::to_string(to[v] + 1);
    s += "\n";
  }
  return s;
}

// ---------------------------------------------------------------------------
// Hostile glTF inputs: variations of one tiny valid asset (the 2 x 2 square
// grid of nan_vertex.obj: 9 positions, 8 triangles), one defect each.
// ---------------------------------------------------------------------------

struct TinyGltf {
  std::vector<float> position;       // 3 per vertex
  std::vector<std::uint16_t> index;  // empty: not indexed
  int mode = 4;                      // TRIANGLES
  std::uint64_t position_count = 9;  // the accessor's count (may lie)
  std::string uri;                   // empty: the buffer is a base64 data URI (or GLB's BIN chunk)
};

TinyGltf tiny_grid() {
  TinyGltf g;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) g.position.insert(g.position.end(), {0.5f * i, 0.5f * j, 0.0f});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::uint16_t a = static_cast<std::uint16_t>(3 * j + i);
      g.index.insert(g.index.end(),
                     {a, std::uint16_t(a + 1), std::uint16_t(a + 4), a, std::uint16_t(a + 4), std::uint16_t(a + 3)});
    }
  return g;
}

std::string tiny_bin(const TinyGltf& g) {
  std::string bin;
  for (float f : g.position) append_f32(bin, f);
  for (std::uint16_t i : g.index) append_le16(bin, i);
  pad_to_4(bin, '\0');
  return bin;
}

/// The asset's JSON; `glb`: the buffer is the GLB's BIN chunk (no uri).
std::string tiny_json(const TinyGltf& g, bool glb) {
  const std::string bin = tiny_bin(g);
  const std::size_t pos_bytes = 4 * g.position.size(), index_bytes = 2 * g.index.size();
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t k = 0; k < g.position.size(); ++k)
    if (std::isfinite(g.position[k]))
      lo[k % 3] = std::min(lo[k % 3], g.position[k]), hi[k % 3] = std::max(hi[k % 3], g.position[k]);
  std::string s =
      "{\"asset\":{\"version\":\"2.0\",\"generator\":\"libscm corpus generator\"},\n"
      "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\n"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}" +
      std::string(g.index.empty() ? "" : ",\"indices\":1") + ",\"mode\":" + std::to_string(g.mode) + "}]}],\n" +
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(g.position_count) +
      ",\"type\":\"VEC3\",\"min\":[" + format_float(lo[0]) + "," + format_float(lo[1]) + "," + format_float(lo[2]) +
      "],\"max\":[" + format_float(hi[0]) + "," + format_float(hi[1]) + "," + format_float(hi[2]) + "]}" +
      (g.index.empty() ? std::string()
                       : ",\n  {\"bufferView\":1,\"componentType\":5123,\"count\":" + std::to_string(g.index.size()) +
                             ",\"type\":\"SCALAR\"}") +
      "],\n\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" + std::to_string(pos_bytes) +
      ",\"target\":34962}" +
      (g.index.empty() ? std::string()
                       : ",\n  {\"buffer\":0,\"byteOffset\":" + std::to_string(pos_bytes) +
                             ",\"byteLength\":" + std::to_string(index_bytes) + ",\"target\":34963}") +
      "],\n\"buffers\":[{\"byteLength\":" + std::to_string(bin.size());
  if (!glb) s += ",\"uri\":\"" + (g.uri.empty() ? "data:application/octet-stream;base64," + base64(bin) : g.uri) + "\"";
  return s + "}]}\n";
}

/// Random bytes that contain no JSON structural character or quote, so no
/// parser can mistake them for the rest of the document.
std::string junk(std::uint64_t seed, std::size_t n) {
  SplitMix64 rng(seed);
  std::string s;
  while (s.size() < n) {
    const char c = static_cast<char>(rng.next() >> 56);
    if (!std::strchr("{}[]\":,", c)) s.push_back(c);
  }
  return s;
}

/// A plausible Draco header (the "DRACO" magic, version 2.2, a triangular
/// mesh, edgebreaker, no flags) followed by random bytes where the
/// connectivity should be.
std::string draco_header_then_garbage() {
  return std::string("DRACO\x02\x02\x01\x01\x00\x00", 11) + junk(0x445241434F21ull, 117);  // "DRACO!"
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

Row& record(const std::filesystem::path& dir, const std::string& file, const std::string& bytes,
            std::uintmax_t max_bytes = kMaxFileBytes) {
  write_bytes(dir / file, bytes);
  const std::string back = read_file(dir / file);
  Row row;
  row.file = file;
  row.bytes = std::filesystem::file_size(dir / file);
  row.hash = fnv1a64(back);
  expect(back == bytes, file, "read back differs from what was written");
  expect(row.bytes < max_bytes, file, "larger than " + std::to_string(max_bytes / 1024) + " KB");
  if (file.size() > 4 && file.compare(file.size() - 4, 4, ".obj") == 0) {
    row.parsed = true;
    row.a = analyze(parse_obj(back));
  }
  g_rows.push_back(row);
  return g_rows.back();
}

/// The checks every good disk must pass (the OBJ analysis of its welded surface).
void expect_clean_disk(const std::string& name, const Analysis& a) {
  expect(a.referenced == a.points, name, "unreferenced vertices");
  expect(a.non_triangles == 0 && a.bad_indices == 0 && a.nonfinite == 0 && a.degenerate == 0, name,
         "not a clean triangle mesh");
  expect(a.nonmanifold_edges == 0 && a.nonmanifold_vertices == 0 && a.misoriented_edges == 0, name,
         "not an oriented manifold");
  expect(a.components == 1 && a.boundary_loops == 1 && a.chi == 1, name, "not a topological disk");
  expect(a.min_angle > kMinAngleDegrees, name, "smallest angle below 15 degrees");
}

/// textured_cap.glb, .obj, .mtl and .png; each read back and checked.
void write_textured_cap(const std::filesystem::path& dir, const std::string& tail) {
  const TexturedCap cap = make_textured_cap();
  const Image texture = make_cap_texture();
  const std::string png = png_bytes(texture);
  CapLayout layout;
  const std::string glb = cap_glb(cap, png, layout);
  const auto outward = [](V3 p) { return p; };

  // The GLB: containers, counts, the embedded PNG, then the topology of the
  // stored vertices (two disks, one per island) and of the welded ones (one disk).
  Row& row = record(dir, "textured_cap.glb", glb, kMaxTexturedBytes);
  const std::string name = "textured_cap.glb";
  const auto [json, bin] = split_glb(read_file(dir / name));
  expect(json_balanced(json), name, "JSON chunk is not valid JSON");
  const std::size_t nv = cap.position.size(), nt = cap.tris.size();
  expect(nv < 65535, name, "too many vertices for uint16 indices");
  expect(layout.length[0] == 12 * nv && layout.length[2] == 8 * nv && layout.length[3] == 4 * nv &&
             layout.length[4] == 6 * nt && layout.offset[5] + png.size() <= bin.size(),
         name, "bufferView sizes");
  expect(json.find("\"count\":" + std::to_string(nv) + ",") != std::string::npos &&
             json.find("\"count\":" + std::to_string(3 * nt) + ",") != std::string::npos,
         name, "accessor counts");
  const Image back = decode_stored_png(bin.substr(layout.offset[5], layout.length[5]));
  expect(back.width == kTexSize && back.height == kTexSize && back.rgba == texture.rgba, name,
         "embedded PNG does not decode to the texture");
  std::vector<std::array<float, 3>> position(nv);
  std::vector<Tri> tris(nt);
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) position[v][k] = read_f32(bin, layout.offset[0] + 12 * v + 4 * k);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::size_t at = layout.offset[4] + 6 * t + 2 * k;
      tris[t][k] = static_cast<unsigned char>(bin[at]) | static_cast<unsigned char>(bin[at + 1]) << 8;
    }
  expect(position == cap.position && tris == cap.tris, name, "binary chunk does not read back");
  ObjData split;
  for (const auto& p : position) split.points.push_back({p[0], p[1], p[2]});
  for (const Tri& t : tris) split.faces.push_back({t[0], t[1], t[2]});
  const Analysis islands = analyze(split);
  expect(islands.components == 2 && islands.boundary_loops == 2 && islands.chi == 2, name,
         "stored vertices are not two disks (the UV islands)");
  const ObjData welded = weld(position, tris);
  row.parsed = true;
  row.a = analyze(welded);
  row.outward = outward_fraction(welded, outward);
  expect_clean_disk(name, row.a);
  expect(row.outward == 1.0, name, "some faces not oriented outwards");
  expect(nv - welded.points.size() == cap.seam_vertices, name, "the seam is not the only split");
  expect(nt >= 2000 && nt <= 4000, name, "not 2,000 - 4,000 triangles");

  // The OBJ: the same surface, positions welded; its own analysis must agree.
  Row& obj = record(dir, "textured_cap.obj", cap_obj(cap, tail));
  expect_clean_disk("textured_cap.obj", obj.a);
  expect(obj.a.points == row.a.points && obj.a.faces == row.a.faces && obj.a.edges == row.a.edges, "textured_cap.obj",
         "differs from the welded GLB");
  obj.outward = outward_fraction(parse_obj(read_file(dir / "textured_cap.obj")), outward);
  expect(obj.outward == 1.0, "textured_cap.obj", "some faces not oriented outwards");
  record(dir, "textured_cap.mtl",
         "# textured_cap.mtl - libscm corpus: the material of textured_cap.obj\n# " + tail +
             "\nnewmtl cap\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd textured_cap.png\n");
  record(dir, "textured_cap.png", png, kMaxTexturedBytes);
  const Image file_png = decode_stored_png(read_file(dir / "textured_cap.png"));
  expect(file_png.rgba == texture.rgba, "textured_cap.png", "does not decode to the texture");
}

/// The hostile glTF, GLB and Draco inputs, each checked for its one defect.
void write_bad_gltf(const std::filesystem::path& bad_dir) {
  const TinyGltf grid = tiny_grid();
  const std::string valid_json = tiny_json(grid, false), glb_json = tiny_json(grid, true);
  const std::string glb = glb_bytes(glb_json, tiny_bin(grid));
  expect(json_balanced(valid_json) && split_glb(glb).second == tiny_bin(grid), "tiny grid", "base asset invalid");
  const std::size_t bin_at = 20 + (glb_json.size() + 3) / 4 * 4;  // the BIN chunk's header

  auto file = [&](const std::string& name, const std::string& bytes) {
    record(bad_dir, name, bytes);
    return read_file(bad_dir / name);
  };
  auto gltf = [&](const std::string& name, const TinyGltf& g) {
    const std::string text = file(name, tiny_json(g, false));
    expect(json_balanced(text), name, "not valid JSON");
    return text;
  };
  {
    const std::string back = file("truncated.glb", glb.substr(0, bin_at + 8 + tiny_bin(grid).size() / 2));
    expect(back.size() > bin_at + 8 && back.size() < glb.size() && read_le32(back, 8) == glb.size(), "truncated.glb",
           "not cut inside the BIN chunk");
  }
  {
    const std::string back = file("bad_magic.glb", "GLTF" + glb.substr(4));
    expect(back.compare(0, 4, "glTF") != 0 && back.substr(4) == glb.substr(4), "bad_magic.glb", "not only the magic");
  }
  {
    std::string length, lie = glb;
    append_le32(length, static_cast<std::uint32_t>(glb.size() + 4096));
    lie.replace(8, 4, length);
    const std::string back = file("glb_length_lies.glb", lie);
    expect(read_le32(back, 8) > back.size() && back.substr(12) == glb.substr(12), "glb_length_lies.glb",
           "header length is not the only lie");
  }
  {
    const std::string back = file("json_garbage.gltf", valid_json.substr(0, valid_json.size() / 2) +
                                                           junk(0x4A534F4E4A554E4Bull, 48));  // "JSONJUNK"
    expect(!json_balanced(back), "json_garbage.gltf", "parses as JSON");
  }
  {
    TinyGltf g = grid;
    g.uri = "missing_buffer.bin";
    gltf("missing_buffer.gltf", g);
    expect(!std::filesystem::exists(bad_dir / g.uri), "missing_buffer.gltf", "the buffer exists");
  }
  {
    TinyGltf g = grid;
    g.position_count = 12;  // 12 x 12 bytes from a bufferView of 108
    const std::string text = gltf("accessor_out_of_range.gltf", g);
    expect(data_uri_buffer(text) == tiny_bin(grid) && 12 * g.position_count > 4 * g.position.size(),
           "accessor_out_of_range.gltf", "accessor within its bufferView");
  }
  {
    TinyGltf g = grid;
    g.position_count = 2000000000;
    const std::string text = gltf("huge_count.gltf", g);
    expect(text.find("\"count\":2000000000,") != std::string::npos && data_uri_buffer(text).size() < 1024,
           "huge_count.gltf", "no huge count on a small buffer");
  }
  {
    TinyGltf g = grid;
    g.index.back() = 12;  // 9 vertices
    const std::string text = gltf("index_out_of_range.gltf", g);
    const std::string bin = data_uri_buffer(text);
    expect(static_cast<unsigned char>(bin[4 * 27 + 2 * 23]) == 12, "index_out_of_range.gltf", "no index 12");
  }
  {
    TinyGltf g = grid;
    g.position[3 * 4 + 1] = std::numeric_limits<float>::quiet_NaN();
    const std::string text = gltf("nan_position.gltf", g);
    expect(std::isnan(read_f32(data_uri_buffer(text), 4 * (3 * 4 + 1))), "nan_position.gltf", "no NaN");
  }
  {
    TinyGltf g = grid;
    g.mode = 1;  // LINES: the 12 edges of the four squares
    g.index.clear();
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i < 2; ++i)
        g.index.insert(g.index.end(), {std::uint16_t(3 * j + i), std::uint16_t(3 * j + i + 1), std::uint16_t(3 * i + j),
                                       std::uint16_t(3 * i + j + 3)});
    const std::string text = gltf("lines.gltf", g);
    expect(text.find("\"mode\":1}") != std::string::npos && data_uri_buffer(text) == tiny_bin(g), "lines.gltf",
           "not a LINES primitive");
  }
  {
    TinyGltf g = grid;
    g.mode = 0;
    g.index.clear();
    const std::string text = gltf("points.gltf", g);
    expect(text.find("\"mode\":0}") != std::string::npos && data_uri_buffer(text) == tiny_bin(g), "points.gltf",
           "not a POINTS primitive");
  }
  {
    std::string bytes = junk(0x4E4F5444524143ull, 128);  // "NOTDRAC"
    if (bytes[0] == 'D') bytes[0] = 'd';
    const std::string back = file("not_draco.drc", bytes);
    expect(back.compare(0, 5, "DRACO") != 0, "not_draco.drc", "starts like Draco");
  }
  {
    const std::string back = file("garbage_after_header.drc", draco_header_then_garbage());
    expect(back.compare(0, 5, "DRACO") == 0 && back.size() == 128, "garbage_after_header.drc", "no Draco header");
  }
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
  expect_clean_disk(g.name, a);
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
  write_textured_cap(dir, tail);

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
  write_bad_gltf(bad_dir);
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
