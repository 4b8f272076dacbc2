// How a surface looks: glTF 2.0's metallic-roughness material, its textures
// and their decoded images, as plain data. Readers (io/gltf_read.h) fill it,
// the texture baker (texture/bake.h) re-makes it for a remesh, the .scm file
// carries it (format-spec: the `mtrl` chunk) and the writers
// (io/gltf_write.h) put it back into glTF, OBJ + MTL.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace scm {

/// Decoded pixels, 8 bits per channel, always 4 channels (RGBA), rows from
/// the top: texture coordinate (0, 0) is the top-left corner of the first
/// row, as in glTF. Colour channels are as stored (sRGB for base colour and
/// emissive, linear for the others).
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes
  std::string name;                ///< for messages and file names; may be empty
  bool empty() const { return width <= 0 || height <= 0; }
};

enum class TextureWrap { Repeat, ClampToEdge, MirroredRepeat };

/// One texture slot of a material.
struct TextureRef {
  int image = -1;    ///< index into the image list that goes with the material; -1: none
  int texcoord = 0;  ///< the texture-coordinate set (glTF TEXCOORD_n)
  TextureWrap wrap_s = TextureWrap::Repeat, wrap_t = TextureWrap::Repeat;
  /// normalTexture.scale, occlusionTexture.strength; 1 for the others.
  double scale = 1.0;
  bool present() const { return image >= 0; }
};

enum class AlphaMode { Opaque, Mask, Blend };

struct Material {
  std::string name;
  std::array<double, 4> base_color_factor{{1.0, 1.0, 1.0, 1.0}};
  double metallic_factor = 1.0;
  double roughness_factor = 1.0;
  std::array<double, 3> emissive_factor{{0.0, 0.0, 0.0}};
  AlphaMode alpha_mode = AlphaMode::Opaque;
  double alpha_cutoff = 0.5;
  bool double_sided = false;
  TextureRef base_color, metallic_roughness, normal, occlusion, emissive;
  bool has_texture() const {
    return base_color.present() || metallic_roughness.present() || normal.present() || occlusion.present() ||
           emissive.present();
  }
};

}  // namespace scm
