// glTF / GLB / Draco input: small assets written here with tinygltf's writer
// (one feature each: sparse accessors, index types, strips and fans, node
// transforms, quantized attributes, welding across a UV seam, errors), and
// the glTF assets of the shared corpus with the figures of its README.
#include "scm/io/gltf_read.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/topology/validate.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using scm::GltfReadOptions;
using scm::GltfReadReport;
using scm::RawMesh;
using scm::Vec2;
using scm::Vec3;
using scm::test::TempDir;

namespace {

/// Builds a glTF model in memory: one buffer, a bufferView per array.
class ModelBuilder {
 public:
  ModelBuilder() {
    model.asset.version = "2.0";
    model.asset.generator = "libscm tests";
    model.buffers.emplace_back();
  }

  /// A bufferView holding `data` (4-byte aligned in the buffer).
  template <typename T>
  int view(const std::vector<T>& data, std::size_t stride = 0) {
    std::vector<unsigned char>& bytes = model.buffers[0].data;
    while (bytes.size() % 4) bytes.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = bytes.size();
    v.byteLength = data.size() * sizeof(T);
    v.byteStride = stride;
    bytes.resize(bytes.size() + v.byteLength);
    if (!data.empty()) std::memcpy(bytes.data() + v.byteOffset, data.data(), v.byteLength);
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size()) - 1;
  }

  int accessor(int view, int component_type, int type, std::size_t count, bool normalized = false,
               std::size_t offset = 0) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    a.normalized = normalized;
    a.byteOffset = offset;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size()) - 1;
  }

  /// A tightly packed accessor of `components`-vectors (or scalars).
  template <typename T>
  int data(const std::vector<T>& values, int component_type, int type, bool normalized = false) {
    const std::size_t components = type == TINYGLTF_TYPE_SCALAR ? 1 : type;  // VEC2..VEC4 are 2..4
    return accessor(view(values), component_type, type, values.size() / components, normalized);
  }
  int vec3(const std::vector<float>& v) { return data(v, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3); }
  int vec2(const std::vector<float>& v) { return data(v, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2); }
  int indices16(const std::vector<std::uint16_t>& v) {
    return data(v, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR);
  }

  tinygltf::Primitive primitive(int position, int indices = -1, int mode = TINYGLTF_MODE_TRIANGLES) {
    tinygltf::Primitive p;
    p.attributes["POSITION"] = position;
    p.indices = indices;
    p.mode = mode;
    return p;
  }

  int mesh(std::vector<tinygltf::Primitive> primitives, const std::string& name = "") {
    tinygltf::Mesh m;
    m.name = name;
    m.primitives = std::move(primitives);
    model.meshes.push_back(m);
    return static_cast<int>(model.meshes.size()) - 1;
  }

  int node(int mesh, const std::vector<int>& children = {}) {
    tinygltf::Node n;
    n.mesh = mesh;
    n.children = children;
    model.nodes.push_back(n);
    return static_cast<int>(model.nodes.size()) - 1;
  }

  /// The default scene with these root nodes.
  void scene(const std::vector<int>& roots) {
    tinygltf::Scene s;
    s.nodes = roots;
    model.scenes = {s};
    model.defaultScene = 0;
  }

  /// A scene with one node per mesh, untransformed.
  void scene_of_all_meshes() {
    std::vector<int> roots;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) roots.push_back(node(static_cast<int>(m)));
    scene(roots);
  }

  /// Writes .gltf (+ .bin, or the buffer as a data URI when `embed`) or .glb
  /// (by the extension of `path`).
  void write(const std::string& path, bool embed = false) {
    tinygltf::TinyGLTF writer;
    const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
    REQUIRE(writer.WriteGltfSceneToFile(&model, path, true, embed || binary, true, binary));
  }

  tinygltf::Model model;
};

