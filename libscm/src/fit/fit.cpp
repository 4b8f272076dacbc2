#include "scm/fit/fit.h"

#include "scm/core/error.h"
#include "scm/core/geometry.h"
#include "scm/metrics/distance.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace scm {

namespace {

Vec3 normal_of(const std::vector<Vec3>& x, const Triangle& t) { return cross(x[t[1]] - x[t[0]], x[t[2]] - x[t[0]]); }

double area_of(const std::vector<Vec3>& x, const Triangle& t) { return 0.5 * normal_of(x, t).norm(); }

// Barycentric weights of p (a point of triangle t, or near it) in t: the
// least-squares solution in the triangle's plane, clamped to the triangle.
// A degenerate triangle gives its nearest corner.
std::array<double, 3> barycentric(const std::vector<Vec3>& x, const Triangle& t, const Vec3& p) {
  const Vec3 e0 = x[t[1]] - x[t[0]], e1 = x[t[2]] - x[t[0]], d = p - x[t[0]];
  const double a = dot(e0, e0), b = dot(e0, e1), c = dot(e1, e1);
  const double det = a * c - b * b;
  if (!(det > 1e-14 * a * c)) {
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if ((x[t[k]] - p).sqrnorm() < (x[t[best]] - p).sqrnorm()) best = k;
    std::array<double, 3> w{0.0, 0.0, 0.0};
    w[best] = 1.0;
    return w;
  }
  const double r0 = dot(d, e0), r1 = dot(d, e1);
  double w1 = std::clamp((c * r0 - b * r1) / det, 0.0, 1.0);
  double w2 = std::clamp((a * r1 - b * r0) / det, 0.0, 1.0);
  if (w1 + w2 > 1.0) {
    const double s = w1 + w2;
    w1 /= s, w2 /= s;
  }
  return {1.0 - w1 - w2, w1, w2};
}

// Where the mesh samples sit in each of its triangles: the centroid, the
// edge midpoints and a point towards each corner (a seven-point pattern that
// sees a triangle's bulge and its corners alike).
constexpr std::array<std::array<double, 3>, 7> kMeshSamplePattern{{{1.0 / 3, 1.0 / 3, 1.0 / 3},
                                                                   {0.5, 0.5, 0.0},
                                                                   {0.0, 0.5, 0.5},
                                                                   {0.5, 0.0, 0.5},
                                                                   {2.0 / 3, 1.0 / 6, 1.0 / 6},
                                                                   {1.0 / 6, 2.0 / 3, 1.0 / 6},
                                                                   {1.0 / 6, 1.0 / 6, 2.0 / 3}}};

// One term w |sum_k b_k x_{t_k} - target|^2 of the energy.
struct Term {
  Triangle t;
  std::array<double, 3> b;
  Vec3 target;
  double w;
  double d = 0.0;  // the distance at the correspondence
};

void check_finite(const TriangleMesh& m, const char* what) {
  for (std::size_t v = 0; v < m.points.size(); ++v)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(m.points[v][c]))
        throw Error(ErrorCode::InvalidGeometry,
                    std::string(what) + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
}

}  // namespace

