// glTF / GLB / Draco input: small assets written here with tinygltf's writer
// (one feature each: sparse accessors, index types, strips and fans, node
// transforms, quantized attributes, welding across a UV seam, errors), and
// the glTF assets of the shared corpus with the figures of its README.
#include "scm/io/gltf_read.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/topology/validate.h"
#include "support/robustness_record.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <tiny_gltf.h>
#include <zlib.h>

#if SCM_WITH_DRACO
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <draco/point_cloud/point_cloud_builder.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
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

/// Records a file the glTF and Draco readers refused with `message`.
void record_refused(const std::string& bad_input_class, const std::string& case_name, const std::string& message,
                    const TempDir& dir, const std::string& area = "readers") {
  scm::test::record_robustness(area, bad_input_class, case_name,
                               "Error(Io): '" + scm::test::record_excerpt(message) + "'");
}

/// The first of a mesh's warnings that holds `part` ("" if none does).
std::string warning_with(const RawMesh& m, const std::string& part) {
  for (const std::string& w : m.warnings)
    if (contains(w, part)) return w;
  return "";
}

/// The bad-input classes of this file's records.
const char* const kNotGltf = "a file that is missing or no glTF";
const char* const kInconsistent = "a glTF accessor, bufferView or node that cannot be";
const char* const kNotTriangles = "glTF points or lines, not triangles";
const char* const kBadDraco = "a Draco stream that does not fit or decode";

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
    CHECK(contains(report.taken[0], "mesh 0 'square' primitive 0: 2 triangles"));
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
  CHECK(report.taken[0] == "mesh 0 'LOD3spShape' primitive 0: 2720 triangles, material 0 'blinn3-fx', node 2");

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

// ---------------------------------------------------------------------------
// Index types, strips, fans, sparse and quantized attributes

TEST_CASE("gltf_read: indices as unsigned byte, short and int, and no indices at all, give the same triangles",
          "[io][gltf]") {
  TempDir dir;
  for (int type : {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, -1}) {
    INFO("component type " << type);
    ModelBuilder b;
    int indices = -1;
    int position = b.vec3(kSquare);
    if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE)
      indices = b.data(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3}, type, TINYGLTF_TYPE_SCALAR);
    else if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) indices = b.indices16(kSquareTriangles);
    else if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      indices = b.data(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}, type, TINYGLTF_TYPE_SCALAR);
    else  // non-indexed: the corners are stored one by one, 6 vertices
      position = b.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0});
    b.mesh({b.primitive(position, indices)});
    b.scene_of_all_meshes();
    b.write(dir.file("square.glb"));
    GltfReadReport report;
    const RawMesh m = scm::read_gltf(dir.file("square.glb"), {}, &report);
    CHECK(report.stored_vertices == (type == -1 ? 6u : 4u));
    REQUIRE(m.points.size() == 4);
    CHECK(m.faces == std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}});
    CHECK(m.points[3] == Vec3(0, 1, 0));
    GltfReadOptions apart;
    apart.weld = false;
    CHECK(scm::read_gltf(dir.file("square.glb"), apart).points.size() == (type == -1 ? 6u : 4u));
  }
}

TEST_CASE("gltf_read: a triangle strip alternates winding and a fan turns about its first vertex", "[io][gltf]") {
  TempDir dir;
  ModelBuilder b;
  // A zigzag strip 0-1-2-3-4 over two rows, and a fan about (0, 0, 1).
  const int strip_points = b.vec3({0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 0});
  const int fan_points = b.vec3({0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, -1, 1, 1});
  b.mesh({b.primitive(strip_points, -1, TINYGLTF_MODE_TRIANGLE_STRIP)}, "strip");
  // The fan indexed, with a repeated index making a degenerate joint.
  b.mesh({b.primitive(fan_points, b.indices16({0, 1, 2, 3, 3, 4}), TINYGLTF_MODE_TRIANGLE_FAN)}, "fan");
  b.scene_of_all_meshes();
  b.write(dir.file("strips.gltf"));
  GltfReadOptions options;
  options.weld = false;
  options.mesh = "strip";
  const RawMesh strip = scm::read_gltf(dir.file("strips.gltf"), options);
  CHECK(strip.faces == std::vector<std::vector<int>>{{0, 1, 2}, {1, 3, 2}, {2, 3, 4}});
  scm::TopologyReport t = scm::analyze_mesh(strip);
  CHECK(t.n_misoriented_edges == 0);
  CHECK(t.n_boundary_loops == 1);
  options.mesh = "fan";
  const RawMesh fan = scm::read_gltf(dir.file("strips.gltf"), options);
  // (1 2 0), (2 3 0), (3 3 0) dropped, (3 4 0).
  CHECK(fan.faces == std::vector<std::vector<int>>{{1, 2, 0}, {2, 3, 0}, {3, 4, 0}});
  t = scm::analyze_mesh(fan);
  CHECK(t.n_misoriented_edges == 0);
  CHECK(t.euler_characteristic == 1);
  // Every fan triangle faces +z (counter-clockwise seen from above).
  for (const auto& f : face_positions(fan)) CHECK(OpenMesh::cross(f[1] - f[0], f[2] - f[0])[2] > 0);
}

TEST_CASE("gltf_read: a sparse accessor replaces the elements it names", "[io][gltf]") {
  TempDir dir;
  ModelBuilder b;
  const int position = b.vec3(kSquare);
  // Vertex 2 moves to (2, 2, 0).
  tinygltf::Accessor& a = b.model.accessors[position];
  a.sparse.isSparse = true;
  a.sparse.count = 1;
  a.sparse.indices.bufferView = b.view(std::vector<std::uint16_t>{2, 0});  // padded to 4 bytes
  a.sparse.indices.byteOffset = 0;
  a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  a.sparse.values.bufferView = b.view(std::vector<float>{2, 2, 0});
  a.sparse.values.byteOffset = 0;
  tinygltf::Primitive p = b.primitive(position, b.indices16(kSquareTriangles));
  // Texture coordinates with no bufferView at all: zeros, then the sparse values.
  const int uv = b.accessor(-1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, 4);
  tinygltf::Accessor& u = b.model.accessors[uv];
  u.sparse.isSparse = true;
  u.sparse.count = 2;
  u.sparse.indices.bufferView = b.view(std::vector<std::uint8_t>{1, 3, 0, 0});
  u.sparse.indices.byteOffset = 0;
  u.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  u.sparse.values.bufferView = b.view(std::vector<float>{0.25f, 0.5f, 0.75f, 1.0f});
  u.sparse.values.byteOffset = 0;
  p.attributes["TEXCOORD_0"] = uv;
  b.mesh({p});
  b.scene_of_all_meshes();
  b.write(dir.file("sparse.glb"));
  const RawMesh m = scm::read_gltf(dir.file("sparse.glb"));
  REQUIRE(m.points.size() == 4);
  CHECK(m.points[0] == Vec3(0, 0, 0));
  CHECK(m.points[1] == Vec3(1, 0, 0));
  CHECK(m.points[2] == Vec3(2, 2, 0));
  CHECK(m.points[3] == Vec3(0, 1, 0));
  REQUIRE(m.corner_texcoords.size() == 1);
  // Corners: 0 1 2, 0 2 3.
  const std::vector<Vec2> expected = {{0, 0}, {0.25, 0.5}, {0, 0}, {0, 0}, {0, 0}, {0.75, 1.0}};
  CHECK(m.corner_texcoords[0] == expected);
}