/// The unit square split along its diagonal: 4 vertices, 2 triangles.
const std::vector<float> kSquare = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
const std::vector<std::uint16_t> kSquareTriangles = {0, 1, 2, 0, 2, 3};

/// The positions of each face's corners, in order (for comparing meshes
/// whatever their vertex numbering).
std::vector<std::array<Vec3, 3>> face_positions(const RawMesh& m) {
  std::vector<std::array<Vec3, 3>> out;
  for (const auto& f : m.faces) out.push_back({m.points[f[0]], m.points[f[1]], m.points[f[2]]});
  return out;
}

std::string read_error(const std::string& path, const GltfReadOptions& options = {}) {
  try {
    scm::read_gltf(path, options);
  } catch (const scm::Error& e) {
    CHECK(e.code() == scm::ErrorCode::Io);
    return e.what();
  }
  FAIL("read_gltf(" << path << ") did not throw");
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

// ---------------------------------------------------------------------------
// Assets written here

TEST_CASE("gltf_read: an indexed quad in .gltf + .bin and .glb loads as 4 vertices and 2 triangles", "[io][gltf]") {
  TempDir dir;
  ModelBuilder b;
  b.mesh({b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles))}, "square");
  b.scene_of_all_meshes();
  for (const std::string name : {"square.gltf", "square.glb"}) {
    INFO(name);
    b.write(dir.file(name));
    GltfReadReport report;
    const RawMesh m = scm::read_gltf(dir.file(name), {}, &report);
    REQUIRE(m.points.size() == 4);
    REQUIRE(m.faces.size() == 2);
    CHECK(m.points[2] == Vec3(1, 1, 0));
    CHECK(m.faces[0] == std::vector<int>{0, 1, 2});
    CHECK(m.faces[1] == std::vector<int>{0, 2, 3});
    CHECK(m.texcoords.empty());
    CHECK(m.normals.empty());
    CHECK(m.corner_texcoords.empty());
    CHECK(m.corner_normals.empty());
    // No material: one default material, used by both faces.
    REQUIRE(m.materials.size() == 1);
    CHECK(m.face_materials == std::vector<int>{0, 0});
    REQUIRE(report.taken.size() == 1);
    CHECK(contains(report.taken[0], "primitive 0 of mesh 0 'square': 2 triangles"));
    CHECK(report.stored_vertices == 4);
    CHECK(report.welded_vertices == 4);
    // read_raw_mesh dispatches both extensions here.
    CHECK(scm::read_raw_mesh(dir.file(name)).faces.size() == 2);
  }
}

TEST_CASE("gltf_read: a quad split at a UV seam welds to 4 vertices, each of its 6 corners keeps its own UV",
          "[io][gltf][weld]") {
  // Two primitives, one triangle each, sharing the diagonal by position only;
  // the second one's UVs are shifted by 0.5 in u (a seam along the diagonal).
  TempDir dir;
  ModelBuilder b;
  tinygltf::Primitive first = b.primitive(b.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0}));
  first.attributes["TEXCOORD_0"] = b.vec2({0, 0, 1, 0, 1, 1});
  tinygltf::Primitive second = b.primitive(b.vec3({0, 0, 0, 1, 1, 0, 0, 1, 0}));
  second.attributes["TEXCOORD_0"] = b.vec2({0.5, 0, 1.5, 1, 0.5, 1});
  b.mesh({first, second});
  b.scene_of_all_meshes();
  b.write(dir.file("seam.glb"));

  GltfReadReport report;
  const RawMesh welded = scm::read_gltf(dir.file("seam.glb"), {}, &report);
  REQUIRE(welded.points.size() == 4);
  REQUIRE(welded.faces.size() == 2);
  CHECK(welded.faces[0] == std::vector<int>{0, 1, 2});
  CHECK(welded.faces[1] == std::vector<int>{0, 2, 3});  // first appearance order
  CHECK(report.stored_vertices == 6);
  CHECK(report.welded_vertices == 4);
  REQUIRE(welded.corner_texcoords.size() == 1);
  const std::vector<Vec2> uv = {{0, 0}, {1, 0}, {1, 1}, {0.5, 0}, {1.5, 1}, {0.5, 1}};
  CHECK(welded.corner_texcoords[0] == uv);
  CHECK(welded.texcoords.empty());
  const scm::TopologyReport topology = scm::analyze_mesh(welded);
  CHECK(topology.n_boundary_loops == 1);
  CHECK(topology.euler_characteristic == 1);
  CHECK(topology.n_components == 1);

  GltfReadOptions apart;
  apart.weld = false;
  const RawMesh stored = scm::read_gltf(dir.file("seam.glb"), apart, &report);
  CHECK(stored.points.size() == 6);
  CHECK(stored.faces[1] == std::vector<int>{3, 4, 5});
  CHECK(stored.corner_texcoords[0] == uv);
  CHECK(report.welded_vertices == 6);
  CHECK(scm::analyze_mesh(stored).n_components == 2);
}

