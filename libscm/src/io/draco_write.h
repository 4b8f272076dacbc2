// Internal. Draco encoding of one level for KHR_draco_mesh_compression and
// .drc files. Every encoding is decoded again before it is used: the point
// count a decoder gets (Draco's edgebreaker may split non-manifold vertices
// and drops unused ones) and the decoded values' ranges are what the glTF
// accessors must state, and the round trip checks libdraco.
// Exists only in a library built with Draco (SCM_WITH_DRACO 1).
#pragma once

#include "io/vertex_streams.h"

#include <cstdint>
#include <vector>

namespace scm {

struct DracoPrimitive {
  std::vector<std::uint8_t> bytes;
  /// Draco attribute unique ids (KHR_draco_mesh_compression's "attributes"), -1: absent.
  int position_id = -1, texcoord_id = -1, normal_id = -1, color_id = -1, tangent_id = -1;
  std::size_t point_count = 0, triangle_count = 0;  ///< as decoded
  /// Ranges of the decoded values (the accessors' min and max).
  ComponentRange positions;
};

/// Encodes `streams` at the bits of `options` (positions, texture
/// coordinates, normals, colours; tangents at the normals' bits) and Draco's
/// speed option. With `flip_v`, texture coordinates are stored as
/// (u, 1 - v) (the bottom-left origin of OBJ, PLY and draco_encoder).
/// Throws Error(NumericalFailure) when libdraco fails or its output does
/// not decode to a mesh with as many triangles.
DracoPrimitive encode_draco_primitive(const VertexStreams& streams, const GltfWriteOptions& options, bool flip_v);

}  // namespace scm
