// Prediction of new vertices and coefficient frames of the .scm file.
#include "format/prediction.h"

#include <algorithm>
#include <cmath>

namespace scm {

namespace {

// The prediction from the parent edge (a, b) and, if `stencil` is given
// (complete butterfly), its six other points, in the order the format
// fixes (format-spec/README.md, "Predicting new vertices").
inline Vec3 prediction_arithmetic(const Vec3* p, int a, int b, const int* stencil) {
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    out[k] = 0.5 * (p[a][k] + p[b][k]);
    if (!stencil) continue;
    const double near = p[stencil[0]][k] + p[stencil[1]][k];
    const double far = (p[stencil[2]][k] + p[stencil[3]][k]) + (p[stencil[4]][k] + p[stencil[5]][k]);
    out[k] += 0.125 * near - 0.0625 * far;
  }
  return out;
}

// The stencil if the butterfly applies to it (all six points there).
inline const int* butterfly_stencil(const std::array<int, 6>& stencil, ScmPredictor predictor) {
  if (predictor != ScmPredictor::Butterfly) return nullptr;
  const bool complete = (stencil[0] | stencil[1] | stencil[2] | stencil[3] | stencil[4] | stencil[5]) >= 0;
  return complete ? stencil.data() : nullptr;
}

}  // namespace

Vec3 predict_new_vertex(const std::vector<Vec3>& p, const std::array<int, 2>& parent_edge,
                        const std::array<int, 6>& stencil, ScmPredictor predictor) {
  return prediction_arithmetic(p.data(), parent_edge[0], parent_edge[1], butterfly_stencil(stencil, predictor));
}

void predict_new_vertices(const std::vector<Vec3>& positions, std::size_t count, const std::array<int, 2>* parent_edges,
                          const NewVertexNeighbours* neighbours, ScmPredictor predictor, Vec3* predictions) {
  const Vec3* p = positions.data();
  for (std::size_t i = 0; i < count; ++i)
    predictions[i] = prediction_arithmetic(p, parent_edges[i][0], parent_edges[i][1],
                                           butterfly_stencil(neighbours[i].stencil, predictor));
}

namespace {

// Steps 2 and 3 of the frame (format-spec/README.md), operation for
// operation and without a branch, so that the loop of coefficient_frames
// vectorizes: from the summed side normal n and the edge e, the axes f0,
// f1, f2 into f[0..8], and the lengths |n| and |e - n (e . n)| that decide
// whether the frame is degenerate (a zero or NaN length).
inline void frame_arithmetic(double nx, double ny, double nz, double ex, double ey, double ez, double* f, double& n_len,
                             double& t_len) {
  n_len = std::sqrt((nx * nx + ny * ny) + nz * nz);
  const double inv_n = 1.0 / n_len;
  const double ux = nx * inv_n, uy = ny * inv_n, uz = nz * inv_n;
  const double d = (ex * ux + ey * uy) + ez * uz;
  const double tx = ex - ux * d, ty = ey - uy * d, tz = ez - uz * d;
  t_len = std::sqrt((tx * tx + ty * ty) + tz * tz);
  const double inv_t = 1.0 / t_len;
  const double fx = tx * inv_t, fy = ty * inv_t, fz = tz * inv_t;
  f[0] = fx, f[1] = fy, f[2] = fz;
  f[3] = uy * fz - uz * fy, f[4] = uz * fx - ux * fz, f[5] = ux * fy - uy * fx;
  f[6] = ux, f[7] = uy, f[8] = uz;
}

const CoefficientFrame kGlobalAxes{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};

// Step 1: the sum of the cross products of the (up to two) side triangles.
inline Vec3 summed_normal(const std::vector<Vec3>& p, const std::vector<Triangle>& coarse,
                          const std::array<int, 2>& sides) {
  Vec3 n(0, 0, 0);
  for (const int side : sides) {
    if (side < 0) continue;
    const Triangle& t = coarse[side];
    n += OpenMesh::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
  }
  return n;
}

void frames_of_arrays(std::size_t count, const double* __restrict nx, const double* __restrict ny,
                      const double* __restrict nz, const double* __restrict ex, const double* __restrict ey,
                      const double* __restrict ez, double* __restrict f, double* __restrict n_len,
                      double* __restrict t_len) {
  for (std::size_t i = 0; i < count; ++i) {
    double nl, tl;
    frame_arithmetic(nx[i], ny[i], nz[i], ex[i], ey[i], ez[i], f + 9 * i, nl, tl);
    n_len[i] = nl, t_len[i] = tl;
  }
}

}  // namespace

CoefficientFrame coefficient_frame(const std::vector<Vec3>& p, const std::vector<Triangle>& coarse,
                                   const std::array<int, 2>& sides, const std::array<int, 2>& parent_edge) {
  const Vec3 n = summed_normal(p, coarse, sides);
  const Vec3 e = p[parent_edge[1]] - p[parent_edge[0]];
  CoefficientFrame f;
  double n_len, t_len;
  frame_arithmetic(n[0], n[1], n[2], e[0], e[1], e[2], &f[0][0], n_len, t_len);
  return n_len > 0.0 && t_len > 0.0 ? f : kGlobalAxes;
}

void coefficient_frames(const std::vector<Vec3>& p, const std::vector<Triangle>& coarse, std::size_t n,
                        const NewVertexNeighbours* neighbours, const std::array<int, 2>* parent_edges,
                        CoefficientFrame* frames) {
  static_assert(sizeof(CoefficientFrame) == 9 * sizeof(double), "a frame is nine doubles");
  // Gathered into structure-of-arrays for the vectorized arithmetic, a
  // block at a time so that the scratch stays in cache.
  constexpr std::size_t kBlock = 256;
  double nx[kBlock], ny[kBlock], nz[kBlock], ex[kBlock], ey[kBlock], ez[kBlock], n_len[kBlock], t_len[kBlock];
  for (std::size_t first = 0; first < n; first += kBlock) {
    const std::size_t m = std::min(kBlock, n - first);
    for (std::size_t j = 0; j < m; ++j) {
      const Vec3 normal = summed_normal(p, coarse, neighbours[first + j].sides);
      const std::array<int, 2>& edge = parent_edges[first + j];
      const Vec3 e = p[edge[1]] - p[edge[0]];
      nx[j] = normal[0], ny[j] = normal[1], nz[j] = normal[2];
      ex[j] = e[0], ey[j] = e[1], ez[j] = e[2];
    }
    frames_of_arrays(m, nx, ny, nz, ex, ey, ez, &frames[first][0][0], n_len, t_len);
    for (std::size_t j = 0; j < m; ++j)
      if (!(n_len[j] > 0.0 && t_len[j] > 0.0)) frames[first + j] = kGlobalAxes;
  }
}


}  // namespace scm
