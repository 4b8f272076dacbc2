// Internal. The payload of the ancillary `mtrl` chunk (format-spec/README.md):
// u32 json_bytes, the JSON description, then the images' bytes in order.
#pragma once

#include "scm/format/scm_material.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace scm {

constexpr std::size_t kMaxMaterialJsonBytes = 1u << 16;
constexpr std::size_t kMaxMaterialImages = 16;
constexpr std::size_t kMaxMaterialChunkBytes = std::size_t{1} << 28;  ///< 256 MiB of images

/// Throws Error(InvalidArgument) for a material the chunk cannot hold
/// (factors out of range, an image index out of range, an unknown MIME type).
std::vector<std::uint8_t> encode_material_chunk(const ScmMaterial& material);

/// Throws ScmDecodeFailure: CorruptChunk when the bytes do not follow the
/// layout (sizes, JSON syntax, types), InvalidValue for values that cannot be.
ScmMaterial decode_material_chunk(const std::uint8_t* data, std::size_t size);

}  // namespace scm
