#include "texture/input_surface.h"

#include <cmath>

namespace scm::texture {

InputSurface::InputSurface(const RawMesh& raw) : raw_(raw) {
  offsets_.reserve(raw.faces.size());
  for (const std::vector<int>& face : raw.faces) {
    offsets_.push_back(n_corners_);
    n_corners_ += face.size();
  }
}

int InputSurface::material_index(std::size_t f) const {
  if (raw_.materials.empty()) return -1;
  if (raw_.face_materials.empty()) return 0;
  return raw_.face_materials[f];
}

bool InputSurface::has_texcoords(int set) const {
  if (set < 0) return false;
  if (static_cast<std::size_t>(set) < raw_.corner_texcoords.size() && raw_.corner_texcoords[set].size() == n_corners_ &&
      n_corners_ > 0)
    return true;
  return set == 0 && !raw_.texcoords.empty() && raw_.texcoords.size() == raw_.points.size();
}

std::array<Vec2, 3> InputSurface::corner_texcoords(std::size_t f, int set) const {
  std::array<Vec2, 3> uv;
  const bool per_corner =
      static_cast<std::size_t>(set) < raw_.corner_texcoords.size() && raw_.corner_texcoords[set].size() == n_corners_;
  for (int k = 0; k < 3; ++k)
    uv[k] = per_corner ? raw_.corner_texcoords[set][offsets_[f] + k] : raw_.texcoords[raw_.faces[f][k]];
  return uv;
}

Vec2 InputSurface::texcoord(std::size_t f, int set, const std::array<double, 3>& bary) const {
  const std::array<Vec2, 3> uv = corner_texcoords(f, set);
  return bary[0] * uv[0] + bary[1] * uv[1] + bary[2] * uv[2];
}

std::array<Vec3, 3> InputSurface::corner_points(std::size_t f) const {
  const std::vector<int>& face = raw_.faces[f];
  return {raw_.points[face[0]], raw_.points[face[1]], raw_.points[face[2]]};
}

Vec3 InputSurface::normal(std::size_t f, const std::array<double, 3>& bary) const {
  Vec3 n(0, 0, 0);
  if (raw_.corner_normals.size() == n_corners_ && n_corners_ > 0) {
    for (int k = 0; k < 3; ++k) n += bary[k] * raw_.corner_normals[offsets_[f] + k].normalized();
  } else if (!raw_.normals.empty() && raw_.normals.size() == raw_.points.size()) {
    for (int k = 0; k < 3; ++k) n += bary[k] * raw_.normals[raw_.faces[f][k]].normalized();
  }
  const double len = n.norm();
  if (len > 1e-8 && std::isfinite(len)) return n / len;
  const std::array<Vec3, 3> p = corner_points(f);
  const Vec3 face = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
  const double face_len = face.norm();
  return face_len > 0.0 ? face / face_len : Vec3(0, 0, 1);
}

Vec4 InputSurface::color(std::size_t f, const std::array<double, 3>& bary) const {
  if (raw_.corner_colors.size() != n_corners_ || n_corners_ == 0) return Vec4(1, 1, 1, 1);
  Vec4 c(0, 0, 0, 0);
  for (int k = 0; k < 3; ++k) c += bary[k] * raw_.corner_colors[offsets_[f] + k];
  return c;
}

}  // namespace scm::texture