TriangleMesh fit_to_surface(const TriangleMesh& mesh, const TriangleMesh& surface, const FitOptions& options,
                            FitStats* stats) {
  if (mesh.triangles.empty() || surface.triangles.empty())
    throw Error(ErrorCode::InvalidArgument, "fitting needs a mesh and a surface with triangles");
  if (options.iterations < 0 || options.iterations > 100 || !(options.smoothness >= 0.0 && options.smoothness <= 1e6) ||
      !(options.far_weight >= 0.0 && options.far_weight <= 4.0) || options.input_samples > 100000000)
    throw Error(ErrorCode::InvalidArgument,
                "fit options out of range: iterations 0-100, smoothness in [0, 1e6], far weight in [0, 4], at most "
                "10^8 samples");
  check_finite(mesh, "the mesh to fit");
  check_finite(surface, "the surface to fit to");
  const std::size_t n = mesh.points.size();
  const std::vector<Vec3>& x0 = mesh.points;

  // The input side: area-uniform samples, fixed for all rounds.
  const std::size_t n_samples = options.input_samples > 0
                                    ? options.input_samples
                                    : std::clamp<std::size_t>(8 * mesh.triangles.size(), 20000, 1000000);
  std::vector<Vec3> input_points;
  for (const SurfaceSample& s : sample_surface_locations(surface, n_samples, options.seed))
    input_points.push_back(surface_sample_point(surface, s));
  double surface_area = 0.0;
  for (const Triangle& t : surface.triangles) surface_area += area_of(surface.points, t);
  const double w_input = surface_area / static_cast<double>(std::max<std::size_t>(input_points.size(), 1));
  const TriangleDistanceIndex surface_index(surface);

  // The reference normals that no triangle may turn against, and the edges.
  std::vector<Vec3> n0(mesh.triangles.size());
  double mesh_area = 0.0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    n0[f] = normal_of(x0, mesh.triangles[f]);
    mesh_area += 0.5 * n0[f].norm();
  }
  // Every edge once, inner and boundary alike.
  std::vector<std::uint64_t> keys;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) keys.push_back(undirected_edge_key(t[k], t[(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::array<int, 2>> edges;
  for (std::uint64_t e : keys) edges.push_back({static_cast<int>(e >> 32), static_cast<int>(e & 0xffffffffu)});
  const double w_edge = options.smoothness * mesh_area / static_cast<double>(std::max<std::size_t>(edges.size(), 1));
  // A vertex no sample reaches stays put: a small pull towards x0.
  const double w_anchor = 1e-6 * mesh_area / static_cast<double>(n);

  std::vector<Vec3> x = x0;
  std::vector<char> held(n, 0);
  // A triangle turned against its interpolating normal (one that was
  // degenerate to begin with has none to turn against).
  auto turned = [&](std::size_t f) {
    return n0[f].sqrnorm() > 0.0 && !(dot(normal_of(x, mesh.triangles[f]), n0[f]) > 0.0);
  };
  FitStats st;
  std::vector<Term> terms;
  for (int round = 0; round <= options.iterations; ++round) {
    // The last round only measures, for the stats.
    if (round == options.iterations && !stats) break;
    // Correspondences at the current positions, both ways.
    terms.clear();
    TriangleMesh current{x, mesh.triangles};
    const TriangleDistanceIndex mesh_index(current);
    double energy = 0.0, weight = 0.0;
    auto add_input_point = [&](const Vec3& p, double w) {
      int f = -1;
      Vec3 q;
      const double d = mesh_index.distance(p, &f, &q);
      if (f < 0) return;
      terms.push_back({mesh.triangles[f], barycentric(x, mesh.triangles[f], q), p, w, d});
      energy += w * d * d, weight += w;
    };
    for (const Vec3& p : input_points) add_input_point(p, w_input);
    for (const Triangle& t : mesh.triangles) {
      const double w = area_of(x, t) / static_cast<double>(kMeshSamplePattern.size());
      if (!(w > 0.0)) continue;
      for (const std::array<double, 3>& b : kMeshSamplePattern) {
        const Vec3 q = b[0] * x[t[0]] + b[1] * x[t[1]] + b[2] * x[t[2]];
        Vec3 c;
        const double d = surface_index.distance(q, nullptr, &c);
        terms.push_back({t, b, c, w, d});
        energy += w * d * d, weight += w;
      }
    }
    const double rms = weight > 0.0 ? std::sqrt(energy / weight) : 0.0;
    if (round == 0) st.rms_before = rms;
    st.rms_after = rms;
    if (round == options.iterations) break;  // the last round only measures
    // Leaning on the far points (FitOptions::far_weight); a term at 0 keeps
    // a twentieth of the RMS as its distance, so that it still counts.
    if (options.far_weight > 0.0 && rms > 0.0)
      for (Term& term : terms) term.w *= std::pow(std::max(term.d / rms, 0.05), options.far_weight);

    // The normal equations: one matrix, three right-hand sides.
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(9 * terms.size() + 4 * edges.size() + n);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), 3);
    for (const Term& term : terms)
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) entries.emplace_back(term.t[i], term.t[j], term.w * term.b[i] * term.b[j]);
        for (int c = 0; c < 3; ++c) rhs(term.t[i], c) += term.w * term.b[i] * term.target[c];
      }
    for (const auto& [a, b] : edges) {
      entries.emplace_back(a, a, w_edge), entries.emplace_back(b, b, w_edge);
      entries.emplace_back(a, b, -w_edge), entries.emplace_back(b, a, -w_edge);
      const Vec3 d = x0[a] - x0[b];
      for (int c = 0; c < 3; ++c) rhs(a, c) += w_edge * d[c], rhs(b, c) -= w_edge * d[c];
    }
    for (std::size_t v = 0; v < n; ++v) {
      entries.emplace_back(static_cast<int>(v), static_cast<int>(v), w_anchor);
      for (int c = 0; c < 3; ++c) rhs(static_cast<Eigen::Index>(v), c) += w_anchor * x0[v][c];
    }
    Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    A.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success)
      throw Error(ErrorCode::NumericalFailure, "fitting: the normal equations are singular");
    const Eigen::MatrixXd solution = solver.solve(rhs);
    if (solver.info() != Eigen::Success) throw Error(ErrorCode::NumericalFailure, "fitting: the solve failed");

    // Step to the solution, each vertex as far as no triangle turns over.
    std::vector<Vec3> target(n);
    for (std::size_t v = 0; v < n; ++v) {
      target[v] = Vec3(solution(v, 0), solution(v, 1), solution(v, 2));
      if (!std::isfinite(target[v][0]) || !std::isfinite(target[v][1]) || !std::isfinite(target[v][2]))
        target[v] = x[v];
    }
    const std::vector<Vec3> from = x;
    std::vector<double> step(n, 1.0);
    x = target;
    // Halve the step of the vertices of turned triangles a few times, then
    // send what still turns back where it came from (a position without
    // turned triangles: the previous round's).
    for (int pass = 0;; ++pass) {
      bool any = false;
      for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        const Triangle& t = mesh.triangles[f];
        if (!turned(f)) continue;
        any = true;
        for (int v : t) {
          step[v] = pass >= 8 ? 0.0 : 0.5 * step[v];
          x[v] = from[v] + step[v] * (target[v] - from[v]);
          held[v] = 1;
        }
      }
      if (!any) break;
    }
    st.iterations = round + 1;
  }
  st.held_back_vertices = static_cast<std::size_t>(std::count(held.begin(), held.end(), 1));
  if (stats) *stats = st;
  return TriangleMesh{x, mesh.triangles};
}

}  // namespace scm
