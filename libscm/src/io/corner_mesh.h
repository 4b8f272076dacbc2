// Private to libscm/src/io: the glTF and Draco readers' common ground. Each
// primitive is first read as stored (vertices with their attributes, and
// triangles indexing them), then every primitive taken is gathered into one
// RawMesh corner by corner, welded by position or not.
#pragma once

#include "scm/core/mesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace scm::io_detail {

/// One primitive as stored: per-vertex values (each array empty or one per
/// position) and triangles (strips and fans already converted) indexing them.
struct StoredPrimitive {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<std::vector<Vec2>> texcoords;  ///< [s]: TEXCOORD_s, empty when the set is absent
  std::vector<Vec4> colors;                  ///< RGBA (RGB inputs get alpha 1)
  std::vector<Triangle> triangles;
};

/// Texture-coordinate sets above this are not read (glTF names them
/// TEXCOORD_n; no renderer uses more than a few).
constexpr int kMaxTexcoordSets = 8;

/// Stores `count` elements of `components` values each (`values`, row by
/// row) as the attribute named by the glTF semantic (POSITION, NORMAL,
/// TEXCOORD_n, COLOR_0). Returns false, with `problem` set, when the
/// semantic is known but the element size is not one it allows; attributes
/// it does not read (TANGENT, JOINTS_n, custom ones) are ignored (true).
bool store_attribute(StoredPrimitive& primitive, const std::string& semantic, std::size_t count, int components,
                     const std::vector<double>& values, std::string* problem);

/// A primitive taken into the mesh, with the index of its material in the
/// RawMesh's material list.
struct TakenPrimitive {
  StoredPrimitive geometry;
  int material = 0;
};

/// Gathers the primitives' triangles, in order, into `out` (points, faces,
/// the per-corner arrays, face_materials). With `weld`, corners whose
/// positions are exactly equal share one vertex, numbered in order of first
/// appearance (vertices no triangle uses are gone); without, each
/// primitive's vertices are kept as stored, one primitive after the other.
/// When only some primitives have an attribute, the others' corners get
/// glTF's defaults (flat normals, white, texture coordinates 0) and a
/// warning. Returns the number of vertices of the result.
std::size_t assemble_corner_mesh(const std::vector<TakenPrimitive>& parts, bool weld, RawMesh& out);

}  // namespace scm::io_detail
