// The per-corner attributes of the input at a surface point: what the baker
// and the fidelity checks read from a RawMesh, always through its faces and
// corners (require_disk renumbers points, never faces or corners).
#pragma once

#include "scm/core/mesh.h"

#include <array>
#include <cstddef>
#include <vector>

namespace scm::texture {

class InputSurface {
 public:
  explicit InputSurface(const RawMesh& raw);

  const RawMesh& raw() const { return raw_; }
  std::size_t n_faces() const { return raw_.faces.size(); }
  /// The material of face f (RawMesh::face_materials, or 0), -1 when the
  /// input has no material.
  int material_index(std::size_t f) const;
  /// True when texture-coordinate set `set` has a value at every corner.
  bool has_texcoords(int set) const;
  /// The three corners' texture coordinates of set `set` on face f.
  std::array<Vec2, 3> corner_texcoords(std::size_t f, int set) const;
  Vec2 texcoord(std::size_t f, int set, const std::array<double, 3>& bary) const;
  std::array<Vec3, 3> corner_points(std::size_t f) const;
  /// The shading normal: the interpolated corner (or vertex) normals,
  /// normalized; the face normal where there are none or they cancel.
  Vec3 normal(std::size_t f, const std::array<double, 3>& bary) const;
  /// COLOR_0 interpolated, or white.
  Vec4 color(std::size_t f, const std::array<double, 3>& bary) const;

 private:
  const RawMesh& raw_;
  std::vector<std::size_t> offsets_;  // first corner of each face
  std::size_t n_corners_ = 0;
};

}  // namespace scm::texture