// ---------------------------------------------------------------------------
// The shared corpus

TEST_CASE("gltf_read: Duck_front.glb welds into a textured topological disk", "[io][gltf][corpus]") {
  const std::string relative = "gltf/Duck_front.glb";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  GltfReadReport report;
  const RawMesh m = scm::read_gltf(*path, {}, &report);
  // README: welded 1404 vertices, 2720 faces, one boundary loop, chi 1.
  CHECK(report.stored_vertices == 1615);
  CHECK(report.welded_vertices == 1404);
  REQUIRE(m.points.size() == 1404);
  REQUIRE(m.faces.size() == 2720);
  scm::TopologyReport topology;
  CHECK_NOTHROW(scm::require_disk(m, {}, &topology));
  CHECK(topology.n_boundary_loops == 1);
  CHECK(topology.euler_characteristic == 1);
  CHECK(topology.genus == 0);
  CHECK(topology.bbox_diagonal == Approx(2.108).epsilon(1e-3));  // the node's 0.01 scale applied
  // Every corner has its TEXCOORD_0 and NORMAL; nothing per vertex.
  REQUIRE(m.corner_texcoords.size() == 1);
  CHECK(m.corner_texcoords[0].size() == 3 * 2720);
  CHECK(m.corner_normals.size() == 3 * 2720);
  CHECK(m.texcoords.empty());
  CHECK(m.normals.empty());
  for (const Vec3& n : m.corner_normals) REQUIRE(n.norm() == Approx(1.0).epsilon(1e-6));
  // One material, its base colour texture the embedded 512 x 512 PNG.
  REQUIRE(m.materials.size() == 1);
  CHECK(m.materials[0].name == "blinn3-fx");
  REQUIRE(m.materials[0].base_color.present());
  CHECK(m.materials[0].base_color.texcoord == 0);
  REQUIRE(m.images.size() == 1);
  const scm::Image& image = m.images[m.materials[0].base_color.image];
  CHECK(image.width == 512);
  CHECK(image.height == 512);
  CHECK(image.rgba.size() == 512u * 512u * 4u);
  CHECK(m.face_materials == std::vector<int>(2720, 0));
  REQUIRE(report.taken.size() == 1);
  CHECK(report.taken[0] == "primitive 0 of mesh 0 'LOD3spShape': 2720 triangles, material 0 'blinn3-fx', node 2");

  // As stored: 8 pieces with 11 boundary loops (README).
  GltfReadOptions apart;
  apart.weld = false;
  const RawMesh stored = scm::read_gltf(*path, apart);
  const scm::TopologyReport pieces = scm::analyze_mesh(stored);
  CHECK(stored.points.size() == 1615);
  CHECK(pieces.n_boundary_loops == 11);
  CHECK(pieces.n_components == 8);
  CHECK(pieces.euler_characteristic == 5);
}
