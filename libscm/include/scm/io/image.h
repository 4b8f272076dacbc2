// Image files in and out: PNG and JPEG decoded to RGBA8, PNG written
// (stb_image, the decoder tinygltf itself uses).
#pragma once

#include "scm/core/material.h"

#include <cstdint>
#include <string>
#include <vector>

namespace scm {

/// Decodes a PNG or JPEG held in memory to RGBA8 (grey and RGB get alpha
/// 255). Throws Error(Io) with `what` (a file or chunk name) in the message
/// when the bytes are not an image it can decode, or the image is larger
/// than 16384 x 16384.
Image decode_image(const std::vector<std::uint8_t>& bytes, const std::string& what);

/// The width and height a PNG or JPEG's header states, without decoding its
/// pixels; false when the bytes are not such an image.
bool image_dimensions(const std::vector<std::uint8_t>& bytes, int& width, int& height);

/// Encodes an image as PNG (RGBA, 8 bits). Throws Error(InvalidArgument)
/// for an empty image or one whose pixel array is not width * height * 4.
std::vector<std::uint8_t> encode_png(const Image& image);

/// encode_png written atomically to `path`. Throws Error(Io).
void write_png(const std::string& path, const Image& image);

}  // namespace scm
