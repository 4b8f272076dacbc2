// Private to libscm/src/io: a way round tinygltf 2.7 as Debian builds it
// (without its own Draco support). It refuses a primitive whose indices
// accessor has no bufferView, and every KHR_draco_mesh_compression
// primitive has one (its indices are in the Draco stream). Such `indices`
// are taken out of the JSON before tinygltf parses it; the reader takes the
// triangles from the Draco stream anyway.
#pragma once

#include <string>

namespace scm::io_detail::gltf {

/// The file's bytes (JSON, or GLB when `binary`) with the `indices` of every
/// Draco primitive whose indices accessor has no bufferView removed; the
/// bytes unchanged when there is none (or the JSON does not parse: tinygltf
/// then says what is wrong).
std::string without_draco_only_indices(const std::string& bytes, bool binary);

}  // namespace scm::io_detail::gltf
