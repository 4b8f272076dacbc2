// What happens to texels no triangle covers: the ring of `gutter` texels
// around the baked ones is filled by dilation (so that mip-maps and
// bilinear lookups at a chart's border do not mix in the background), the
// rest gets a neutral colour that compresses to almost nothing.
#pragma once

#include "scm/core/material.h"
#include "scm/texture/bake.h"

#include <array>
#include <cstdint>
#include <vector>

namespace scm::texture {

/// `gutter` rounds of dilation: each empty texel with a non-empty
/// 8-neighbour takes the average of those neighbours, in every image at
/// once, and becomes TexelState::Gutter. After it, every texel within
/// Chebyshev distance `gutter` of a baked texel is filled. Images flagged in
/// `unit_vectors` hold encoded normals: their averages are renormalized.
void fill_gutter(std::vector<Image>& images, const std::vector<bool>& unit_vectors, std::vector<TexelState>& coverage,
                 int gutter);

/// Sets every texel still Empty to `colour`.
void fill_empty(Image& image, const std::vector<TexelState>& coverage, const std::array<std::uint8_t, 4>& colour);

}  // namespace scm::texture