TEST_CASE("gltf_read: KHR_mesh_quantization normalized shorts, interleaved, dequantized by the node transform",
          "[io][gltf][transform]") {
  TempDir dir;
  ModelBuilder b;
  // One interleaved bufferView, 16 bytes per vertex: position as 3 normalized
  // shorts + 2 bytes padding, normal as 3 normalized bytes + 1 padding, uv as
  // 2 normalized unsigned shorts.
  struct Vertex {
    std::int16_t position[3], pad;
    std::int8_t normal[3], pad2;
    std::uint16_t uv[2];
  };
  static_assert(sizeof(Vertex) == 16, "packed as glTF needs it");
  const std::vector<Vertex> vertices = {{{0, 0, 0}, 0, {0, 0, 127}, 0, {0, 0}},
                                        {{32767, 0, 0}, 0, {0, 0, 127}, 0, {65535, 0}},
                                        {{32767, 32767, 0}, 0, {0, 0, 127}, 0, {65535, 65535}},
                                        {{-32767, 32767, -32768}, 0, {-128, 0, 0}, 0, {0, 32768}}};
  const int view = b.view(vertices, sizeof(Vertex));
  tinygltf::Primitive p = b.primitive(b.accessor(view, TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_TYPE_VEC3, 4, true, 0),
                                      b.indices16(kSquareTriangles));
  p.attributes["NORMAL"] = b.accessor(view, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC3, 4, true, 8);
  p.attributes["TEXCOORD_0"] =
      b.accessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC2, 4, true, 12);
  b.mesh({p});
  // The dequantizing node: scale 10, then translate by (5, 0, 0).
  const int node = b.node(0);
  b.model.nodes[node].scale = {10, 10, 10};
  b.model.nodes[node].translation = {5, 0, 0};
  b.scene({node});
  b.model.extensionsUsed = {"KHR_mesh_quantization"};
  b.model.extensionsRequired = {"KHR_mesh_quantization"};
  b.write(dir.file("quantized.glb"));
  const RawMesh m = scm::read_gltf(dir.file("quantized.glb"));
  CHECK(m.warnings.empty());
  REQUIRE(m.points.size() == 4);
  CHECK(m.points[0] == Vec3(5, 0, 0));
  CHECK(m.points[1] == Vec3(15, 0, 0));
  CHECK(m.points[2] == Vec3(15, 10, 0));
  CHECK(m.points[3] == Vec3(-5, 10, -10));  // -32768 clamps to -1
  REQUIRE(m.corner_normals.size() == 6);
  CHECK(m.corner_normals[0] == Vec3(0, 0, 1));
  CHECK(m.corner_normals[5] == Vec3(-1, 0, 0));  // corner 2 of face 1 is vertex 3
  REQUIRE(m.corner_texcoords.size() == 1);
  CHECK(m.corner_texcoords[0][2] == Vec2(1, 1));
  CHECK(m.corner_texcoords[0][5][1] == Approx(32768.0 / 65535.0));
  // Without transforms: mesh space, the quantized values normalized.
  GltfReadOptions local;
  local.apply_transforms = false;
  const RawMesh raw = scm::read_gltf(dir.file("quantized.glb"), local);
  CHECK(raw.points[1] == Vec3(1, 0, 0));
  CHECK(raw.points[3] == Vec3(-1, 1, -1));
}

// ---------------------------------------------------------------------------
// Node transforms

TEST_CASE("gltf_read: a node hierarchy with rotation and non-uniform scale gives world positions and normals",
          "[io][gltf][transform]") {
  TempDir dir;
  ModelBuilder b;
  tinygltf::Primitive p = b.primitive(b.vec3({1, 1, 1, 2, 1, 1, 1, 2, 1}));
  const double r = 1.0 / std::sqrt(2.0);
  p.attributes["NORMAL"] = b.vec3({float(r), float(r), 0, 1, 0, 0, 0, 0, 1});
  b.mesh({p}, "tri");
  // parent: translate (1, 2, 3) after a rotation by 90 degrees about z;
  // child: scale (2, 3, 4), the mesh. A second, mirrored instance beside it.
  const int child = b.node(0);
  b.model.nodes[child].scale = {2, 3, 4};
  const int parent = b.node(-1, {child});
  b.model.nodes[parent].translation = {1, 2, 3};
  b.model.nodes[parent].rotation = {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)};
  const int mirror = b.node(0);
  b.model.nodes[mirror].matrix = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1};
  b.scene({parent, mirror});
  b.write(dir.file("hierarchy.gltf"));

  GltfReadReport report;
  const RawMesh m = scm::read_gltf(dir.file("hierarchy.gltf"), {}, &report);
  REQUIRE(m.faces.size() == 2);
  REQUIRE(m.points.size() == 6);
  REQUIRE(report.taken.size() == 2);
  CHECK(contains(report.taken[0], "node 0"));
  CHECK(contains(report.taken[1], "node 2"));
  // (x, y, z) -> scale (2x, 3y, 4z) -> rotate (-3y, 2x, 4z) -> + (1, 2, 3).
  auto world = [](double x, double y, double z) { return Vec3(-3 * y + 1, 2 * x + 2, 4 * z + 3); };
  const Vec3 expected[3] = {world(1, 1, 1), world(2, 1, 1), world(1, 2, 1)};
  for (int k = 0; k < 3; ++k) CHECK((m.points[m.faces[0][k]] - expected[k]).norm() < 1e-12);
  // Normals: inverse transpose of R S, renormalized. (1, 1, 0) / sqrt 2
  // -> S^-1: (1/2, 1/3, 0) -> R: (-1/3, 1/2, 0).
  const Vec3 n0 = Vec3(-1.0 / 3, 0.5, 0).normalized();
  CHECK((m.corner_normals[0] - n0).norm() < 1e-12);
  CHECK((m.corner_normals[1] - Vec3(0, 1, 0)).norm() < 1e-12);
  CHECK((m.corner_normals[2] - Vec3(0, 0, 1)).norm() < 1e-12);
  // The mirrored instance: positions x -> 10 - x, winding flipped so that
  // the face's geometric normal still agrees with its (mirrored) normals.
  const auto mirrored = face_positions(m)[1];
  CHECK(mirrored[0] == Vec3(9, 1, 1));
  CHECK(mirrored[1] == Vec3(9, 2, 1));  // corners 1 and 2 swapped
  CHECK(mirrored[2] == Vec3(8, 1, 1));
  const Vec3 geometric = OpenMesh::cross(mirrored[1] - mirrored[0], mirrored[2] - mirrored[0]);
  CHECK(geometric[2] > 0);                                           // as the original (1,1,1),(2,1,1),(1,2,1) faces +z
  CHECK((m.corner_normals[3 + 2] - Vec3(-1, 0, 0)).norm() < 1e-12);  // (1,0,0) mirrored, on the swapped corner

  // Mesh space: one copy, untransformed.
  GltfReadOptions local;
  local.apply_transforms = false;
  const RawMesh raw = scm::read_gltf(dir.file("hierarchy.gltf"), local);
  REQUIRE(raw.faces.size() == 1);
  CHECK(raw.points[0] == Vec3(1, 1, 1));
  CHECK(raw.corner_normals[0] == Vec3(float(r), float(r), 0));
}

TEST_CASE("gltf_read: a cycle in the node hierarchy is refused", "[io][gltf][errors]") {
  TempDir dir;
  ModelBuilder b;
  b.mesh({b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles))});
  const int a = b.node(0);
  const int c = b.node(-1, {a});
  b.model.nodes[a].children = {c};
  b.scene({a});
  b.write(dir.file("cycle.gltf"));
  const std::string message = read_error(dir.file("cycle.gltf"));
  CHECK(contains(message, "cycle"));
  record_refused(kInconsistent, "a cycle in the node hierarchy", message, dir);
}

// ---------------------------------------------------------------------------
// Buffers, meshes and primitives

TEST_CASE("gltf_read: a .gltf with its buffer embedded as a base64 data URI", "[io][gltf]") {
  TempDir dir;
  ModelBuilder b;
  b.mesh({b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles))});
  b.scene_of_all_meshes();
  b.write(dir.file("embedded.gltf"), true);
  REQUIRE(contains(scm::test::read_bytes(dir.file("embedded.gltf")), "data:application/octet-stream;base64,"));
  REQUIRE(dir.entries().size() == 1);  // no .bin beside it
  const RawMesh m = scm::read_gltf(dir.file("embedded.gltf"));
  CHECK(m.points.size() == 4);
  CHECK(m.faces.size() == 2);
  CHECK(m.points[1] == Vec3(1, 0, 0));
}

