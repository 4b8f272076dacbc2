#include "scm/texture/fidelity.h"

#include "scm/core/error.h"
#include "texture/color.h"
#include "texture/input_surface.h"
#include "texture/material_slots.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace scm {

using namespace texture;

namespace {

/// The baked material's base colour at atlas uv, with the input's COLOR_0
/// at that surface point (as input_base_color has it).
Vec4 baked_base_color(const BakedTextures& baked, const Vec2& uv, const Vec4& vertex_colour) {
  const Material& m = baked.material;
  Vec4 c =
      apply_factors(Slot::BaseColor, m,
                    sample_bilinear(baked.images[m.base_color.image], uv, m.base_color.wrap_s, m.base_color.wrap_t));
  for (int k = 0; k < 3; ++k) c[k] = linear_to_srgb(srgb_to_linear(c[k]) * vertex_colour[k]);
  return c;
}

}  // namespace

BakeFidelity measure_bake_fidelity(const RawMesh& input, const BakeChart& chart, const std::vector<Triangle>& finest,
                                   const std::vector<Vec3>& positions, const std::vector<Vec2>& texcoords,
                                   const BakedTextures& baked, const FidelityOptions& options) {
  auto fail = [](const std::string& what) {
    throw Error(ErrorCode::InvalidArgument, "measure_bake_fidelity: " + what);
  };
  if (!chart.domain || !chart.locations) fail("the chart has no domain or no vertex locations");
  const std::vector<Location>& locations = *chart.locations;
  if (texcoords.size() != locations.size() || positions.size() < locations.size())
    fail("texture coordinates, positions and locations differ in number (" + std::to_string(texcoords.size()) + ", " +
         std::to_string(positions.size()) + ", " + std::to_string(locations.size()) + ")");
  if (!baked.material.base_color.present() ||
      static_cast<std::size_t>(baked.material.base_color.image) >= baked.images.size())
    fail("the baked material has no base colour texture");
  const InputSurface surface(input);
  auto face_of = [&](int t) { return chart.input_faces.empty() ? t : chart.input_faces[t]; };

  std::vector<double> diffs;
  diffs.reserve(locations.size() + options.samples);
  auto measure = [&](const Location& l, const Vec2& uv) {
    const int f = face_of(l.triangle);
    const Vec4 want = base_color_at(surface, f, l.bary);
    const Vec4 got = baked_base_color(baked, uv, surface.color(f, l.bary));
    double d = 0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(want[k] - got[k]));
    diffs.push_back(255.0 * d);
  };
  for (std::size_t v = 0; v < locations.size(); ++v) measure(locations[v], texcoords[v]);

  if (options.samples > 0 && !finest.empty()) {
    std::vector<double> cumulative(finest.size());
    double total = 0;
    for (std::size_t t = 0; t < finest.size(); ++t) {
      const Triangle& tri = finest[t];
      total +=
          0.5 * OpenMesh::cross(positions[tri[1]] - positions[tri[0]], positions[tri[2]] - positions[tri[0]]).norm();
      cumulative[t] = total;
    }
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (std::size_t s = 0; s < options.samples; ++s) {
      const double pick = unit(rng) * total;
      const std::size_t t = std::min<std::size_t>(
          finest.size() - 1, std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
      // Uniform barycentrics: the square-root rule.
      const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
      const double w[3] = {1.0 - r1, r1 * (1.0 - r2), r1 * r2};
      const Triangle& tri = finest[t];
      Vec2 p(0, 0), uv(0, 0);
      for (int k = 0; k < 3; ++k) {
        p += w[k] * chart.domain->uv(locations[tri[k]]);
        uv += w[k] * texcoords[tri[k]];
      }
      measure(chart.domain->walk(p, locations[tri[0]]), uv);
    }
  }

  BakeFidelity out;
  out.points = diffs.size();
  if (diffs.empty()) return out;
  double sum = 0;
  for (double d : diffs) sum += d;
  out.mean = sum / diffs.size();
  out.max = *std::max_element(diffs.begin(), diffs.end());
  const std::size_t k = static_cast<std::size_t>(std::floor(0.99 * (diffs.size() - 1)));
  std::nth_element(diffs.begin(), diffs.begin() + k, diffs.end());
  out.p99 = diffs[k];
  return out;
}

}  // namespace scm
