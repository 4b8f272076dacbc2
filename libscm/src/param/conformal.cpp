#include "scm/param/conformal.h"

#include "scm/core/geometry.h"
#include "scm/topology/boundary.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <array>
#include <cmath>

namespace scm {

std::vector<Vec2> least_squares_conformal_map(const TriangleMesh& disk) {
  const int n = static_cast<int>(disk.points.size());
  const std::vector<int> loop = boundary_loop(disk);
  if (loop.size() < 2) return {};

  // Pins: the loop's first vertex and the boundary vertex farthest from it,
  // on the x axis at their 3D distance (the map is then in 3D units).
  const int pin0 = loop.front();
  int pin1 = loop[1];
  for (int v : loop)
    if ((disk.points[v] - disk.points[pin0]).sqrnorm() > (disk.points[pin1] - disk.points[pin0]).sqrnorm()) pin1 = v;
  std::vector<Vec2> uv(n, Vec2(0, 0));
  uv[pin1] = Vec2((disk.points[pin1] - disk.points[pin0]).norm(), 0.0);

  // Unknowns u then v of every referenced, unpinned vertex.
  std::vector<int> column(n, -1);
  std::vector<char> used(n, 0);
  for (const Triangle& t : disk.triangles)
    for (int v : t) used[v] = 1;
  int free = 0;
  for (int v = 0; v < n; ++v)
    if (used[v] && v != pin0 && v != pin1) column[v] = free++;
  if (free == 0) return uv;

  // Per triangle, in a local orthonormal frame with counter-clockwise
  // corners z_k: sum_k W_k U_k = 0 with W_k = z_{k+2} - z_{k+1} is the
  // Cauchy-Riemann condition on the linear map U = u + iv; its real and
  // imaginary parts are two rows, weighted by 1 / sqrt(2 area).
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(disk.triangles.size() * 12);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * static_cast<Eigen::Index>(disk.triangles.size()));
  int row = 0;
  for (const Triangle& t : disk.triangles) {
    const Vec3 &p0 = disk.points[t[0]], &p1 = disk.points[t[1]], &p2 = disk.points[t[2]];
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    const Vec3 normal = cross(e1, e2);
    const double area2 = normal.norm();
    const double len1 = e1.norm();
    if (!(area2 > 0.0) || !(len1 > 0.0)) {
      row += 2;
      continue;
    }
    const Vec3 ex = e1 / len1, ey = cross(normal / area2, ex);
    const std::array<Vec2, 3> z = {Vec2(0, 0), Vec2(len1, 0), Vec2(dot(e2, ex), dot(e2, ey))};
    const double weight = 1.0 / std::sqrt(area2);
    for (int k = 0; k < 3; ++k) {
      const Vec2 w = (z[(k + 2) % 3] - z[(k + 1) % 3]) * weight;  // W_k = a + ib
      const int v = t[k];
      // Re: a u - b v;  Im: b u + a v.
      if (column[v] >= 0) {
        triplets.emplace_back(row, column[v], w[0]);
        triplets.emplace_back(row, free + column[v], -w[1]);
        triplets.emplace_back(row + 1, column[v], w[1]);
        triplets.emplace_back(row + 1, free + column[v], w[0]);
      } else {
        rhs[row] -= w[0] * uv[v][0] - w[1] * uv[v][1];
        rhs[row + 1] -= w[1] * uv[v][0] + w[0] * uv[v][1];
      }
    }
    row += 2;
  }
  Eigen::SparseMatrix<double> A(row, 2 * free);
  A.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SparseMatrix<double> normal_matrix = A.transpose() * A;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal_matrix);
  if (solver.info() != Eigen::Success) return {};
  const Eigen::VectorXd x = solver.solve(A.transpose() * rhs);
  if (solver.info() != Eigen::Success) return {};
  for (int v = 0; v < n; ++v)
    if (column[v] >= 0) {
      uv[v] = Vec2(x[column[v]], x[free + column[v]]);
      if (!std::isfinite(uv[v][0]) || !std::isfinite(uv[v][1])) return {};
    }
  return uv;
}

}  // namespace scm