TEST_CASE("gltf_read: several meshes and primitives are merged, or one is selected by name, index or primitive",
          "[io][gltf]") {
  TempDir dir;
  ModelBuilder b;
  tinygltf::Material red, blue;
  red.name = "red";
  red.pbrMetallicRoughness.baseColorFactor = {1, 0, 0, 1};
  blue.name = "blue";
  b.model.materials = {red, blue};
  tinygltf::Primitive square = b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles));
  square.material = 0;
  tinygltf::Primitive triangle = b.primitive(b.vec3({1, 0, 0, 2, 0, 0, 1, 1, 0}));
  triangle.material = 1;
  tinygltf::Primitive far = b.primitive(b.vec3({0, 0, 5, 1, 0, 5, 0, 1, 5}));  // no material
  b.mesh({square, triangle}, "two");
  b.mesh({far}, "far");
  b.scene_of_all_meshes();
  b.write(dir.file("several.glb"));

  GltfReadReport report;
  const RawMesh all = scm::read_gltf(dir.file("several.glb"), {}, &report);
  CHECK(all.faces.size() == 4);
  CHECK(all.points.size() == 8);       // (1,0,0) and (1,1,0) shared by square and triangle
  REQUIRE(all.materials.size() == 3);  // red, blue, and the default one for "far"
  CHECK(all.materials[0].base_color_factor == std::array<double, 4>{1, 0, 0, 1});
  CHECK(all.materials[2].name == "default");
  CHECK(all.face_materials == std::vector<int>{0, 0, 1, 2});
  REQUIRE(report.taken.size() == 3);
  CHECK(report.taken[0] == "mesh 0 'two' primitive 0: 2 triangles, material 0 'red', node 0");
  CHECK(report.taken[1] == "mesh 0 'two' primitive 1: 1 triangle, material 1 'blue', node 0");
  CHECK(report.taken[2] == "mesh 1 'far' primitive 0: 1 triangle, material 2 (default), node 1");
  CHECK(scm::analyze_mesh(all).n_components == 2);

  GltfReadOptions one;
  one.mesh = "two";
  one.primitive = 1;
  const RawMesh triangle_only = scm::read_gltf(dir.file("several.glb"), one, &report);
  REQUIRE(triangle_only.faces.size() == 1);
  CHECK(triangle_only.points[0] == Vec3(1, 0, 0));
  CHECK(triangle_only.face_materials == std::vector<int>{1});
  CHECK(triangle_only.materials.size() == 2);  // no default needed
  CHECK(report.taken.size() == 1);

  one.mesh = "1";  // by index
  one.primitive = -1;
  CHECK(scm::read_gltf(dir.file("several.glb"), one).points[0] == Vec3(0, 0, 5));
  one.mesh = "two";
  CHECK(scm::read_gltf(dir.file("several.glb"), one).faces.size() == 3);

  one.mesh = "three";
  CHECK(contains(read_error(dir.file("several.glb"), one), "no mesh named 'three'"));
  one.mesh = "two";
  one.primitive = 2;
  CHECK(contains(read_error(dir.file("several.glb"), one), "no selected mesh has a primitive 2"));
}

TEST_CASE("gltf_read: points and lines are refused by name", "[io][gltf][errors]") {
  TempDir dir;
  ModelBuilder b;
  b.mesh({b.primitive(b.vec3(kSquare), b.indices16({0, 1, 1, 2}), TINYGLTF_MODE_LINE)}, "x");
  b.scene_of_all_meshes();
  b.write(dir.file("lines.glb"));
  const std::string message = read_error(dir.file("lines.glb"));
  CHECK(message == dir.file("lines.glb") + ": primitive 0 of mesh 0 'x' is LINES: only triangles can be remeshed");
  record_refused(kNotTriangles, "a LINES primitive alone", message, dir);

  // Beside a triangle primitive, merged: left out with a warning.
  ModelBuilder mixed;
  mixed.mesh({mixed.primitive(mixed.vec3(kSquare), -1, TINYGLTF_MODE_POINTS),
              mixed.primitive(mixed.vec3(kSquare), mixed.indices16(kSquareTriangles))},
             "mixed");
  mixed.scene_of_all_meshes();
  mixed.write(dir.file("mixed.glb"));
  const RawMesh m = scm::read_gltf(dir.file("mixed.glb"));
  CHECK(m.faces.size() == 2);
  CHECK(std::any_of(m.warnings.begin(), m.warnings.end(), [](const std::string& w) {
    return contains(w, "primitive 0 of mesh 0 'mixed' is POINTS: only triangles can be remeshed");
  }));
  scm::test::record_robustness("readers", kNotTriangles, "a POINTS primitive beside a triangle one",
                               "the triangles read (" + std::to_string(m.faces.size()) + " faces), the points left " +
                                   "out with a warning: '" + scm::test::record_excerpt(warning_with(m, "is POINTS")) +
                                   "'");
  // Selected by itself, the points primitive is refused.
  GltfReadOptions points;
  points.primitive = 0;
  const std::string points_only = read_error(dir.file("mixed.glb"), points);
  CHECK(contains(points_only, "is POINTS: only triangles can be remeshed"));
  record_refused(kNotTriangles, "a POINTS primitive selected alone", points_only, dir);
}

// ---------------------------------------------------------------------------
// Materials, images and colours

namespace {

/// A w x h RGBA image whose texel (x, y) is (x, y, 7, 255 - x).
tinygltf::Image test_image(int w, int h, const std::string& name) {
  tinygltf::Image image;
  image.name = name;
  image.width = w;
  image.height = h;
  image.component = 4;
  image.bits = 8;
  image.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image.mimeType = "image/png";
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int v : {x, y, 7, 255 - x}) image.image.push_back(static_cast<unsigned char>(v));
  return image;
}

}  // namespace

TEST_CASE("gltf_read: materials keep their factors, textures, texture sets, samplers and alpha; images decode",
          "[io][gltf][material]") {
  TempDir dir;
  ModelBuilder b;
  b.model.images = {test_image(3, 2, "albedo"), test_image(2, 2, "other")};
  tinygltf::Sampler sampler;
  sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
  sampler.wrapT = TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
  b.model.samplers = {sampler};
  tinygltf::Texture albedo, other;
  albedo.source = 0;
  albedo.sampler = 0;
  other.source = 1;
  b.model.textures = {albedo, other};
  tinygltf::Material m;
  m.name = "painted";
  m.pbrMetallicRoughness.baseColorFactor = {0.5, 0.25, 1, 0.75};
  m.pbrMetallicRoughness.metallicFactor = 0.1;
  m.pbrMetallicRoughness.roughnessFactor = 0.6;
  m.pbrMetallicRoughness.baseColorTexture.index = 0;
  m.pbrMetallicRoughness.metallicRoughnessTexture.index = 1;
  m.normalTexture.index = 1;
  m.normalTexture.scale = 0.5;
  m.occlusionTexture.index = 1;
  m.occlusionTexture.strength = 0.25;
  m.emissiveTexture.index = 0;
  m.emissiveTexture.texCoord = 1;
  m.emissiveFactor = {1, 0.5, 0};
  m.alphaMode = "MASK";
  m.alphaCutoff = 0.3;
  m.doubleSided = true;
  b.model.materials = {m};
  tinygltf::Primitive p = b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles));
  p.material = 0;
  p.attributes["TEXCOORD_0"] = b.vec2({0, 0, 1, 0, 1, 1, 0, 1});
  p.attributes["TEXCOORD_1"] = b.vec2({0, 1, 1, 1, 1, 0, 0, 0});
  // COLOR_0 as normalized unsigned bytes, RGB: alpha 1.
  p.attributes["COLOR_0"] = b.data(std::vector<std::uint8_t>{255, 0, 51, 0, 255, 0, 0, 0, 255, 255, 255, 255},
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC3, true);
  b.mesh({p});
  b.scene_of_all_meshes();
  b.write(dir.file("painted.glb"));

  const RawMesh mesh = scm::read_gltf(dir.file("painted.glb"));
  CHECK(mesh.warnings.empty());
  REQUIRE(mesh.materials.size() == 1);
  const scm::Material& out = mesh.materials[0];
  CHECK(out.name == "painted");
  CHECK(out.base_color_factor == std::array<double, 4>{0.5, 0.25, 1, 0.75});
  CHECK(out.metallic_factor == 0.1);
  CHECK(out.roughness_factor == 0.6);
  CHECK(out.emissive_factor == std::array<double, 3>{1, 0.5, 0});
  CHECK(out.alpha_mode == scm::AlphaMode::Mask);
  CHECK(out.alpha_cutoff == 0.3);
  CHECK(out.double_sided);
  REQUIRE(out.base_color.present());
  CHECK(out.base_color.wrap_s == scm::TextureWrap::ClampToEdge);
  CHECK(out.base_color.wrap_t == scm::TextureWrap::MirroredRepeat);
  CHECK(out.metallic_roughness.wrap_s == scm::TextureWrap::Repeat);  // no sampler: repeat
  CHECK(out.normal.scale == 0.5);
  CHECK(out.occlusion.scale == 0.25);
  CHECK(out.emissive.texcoord == 1);
  CHECK(out.emissive.image == out.base_color.image);  // one image, decoded once
  REQUIRE(mesh.images.size() == 2);
  const scm::Image& albedo_image = mesh.images[out.base_color.image];
  CHECK(albedo_image.name == "albedo");
  REQUIRE(albedo_image.width == 3);
  REQUIRE(albedo_image.height == 2);
  const std::vector<std::uint8_t> texel_2_1(albedo_image.rgba.begin() + (1 * 3 + 2) * 4,
                                            albedo_image.rgba.begin() + (1 * 3 + 2) * 4 + 4);
  CHECK(texel_2_1 == std::vector<std::uint8_t>{2, 1, 7, 253});
  CHECK(mesh.images[out.normal.image].width == 2);
  REQUIRE(mesh.corner_texcoords.size() == 2);
  CHECK(mesh.corner_texcoords[1][1] == Vec2(1, 1));
  REQUIRE(mesh.corner_colors.size() == 6);
  CHECK(mesh.corner_colors[0] == scm::Vec4(1, 0, 0.2, 1));
  CHECK(mesh.corner_colors[5] == scm::Vec4(1, 1, 1, 1));
}

