#include "texture/tangent_frame.h"

#include <cmath>

namespace scm::texture {
namespace {

/// Any unit vector perpendicular to n.
Vec3 some_perpendicular(const Vec3& n) {
  const Vec3 axis = std::abs(n[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return OpenMesh::cross(axis, n).normalized();
}

}  // namespace

TangentFrame tangent_frame(const std::array<Vec3, 3>& p, const std::array<Vec2, 3>& uv, const Vec3& n) {
  const Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const Vec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
  const double det = d1[0] * d2[1] - d2[0] * d1[1];
  TangentFrame f;
  f.n = n;
  const double uv_scale = d1.sqrnorm() + d2.sqrnorm();
  if (!(std::abs(det) > 1e-14 * uv_scale) || !std::isfinite(det)) {
    f.t = some_perpendicular(n);
    f.b = OpenMesh::cross(n, f.t);
    return f;
  }
  // Solve e1 = d1.u dP/du + d1.v dP/dv, e2 = d2.u dP/du + d2.v dP/dv.
  const Vec3 dp_du = (e1 * d2[1] - e2 * d1[1]) / det;
  const Vec3 dp_dv = (e2 * d1[0] - e1 * d2[0]) / det;
  Vec3 t = dp_du - n * OpenMesh::dot(n, dp_du);
  const double len = t.norm();
  f.t = len > 1e-12 * dp_du.norm() && len > 0 ? t / len : some_perpendicular(n);
  const Vec3 b = OpenMesh::cross(n, f.t);
  // Green points up the image, against dP/dv.
  f.b = OpenMesh::dot(b, dp_dv) > 0 ? -b : b;
  return f;
}

Vec3 reexpress(const Vec3& v, const TangentFrame& from, const TangentFrame& to) {
  const Vec3 object = v[0] * from.t + v[1] * from.b + v[2] * from.n;
  Vec3 out(OpenMesh::dot(object, to.t), OpenMesh::dot(object, to.b), OpenMesh::dot(object, to.n));
  const double len = out.norm();
  return len > 0 ? out / len : Vec3(0, 0, 1);
}

}  // namespace scm::texture
