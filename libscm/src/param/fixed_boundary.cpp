#include "scm/param/fixed_boundary.h"

#include "scm/core/error.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>

namespace scm {

namespace {

double angle_at(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 u = a - p, v = b - p;
  return std::atan2(cross(u, v).norm(), dot(u, v));
}

}  // namespace

std::vector<Vec2> fixed_boundary_embedding(const TriangleMesh& disk, EmbeddingWeights weights) {
  const int n = static_cast<int>(disk.points.size());
  const std::vector<int> loop = boundary_loop(disk);
  std::vector<Vec2> uv(n, Vec2(0, 0));

  // Boundary on the unit circle by 3D arc length (paper Sec. 4 / Floater).
  std::vector<double> s(loop.size() + 1, 0.0);
  for (std::size_t i = 0; i < loop.size(); ++i)
    s[i + 1] = s[i] + (disk.points[loop[(i + 1) % loop.size()]] - disk.points[loop[i]]).norm();
  std::vector<int> unknown(n, -1);  // interior vertex -> row
  std::vector<char> on_boundary(n, 0);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double a = 2.0 * M_PI * s[i] / s.back();
    uv[loop[i]] = Vec2(std::cos(a), std::sin(a));
    on_boundary[loop[i]] = 1;
  }
  int rows = 0;
  for (int v = 0; v < n; ++v)
    if (!on_boundary[v]) unknown[v] = rows++;
  if (rows == 0) return uv;

  // w(i, j) accumulated per triangle corner; row i: sum_j w_ij (u_i - u_j) = 0.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(disk.triangles.size() * 12);
  Eigen::VectorXd bx = Eigen::VectorXd::Zero(rows), by = Eigen::VectorXd::Zero(rows);
  auto add = [&](int i, int j, double w) {
    const int r = unknown[i];
    if (r < 0) return;
    triplets.emplace_back(r, r, w);
    if (unknown[j] >= 0) triplets.emplace_back(r, unknown[j], -w);
    else {
      bx[r] += w * uv[j][0];
      by[r] += w * uv[j][1];
    }
  };
  for (const Triangle& t : disk.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3], l = t[(k + 2) % 3];
      const Vec3 &pi = disk.points[i], &pj = disk.points[j], &pl = disk.points[l];
      switch (weights) {
        case EmbeddingWeights::Uniform:
          // Every edge at an interior vertex is interior: two halves make 1.
          add(i, j, 0.5);
          add(j, i, 0.5);
          break;
        case EmbeddingWeights::Cotangent: {
          // The angle at i is opposite edge (j, l).
          const double a = angle_at(pi, pj, pl);
          const double w = 0.5 / std::tan(a);
          add(j, l, w);
          add(l, j, w);
          break;
        }
        case EmbeddingWeights::MeanValue: {
          // Floater 2003: w_ij = (tan(d_ij/2) + tan(g_ij/2)) / |p_j - p_i|,
          // d, g the angles at i of the two triangles sharing edge ij.
          const double a = angle_at(pi, pj, pl);
          const double half_tan = std::tan(0.5 * a);
          add(i, j, half_tan / (pj - pi).norm());
          add(i, l, half_tan / (pl - pi).norm());
          break;
        }
      }
    }
  }
  Eigen::SparseMatrix<double> A(rows, rows);
  A.setFromTriplets(triplets.begin(), triplets.end());
  A.makeCompressed();
  Eigen::VectorXd x, y;
  bool solved = false;
  if (weights != EmbeddingWeights::MeanValue) {
    // Symmetric; positive definite for uniform weights and for cotangent
    // weights on reasonable meshes. LDLT is several times faster than LU.
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() == Eigen::Success) {
      x = ldlt.solve(bx);
      y = ldlt.solve(by);
      solved = ldlt.info() == Eigen::Success;
    }
  }
  if (!solved) {
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.analyzePattern(A);
    lu.factorize(A);
    if (lu.info() != Eigen::Success)
      throw Error(ErrorCode::NumericalFailure,
                  "the sparse solve of the initial embedding failed: " + lu.lastErrorMessage());
    x = lu.solve(bx);
    y = lu.solve(by);
  }
  for (int v = 0; v < n; ++v)
    if (unknown[v] >= 0) {
      uv[v] = Vec2(x[unknown[v]], y[unknown[v]]);
      if (!std::isfinite(uv[v][0]) || !std::isfinite(uv[v][1]))
        throw Error(ErrorCode::NumericalFailure, "the initial embedding has non-finite positions");
    }
  return uv;
}

}  // namespace scm