TEST_CASE("gltf_read: COLOR_0 as RGBA unsigned shorts; primitives without it get white", "[io][gltf][material]") {
  TempDir dir;
  ModelBuilder b;
  tinygltf::Primitive coloured = b.primitive(b.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  coloured.attributes["COLOR_0"] =
      b.data(std::vector<std::uint16_t>{65535, 0, 0, 32768, 0, 65535, 0, 65535, 0, 0, 65535, 0},
             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, true);
  b.mesh({coloured, b.primitive(b.vec3({0, 0, 1, 1, 0, 1, 0, 1, 1}))});
  b.scene_of_all_meshes();
  b.write(dir.file("colours.glb"));
  const RawMesh m = scm::read_gltf(dir.file("colours.glb"));
  REQUIRE(m.corner_colors.size() == 6);
  CHECK(m.corner_colors[0][0] == 1.0);
  CHECK(m.corner_colors[0][3] == Approx(32768.0 / 65535.0));
  CHECK(m.corner_colors[2] == scm::Vec4(0, 0, 1, 0));
  CHECK(m.corner_colors[3] == scm::Vec4(1, 1, 1, 1));
  CHECK(std::any_of(m.warnings.begin(), m.warnings.end(), [](const std::string& w) { return contains(w, "COLOR_0"); }));
}

TEST_CASE("gltf_read: an unsupported optional extension is a warning, an unsupported required one an error",
          "[io][gltf][errors]") {
  TempDir dir;
  ModelBuilder b;
  b.model.images = {test_image(2, 2, "albedo")};
  tinygltf::Texture texture;
  texture.source = 0;
  b.model.textures = {texture};
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorTexture.index = 0;
  tinygltf::Value::Object transform;
  transform["scale"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(2.0), tinygltf::Value(2.0)});
  m.pbrMetallicRoughness.baseColorTexture.extensions["KHR_texture_transform"] = tinygltf::Value(transform);
  b.model.materials = {m};
  tinygltf::Primitive p = b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles));
  p.material = 0;
  p.attributes["TEXCOORD_0"] = b.vec2({0, 0, 1, 0, 1, 1, 0, 1});
  b.mesh({p});
  b.scene_of_all_meshes();
  b.model.extensionsUsed = {"KHR_texture_transform"};
  b.write(dir.file("transform.glb"));
  const RawMesh mesh = scm::read_gltf(dir.file("transform.glb"));
  CHECK(mesh.faces.size() == 2);
  CHECK(mesh.materials[0].base_color.present());
  CHECK(std::any_of(mesh.warnings.begin(), mesh.warnings.end(), [](const std::string& w) {
    return contains(w, "KHR_texture_transform is not supported: ignored");
  }));
  scm::test::record_robustness("readers", "an unsupported glTF extension", "KHR_texture_transform, optional",
                               "read (" + std::to_string(mesh.faces.size()) + " faces) with a warning: '" +
                                   scm::test::record_excerpt(warning_with(mesh, "KHR_texture_transform")) + "'");

  b.model.extensionsUsed = {"KHR_texture_transform", "EXT_unknown_thing"};
  b.model.extensionsRequired = {"KHR_texture_transform", "EXT_unknown_thing"};
  b.write(dir.file("required.glb"));
  const std::string required = read_error(dir.file("required.glb"));
  CHECK(required == dir.file("required.glb") +
                        ": requires extensions this reader does not support: KHR_texture_transform, EXT_unknown_thing");
  record_refused("an unsupported glTF extension", "EXT_unknown_thing and KHR_texture_transform, required", required,
                 dir);
}

// ---------------------------------------------------------------------------
// Bad files

TEST_CASE("gltf_read: missing, foreign, truncated and inconsistent files give Error(Io) naming file and problem",
          "[io][gltf][errors]") {
  TempDir dir;
  const std::string missing = dir.file("missing.glb");
  const std::string not_there = read_error(missing);
  CHECK(contains(not_there, missing + ": "));
  record_refused(kNotGltf, "missing.glb", not_there, dir);

  scm::test::write_bytes(dir.file("text.gltf"), "solid cube\nfacet normal 0 0 1\n");
  const std::string text = read_error(dir.file("text.gltf"));
  CHECK(text == dir.file("text.gltf") + ": not a glTF file: neither binary glTF (no 'glTF' magic) nor JSON");
  record_refused(kNotGltf, "an ASCII STL named .gltf", text, dir);
  scm::test::write_bytes(dir.file("object.gltf"), "{\"hello\": 1}");
  const std::string no_asset = read_error(dir.file("object.gltf"));
  CHECK(contains(no_asset, dir.file("object.gltf") + ": not a valid glTF file: tinygltf says: "));
  record_refused(kNotGltf, "a JSON object without 'asset'", no_asset, dir);

  ModelBuilder b;
  b.mesh({b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles))});
  b.scene_of_all_meshes();
  b.write(dir.file("good.glb"));
  const std::string glb = scm::test::read_bytes(dir.file("good.glb"));
  scm::test::write_bytes(dir.file("cut.glb"), glb.substr(0, glb.size() - 10));
  const std::string cut = read_error(dir.file("cut.glb"));
  CHECK(contains(cut, dir.file("cut.glb") + ": truncated GLB: its header declares " + std::to_string(glb.size()) +
                          " bytes, the file has " + std::to_string(glb.size() - 10)));
  record_refused("a truncated GLB", "10 bytes short", cut, dir);

  b.write(dir.file("split.gltf"));
  std::filesystem::remove(dir.file("split.bin"));
  const std::string no_bin = read_error(dir.file("split.gltf"));
  CHECK(contains(no_bin, dir.file("split.gltf") + ": not a valid glTF file: tinygltf says: "));
  CHECK(contains(no_bin, "split.bin"));
  record_refused(kNotGltf, "a .gltf whose .bin is missing", no_bin, dir);

  // An accessor reaching past its bufferView.
  ModelBuilder overrun;
  const int position = overrun.vec3(kSquare);
  overrun.model.accessors[position].count = 5;
  overrun.mesh({overrun.primitive(position)});
  overrun.scene_of_all_meshes();
  overrun.write(dir.file("overrun.glb"));
  const std::string past_view = read_error(dir.file("overrun.glb"));
  CHECK(contains(past_view,
                 dir.file("overrun.glb") + ": accessor 0 (POSITION of primitive 0 of mesh 0): needs bytes 0 .. 60"));
  record_refused(kInconsistent, "an accessor reaching past its bufferView", past_view, dir);
  // A huge count is refused before anything is allocated.
  overrun.model.accessors[position].count = std::size_t(1) << 40;
  overrun.write(dir.file("huge.glb"));
  const std::string huge = read_error(dir.file("huge.glb"));
  CHECK(contains(huge,
                 "accessor 0 (POSITION of primitive 0 of mesh 0): 1099511627776 "
                 "elements, more than the limit"));
  record_refused("a glTF accessor count beyond the limit", "2^40 positions", huge, dir, "limits");
  // No bufferView: zeros, which no data in the file bounds; a tighter limit.
  ModelBuilder empty;
  const int zeros = empty.accessor(-1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, std::size_t(1) << 21);
  empty.mesh({empty.primitive(zeros, empty.indices16({0, 1, 2}))});  // (a GLB's BIN chunk may not be empty)
  empty.scene_of_all_meshes();
  empty.write(dir.file("zeros.glb"));
  const std::string zeros_error = read_error(dir.file("zeros.glb"));
  CHECK(contains(zeros_error, "2097152 elements and no bufferView: more than the limit"));
  record_refused("a glTF accessor count beyond the limit", "2^21 positions without a bufferView", zeros_error, dir,
                 "limits");
  // An attribute with another count than POSITION.
  ModelBuilder counts;
  tinygltf::Primitive p = counts.primitive(counts.vec3(kSquare), counts.indices16(kSquareTriangles));
  p.attributes["NORMAL"] = counts.vec3({0, 0, 1, 0, 0, 1, 0, 0, 1});
  counts.mesh({p});
  counts.scene_of_all_meshes();
  counts.write(dir.file("counts.glb"));
  const std::string other_count = read_error(dir.file("counts.glb"));
  CHECK(contains(other_count,
                 "accessor 2 (NORMAL of primitive 0 of mesh 0) has 3 elements, but the primitive has 4 vertices"));
  record_refused(kInconsistent, "NORMAL with another count than POSITION", other_count, dir);
  // An index naming no vertex, and an accessor that does not exist.
  ModelBuilder bad_index;
  bad_index.mesh({bad_index.primitive(bad_index.vec3(kSquare), bad_index.indices16({0, 1, 4}))});
  bad_index.scene_of_all_meshes();
  bad_index.write(dir.file("index.glb"));
  const std::string index = read_error(dir.file("index.glb"));
  CHECK(contains(index, "holds index 4, but the primitive has 4 vertices"));
  record_refused(kInconsistent, "an index naming no vertex", index, dir);
  bad_index.model.meshes[0].primitives[0].attributes["NORMAL"] = 17;
  bad_index.write(dir.file("accessor.glb"));
  const std::string no_accessor = read_error(dir.file("accessor.glb"));
  CHECK(contains(no_accessor,
                 "accessor 17 (NORMAL of primitive 0 of mesh 0): there is no "
                 "such accessor"));
  record_refused(kInconsistent, "an accessor that does not exist", no_accessor, dir);
  // A bufferView reaching past its buffer.
  ModelBuilder view;
  view.mesh({view.primitive(view.vec3(kSquare))});
  view.scene_of_all_meshes();
  view.model.bufferViews[0].byteOffset = 40;
  view.write(dir.file("view.glb"));
  const std::string past_buffer = read_error(dir.file("view.glb"));
  CHECK(contains(past_buffer, "reaches past the end of buffer 0"));
  record_refused(kInconsistent, "a bufferView reaching past its buffer", past_buffer, dir);
}

