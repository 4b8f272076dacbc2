// Draco output decodes to what was written: KHR_draco_mesh_compression
// primitives through libdraco (counts equal to the accessors', positions and
// texture coordinates within the quantization error, the same triangles),
// and .drc files through Debian's draco_decoder command (skipped without it).
#include "scm/io/gltf_write.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "support/gltf_samples.h"
#include "support/skip.h"
#include "support/temp_files.h"

#include <catch2/catch.hpp>

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

using nlohmann::json;
using scm::GltfWriteOptions;
using scm::LodMesh;
using scm::Vec3;
using scm::test::TempDir;

namespace {

/// Half a step of Draco's quantization of `bits` over the largest side of the box of `points`.
double half_step(const std::vector<Vec3>& points, int bits) {
  double range = 0;
  for (int k = 0; k < 3; ++k) {
    double lo = 1e300, hi = -1e300;
    for (const Vec3& p : points) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
    range = std::max(range, hi - lo);
  }
  return 0.5 * range / ((1 << bits) - 1);
}

/// The input point nearest to p (brute force: the test meshes are small), and its distance.
std::pair<int, double> nearest(const std::vector<Vec3>& points, const Vec3& p) {
  int best = -1;
  double d = 1e300;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double di = (points[i] - p).norm();
    if (di < d) d = di, best = static_cast<int>(i);
  }
  return {best, d};
}

/// A triangle as its rotation starting at the smallest index (orientation kept).
std::array<int, 3> canonical(std::array<int, 3> t) {
  while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
  return t;
}

std::set<std::array<int, 3>> triangle_set(const scm::TriangleMesh& mesh) {
  std::set<std::array<int, 3>> out;
  for (const scm::Triangle& t : mesh.triangles) out.insert(canonical({t[0], t[1], t[2]}));
  return out;
}

}  // namespace

