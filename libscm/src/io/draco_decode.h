// Private to libscm/src/io: Draco bit-streams decoded into a StoredPrimitive,
// for KHR_draco_mesh_compression primitives and standalone .drc files. In a
// build without Draco (SCM_WITH_DRACO 0) both refuse with Error(Io).
#pragma once

#include "corner_mesh.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scm::io_detail {

/// True when this build decodes Draco.
bool draco_available();

/// What a build without Draco says about Draco input, and what to do.
inline const char* no_draco_reason() {
  return "this build of libscm has no Draco decoder (configure with SCM_WITH_DRACO=ON, libdraco-dev installed)";
}

/// One attribute a glTF primitive takes from its Draco stream: the glTF
/// semantic, the Draco attribute's unique id (the extension's attributes
/// map), and whether the accessor declares integer values normalized.
struct DracoAttributeRequest {
  std::string semantic;
  int unique_id = -1;
  bool normalized = false;
};

/// Decodes a Draco mesh and takes the requested attributes by unique id.
/// Throws Error(Io) "<what>: ..." when the bytes are not a Draco mesh (a
/// point cloud is refused by name), an id is absent, or the build has no
/// Draco.
StoredPrimitive decode_draco_primitive(const std::uint8_t* bytes, std::size_t size,
                                       const std::vector<DracoAttributeRequest>& attributes, const std::string& what);

/// Decodes a standalone Draco mesh (.drc): positions, every texture-
/// coordinate set, normals and the first colour attribute, by their Draco
/// attribute types. Throws as decode_draco_primitive.
StoredPrimitive decode_drc(const std::uint8_t* bytes, std::size_t size, const std::string& what);

}  // namespace scm::io_detail