TEST_CASE("gltf_read: every prefix and many corruptions of a GLB are refused or read, never a crash",
          "[io][gltf][errors]") {
  TempDir dir;
  ModelBuilder b;
  b.model.images = {test_image(2, 2, "albedo")};
  tinygltf::Texture texture;
  texture.source = 0;
  b.model.textures = {texture};
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorTexture.index = 0;
  b.model.materials = {m};
  tinygltf::Primitive p = b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles));
  p.material = 0;
  p.attributes["TEXCOORD_0"] = b.vec2({0, 0, 1, 0, 1, 1, 0, 1});
  b.mesh({p});
  b.scene_of_all_meshes();
  b.write(dir.file("good.glb"));
  const std::string glb = scm::test::read_bytes(dir.file("good.glb"));
  const std::string path = dir.file("bad.glb");
  std::size_t lengths = 0, refused = 0;
  for (std::size_t n = 0; n < glb.size(); ++n) {
    ++lengths;
    scm::test::write_bytes(path, glb.substr(0, n));
    try {
      scm::read_gltf(path);
    } catch (const scm::Error& e) {
      ++refused;
      REQUIRE(contains(e.what(), path));
    }
  }
  CHECK(refused == glb.size());  // a GLB without its end is never complete
  scm::test::record_robustness(
      "readers", "a truncated GLB", "every truncation of a textured GLB (" + std::to_string(lengths) + " lengths)",
      std::to_string(refused) + " of " + std::to_string(lengths) + " refused with an Error naming the file; 0 crashes");
  std::mt19937 random(7);
  std::size_t trials = 0, read = 0, refused_io = 0;
  for (int trial = 0; trial < 300; ++trial) {
    ++trials;
    std::string bytes = glb;
    for (int k = 0; k < 3; ++k) bytes[random() % bytes.size()] = static_cast<char>(random());
    scm::test::write_bytes(path, bytes);
    try {
      const RawMesh mesh = scm::read_gltf(path);
      for (const auto& f : mesh.faces)
        for (int v : f) REQUIRE((v >= 0 && static_cast<std::size_t>(v) < mesh.points.size()));
      ++read;
    } catch (const scm::Error& e) {
      REQUIRE(e.code() == scm::ErrorCode::Io);
      ++refused_io;
    }
  }
  scm::test::record_robustness("readers", "a corrupted GLB",
                               "3 random bytes changed in a textured GLB (" + std::to_string(trials) + " copies)",
                               std::to_string(read) + " read with every index in range, " + std::to_string(refused_io) +
                                   " refused with Error(Io); 0 crashes");
}