TEST_CASE("KHR_draco_mesh_compression: every primitive decodes to its accessors' counts and the written surface",
          "[gltf_write][draco]") {
  TempDir dir;
  const std::vector<LodMesh> levels = scm::test::bump_chain(3, 24);
  const scm::Material material = scm::test::sample_material();
  GltfWriteOptions options;
  options.draco = true;
  options.position_bits = 12;
  const std::string path = dir.file("draco.glb");
  scm::write_gltf(path, levels, &material, scm::test::sample_images(), options);
  const scm::test::Glb glb = scm::test::parse_glb(path);
  const json& doc = glb.json;
  CHECK(doc["extensionsRequired"] == json::array({"KHR_draco_mesh_compression"}));
  CHECK(doc["extensionsUsed"] == json::array({"KHR_draco_mesh_compression", "MSFT_lod"}));
  REQUIRE(doc["meshes"].size() == levels.size());
  for (std::size_t l = 0; l < levels.size(); ++l) {
    INFO("level " << l);
    const LodMesh& level = levels[l];
    const json& primitive = doc["meshes"][l]["primitives"][0];
    const json& ext = primitive["extensions"]["KHR_draco_mesh_compression"];
    const json& view = doc["bufferViews"][ext["bufferView"].get<int>()];
    draco::DecoderBuffer buffer;
    buffer.Init(glb.bin.data() + view["byteOffset"].get<std::size_t>(), view["byteLength"].get<std::size_t>());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    REQUIRE(decoded.ok());
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();

    // Counts: the accessors state what a decoder gets; no accessor has a bufferView.
    const json& attributes = primitive["attributes"];
    for (const auto& [semantic, accessor] : attributes.items()) {
      const json& a = doc["accessors"][accessor.get<int>()];
      CHECK(a.count("bufferView") == 0);
      CHECK(a["count"] == mesh->num_points());
      CHECK(ext["attributes"].count(semantic) == 1);
    }
    const json& indices = doc["accessors"][primitive["indices"].get<int>()];
    CHECK(indices["count"] == 3 * mesh->num_faces());
    CHECK(mesh->num_faces() == level.mesh.triangles.size());
    for (const char* semantic : {"POSITION", "NORMAL", "TEXCOORD_0", "COLOR_0", "TANGENT"})
      REQUIRE(ext["attributes"].count(semantic) == 1);
    const draco::PointAttribute* pos = mesh->GetAttributeByUniqueId(ext["attributes"]["POSITION"].get<int>());
    const draco::PointAttribute* uv = mesh->GetAttributeByUniqueId(ext["attributes"]["TEXCOORD_0"].get<int>());
    const draco::PointAttribute* nrm = mesh->GetAttributeByUniqueId(ext["attributes"]["NORMAL"].get<int>());
    REQUIRE(pos != nullptr);
    REQUIRE(uv != nullptr);
    REQUIRE(nrm != nullptr);
    CHECK(pos->attribute_type() == draco::GeometryAttribute::POSITION);
    CHECK(uv->attribute_type() == draco::GeometryAttribute::TEX_COORD);
    CHECK(nrm->attribute_type() == draco::GeometryAttribute::NORMAL);

    // Positions within half a quantization step (per axis: sqrt(3) of it in
    // distance) of the point they came from, and the same triangles.
    const double tolerance = std::sqrt(3.0) * half_step(level.mesh.points, options.position_bits) * 1.001;
    std::vector<int> source(mesh->num_points());
    double worst = 0, worst_uv = 0;
    std::array<double, 3> lo{{1e300, 1e300, 1e300}}, hi{{-1e300, -1e300, -1e300}};
    for (draco::PointIndex i(0); i < mesh->num_points(); ++i) {
      float p[3], t[2];
      pos->ConvertValue<float>(pos->mapped_index(i), 3, p);
      uv->ConvertValue<float>(uv->mapped_index(i), 2, t);
      for (int k = 0; k < 3; ++k) lo[k] = std::min<double>(lo[k], p[k]), hi[k] = std::max<double>(hi[k], p[k]);
      const auto [j, d] = nearest(level.mesh.points, Vec3(p[0], p[1], p[2]));
      source[i.value()] = j;
      worst = std::max(worst, d);
      for (int k = 0; k < 2; ++k) worst_uv = std::max(worst_uv, std::abs(t[k] - level.attributes.texcoords[j][k]));
    }
    CHECK(worst <= tolerance);
    CHECK(worst_uv <= 0.5 / ((1 << options.texcoord_bits) - 1) * 1.001 + 1e-6);
    const json& position = doc["accessors"][attributes["POSITION"].get<int>()];
    for (int k = 0; k < 3; ++k) {
      CHECK(position["min"][k].get<double>() == lo[k]);
      CHECK(position["max"][k].get<double>() == hi[k]);
    }
    std::set<std::array<int, 3>> triangles;
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
      const auto& face = mesh->face(f);
      triangles.insert(canonical({source[face[0].value()], source[face[1].value()], source[face[2].value()]}));
    }
    CHECK(triangles == triangle_set(level.mesh));
  }
}

