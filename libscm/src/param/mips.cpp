#include "scm/param/mips.h"
#include "scm/core/geometry.h"

#include "scm/core/error.h"
#include "scm/param/fixed_boundary.h"
#include "topology/adjacency.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_map>

namespace scm {

namespace {

/// Cotangents of the three 3D angles of every triangle: the constants of eq. (1).
std::vector<std::array<double, 3>> triangle_cotangents(const TriangleMesh& disk) {
  std::vector<std::array<double, 3>> cot(disk.triangles.size());
  for (std::size_t t = 0; t < disk.triangles.size(); ++t) {
    const Triangle& tri = disk.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = disk.points[tri[k]];
      const Vec3 u = disk.points[tri[(k + 1) % 3]] - p, v = disk.points[tri[(k + 2) % 3]] - p;
      cot[t][k] = dot(u, v) / cross(u, v).norm();
    }
  }
  return cot;
}

/// Eq. (1) for one triangle; +inf when the parameter triangle is not positive.
double triangle_energy(const std::array<double, 3>& c, const Vec2& p0, const Vec2& p1, const Vec2& p2) {
  const double area2 = cross2(p1 - p0, p2 - p0);
  if (!(area2 > 0.0)) return std::numeric_limits<double>::infinity();
  return (c[0] * (p2 - p1).sqrnorm() + c[1] * (p2 - p0).sqrnorm() + c[2] * (p1 - p0).sqrnorm()) / area2;
}

/// One incident triangle of the free vertex p, seen from p: (p, a, b) is
/// counter-clockwise, cp/ca/cb the 3D cotangents at p, a, b.
struct Wedge {
  int a, b;
  double cp, ca, cb;
};

/// The local problem of one vertex: its wedges, evaluated at a trial position.
class LocalEnergy {
 public:
  LocalEnergy(const Wedge* w, int n, const std::vector<Vec2>& uv) : w_(w), n_(n), uv_(uv) {}

  double value(const Vec2& p) const {
    double e = 0.0;
    for (int i = 0; i < n_; ++i) {
      const Vec2 &a = uv_[w_[i].a], &b = uv_[w_[i].b];
      const double D = cross2(a - p, b - p);
      if (!(D > 0.0)) return std::numeric_limits<double>::infinity();
      e += (w_[i].cp * (b - a).sqrnorm() + w_[i].ca * (b - p).sqrnorm() + w_[i].cb * (a - p).sqrnorm()) / D;
    }
    return e;
  }

  /// Energy, gradient and Hessian of E(p) = sum N(p)/D(p); N is quadratic and
  /// D = 2 area affine in p, so everything is closed form.
  double derivatives(const Vec2& p, Vec2& g, double H[3]) const {
    double e = 0.0;
    g = Vec2(0, 0);
    H[0] = H[1] = H[2] = 0.0;  // xx, xy, yy
    for (int i = 0; i < n_; ++i) {
      const Wedge& w = w_[i];
      const Vec2 &a = uv_[w.a], &b = uv_[w.b];
      const double D = cross2(a - p, b - p);
      const double N = w.cp * (b - a).sqrnorm() + w.ca * (b - p).sqrnorm() + w.cb * (a - p).sqrnorm();
      const Vec2 gN = (p - b) * (2.0 * w.ca) + (p - a) * (2.0 * w.cb);
      const double hN = 2.0 * (w.ca + w.cb);
      const Vec2 gD(a[1] - b[1], b[0] - a[0]);
      const double inv = 1.0 / D, inv2 = inv * inv, inv3 = inv2 * inv;
      e += N * inv;
      g += gN * inv - gD * (N * inv2);
      // H = hN/D I - (gN gD^T + gD gN^T)/D^2 + 2 N gD gD^T / D^3
      H[0] += hN * inv - 2.0 * gN[0] * gD[0] * inv2 + 2.0 * N * gD[0] * gD[0] * inv3;
      H[1] += -(gN[0] * gD[1] + gD[0] * gN[1]) * inv2 + 2.0 * N * gD[0] * gD[1] * inv3;
      H[2] += hN * inv - 2.0 * gN[1] * gD[1] * inv2 + 2.0 * N * gD[1] * gD[1] * inv3;
    }
    return e;
  }

