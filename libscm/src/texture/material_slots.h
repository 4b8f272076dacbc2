// The five texture slots of a glTF metallic-roughness material, how each
// reads the input at a surface point and how its factors combine with its
// texture. Shared by the baker and input_base_color.
#pragma once

#include "scm/core/material.h"
#include "scm/core/mesh.h"
#include "texture/input_surface.h"

#include <array>
#include <cstddef>

namespace scm::texture {

enum class Slot { BaseColor, MetallicRoughness, Normal, Occlusion, Emissive };
constexpr std::array<Slot, 5> kSlots{
    {Slot::BaseColor, Slot::MetallicRoughness, Slot::Normal, Slot::Occlusion, Slot::Emissive}};

const char* slot_name(Slot s);
TextureRef& slot_ref(Material& m, Slot s);
const TextureRef& slot_ref(const Material& m, Slot s);

/// The slot's texture of material `m` at a point of face f (bilinear, its
/// wrap modes); white where the material has no texture in that slot (for a
/// normal map: the flat normal's encoding 0.5 0.5 1).
Vec4 sample_slot(const InputSurface& input, const Material& m, Slot s, std::size_t f,
                 const std::array<double, 3>& bary);

/// A texel with the slot's factors multiplied in as glTF defines them:
/// base colour and emissive in linear light (the result sRGB-encoded again),
/// metallic in B and roughness in G, occlusion as 1 + strength (R - 1).
/// Normal maps are not handled here (their scale applies when decoding).
Vec4 apply_factors(Slot s, const Material& m, const Vec4& texel);

/// input_base_color (texture/bake.h) on a prepared surface.
Vec4 base_color_at(const InputSurface& input, std::size_t f, const std::array<double, 3>& bary);

/// True when two materials have the same factors for slot s (so that the
/// factors can stay on the baked material instead of in the texels).
bool same_factors(Slot s, const Material& a, const Material& b);

}  // namespace scm::texture
