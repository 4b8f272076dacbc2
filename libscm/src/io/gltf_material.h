// Private to libscm/src/io: glTF materials and their images as libscm's
// plain Material and Image (core/material.h).
#pragma once

#include "scm/core/mesh.h"

#include <tiny_gltf.h>

#include <string>

namespace scm::io_detail::gltf {

/// tinygltf image callback that keeps each image's encoded bytes as they are
/// (Image::as_is); read_materials decodes them. `model` (user data) is the
/// tinygltf::Model being loaded: an image's bufferView range is checked
/// against it before a byte is read.
bool keep_encoded_image(tinygltf::Image* image, int index, std::string* err, std::string* warn, int, int,
                        const unsigned char* bytes, int size, void* model);

/// Appends the asset's materials (in its order, so glTF material i is
/// out.materials[i]) and the images their textures use, decoded to RGBA8,
/// to `out`. A texture whose image is missing or does not decode is left
/// out of its material, with a warning; so is a KHR_texture_transform.
void read_materials(const tinygltf::Model& model, const std::string& path, RawMesh& out);

}  // namespace scm::io_detail::gltf
