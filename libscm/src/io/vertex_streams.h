// Internal. One level of detail as the flat float arrays that glTF, Draco and
// OBJ writers store: checked once, normals made unit length, tangents
// computed where a normal texture needs them. Shared by gltf_write.cpp,
// draco_write.cpp and obj_textured.cpp.
#pragma once

#include "scm/io/gltf_write.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scm {

struct VertexStreams {
  std::vector<float> positions;        ///< 3 per vertex
  std::vector<float> texcoords;        ///< 2 per vertex (glTF's top-left origin), or empty
  std::vector<float> normals;          ///< 3 per vertex, unit length, or empty
  std::vector<float> colors;           ///< 4 per vertex (linear RGBA clamped to [0, 1]), or empty
  std::vector<float> tangents;         ///< 4 per vertex (unit xyz, w = +-1 the bitangent's sign), or empty
  std::vector<std::uint32_t> indices;  ///< 3 per triangle
  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

/// Per-component minimum and maximum of an array of `components`-vectors.
struct ComponentRange {
  std::vector<double> min, max;
};
ComponentRange component_range(const std::vector<float>& values, int components);

/// Checks one level (`what` names it in messages: "level 2") and converts
/// it. Positions must be finite, triangles index existing points, each
/// attribute empty or one per point. Normals are normalized; a zero or
/// non-finite one is replaced by the area-weighted normal of the triangles
/// around its vertex (or +z when there is none), because glTF requires unit
/// normals. With `with_tangents` (a material with a normal texture: glTF
/// viewers otherwise make up a tangent space of their own), normals are
/// computed from the triangles when absent and tangents follow the texture
/// coordinates' gradients per triangle (Lengyel's method, averaged at the
/// vertices and orthogonalized against the normal); that needs texture
/// coordinates. Throws Error(InvalidArgument), or Error(InvalidGeometry) for
/// a non-finite position.
VertexStreams make_vertex_streams(const LodMesh& level, bool with_tangents, const std::string& what);

}  // namespace scm
