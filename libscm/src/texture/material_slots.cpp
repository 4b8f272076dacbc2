#include "texture/material_slots.h"

#include "scm/core/error.h"
#include "scm/texture/bake.h"
#include "texture/color.h"

#include <string>

namespace scm::texture {

const char* slot_name(Slot s) {
  switch (s) {
    case Slot::BaseColor: return "base_color";
    case Slot::MetallicRoughness: return "metallic_roughness";
    case Slot::Normal: return "normal";
    case Slot::Occlusion: return "occlusion";
    case Slot::Emissive: return "emissive";
  }
  return "?";
}

TextureRef& slot_ref(Material& m, Slot s) {
  switch (s) {
    case Slot::BaseColor: return m.base_color;
    case Slot::MetallicRoughness: return m.metallic_roughness;
    case Slot::Normal: return m.normal;
    case Slot::Occlusion: return m.occlusion;
    case Slot::Emissive: return m.emissive;
  }
  return m.base_color;
}

const TextureRef& slot_ref(const Material& m, Slot s) { return slot_ref(const_cast<Material&>(m), s); }

Vec4 sample_slot(const InputSurface& input, const Material& m, Slot s, std::size_t f,
                 const std::array<double, 3>& bary) {
  const TextureRef& ref = slot_ref(m, s);
  if (!ref.present()) return s == Slot::Normal ? Vec4(0.5, 0.5, 1.0, 1.0) : Vec4(1, 1, 1, 1);
  return sample_bilinear(input.raw().images[ref.image], input.texcoord(f, ref.texcoord, bary), ref.wrap_s, ref.wrap_t);
}

Vec4 apply_factors(Slot s, const Material& m, const Vec4& t) {
  switch (s) {
    case Slot::BaseColor: {
      const auto& k = m.base_color_factor;
      return Vec4(linear_to_srgb(srgb_to_linear(t[0]) * k[0]), linear_to_srgb(srgb_to_linear(t[1]) * k[1]),
                  linear_to_srgb(srgb_to_linear(t[2]) * k[2]), t[3] * k[3]);
    }
    case Slot::MetallicRoughness: return Vec4(t[0], t[1] * m.roughness_factor, t[2] * m.metallic_factor, t[3]);
    case Slot::Occlusion: return Vec4(1.0 + m.occlusion.scale * (t[0] - 1.0), t[1], t[2], t[3]);
    case Slot::Emissive: {
      const auto& k = m.emissive_factor;
      return Vec4(linear_to_srgb(srgb_to_linear(t[0]) * k[0]), linear_to_srgb(srgb_to_linear(t[1]) * k[1]),
                  linear_to_srgb(srgb_to_linear(t[2]) * k[2]), t[3]);
    }
    case Slot::Normal: return t;
  }
  return t;
}

Vec4 base_color_at(const InputSurface& input, std::size_t f, const std::array<double, 3>& bary) {
  const int m = input.material_index(f);
  const Material plain;
  const Material& material = m >= 0 ? input.raw().materials.at(m) : plain;
  if (material.base_color.present() && !input.has_texcoords(material.base_color.texcoord))
    throw Error(ErrorCode::InvalidArgument, "input_base_color: the base colour texture reads TEXCOORD_" +
                                                std::to_string(material.base_color.texcoord) +
                                                ", which the input does not have at every corner");
  Vec4 c = apply_factors(Slot::BaseColor, material, sample_slot(input, material, Slot::BaseColor, f, bary));
  const Vec4 vertex = input.color(f, bary);
  for (int k = 0; k < 3; ++k) c[k] = linear_to_srgb(srgb_to_linear(c[k]) * vertex[k]);
  c[3] *= vertex[3];
  return c;
}

bool same_factors(Slot s, const Material& a, const Material& b) {
  switch (s) {
    case Slot::BaseColor: return a.base_color_factor == b.base_color_factor;
    case Slot::MetallicRoughness:
      return a.metallic_factor == b.metallic_factor && a.roughness_factor == b.roughness_factor;
    case Slot::Normal: return a.normal.scale == b.normal.scale;
    case Slot::Occlusion: return a.occlusion.scale == b.occlusion.scale;
    case Slot::Emissive: return a.emissive_factor == b.emissive_factor;
  }
  return true;
}

}  // namespace scm::texture
