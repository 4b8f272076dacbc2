// Private to libscm/src/io: the node hierarchy of a glTF scene flattened to
// the mesh instances it places, each with its world transform.
#pragma once

#include "corner_mesh.h"

#include <tiny_gltf.h>

#include <array>
#include <string>
#include <vector>

namespace scm::io_detail::gltf {

/// A 4 x 4 affine transform, column-major as glTF stores it.
using Mat4 = std::array<double, 16>;

Mat4 identity();
Mat4 multiply(const Mat4& a, const Mat4& b);

/// A node's local transform: its matrix, or translation * rotation * scale.
/// Throws Error(Io) for a matrix or TRS array of the wrong length.
Mat4 local_transform(const tinygltf::Node& node, int index, const std::string& path);

/// A mesh placed by a node.
struct MeshInstance {
  int mesh = -1;
  int node = -1;  ///< -1: taken without a node (an asset with no scene)
  Mat4 world = identity();
};

/// The mesh instances of the default scene (scene 0 when none is named), in
/// depth-first order of its nodes. An asset without scenes gives each mesh
/// once, untransformed, with a warning. Throws Error(Io) for a node or mesh
/// index that does not exist, a cycle in the hierarchy, or a scene index
/// that does not exist.
std::vector<MeshInstance> scene_mesh_instances(const tinygltf::Model& model, const std::string& path,
                                               std::vector<std::string>& warnings);

/// Applies `world` to a primitive: positions by the affine map, normals by
/// the inverse transpose of its linear part (renormalized), and, when the
/// map mirrors (negative determinant), every triangle's winding flipped so
/// that it keeps facing outwards.
void transform_primitive(StoredPrimitive& primitive, const Mat4& world);

}  // namespace scm::io_detail::gltf
