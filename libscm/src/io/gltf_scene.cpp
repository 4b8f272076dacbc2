#include "gltf_scene.h"

#include "scm/core/error.h"

#include <cmath>
#include <utility>

namespace scm::io_detail::gltf {

namespace {

/// Node visits beyond this are refused: a hierarchy that shares subtrees
/// (invalid glTF, but possible in a file) could otherwise multiply them.
constexpr std::size_t kMaxNodeVisits = std::size_t(1) << 20;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error(ErrorCode::Io, path + ": " + what);
}

double& at(Mat4& m, int row, int col) { return m[col * 4 + row]; }
double at(const Mat4& m, int row, int col) { return m[col * 4 + row]; }

bool is_identity(const Mat4& m) { return m == identity(); }

}  // namespace

Mat4 identity() { return Mat4{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += at(a, row, k) * at(b, k, col);
      at(c, row, col) = sum;
    }
  return c;
}

Mat4 local_transform(const tinygltf::Node& node, int index, const std::string& path) {
  const std::string name = "node " + std::to_string(index) + (node.name.empty() ? "" : " '" + node.name + "'");
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16)
      fail(path, name + ": matrix has " + std::to_string(node.matrix.size()) + " numbers, not 16");
    Mat4 m;
    for (int i = 0; i < 16; ++i) m[i] = node.matrix[i];
    return m;
  }
  auto check = [&](const std::vector<double>& v, std::size_t n, const char* what) {
    if (!v.empty() && v.size() != n)
      fail(path, name + ": " + what + " has " + std::to_string(v.size()) + " numbers, not " + std::to_string(n));
  };
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  Mat4 m = identity();
  if (!node.rotation.empty()) {
    double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
    const double length = std::sqrt(x * x + y * y + z * z + w * w);
    if (length > 0.0) x /= length, y /= length, z /= length, w /= length;
    at(m, 0, 0) = 1 - 2 * (y * y + z * z);
    at(m, 0, 1) = 2 * (x * y - z * w);
    at(m, 0, 2) = 2 * (x * z + y * w);
    at(m, 1, 0) = 2 * (x * y + z * w);
    at(m, 1, 1) = 1 - 2 * (x * x + z * z);
    at(m, 1, 2) = 2 * (y * z - x * w);
    at(m, 2, 0) = 2 * (x * z - y * w);
    at(m, 2, 1) = 2 * (y * z + x * w);
    at(m, 2, 2) = 1 - 2 * (x * x + y * y);
  }
  if (!node.scale.empty())
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row) at(m, row, col) *= node.scale[col];
  if (!node.translation.empty())
    for (int row = 0; row < 3; ++row) at(m, row, 3) = node.translation[row];
  return m;
}

std::vector<MeshInstance> scene_mesh_instances(const tinygltf::Model& model, const std::string& path,
                                               std::vector<std::string>& warnings) {
  std::vector<MeshInstance> instances;
  if (model.scenes.empty()) {
    if (!model.meshes.empty()) warnings.push_back("the asset has no scene: every mesh is taken once, in its own space");
    for (std::size_t m = 0; m < model.meshes.size(); ++m) instances.push_back({static_cast<int>(m), -1, identity()});
    return instances;
  }
  const int scene = model.defaultScene < 0 ? 0 : model.defaultScene;
  if (static_cast<std::size_t>(scene) >= model.scenes.size())
    fail(path, "the default scene " + std::to_string(scene) + " does not exist (the file has " +
                   std::to_string(model.scenes.size()) + ")");

  // Depth-first, children in their stored order; `on_path` finds cycles.
  struct Frame {
    int node;
    Mat4 world;
    std::size_t next_child = 0;
  };
  std::vector<bool> on_path(model.nodes.size(), false);
  std::size_t visits = 0;
  auto enter = [&](std::vector<Frame>& stack, int node, const Mat4& parent) {
    if (node < 0 || static_cast<std::size_t>(node) >= model.nodes.size())
      fail(path, "node " + std::to_string(node) + " does not exist (the file has " +
                     std::to_string(model.nodes.size()) + ")");
    if (on_path[node]) fail(path, "node " + std::to_string(node) + " is its own ancestor: the hierarchy has a cycle");
    if (++visits > kMaxNodeVisits)
      fail(path, "the node hierarchy places more than " + std::to_string(kMaxNodeVisits) + " nodes");
    const tinygltf::Node& n = model.nodes[node];
    const Mat4 world = multiply(parent, local_transform(n, node, path));
    if (n.mesh >= 0) {
      if (static_cast<std::size_t>(n.mesh) >= model.meshes.size())
        fail(path, "node " + std::to_string(node) + " uses mesh " + std::to_string(n.mesh) +
                       ", which does not exist (the file has " + std::to_string(model.meshes.size()) + ")");
      instances.push_back({n.mesh, node, world});
    }
    on_path[node] = true;
    stack.push_back({node, world});
  };
  for (int root : model.scenes[scene].nodes) {
    std::vector<Frame> stack;
    enter(stack, root, identity());
    while (!stack.empty()) {
      Frame& top = stack.back();
      const std::vector<int>& children = model.nodes[top.node].children;
      if (top.next_child < children.size()) {
        const int child = children[top.next_child++];
        const Mat4 world = top.world;  // `top` may move when the stack grows
        enter(stack, child, world);
      } else {
        on_path[top.node] = false;
        stack.pop_back();
      }
    }
  }
  return instances;
}

void transform_primitive(StoredPrimitive& primitive, const Mat4& world) {
  if (is_identity(world)) return;
  for (Vec3& p : primitive.positions) {
    Vec3 q;
    for (int row = 0; row < 3; ++row)
      q[row] = at(world, row, 0) * p[0] + at(world, row, 1) * p[1] + at(world, row, 2) * p[2] + at(world, row, 3);
    p = q;
  }
  // The cofactor matrix is det * inverse transpose: the same directions up
  // to det's sign, and defined also for a singular map.
  auto a = [&](int r, int c) { return at(world, r, c); };
  double cof[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      cof[r][c] = a(r1, c1) * a(r2, c2) - a(r1, c2) * a(r2, c1);
    }
  const double det = a(0, 0) * cof[0][0] + a(0, 1) * cof[0][1] + a(0, 2) * cof[0][2];
  const double sign = det < 0.0 ? -1.0 : 1.0;
  for (Vec3& n : primitive.normals) {
    Vec3 m;
    for (int r = 0; r < 3; ++r) m[r] = sign * (cof[r][0] * n[0] + cof[r][1] * n[1] + cof[r][2] * n[2]);
    const double length = m.norm();
    n = length > 0.0 ? m / length : m;
  }
  if (det < 0.0)
    for (Triangle& t : primitive.triangles) std::swap(t[1], t[2]);
}

}  // namespace scm::io_detail::gltf