TEST_CASE("write_drc: Debian's draco_decoder decodes the file to the triangles and positions written",
          "[gltf_write][draco]") {
  const std::string decoder = "/usr/bin/draco_decoder";
  if (!std::filesystem::exists(decoder)) {
    scm::test::record_skip("draco_decoder is not installed (Debian: draco)");
    WARN("SKIPPED: " << decoder << " is not installed");
    return;
  }
  TempDir dir;
  const LodMesh level = scm::test::textured_bump(20, 15);
  for (int bits : {11, 16}) {
    INFO("position bits " << bits);
    GltfWriteOptions options;
    options.position_bits = bits;
    const std::string drc = dir.file("bump" + std::to_string(bits) + ".drc");
    const std::string obj = dir.file("bump" + std::to_string(bits) + ".obj");
    scm::write_drc(drc, level, options);
    std::string output;
    const int code =
        scm::test::run_capturing(decoder + " -i '" + drc + "' -o '" + obj + "'", output, dir.file("decoder.txt"));
    INFO(output);
    REQUIRE(code == 0);
    const scm::RawMesh raw = scm::read_raw_mesh(obj);
    REQUIRE(raw.faces.size() == level.mesh.triangles.size());
    const double tolerance = std::sqrt(3.0) * half_step(level.mesh.points, bits) * 1.001;
    std::vector<int> source(raw.points.size());
    double worst = 0;
    for (std::size_t i = 0; i < raw.points.size(); ++i) {
      const auto [j, d] = nearest(level.mesh.points, raw.points[i]);
      source[i] = j;
      worst = std::max(worst, d);
    }
    CHECK(worst <= tolerance);
    std::set<std::array<int, 3>> triangles;
    for (const auto& f : raw.faces) {
      REQUIRE(f.size() == 3);
      triangles.insert(canonical({source[f[0]], source[f[1]], source[f[2]]}));
    }
    CHECK(triangles == triangle_set(level.mesh));
    // The .drc holds texture coordinates with OBJ's bottom-left origin:
    // draco_decoder's OBJ has v = 1 - v(glTF).
    if (!raw.texcoords.empty()) {
      double worst_uv = 0;
      for (std::size_t i = 0; i < raw.points.size(); ++i) {
        const scm::Vec2& t = level.attributes.texcoords[source[i]];
        worst_uv =
            std::max({worst_uv, std::abs(raw.texcoords[i][0] - t[0]), std::abs(raw.texcoords[i][1] - (1 - t[1]))});
      }
      CHECK(worst_uv <= 0.5 / ((1 << options.texcoord_bits) - 1) * 1.001 + 1e-6);
    } else {
      // draco_decoder's OBJ lists vt per corner; a seam-free mesh still reads per vertex.
      FAIL("draco_decoder's OBJ has no per-vertex texture coordinates: " << raw.warnings.size() << " warnings");
    }
  }
}

TEST_CASE("write_drc refuses bad options and geometry without leaving a file", "[gltf_write][draco]") {
  TempDir dir;
  LodMesh level = scm::test::textured_bump(4, 3);
  GltfWriteOptions options;
  options.position_bits = 31;
  CHECK_THROWS_AS(scm::write_drc(dir.file("a.drc"), level, options), scm::Error);
  options = {};
  options.quantize = options.draco = true;  // ignored by write_drc
  CHECK_NOTHROW(scm::write_drc(dir.file("ok.drc"), level, options));
  level.attributes.normals.resize(2);
  CHECK_THROWS_AS(scm::write_drc(dir.file("b.drc"), level, {}), scm::Error);
  CHECK(dir.entries() == std::vector<std::string>{"ok.drc"});
}

TEST_CASE(
    "KHR_draco_mesh_compression: with an unused point and a vertex two fans share, the accessors state what decodes",
    "[gltf_write][draco]") {
  // Two triangles touching at point 2 only (a bowtie) and point 5 used by none:
  // Draco's connectivity coding drops or splits points, so the counts come
  // from the decoded stream, not from the input.
  LodMesh level;
  level.mesh.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0, 2, 0), Vec3(1, 2, 0), Vec3(5, 5, 5)};
  level.mesh.triangles = {{0, 1, 2}, {2, 4, 3}};
  TempDir dir;
  GltfWriteOptions options;
  options.draco = true;
  scm::write_gltf(dir.file("bowtie.glb"), {level}, nullptr, {}, options);
  const scm::test::Glb glb = scm::test::parse_glb(dir.file("bowtie.glb"));
  const json& primitive = glb.json["meshes"][0]["primitives"][0];
  const json& view =
      glb.json["bufferViews"][primitive["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<int>()];
  draco::DecoderBuffer buffer;
  buffer.Init(glb.bin.data() + view["byteOffset"].get<std::size_t>(), view["byteLength"].get<std::size_t>());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  REQUIRE(decoded.ok());
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  const json& position = glb.json["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  CHECK(position["count"] == mesh->num_points());
  CHECK(mesh->num_faces() == 2);
  INFO("decoded points: " << mesh->num_points());
  // The position bounds are the decoded points' (the unused far point is not among them).
  CHECK(position["max"][2].get<double>() < 1.0);
}