TEST_CASE("gltf_read: Duck_front_draco.glb decodes to the surface of Duck_front.glb within Draco's quantization",
          "[io][gltf][draco][corpus]") {
  const std::string plain_file = "gltf/Duck_front.glb", draco_file = "gltf/Duck_front_draco.glb";
  const auto plain_path = scm::test::shared_corpus_file(plain_file);
  const auto draco_path = scm::test::shared_corpus_file(draco_file);
  SKIP_WITHOUT_SHARED_CORPUS(plain_path, plain_file);
  SKIP_WITHOUT_SHARED_CORPUS(draco_path, draco_file);
#if !SCM_WITH_DRACO
  CHECK(contains(read_error(*draco_path), "no Draco decoder"));
  return;
#endif
  GltfReadReport report;
  const RawMesh plain = scm::read_gltf(*plain_path);
  const RawMesh draco = scm::read_gltf(*draco_path, {}, &report);
  REQUIRE(report.taken.size() == 1);
  CHECK(contains(report.taken[0], "2720 triangles, material 0 'blinn3-fx', Draco"));
  CHECK(report.stored_vertices == 1615);
  REQUIRE(draco.faces.size() == plain.faces.size());
  REQUIRE(draco.points.size() == 1404);
  scm::TopologyReport topology;
  CHECK_NOTHROW(scm::require_disk(draco, {}, &topology));
  CHECK(topology.n_boundary_loops == 1);
  CHECK(topology.euler_characteristic == 1);
  // Each decoded vertex lies within half a quantization step (README: 0.0047
  // per axis in mesh units, times the node's 0.01) of exactly one plain one.
  const double step = 0.0047 * 0.01 * 1.01;
  std::vector<int> match(draco.points.size(), -1);
  std::set<int> matched;
  for (std::size_t i = 0; i < draco.points.size(); ++i) {
    for (std::size_t j = 0; j < plain.points.size(); ++j) {
      const Vec3 d = draco.points[i] - plain.points[j];
      if (std::abs(d[0]) <= step && std::abs(d[1]) <= step && std::abs(d[2]) <= step) {
        REQUIRE(match[i] == -1);  // never two candidates
        match[i] = static_cast<int>(j);
      }
    }
    REQUIRE(match[i] >= 0);
    matched.insert(match[i]);
  }
  CHECK(matched.size() == plain.points.size());
  // The same triangles, same orientation, and per corner the same texture
  // coordinates (within 1e-4) and normals (within 0.23 degrees).
  std::map<std::array<int, 3>, std::size_t> plain_faces;  // rotated to start at the smallest index
  auto canonical = [](std::array<int, 3> t) {
    std::size_t k = std::min_element(t.begin(), t.end()) - t.begin();
    return std::array<int, 3>{t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
  };
  for (std::size_t f = 0; f < plain.faces.size(); ++f)
    plain_faces[canonical({plain.faces[f][0], plain.faces[f][1], plain.faces[f][2]})] = f;
  const double cos_limit = std::cos(0.23 * M_PI / 180.0);
  for (std::size_t f = 0; f < draco.faces.size(); ++f) {
    const std::array<int, 3> mapped = {match[draco.faces[f][0]], match[draco.faces[f][1]], match[draco.faces[f][2]]};
    const auto found = plain_faces.find(canonical(mapped));
    REQUIRE(found != plain_faces.end());
    for (int k = 0; k < 3; ++k) {
      int kp = 0;
      while (plain.faces[found->second][kp] != mapped[k]) ++kp;
      const std::size_t cd = 3 * f + k, cp = 3 * found->second + kp;
      REQUIRE((draco.corner_texcoords[0][cd] - plain.corner_texcoords[0][cp]).norm() < 1e-4 * std::sqrt(2.0));
      REQUIRE(OpenMesh::dot(draco.corner_normals[cd], plain.corner_normals[cp]) >= cos_limit);
    }
  }
  REQUIRE(draco.images.size() == 1);
  CHECK(draco.images[0].width == 512);
}

TEST_CASE("gltf_read: the corpus's other glTF and Draco assets load with their documented topology",
          "[io][gltf][draco][corpus]") {
  // Welded figures of README.md / stats.json ("welded"), node transforms applied.
  struct Expected {
    const char* file;
    std::size_t stored, vertices, faces;
    int boundary_loops;
    long chi;
    int components;
    bool draco;
  };
  const std::vector<Expected> assets = {
      {"gltf/Duck.glb", 2399, 2108, 4212, 0, 2, 1, false},
      {"gltf/Duck/Duck.gltf", 2399, 2108, 4212, 0, 2, 1, false},
      {"gltf/Box_Draco.glb", 24, 8, 12, 0, 2, 1, true},
      // stats.json counts 770 loops and chi -846 with its 10 collapsed faces
      // (a corner welded onto another) as faces; analyze_mesh leaves them out
      // of the edge analysis: chi 57384 - 168566 + 110326 and 706 loops.
      {"gltf/2CylinderEngine-Draco/2CylinderEngine.gltf", 84716, 57384, 110336, 706, -856, 132, true},
  };
  for (const Expected& e : assets) {
    INFO(e.file);
    const auto path = scm::test::shared_corpus_file(e.file);
    SKIP_WITHOUT_SHARED_CORPUS(path, e.file);
    if (e.draco && !SCM_WITH_DRACO) {
      CHECK(contains(read_error(*path), "no Draco decoder"));
      continue;
    }
    GltfReadReport report;
    const RawMesh m = scm::read_gltf(*path, {}, &report);
    CHECK(report.stored_vertices == e.stored);
    CHECK(report.welded_vertices == e.vertices);
    CHECK(m.points.size() == e.vertices);
    CHECK(m.faces.size() == e.faces);
    const scm::TopologyReport t = scm::analyze_mesh(m);
    CHECK(t.n_boundary_loops == e.boundary_loops);
    CHECK(t.euler_characteristic == e.chi);
    CHECK(t.n_components == e.components);
    CHECK(m.face_materials.size() == e.faces);
    CHECK(m.corner_normals.size() == 3 * e.faces);
  }
  // The Duck as .gltf: its .bin and PNG are separate files.
  const auto duck = scm::test::shared_corpus_file("gltf/Duck/Duck.gltf");
  SKIP_WITHOUT_SHARED_CORPUS(duck, "gltf/Duck/Duck.gltf");
  const RawMesh m = scm::read_gltf(*duck);
  REQUIRE(m.images.size() == 1);
  CHECK(m.images[0].width == 512);
  CHECK(m.images[0].name == "DuckCM.png");
  // The engine: 29 meshes (34 primitives) placed 67 times, 115 primitives in all.
  const auto engine = scm::test::shared_corpus_file("gltf/2CylinderEngine-Draco/2CylinderEngine.gltf");
  if (engine && SCM_WITH_DRACO) {
    GltfReadReport report;
    const RawMesh e = scm::read_gltf(*engine, {}, &report);
    CHECK(report.taken.size() == 115);
    CHECK(e.materials.size() == 34);
    CHECK(scm::analyze_mesh(e).n_repeated_index_faces == 10);
    GltfReadOptions local;
    local.apply_transforms = false;  // each of the 29 meshes once
    CHECK(scm::read_gltf(*engine, local, &report).faces.size() < e.faces.size());
    CHECK(report.taken.size() == 34);
  }
}

TEST_CASE("gltf_read: bunny_gltf.drc is the bunny of bun_zipper.ply without its unreferenced vertices",
          "[io][draco][corpus]") {
  const std::string relative = "gltf/bunny_gltf.drc";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
#if !SCM_WITH_DRACO
  CHECK_THROWS_AS(scm::read_drc(*path), scm::Error);
  return;
#endif
  GltfReadReport report;
  const RawMesh m = scm::read_drc(*path, true, &report);
  CHECK(report.stored_vertices == 34834);
  CHECK(m.points.size() == 34834);
  CHECK(m.faces.size() == 69451);
  const scm::TopologyReport t = scm::analyze_mesh(m);
  CHECK(t.n_boundary_loops == 5);
  CHECK(t.euler_characteristic == -3);
  CHECK(t.n_components == 1);
  CHECK(t.genus == 0);
  CHECK(t.bbox_diagonal == Approx(0.2502).epsilon(1e-3));
  CHECK(m.materials.empty());
  CHECK(m.face_materials.empty());
  // read_raw_mesh takes .drc too.
  CHECK(scm::read_raw_mesh(*path).faces.size() == 69451);
}

// ---------------------------------------------------------------------------
// Draco streams made here

#if SCM_WITH_DRACO
namespace {

/// The seam quad of the welding test as one Draco mesh: 2 triangles, the
/// second one's UVs shifted by 0.5; attributes added in the order normal,
/// position, uv, colour (so unique ids differ from any glTF order).
struct DracoQuad {
  std::string bytes;
  int normal_id = -1, position_id = -1, uv_id = -1, color_id = -1;
};

DracoQuad encode_draco_quad() {
  draco::TriangleSoupMeshBuilder builder;
  builder.Start(2);
  const int normal = builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
  const int position = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int uv = builder.AddAttribute(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32);
  const int color = builder.AddAttribute(draco::GeometryAttribute::COLOR, 4, draco::DT_UINT8);
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const float n[3] = {0, 0, 1};
  const float uv0[3][2] = {{0, 0}, {1, 0}, {1, 1}}, uv1[3][2] = {{0.5, 0}, {1.5, 1}, {0.5, 1}};
  const std::uint8_t c[4] = {255, 0, 0, 255}, d[4] = {0, 0, 255, 255};
  builder.SetAttributeValuesForFace(position, draco::FaceIndex(0), p[0], p[1], p[2]);
  builder.SetAttributeValuesForFace(position, draco::FaceIndex(1), p[0], p[2], p[3]);
  for (int f = 0; f < 2; ++f) builder.SetAttributeValuesForFace(normal, draco::FaceIndex(f), n, n, n);
  builder.SetAttributeValuesForFace(uv, draco::FaceIndex(0), uv0[0], uv0[1], uv0[2]);
  builder.SetAttributeValuesForFace(uv, draco::FaceIndex(1), uv1[0], uv1[1], uv1[2]);
  builder.SetAttributeValuesForFace(color, draco::FaceIndex(0), c, c, c);
  builder.SetAttributeValuesForFace(color, draco::FaceIndex(1), d, d, d);
  std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
  REQUIRE(mesh);
  DracoQuad out;
  out.normal_id = static_cast<int>(mesh->attribute(normal)->unique_id());
  out.position_id = static_cast<int>(mesh->attribute(position)->unique_id());
  out.uv_id = static_cast<int>(mesh->attribute(uv)->unique_id());
  out.color_id = static_cast<int>(mesh->attribute(color)->unique_id());
  draco::Encoder encoder;  // no quantization: the values come back exactly
  draco::EncoderBuffer buffer;
  REQUIRE(encoder.EncodeMeshToBuffer(*mesh, &buffer).ok());
  out.bytes.assign(buffer.data(), buffer.size());
  return out;
}

}  // namespace

TEST_CASE("gltf_read: a KHR_draco_mesh_compression primitive takes its attributes by the extension's ids",
          "[io][gltf][draco]") {
  TempDir dir;
  const DracoQuad quad = encode_draco_quad();
  ModelBuilder b;
  const int view = b.view(std::vector<char>(quad.bytes.begin(), quad.bytes.end()));
  // The accessors describe the decoded data and have no bufferView.
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.indices = b.accessor(-1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 6);
  p.attributes["POSITION"] = b.accessor(-1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 6);
  p.attributes["NORMAL"] = b.accessor(-1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 6);
  p.attributes["TEXCOORD_0"] = b.accessor(-1, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, 6);
  p.attributes["COLOR_0"] = b.accessor(-1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 6, true);
  tinygltf::Value::Object ids;
  ids["POSITION"] = tinygltf::Value(quad.position_id);
  ids["NORMAL"] = tinygltf::Value(quad.normal_id);
  ids["TEXCOORD_0"] = tinygltf::Value(quad.uv_id);
  ids["COLOR_0"] = tinygltf::Value(quad.color_id);
  tinygltf::Value::Object extension;
  extension["bufferView"] = tinygltf::Value(view);
  extension["attributes"] = tinygltf::Value(ids);
  p.extensions["KHR_draco_mesh_compression"] = tinygltf::Value(extension);
  b.mesh({p}, "compressed");
  b.scene_of_all_meshes();
  b.model.extensionsUsed = {"KHR_draco_mesh_compression"};
  b.model.extensionsRequired = {"KHR_draco_mesh_compression"};
  for (const std::string name : {"draco.glb", "draco.gltf"}) {
    INFO(name);
    b.write(dir.file(name));
    GltfReadReport report;
    const RawMesh m = scm::read_gltf(dir.file(name), {}, &report);
    CHECK(m.warnings.empty());
    REQUIRE(m.faces.size() == 2);
    REQUIRE(m.points.size() == 4);
    REQUIRE(report.taken.size() == 1);
    CHECK(report.taken[0] == "mesh 0 'compressed' primitive 0: 2 triangles, material 0 (default), Draco, node 0");
    // Draco may renumber points and rotate faces: compare corner by corner
    // through the positions.
    std::map<std::tuple<double, double, double>, std::pair<Vec2, scm::Vec4>> by_face0, by_face1;
    const scm::TopologyReport t = scm::analyze_mesh(m);
    CHECK(t.n_boundary_loops == 1);
    CHECK(t.euler_characteristic == 1);
    REQUIRE(m.corner_texcoords.size() == 1);
    REQUIRE(m.corner_colors.size() == 6);
    REQUIRE(m.corner_normals.size() == 6);
    for (std::size_t f = 0; f < 2; ++f) {
      // The face holding (1, 0, 0) is the first triangle.
      bool first = false;
      for (int k = 0; k < 3; ++k) first = first || m.points[m.faces[f][k]] == Vec3(1, 0, 0);
      for (int k = 0; k < 3; ++k) {
        const Vec3 q = m.points[m.faces[f][k]];
        const Vec2 uv = m.corner_texcoords[0][3 * f + k];
        CHECK(uv == (first ? Vec2(q[0], q[1]) : Vec2(q[0] + 0.5, q[1])));
        CHECK(m.corner_colors[3 * f + k] == (first ? scm::Vec4(1, 0, 0, 1) : scm::Vec4(0, 0, 1, 1)));
        CHECK(m.corner_normals[3 * f + k] == Vec3(0, 0, 1));
      }
      const auto pos = face_positions(m)[f];
      CHECK(OpenMesh::cross(pos[1] - pos[0], pos[2] - pos[0])[2] > 0);  // orientation kept
    }
  }
  // An id the stream does not have.
  ids["TEXCOORD_0"] = tinygltf::Value(17);
  extension["attributes"] = tinygltf::Value(ids);
  b.model.meshes[0].primitives[0].extensions["KHR_draco_mesh_compression"] = tinygltf::Value(extension);
  b.write(dir.file("bad_id.glb"));
  const std::string bad_id = read_error(dir.file("bad_id.glb"));
  CHECK(contains(bad_id,
                 "TEXCOORD_0 is Draco attribute 17, which the Draco stream does "
                 "not have"));
  record_refused(kBadDraco, "a glTF attribute id the Draco stream does not have", bad_id, dir);
  // Bytes that are not Draco.
  b.model.buffers[0].data.assign(b.model.buffers[0].data.size(), 0x5a);
  b.write(dir.file("garbage.glb"));
  const std::string garbage = read_error(dir.file("garbage.glb"));
  CHECK(contains(garbage, "not a Draco bit-stream"));
  record_refused(kBadDraco, "a required Draco extension over bytes that are not Draco", garbage, dir);
}

TEST_CASE("gltf_read: read_drc reads a Draco mesh welded or as stored, and refuses a point cloud by name",
          "[io][draco]") {
  TempDir dir;
  const DracoQuad quad = encode_draco_quad();
  scm::test::write_bytes(dir.file("quad.drc"), quad.bytes);
  GltfReadReport report;
  const RawMesh m = scm::read_drc(dir.file("quad.drc"), true, &report);
  CHECK(m.points.size() == 4);
  CHECK(m.faces.size() == 2);
  CHECK(report.welded_vertices == 4);
  REQUIRE(m.corner_texcoords.size() == 1);
  CHECK(m.corner_colors.size() == 6);
  CHECK(m.corner_normals.size() == 6);
  CHECK(m.texcoords.empty());
  const RawMesh stored = scm::read_drc(dir.file("quad.drc"), false, &report);
  CHECK(stored.points.size() == report.stored_vertices);
  CHECK(stored.points.size() > 4);  // split where the UVs differ
  CHECK(scm::read_raw_mesh(dir.file("quad.drc")).faces.size() == 2);

  draco::PointCloudBuilder builder;
  builder.Start(3);
  const int position = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const float points[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  builder.SetAttributeValuesForAllPoints(position, points, 3 * sizeof(float));
  std::unique_ptr<draco::PointCloud> cloud = builder.Finalize(false);
  draco::Encoder encoder;
  draco::EncoderBuffer buffer;
  REQUIRE(encoder.EncodePointCloudToBuffer(*cloud, &buffer).ok());
  scm::test::write_bytes(dir.file("cloud.drc"), std::string(buffer.data(), buffer.size()));
  try {
    scm::read_drc(dir.file("cloud.drc"));
    FAIL("a point cloud was read");
  } catch (const scm::Error& e) {
    CHECK(e.code() == scm::ErrorCode::Io);
    CHECK(std::string(e.what()) ==
          dir.file("cloud.drc") + ": a Draco point cloud, not a triangle mesh: only triangle meshes can be remeshed");
    record_refused(kBadDraco, "a .drc point cloud", e.what(), dir);
  }
  scm::test::write_bytes(dir.file("text.drc"), "DRACO? no.");
  CHECK_THROWS_AS(scm::read_drc(dir.file("text.drc")), scm::Error);
  scm::test::record_robustness("readers", kBadDraco, "a .drc of 10 bytes of text", "scm::Error thrown");
}
#endif

// ---------------------------------------------------------------------------
// Images that need converting, and images that cannot be had

namespace {

void append_be32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xff));
}

