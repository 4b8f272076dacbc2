// A textured test disk whose true colour is known everywhere: the bumpy
// grid (as in write_bumpy_grid_with_uv) with its texture coordinates split
// at x = 1 into two UV islands of one texture (per-corner UVs that differ
// along the seam; the right island turned by 90 degrees), and a texture
// that holds, at every texel of either island's half, a smooth function of
// the 3D surface point that texel maps to. Header-only: the texture tests
// and bench/texture_bake_bench.cpp share it.
#pragma once

#include "scm/core/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace scm::test {

constexpr int kSeamDiskNx = 12, kSeamDiskNy = 9;
constexpr double kSeamDiskWidth = 2.0, kSeamDiskHeight = 1.5;
constexpr double kSeamX = 1.0;  ///< the UV seam runs along x = 1

inline double seam_disk_bump(double x, double y) { return 0.1 * std::sin(3.0 * x) * std::cos(2.0 * y); }

/// The true colour (RGBA in [0, 1], as stored) at a surface point.
inline Vec4 seam_disk_colour(const Vec3& p) {
  return Vec4(0.5 + 0.35 * std::sin(2.1 * p[0] + 0.7 * p[1]), 0.5 + 0.35 * std::cos(1.7 * p[1] - 0.9 * p[0]),
              0.5 + 0.35 * std::sin(12.0 * p[2] + 1.3 * p[0]), 1.0);
}

/// Island maps (x, y) -> uv: left island upright, right island turned.
inline Vec2 seam_disk_uv(double x, double y, bool right) {
  return right ? Vec2(0.96 - 0.3 * y, 0.6 + 0.3 * (x - kSeamX)) : Vec2(0.05 + 0.3 * x, 0.05 + 0.3 * y);
}
inline Vec2 seam_disk_xy(const Vec2& uv, bool right) {
  return right ? Vec2(kSeamX + (uv[1] - 0.6) / 0.3, (0.96 - uv[0]) / 0.3)
               : Vec2((uv[0] - 0.05) / 0.3, (uv[1] - 0.05) / 0.3);
}

/// z of the input surface over (x, y): the bump interpolated linearly on
/// the grid's triangles (as the input triangles are), clamped to the grid.
inline double seam_disk_surface_z(double x, double y) {
  const double dx = kSeamDiskWidth / kSeamDiskNx, dy = kSeamDiskHeight / kSeamDiskNy;
  x = std::clamp(x, 0.0, kSeamDiskWidth);
  y = std::clamp(y, 0.0, kSeamDiskHeight);
  const int i = std::min(kSeamDiskNx - 1, static_cast<int>(x / dx)),
            j = std::min(kSeamDiskNy - 1, static_cast<int>(y / dy));
  const double fx = x / dx - i, fy = y / dy - j;
  auto z = [&](int a, int b) { return seam_disk_bump(a * dx, b * dy); };
  // Cells are split along (i, j) - (i+1, j+1), as grid_mesh splits them.
  if (fx >= fy) return z(i, j) + fx * (z(i + 1, j) - z(i, j)) + fy * (z(i + 1, j + 1) - z(i + 1, j));
  return z(i, j) + fy * (z(i, j + 1) - z(i, j)) + fx * (z(i + 1, j + 1) - z(i, j + 1));
}

/// The disk, one material whose base colour texture (texture_size squared,
/// TEXCOORD_0) holds seam_disk_colour.
inline RawMesh seam_disk(int texture_size = 512) {
  RawMesh m;
  const int nx = kSeamDiskNx, ny = kSeamDiskNy;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = kSeamDiskWidth * i / nx, y = kSeamDiskHeight * j / ny;
      m.points.push_back(Vec3(x, y, seam_disk_bump(x, y)));
    }
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  m.corner_texcoords.emplace_back();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (const std::vector<int>& face : {std::vector<int>{id(i, j), id(i + 1, j), id(i + 1, j + 1)},
                                           std::vector<int>{id(i, j), id(i + 1, j + 1), id(i, j + 1)}}) {
        double cx = 0;
        for (int v : face) cx += m.points[v][0] / 3;
        const bool right = cx > kSeamX;
        m.faces.push_back(face);
        for (int v : face) m.corner_texcoords[0].push_back(seam_disk_uv(m.points[v][0], m.points[v][1], right));
      }
  Image image;
  image.width = image.height = texture_size;
  image.name = "seam_disk_colour";
  image.rgba.resize(static_cast<std::size_t>(texture_size) * texture_size * 4);
  for (int y = 0; y < texture_size; ++y)
    for (int x = 0; x < texture_size; ++x) {
      const Vec2 uv((x + 0.5) / texture_size, (y + 0.5) / texture_size);
      const bool right = uv[0] >= 0.5;  // each island's half of the texture, padding included
      const Vec2 xy = seam_disk_xy(uv, right);
      const Vec4 c = seam_disk_colour(Vec3(xy[0], xy[1], seam_disk_surface_z(xy[0], xy[1])));
      for (int k = 0; k < 4; ++k)
        image.rgba[(static_cast<std::size_t>(y) * texture_size + x) * 4 + k] =
            static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
    }
  m.images.push_back(std::move(image));
  Material material;
  material.name = "seam_disk";
  material.base_color.image = 0;
  m.materials.push_back(material);
  return m;
}

}  // namespace scm::test
