// Prediction of new vertices and coefficient frames of the .scm file.
#include "scm/format/prediction.h"

#include <cmath>

namespace scm {

Vec3 predict_new_vertex(const std::vector<Vec3>& p, const std::array<int, 2>& parent_edge,
                        const std::array<int, 6>& stencil, ScmPredictor predictor) {
  const Vec3& a = p[parent_edge[0]];
  const Vec3& b = p[parent_edge[1]];
  bool butterfly = predictor == ScmPredictor::Butterfly;
  for (const int v : stencil) butterfly = butterfly && v >= 0;
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    out[k] = 0.5 * (a[k] + b[k]);
    if (!butterfly) continue;
    const double near = p[stencil[0]][k] + p[stencil[1]][k];
    const double far = (p[stencil[2]][k] + p[stencil[3]][k]) + (p[stencil[4]][k] + p[stencil[5]][k]);
    out[k] += 0.125 * near - 0.0625 * far;
  }
  return out;
}

CoefficientFrame coefficient_frame(const std::vector<Vec3>& p, const std::vector<Triangle>& coarse,
                                   const std::array<int, 2>& sides, const std::array<int, 2>& parent_edge) {
  const CoefficientFrame global{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const int a = parent_edge[0], b = parent_edge[1];
  Vec3 n(0, 0, 0);
  for (const int side : sides) {
    if (side < 0) continue;
    const Triangle& t = coarse[side];
    n += OpenMesh::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
  }
  // Normalized by multiplying with the reciprocal length: one division per
  // vector instead of three (the decoder runs this per new vertex).
  const double n_len = n.norm();
  if (!(n_len > 0.0)) return global;
  n *= 1.0 / n_len;
  Vec3 t1 = p[b] - p[a];
  t1 -= n * OpenMesh::dot(t1, n);
  const double t_len = t1.norm();
  if (!(t_len > 0.0)) return global;
  t1 *= 1.0 / t_len;
  return {t1, OpenMesh::cross(n, t1), n};
}

namespace {

// The arithmetic of coefficient_frame's steps 2 and 3 over arrays (kept
// apart so the compiler sees restrict pointers and vectorizes it).
void normalize_frames(std::size_t n, const double* __restrict nx, const double* __restrict ny,
                      const double* __restrict nz, const double* __restrict ex, const double* __restrict ey,
                      const double* __restrict ez, double* __restrict f) {
  for (std::size_t i = 0; i < n; ++i) {
    const double inv_n = 1.0 / std::sqrt((nx[i] * nx[i] + ny[i] * ny[i]) + nz[i] * nz[i]);
    const double ux = nx[i] * inv_n, uy = ny[i] * inv_n, uz = nz[i] * inv_n;
    const double d = (ex[i] * ux + ey[i] * uy) + ez[i] * uz;
    const double tx = ex[i] - ux * d, ty = ey[i] - uy * d, tz = ez[i] - uz * d;
    const double inv_t = 1.0 / std::sqrt((tx * tx + ty * ty) + tz * tz);
    const double fx = tx * inv_t, fy = ty * inv_t, fz = tz * inv_t;
    double* out = f + 9 * i;  // f0, f1 = cross(n, f0), f2 = n
    out[0] = fx, out[1] = fy, out[2] = fz;
    out[3] = uy * fz - uz * fy, out[4] = uz * fx - ux * fz, out[5] = ux * fy - uy * fx;
    out[6] = ux, out[7] = uy, out[8] = uz;
  }
}

}  // namespace

void coefficient_frames(const std::vector<Vec3>& p, const std::vector<Triangle>& coarse, std::size_t n,
                        const std::array<int, 2>* sides, const std::array<int, 2>* parent_edges,
                        CoefficientFrame* frames) {
  // The summed normal and the edge of every vertex, gathered into
  // structure-of-arrays for the vectorized arithmetic.
  std::vector<double> in(6 * n);
  double *nx = in.data(), *ny = nx + n, *nz = ny + n, *ex = nz + n, *ey = ex + n, *ez = ey + n;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 normal(0, 0, 0);
    for (const int side : sides[i]) {
      if (side < 0) continue;
      const Triangle& t = coarse[side];
      normal += OpenMesh::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
    }
    const Vec3 e = p[parent_edges[i][1]] - p[parent_edges[i][0]];
    nx[i] = normal[0], ny[i] = normal[1], nz[i] = normal[2];
    ex[i] = e[0], ey[i] = e[1], ez[i] = e[2];
  }
  // Steps 2 and 3 of coefficient_frame, operation for operation; a zero or
  // NaN length comes out as NaN or infinity here and is redone below.
  static_assert(sizeof(CoefficientFrame) == 9 * sizeof(double), "a frame is nine doubles");
  if (n > 0) normalize_frames(n, nx, ny, nz, ex, ey, ez, &frames[0][0][0]);
  for (std::size_t i = 0; i < n; ++i) {
    const double nl2 = (nx[i] * nx[i] + ny[i] * ny[i]) + nz[i] * nz[i];
    const CoefficientFrame& f = frames[i];
    const double tl2 = (f[0][0] * f[0][0] + f[0][1] * f[0][1]) + f[0][2] * f[0][2];
    // Degenerate (or non-finite) normal or edge: the scalar path decides.
    if (!(nl2 > 0.0) || !(tl2 > 0.0) || !std::isfinite(tl2) || !std::isfinite(nl2))
      frames[i] = coefficient_frame(p, coarse, sides[i], parent_edges[i]);
  }
}

Vec3 from_frame(const Vec3& prediction, const CoefficientFrame& f, const std::int32_t q[3], double step) {
  Vec3 out;
  for (int k = 0; k < 3; ++k)
    out[k] = prediction[k] + step * (static_cast<double>(q[0]) * f[0][k] + static_cast<double>(q[1]) * f[1][k] +
                                     static_cast<double>(q[2]) * f[2][k]);
  return out;
}

}  // namespace scm