void append_png_chunk(std::string& png, const char* type, const std::string& data) {
  append_be32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  append_be32(png, static_cast<std::uint32_t>(
                       crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

/// A 2 x 1 PNG, RGB, 16 bits per channel: texels (0x1234, 0xfedc, 0x8000)
/// and (0xffff, 0x0000, 0x00ff).
std::string png_16_bit() {
  std::string header;
  append_be32(header, 2);
  append_be32(header, 1);
  header += std::string("\x10\x02\x00\x00\x00", 5);  // 16 bits, RGB, deflate, no filter, no interlace
  const std::string row = std::string("\x00\x12\x34\xfe\xdc\x80\x00\xff\xff\x00\x00\x00\xff", 13);
  std::vector<Bytef> packed(compressBound(row.size()));
  uLongf size = packed.size();
  REQUIRE(compress(packed.data(), &size, reinterpret_cast<const Bytef*>(row.data()), row.size()) == Z_OK);
  std::string png = "\x89PNG\r\n\x1a\n";
  append_png_chunk(png, "IHDR", header);
  append_png_chunk(png, "IDAT", std::string(packed.begin(), packed.begin() + size));
  append_png_chunk(png, "IEND", "");
  return png;
}

}  // namespace

TEST_CASE("gltf_read: a 16-bit PNG becomes RGBA8; a missing or broken image leaves its texture out with a warning",
          "[io][gltf][material]") {
  TempDir dir;
  ModelBuilder b;
  const std::string png = png_16_bit();
  tinygltf::Image deep, missing, broken;
  deep.bufferView = b.view(std::vector<char>(png.begin(), png.end()));
  deep.mimeType = "image/png";
  missing.uri = "missing.png";
  broken.bufferView = b.view(std::vector<char>(100, 'x'));
  broken.mimeType = "image/png";
  b.model.images = {deep, missing, broken};
  b.model.textures.resize(3);
  for (int i = 0; i < 3; ++i) b.model.textures[i].source = i;
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorTexture.index = 0;
  m.normalTexture.index = 1;
  m.emissiveTexture.index = 2;
  b.model.materials = {m};
  tinygltf::Primitive p = b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles));
  p.material = 0;
  p.attributes["TEXCOORD_0"] = b.vec2({0, 0, 1, 0, 1, 1, 0, 1});
  b.mesh({p});
  b.scene_of_all_meshes();
  b.write(dir.file("images.glb"));
  const RawMesh mesh = scm::read_gltf(dir.file("images.glb"));
  CHECK(mesh.faces.size() == 2);
  REQUIRE(mesh.images.size() == 1);
  const scm::Image& image = mesh.images[0];
  REQUIRE(image.width == 2);
  REQUIRE(image.height == 1);
  // The high byte of each 16-bit channel, alpha 255.
  CHECK(image.rgba == std::vector<std::uint8_t>{0x12, 0xfe, 0x80, 0xff, 0xff, 0x00, 0x00, 0xff});
  const scm::Material& out = mesh.materials[0];
  CHECK(out.base_color.image == 0);
  CHECK_FALSE(out.normal.present());
  CHECK_FALSE(out.emissive.present());
  auto warned = [&](const std::string& part) {
    return std::any_of(mesh.warnings.begin(), mesh.warnings.end(),
                       [&](const std::string& w) { return contains(w, part); });
  };
  CHECK(warned("image 1 (missing.png) could not be loaded: the textures using it are left out"));
  CHECK(warned("image 2: not a PNG or JPEG image"));
  auto record_left_out = [&](const std::string& case_name, const std::string& part) {
    scm::test::record_robustness("readers", "a glTF texture image that cannot be had", case_name,
                                 "the mesh read (" + std::to_string(mesh.faces.size()) +
                                     " faces), the texture left out with a warning: '" +
                                     scm::test::record_excerpt(warning_with(mesh, part)) + "'");
  };
  record_left_out("an image file that is missing", "image 1");
  record_left_out("an embedded image that is no PNG or JPEG", "image 2");
}

