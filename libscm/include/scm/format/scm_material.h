// The material of a .scm file (format-spec/README.md, "mtrl"): glTF's
// metallic-roughness material whose textures all use the file's texture
// coordinates, with its images kept encoded (PNG or JPEG) as the file holds
// them, so that a reader can hand them on without decoding.
#pragma once

#include "scm/core/material.h"

#include <cstdint>
#include <string>
#include <vector>

namespace scm {

struct ScmImageFile {
  std::string mime_type;  ///< "image/png" or "image/jpeg"
  std::vector<std::uint8_t> bytes;
};

struct ScmMaterial {
  /// Texture slots' `image` index ScmMaterial::images; their texcoord is 0.
  Material material;
  std::vector<ScmImageFile> images;
};

/// The material with the images its slots use, encoded as PNG and
/// renumbered in slot order (unused images are left out). Throws
/// Error(InvalidArgument) for a slot naming no image of `images`.
ScmMaterial make_scm_material(const Material& material, const std::vector<Image>& images);

/// The images decoded to RGBA8, in order (names "base_color" etc. where a
/// slot uses them). Throws Error(Io) for an image that does not decode.
std::vector<Image> decode_scm_images(const ScmMaterial& material);

}  // namespace scm
