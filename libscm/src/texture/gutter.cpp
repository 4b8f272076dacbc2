#include "texture/gutter.h"

#include "texture/color.h"

#include <cmath>
#include <cstddef>

namespace scm::texture {

void fill_gutter(std::vector<Image>& images, const std::vector<bool>& unit_vectors, std::vector<TexelState>& coverage,
                 int gutter) {
  if (images.empty()) return;
  const int w = images[0].width, h = images[0].height;
  std::vector<std::size_t> ring;
  std::vector<std::array<double, 4>> sums;
  for (int round = 0; round < gutter; ++round) {
    ring.clear();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (coverage[i] != TexelState::Empty) continue;
        bool touches = false;
        for (int dy = -1; dy <= 1 && !touches; ++dy)
          for (int dx = -1; dx <= 1 && !touches; ++dx) {
            const int nx = x + dx, ny = y + dy;
            touches = nx >= 0 && ny >= 0 && nx < w && ny < h &&
                      coverage[static_cast<std::size_t>(ny) * w + nx] != TexelState::Empty;
          }
        if (touches) ring.push_back(i);
      }
    if (ring.empty()) return;
    // Every image reads the coverage of the round before, then the ring is marked.
    for (std::size_t k = 0; k < images.size(); ++k) {
      Image& image = images[k];
      sums.assign(ring.size(), {0, 0, 0, 0});
      for (std::size_t r = 0; r < ring.size(); ++r) {
        const int x = static_cast<int>(ring[r] % w), y = static_cast<int>(ring[r] / w);
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const std::size_t j = static_cast<std::size_t>(ny) * w + nx;
            if (coverage[j] == TexelState::Empty) continue;
            for (int c = 0; c < 4; ++c) sums[r][c] += image.rgba[4 * j + c];
            ++n;
          }
        for (int c = 0; c < 4; ++c) sums[r][c] /= 255.0 * n;
        if (unit_vectors[k]) {
          Vec3 v(2 * sums[r][0] - 1, 2 * sums[r][1] - 1, 2 * sums[r][2] - 1);
          const double len = v.norm();
          v = len > 1e-6 ? v / len : Vec3(0, 0, 1);
          for (int c = 0; c < 3; ++c) sums[r][c] = 0.5 * (v[c] + 1.0);
        }
      }
      for (std::size_t r = 0; r < ring.size(); ++r)
        for (int c = 0; c < 4; ++c) image.rgba[4 * ring[r] + c] = to_byte(sums[r][c]);
    }
    for (std::size_t i : ring) coverage[i] = TexelState::Gutter;
  }
}

void fill_empty(Image& image, const std::vector<TexelState>& coverage, const std::array<std::uint8_t, 4>& colour) {
  for (std::size_t i = 0; i < coverage.size(); ++i)
    if (coverage[i] == TexelState::Empty)
      for (int c = 0; c < 4; ++c) image.rgba[4 * i + c] = colour[c];
}

}  // namespace scm::texture