  /// Largest step t along d that keeps every incident area positive.
  double max_step(const Vec2& p, const Vec2& d) const {
    double t = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n_; ++i) {
      const Vec2 &a = uv_[w_[i].a], &b = uv_[w_[i].b];
      const double D = cross2(a - p, b - p);
      const double dD = (a[1] - b[1]) * d[0] + (b[0] - a[0]) * d[1];
      if (dD < 0.0) t = std::min(t, -D / dD);
    }
    return t;
  }

 private:
  const Wedge* w_;
  int n_;
  const std::vector<Vec2>& uv_;
};

/// One damped Newton step on vertex v; returns the energy decrease (>= 0).
double newton_step(Vec2& p, const LocalEnergy& local) {
  Vec2 g;
  double H[3];
  const double e0 = local.derivatives(p, g, H);
  if (!std::isfinite(e0)) return 0.0;
  const double gnorm2 = g.sqrnorm();
  if (gnorm2 == 0.0) return 0.0;
  Vec2 d;
  const double det = H[0] * H[2] - H[1] * H[1];
  if (det > 0.0 && H[0] > 0.0) {
    d = Vec2(-(H[2] * g[0] - H[1] * g[1]) / det, -(-H[1] * g[0] + H[0] * g[1]) / det);
  } else {
    // Not locally convex here (round-off on nearly flat energies): steepest
    // descent, scaled like a Newton step on the diagonal.
    const double scale = std::max(std::abs(H[0]) + std::abs(H[2]), 1e-300);
    d = g * (-2.0 / scale);
  }
  const double slope = dot(g, d);
  if (!(slope < 0.0)) return 0.0;
  // Stay strictly inside the region where all incident triangles are
  // positive: the energy is infinite on its border.
  double t = std::min(1.0, 0.9 * local.max_step(p, d));
  for (int i = 0; i < 40; ++i, t *= 0.5) {
    const Vec2 q = p + d * t;
    const double e = local.value(q);
    if (e <= e0 + 1e-4 * t * slope) {  // Armijo; value() is +inf for any flip
      p = q;
      return e0 - e;
    }
  }
  return 0.0;
}

}  // namespace

double mips_mean_energy(const TriangleMesh& disk, const std::vector<Vec2>& uv) {
  if (disk.triangles.empty()) return 0.0;
  const auto cot = triangle_cotangents(disk);
  double sum = 0.0;
  for (std::size_t t = 0; t < disk.triangles.size(); ++t) {
    const Triangle& tri = disk.triangles[t];
    sum += triangle_energy(cot[t], uv[tri[0]], uv[tri[1]], uv[tri[2]]);
  }
  return sum / static_cast<double>(disk.triangles.size());
}

std::size_t count_flipped_triangles(const TriangleMesh& disk, const std::vector<Vec2>& uv) {
  std::size_t n = 0;
  for (const Triangle& t : disk.triangles)
    if (!(cross2(uv[t[1]] - uv[t[0]], uv[t[2]] - uv[t[0]]) > 0.0)) ++n;
  return n;
}

std::size_t count_boundary_crossings(const TriangleMesh& disk, const std::vector<Vec2>& uv) {
  const std::vector<int> loop = boundary_loop(disk);
  const std::size_t n = loop.size();
  struct Segment {
    double xmin, xmax;
    std::size_t i;
  };
  std::vector<Segment> segs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = uv[loop[i]], &b = uv[loop[(i + 1) % n]];
    segs[i] = {std::min(a[0], b[0]), std::max(a[0], b[0]), i};
  }
  std::sort(segs.begin(), segs.end(), [](const Segment& x, const Segment& y) { return x.xmin < y.xmin; });
  auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) { return cross2(b - a, c - a); };
  std::size_t crossings = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = segs[s].i;
    const Vec2 &a = uv[loop[i]], &b = uv[loop[(i + 1) % n]];
    for (std::size_t r = s + 1; r < n && segs[r].xmin <= segs[s].xmax; ++r) {
      const std::size_t j = segs[r].i;
      if (j == (i + 1) % n || i == (j + 1) % n || i == j) continue;  // neighbours share a vertex
      const Vec2 &c = uv[loop[j]], &d = uv[loop[(j + 1) % n]];
      const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
      if (((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) ++crossings;
    }
  }
  return crossings;
}

