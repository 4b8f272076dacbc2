// Prediction of new vertices and coefficient frames of the .scm file.
#include "scm/format/prediction.h"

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

Vec3 from_frame(const Vec3& prediction, const CoefficientFrame& f, const std::int32_t q[3], double step) {
  Vec3 out;
  for (int k = 0; k < 3; ++k)
    out[k] = prediction[k] + step * (static_cast<double>(q[0]) * f[0][k] + static_cast<double>(q[1]) * f[1][k] +
                                     static_cast<double>(q[2]) * f[2][k]);
  return out;
}

}  // namespace scm
