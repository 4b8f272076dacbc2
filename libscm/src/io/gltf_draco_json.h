// Private to libscm/src/io: what is read from a glTF's JSON before tinygltf
// parses it. First, a way round tinygltf 2.7 as Debian builds it
// (without its own Draco support). It refuses a primitive whose indices
// accessor has no bufferView, and every KHR_draco_mesh_compression
// primitive has one (its indices are in the Draco stream). Such `indices`
// are taken out of the JSON before tinygltf parses it; the reader takes the
// triangles from the Draco stream anyway.
#pragma once

#include <string>
#include <vector>

namespace scm::io_detail::gltf {

/// The file's bytes (JSON, or GLB when `binary`) with the `indices` of every
/// Draco primitive whose indices accessor has no bufferView removed; the
/// bytes unchanged when there is none (or the JSON does not parse: tinygltf
/// then says what is wrong).
std::string without_draco_only_indices(const std::string& bytes, bool binary);

/// The files a glTF names (the `uri` of its buffers and images, as written
/// and as tinygltf decodes it), for their sizes to be checked before
/// tinygltf reads them; empty when the JSON does not parse (tinygltf then
/// says what is wrong). tinygltf's own file callbacks cannot be used for
/// this: libdraco exports a copy of tinygltf's symbols with another layout.
std::vector<std::string> external_files(const std::string& bytes, bool binary);

}  // namespace scm::io_detail::gltf