MipsResult mips_optimize(const TriangleMesh& disk, std::vector<Vec2>& uv, const MipsOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  if (!(options.relative_tolerance >= 0.0) || options.max_sweeps < 0 || options.newton_steps < 1 ||
      !(options.time_limit_seconds >= 0.0))
    throw Error(ErrorCode::InvalidArgument,
                "MIPS options: relative_tolerance >= 0, max_sweeps >= 0, newton_steps >= 1 and time_limit_seconds >= 0 "
                "are required");
  const std::size_t nv = disk.points.size(), nt = disk.triangles.size();
  if (uv.size() != nv) throw Error(ErrorCode::InvalidArgument, "MIPS: one parameter position per vertex is required");
  const std::size_t flipped = count_flipped_triangles(disk, uv);
  if (flipped > 0)
    throw Error(ErrorCode::NumericalFailure, "MIPS needs a valid start: " + std::to_string(flipped) +
                                                 " triangle(s) of the initial embedding are flipped or degenerate");
  const auto cot = triangle_cotangents(disk);

  // Wedges of every vertex, in the order of its triangles (vertex_triangles:
  // ascending triangle index); the start check above rules out a triangle
  // naming a vertex twice, so each has one corner at v.
  const Csr star = vertex_triangles(nv, disk.triangles);
  const std::vector<int>& offset = star.offset;
  std::vector<Wedge> wedges;
  wedges.reserve(star.items.size());
  for (std::size_t v = 0; v < nv; ++v)
    for (const int* f = star.row_begin(v); f != star.row_end(v); ++f) {
      const int t = *f;
      const Triangle& tri = disk.triangles[t];
      const int k = tri[0] == static_cast<int>(v) ? 0 : tri[1] == static_cast<int>(v) ? 1 : 2;
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      wedges.push_back(Wedge{tri[k1], tri[k2], cot[t][k], cot[t][k1], cot[t][k2]});
    }
  std::vector<char> movable(nv, 1);
  if (!options.free_boundary)
    for (int v : boundary_loop(disk)) movable[v] = 0;

  // The paper picks vertices at random; a fixed random permutation visits
  // each once per sweep and keeps runs reproducible.
  std::vector<int> order;
  order.reserve(nv);
  for (std::size_t v = 0; v < nv; ++v)
    if (movable[v] && offset[v + 1] > offset[v]) order.push_back(static_cast<int>(v));
  std::mt19937_64 rng(options.seed);
  std::shuffle(order.begin(), order.end(), rng);

  MipsResult result;
  double total = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    const Triangle& tri = disk.triangles[t];
    total += triangle_energy(cot[t], uv[tri[0]], uv[tri[1]], uv[tri[2]]);
  }
  result.initial_mean_energy = nt ? total / nt : 0.0;
  // Each wedge energy is counted by all three corners of its triangle, so
  // the sum over local decreases is the exact change of the total.
  for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
    double decrease = 0.0;
    for (int v : order) {
      const LocalEnergy local(&wedges[offset[v]], offset[v + 1] - offset[v], uv);
      for (int s = 0; s < options.newton_steps; ++s) {
        const double d = newton_step(uv[v], local);
        decrease += d;
        if (d == 0.0) break;
      }
    }
    total -= decrease;
    result.sweeps = sweep + 1;
    if (sweep % 64 == 63) {
      // Re-sum now and then so round-off in the running total cannot stall
      // the stopping test.
      total = 0.0;
      for (std::size_t t = 0; t < nt; ++t) {
        const Triangle& tri = disk.triangles[t];
        total += triangle_energy(cot[t], uv[tri[0]], uv[tri[1]], uv[tri[2]]);
      }
    }
    if (options.progress && sweep % 16 == 0)
      options.progress("MIPS sweeps", static_cast<double>(sweep) / options.max_sweeps);
    if (decrease <= options.relative_tolerance * total) {
      result.converged = true;
      break;
    }
    if (options.time_limit_seconds > 0.0 &&
        std::chrono::duration<double>(Clock::now() - start).count() > options.time_limit_seconds)
      break;
  }
  result.mean_energy = mips_mean_energy(disk, uv);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace scm
