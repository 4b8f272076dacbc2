#include "scm/io/image.h"

#include "scm/core/error.h"
#include "scm/core/files.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <climits>
#include <memory>

namespace scm {

namespace {
constexpr int kMaxImageSide = 16384;
}

Image decode_image(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  if (bytes.empty() || bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw Error(ErrorCode::Io, what + ": not an image (" + std::to_string(bytes.size()) + " bytes)");
  const int size = static_cast<int>(bytes.size());
  int width = 0, height = 0, channels = 0;
  // The size is checked before any pixel is decoded: no allocation sized by
  // a header that was not checked.
  if (!stbi_info_from_memory(bytes.data(), size, &width, &height, &channels))
    throw Error(ErrorCode::Io, what + ": not a PNG or JPEG image (" + stbi_failure_reason() + ")");
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide)
    throw Error(ErrorCode::Io, what + ": image of " + std::to_string(width) + " x " + std::to_string(height) +
                                   " texels is outside 1 .. " + std::to_string(kMaxImageSide) + " per side");
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load_from_memory(bytes.data(), size, &width, &height, &channels, 4), stbi_image_free);
  if (!pixels) throw Error(ErrorCode::Io, what + ": the image does not decode (" + stbi_failure_reason() + ")");
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(width) * height * 4);
  image.name = what;
  return image;
}

bool image_dimensions(const std::vector<std::uint8_t>& bytes, int& width, int& height) {
  int channels = 0;
  return !bytes.empty() && bytes.size() <= static_cast<std::size_t>(INT_MAX) &&
         stbi_info_from_memory(bytes.data(), static_cast<int>(bytes.size()), &width, &height, &channels);
}

std::vector<std::uint8_t> encode_png(const Image& image) {
  if (image.empty() || image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw Error(ErrorCode::InvalidArgument, "encode_png: image '" + image.name + "' of " + std::to_string(image.width) +
                                                " x " + std::to_string(image.height) + " texels has " +
                                                std::to_string(image.rgba.size()) + " bytes of pixels");
  std::vector<std::uint8_t> png;
  auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
  };
  if (!stbi_write_png_to_func(append, &png, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    throw Error(ErrorCode::InvalidArgument, "encode_png: stb could not encode image '" + image.name + "'");
  return png;
}

void write_png(const std::string& path, const Image& image) { write_file_atomically(path, encode_png(image)); }

}  // namespace scm