TEST_CASE("gltf_read: an optional Draco extension that does not decode falls back to the uncompressed accessors",
          "[io][gltf][draco]") {
  TempDir dir;
  ModelBuilder b;
  tinygltf::Primitive p = b.primitive(b.vec3(kSquare), b.indices16(kSquareTriangles));
  tinygltf::Value::Object ids, extension;
  ids["POSITION"] = tinygltf::Value(0);
  extension["bufferView"] = tinygltf::Value(b.view(std::vector<char>(64, 'x')));
  extension["attributes"] = tinygltf::Value(ids);
  p.extensions["KHR_draco_mesh_compression"] = tinygltf::Value(extension);
  b.mesh({p});
  b.scene_of_all_meshes();
  b.model.extensionsUsed = {"KHR_draco_mesh_compression"};
  b.write(dir.file("fallback.glb"));
  GltfReadReport report;
  const RawMesh m = scm::read_gltf(dir.file("fallback.glb"), {}, &report);
  CHECK(m.faces == std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}});
  REQUIRE(report.taken.size() == 1);
  CHECK_FALSE(contains(report.taken[0], "Draco"));
  REQUIRE(m.warnings.size() == 1);
  CHECK(contains(m.warnings[0], SCM_WITH_DRACO ? "not a Draco bit-stream" : "no Draco decoder"));
  CHECK(contains(m.warnings[0], "uncompressed fallback is read"));
  scm::test::record_robustness("readers", kBadDraco, "an optional Draco extension over bytes that are not Draco",
                               "the uncompressed fallback read (" + std::to_string(m.faces.size()) +
                                   " faces) with a warning: '" + scm::test::record_excerpt(m.warnings[0]) + "'");
}

TEST_CASE("gltf_read: a byteStride shorter than an element, and a mesh the scene does not place",
          "[io][gltf][errors]") {
  TempDir dir;
  ModelBuilder b;
  const int position = b.vec3(kSquare);
  b.model.bufferViews[b.model.accessors[position].bufferView].byteStride = 8;  // a VEC3 of floats has 12 bytes
  b.mesh({b.primitive(position)});
  b.scene_of_all_meshes();
  b.write(dir.file("stride.glb"));
  const std::string stride = read_error(dir.file("stride.glb"));
  CHECK(contains(stride,
                 "accessor 0 (POSITION of primitive 0 of mesh 0): byteStride 8 of bufferView 0 is smaller than an "
                 "element (12 bytes)"));
  record_refused(kInconsistent, "a byteStride shorter than an element", stride, dir);

  // Mesh 1 is in no node: selected by name it is taken in its own space.
  ModelBuilder unplaced;
  unplaced.mesh({unplaced.primitive(unplaced.vec3(kSquare), unplaced.indices16(kSquareTriangles))}, "placed");
  unplaced.mesh({unplaced.primitive(unplaced.vec3({0, 0, 3, 1, 0, 3, 0, 1, 3}))}, "loose");
  const int node = unplaced.node(0);
  unplaced.model.nodes[node].translation = {0, 0, 1};
  unplaced.scene({node});
  unplaced.write(dir.file("unplaced.glb"));
  CHECK(scm::read_gltf(dir.file("unplaced.glb")).faces.size() == 2);  // only what the scene places
  GltfReadOptions loose;
  loose.mesh = "loose";
  const RawMesh m = scm::read_gltf(dir.file("unplaced.glb"), loose);
  REQUIRE(m.faces.size() == 1);
  CHECK(m.points[0] == Vec3(0, 0, 3));
  CHECK(std::any_of(m.warnings.begin(), m.warnings.end(), [](const std::string& w) {
    return contains(w, "the default scene does not use mesh 1 'loose': taken in its own space");
  }));
  // An asset without a scene: every mesh once, untransformed.
  unplaced.model.scenes.clear();
  unplaced.model.defaultScene = -1;
  unplaced.write(dir.file("sceneless.glb"));
  const RawMesh all = scm::read_gltf(dir.file("sceneless.glb"));
  CHECK(all.faces.size() == 3);
  CHECK(all.points[0] == Vec3(0, 0, 0));  // no node translation
}

TEST_CASE("gltf_read: sparse indices", "[io][gltf]") {
  TempDir dir;
  ModelBuilder b;
  // Dense indices 0 1 2 0 1 3, the sparse part turns the 5th into 2: 0 2 3.
  const int indices = b.indices16({0, 1, 2, 0, 1, 3});
  tinygltf::Accessor& a = b.model.accessors[indices];
  a.sparse.isSparse = true;
  a.sparse.count = 1;
  a.sparse.indices.bufferView = b.view(std::vector<std::uint8_t>{4, 0, 0, 0});
  a.sparse.indices.byteOffset = 0;
  a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  a.sparse.values.bufferView = b.view(std::vector<std::uint16_t>{2, 0});
  a.sparse.values.byteOffset = 0;
  b.mesh({b.primitive(b.vec3(kSquare), indices)});
  b.scene_of_all_meshes();
  b.write(dir.file("sparse_indices.glb"));
  GltfReadOptions apart;
  apart.weld = false;
  CHECK(scm::read_gltf(dir.file("sparse_indices.glb"), apart).faces ==
        std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}});
}
