// sample_bilinear and input_base_color: how the input's textures are read,
// the same way by the baker and by the fidelity checks.
#include "scm/core/error.h"
#include "scm/texture/bake.h"
#include "texture/color.h"
#include "texture/input_surface.h"
#include "texture/material_slots.h"

#include <cmath>

namespace scm {
namespace {

/// Texel index i of an image n texels wide under a wrap mode.
int wrap_index(long i, int n, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::ClampToEdge: return static_cast<int>(i < 0 ? 0 : (i >= n ? n - 1 : i));
    case TextureWrap::Repeat: {
      const long r = i % n;
      return static_cast<int>(r < 0 ? r + n : r);
    }
    case TextureWrap::MirroredRepeat: {
      const long period = 2L * n;
      long r = i % period;
      if (r < 0) r += period;
      return static_cast<int>(r < n ? r : period - 1 - r);
    }
  }
  return 0;
}

/// A texel coordinate far outside the image (a huge or non-finite uv)
/// would overflow the index arithmetic; such lookups read texel 0.
double finite_or_zero(double x) { return std::isfinite(x) && std::abs(x) < 1e9 ? x : 0.0; }

}  // namespace

Vec4 sample_bilinear(const Image& image, Vec2 uv, TextureWrap wrap_s, TextureWrap wrap_t) {
  if (image.empty() || image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw Error(ErrorCode::InvalidArgument, "sample_bilinear: image '" + image.name +
                                                "' is empty or its pixel array is not width * height * 4 bytes");
  // Texel centres are at half-integer texel coordinates.
  const double x = finite_or_zero(uv[0] * image.width - 0.5), y = finite_or_zero(uv[1] * image.height - 0.5);
  const double x0 = std::floor(x), y0 = std::floor(y);
  const double fx = x - x0, fy = y - y0;
  const int xs[2] = {wrap_index(static_cast<long>(x0), image.width, wrap_s),
                     wrap_index(static_cast<long>(x0) + 1, image.width, wrap_s)};
  const int ys[2] = {wrap_index(static_cast<long>(y0), image.height, wrap_t),
                     wrap_index(static_cast<long>(y0) + 1, image.height, wrap_t)};
  const double wx[2] = {1.0 - fx, fx}, wy[2] = {1.0 - fy, fy};
  Vec4 out(0, 0, 0, 0);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(ys[j]) * image.width + xs[i]) * 4];
      const double w = wx[i] * wy[j];
      for (int c = 0; c < 4; ++c) out[c] += w * p[c];
    }
  return out / 255.0;
}

Vec4 input_base_color(const RawMesh& input, int face, const std::array<double, 3>& bary) {
  if (face < 0 || static_cast<std::size_t>(face) >= input.faces.size() || input.faces[face].size() != 3)
    throw Error(ErrorCode::InvalidArgument,
                "input_base_color: face " + std::to_string(face) + " is not a triangle of the input");
  return texture::base_color_at(texture::InputSurface(input), face, bary);
}

}  // namespace scm
