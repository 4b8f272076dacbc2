// Colour-space helpers of the baker: glTF's sRGB transfer function (base
// colour and emissive textures are sRGB, factors and COLOR_0 are linear) and
// the rounding of [0, 1] values to bytes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace scm::texture {

inline double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

inline double linear_to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

/// Rounds a value in [0, 1] to a byte (clamped: NaN becomes 0).
inline std::uint8_t to_byte(double c) {
  if (!(c > 0.0)) return 0;
  if (c >= 1.0) return 255;
  return static_cast<std::uint8_t>(std::lround(c * 255.0));
}

}  // namespace scm::texture
