// glTF 2.0 output: the GLB container and its alignment, accessors and their
// bounds, index widths, the material with its five texture slots, .gltf with
// NAME.bin beside it, KHR_mesh_quantization (dequantization through the
// node, texture coordinates outside [0, 1] kept float), MSFT_lod chains,
// refusals that leave no file behind, and every variant checked by the
// Khronos glTF Validator (tests/gltf_validator).
#include "scm/io/gltf_write.h"

#include "scm/core/error.h"
#include "support/gltf_samples.h"
#include "support/skip.h"
#include "support/temp_files.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;
using scm::ErrorCode;
using scm::GltfWriteOptions;
using scm::LodMesh;
using scm::Vec3;
using scm::test::parse_glb;
using scm::test::TempDir;

namespace {

/// Whether `f` throws scm::Error with `code`.
template <typename F>
bool throws_code(F&& f, ErrorCode code) {
  try {
    f();
  } catch (const scm::Error& e) {
    return e.code() == code;
  }
  return false;
}

}  // namespace

TEST_CASE("write_gltf: a .glb holds float positions with bounds, TEXCOORD_0, NORMAL, COLOR_0 and a textured material",
          "[gltf_write]") {
  TempDir dir;
  const LodMesh level = scm::test::textured_bump(12, 9);
  const scm::Material material = scm::test::sample_material();
  const std::string path = dir.file("bump.glb");
  scm::write_gltf(path, {level}, &material, scm::test::sample_images());
  const scm::test::Glb glb = parse_glb(path);
  const json& doc = glb.json;
  CHECK(doc["asset"]["version"] == "2.0");
  CHECK(doc["asset"]["generator"] == "libscm");
  CHECK(doc.count("extensionsUsed") == 0);
  REQUIRE(doc["buffers"].size() == 1);
  CHECK(doc["buffers"][0].count("uri") == 0);
  CHECK(doc["buffers"][0]["byteLength"] == glb.bin.size());
  CHECK(glb.bin.size() % 4 == 0);
  for (const json& view : doc["bufferViews"]) CHECK(view["byteOffset"].get<std::size_t>() % 4 == 0);

  REQUIRE(doc["nodes"].size() == 1);
  CHECK(doc["nodes"][0]["name"] == "LOD0");
  CHECK(doc["scenes"][0]["nodes"] == json::array({0}));
  const json& primitive = doc["meshes"][0]["primitives"][0];
  CHECK(primitive["material"] == 0);
  const json& attributes = primitive["attributes"];
  for (const char* semantic : {"POSITION", "NORMAL", "TEXCOORD_0", "COLOR_0", "TANGENT"})
    CHECK(attributes.count(semantic) == 1);

  // Positions: float, bounds equal to the data's, values the input's floats.
  const json& position = doc["accessors"][attributes["POSITION"].get<int>()];
  CHECK(position["componentType"] == 5126);
  CHECK(position["count"] == level.mesh.points.size());
  const std::vector<double> p = scm::test::accessor_values(doc, glb.bin, attributes["POSITION"]);
  for (std::size_t i = 0; i < level.mesh.points.size(); ++i)
    for (int k = 0; k < 3; ++k) REQUIRE(p[3 * i + k] == static_cast<float>(level.mesh.points[i][k]));
  for (int k = 0; k < 3; ++k) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < level.mesh.points.size(); ++i)
      lo = std::min(lo, p[3 * i + k]), hi = std::max(hi, p[3 * i + k]);
    CHECK(position["min"][k].get<double>() == lo);
    CHECK(position["max"][k].get<double>() == hi);
  }
  const std::vector<double> uv = scm::test::accessor_values(doc, glb.bin, attributes["TEXCOORD_0"]);
  CHECK(uv[2 * 5 + 1] == Approx(level.attributes.texcoords[5][1]));
  const std::vector<double> colour = scm::test::accessor_values(doc, glb.bin, attributes["COLOR_0"]);
  CHECK(doc["accessors"][attributes["COLOR_0"].get<int>()]["type"] == "VEC4");
  CHECK(colour[4 * 7] == Approx(level.attributes.colors[7][0]));

  // Indices: u16 for this small mesh, in triangle order.
  const json& indices = doc["accessors"][primitive["indices"].get<int>()];
  CHECK(indices["componentType"] == 5123);
  CHECK(indices["count"] == 3 * level.mesh.triangles.size());
  const std::vector<double> idx = scm::test::accessor_values(doc, glb.bin, primitive["indices"]);
  CHECK(idx[3] == level.mesh.triangles[1][0]);

  // The material: factors, five slots, samplers with the wrap modes, PNG images in buffer views.
  const json& m = doc["materials"][0];
  CHECK(m["name"] == "sample");
  CHECK(m["pbrMetallicRoughness"]["metallicFactor"] == 0.2);
  CHECK(m["pbrMetallicRoughness"].count("baseColorTexture") == 1);
  CHECK(m["pbrMetallicRoughness"].count("metallicRoughnessTexture") == 1);
  CHECK(m["normalTexture"]["scale"] == 0.8);
  CHECK(m["occlusionTexture"]["strength"] == 0.5);
  CHECK(m.count("emissiveTexture") == 1);
  CHECK(m["alphaMode"] == "OPAQUE");
  CHECK(m.count("alphaCutoff") == 0);
  CHECK(doc["images"].size() == 5);
  CHECK(doc["textures"].size() == 5);
  CHECK(doc["samplers"].size() == 3);  // repeat/repeat, clamp/repeat, repeat/mirrored
  for (const json& image : doc["images"]) {
    CHECK(image["mimeType"] == "image/png");
    const json& view = doc["bufferViews"][image["bufferView"].get<int>()];
    CHECK(glb.bin.compare(view["byteOffset"].get<std::size_t>() + 1, 3, "PNG") == 0);
  }
  const json& mr_sampler =
      doc["samplers"]
         [doc["textures"][m["pbrMetallicRoughness"]["metallicRoughnessTexture"]["index"].get<int>()]["sampler"]
              .get<int>()];
  CHECK(mr_sampler["wrapS"] == 33071);
  CHECK(mr_sampler["wrapT"] == 10497);
  CHECK(mr_sampler["minFilter"] == 9987);
  CHECK(mr_sampler["magFilter"] == 9729);
}

TEST_CASE("write_gltf: a .gltf gets NAME.bin beside it and refers to it by relative URI", "[gltf_write]") {
  TempDir dir;
  const LodMesh level = scm::test::textured_bump(6, 4);
  const scm::Material material = scm::test::sample_material();
  scm::write_gltf(dir.file("my bump.gltf"), {level}, &material, scm::test::sample_images());
  std::vector<std::string> entries = dir.entries();
  std::sort(entries.begin(), entries.end());
  CHECK(entries == std::vector<std::string>{"my bump.bin", "my bump.gltf"});
  const json doc = json::parse(scm::test::read_bytes(dir.file("my bump.gltf")));
  CHECK(doc["buffers"][0]["uri"] == "my%20bump.bin");
  CHECK(doc["buffers"][0]["byteLength"] == fs::file_size(dir.file("my bump.bin")));
  for (const json& image : doc["images"]) CHECK(image.count("bufferView") == 1);
}

TEST_CASE("write_gltf: indices are u32 once a level has more than 65535 points", "[gltf_write]") {
  TempDir dir;
  LodMesh level;
  level.mesh = scm::test::grid_mesh(300, 220);  // 66521 points
  scm::write_gltf(dir.file("big.glb"), {level}, nullptr, {});
  const scm::test::Glb glb = parse_glb(dir.file("big.glb"));
  const json& primitive = glb.json["meshes"][0]["primitives"][0];
  CHECK(glb.json["accessors"][primitive["indices"].get<int>()]["componentType"] == 5125);
  CHECK(primitive.count("material") == 0);
  CHECK(glb.json.count("materials") == 0);
  CHECK(primitive["attributes"].size() == 1);
}

TEST_CASE("write_gltf quantize: KHR_mesh_quantization, positions dequantized by the node within half a grid step",
          "[gltf_write]") {
  TempDir dir;
  const LodMesh level = scm::test::textured_bump(12, 9);
  const scm::Material material = scm::test::sample_material();
  for (int bits : {8, 12, 16}) {
    GltfWriteOptions options;
    options.quantize = true;
    options.position_bits = bits;
    const std::string path = dir.file("q" + std::to_string(bits) + ".glb");
    scm::write_gltf(path, {level}, &material, scm::test::sample_images(), options);
    const scm::test::Glb glb = parse_glb(path);
    const json& doc = glb.json;
    CHECK(doc["extensionsUsed"] == json::array({"KHR_mesh_quantization"}));
    CHECK(doc["extensionsRequired"] == json::array({"KHR_mesh_quantization"}));
    const json& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
    const json& position = doc["accessors"][attributes["POSITION"].get<int>()];
    CHECK(position["componentType"] == (bits <= 8 ? 5120 : 5122));
    CHECK(position.value("normalized", false) == false);
    CHECK(doc["bufferViews"][position["bufferView"].get<int>()]["byteStride"] == (bits <= 8 ? 4 : 8));
    CHECK(doc["accessors"][attributes["NORMAL"].get<int>()]["componentType"] == 5120);
    CHECK(doc["accessors"][attributes["TEXCOORD_0"].get<int>()]["componentType"] == 5123);
    CHECK(doc["accessors"][attributes["COLOR_0"].get<int>()]["componentType"] == 5121);
    const json& node = doc["nodes"][0];
    const double s = node["scale"][0];
    CHECK(node["scale"][1] == s);
    const std::vector<double> q = scm::test::accessor_values(doc, glb.bin, attributes["POSITION"]);
    // The largest half side of the box is 1 (x in [0, 2]): a grid step is 1 / (2^(bits-1) - 1).
    const double step = 1.0 / ((1 << (bits - 1)) - 1);
    double worst = 0;
    for (std::size_t i = 0; i < level.mesh.points.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const double back = node["translation"][k].get<double>() + s * q[3 * i + k];
        worst = std::max(worst, std::abs(back - level.mesh.points[i][k]));
      }
    INFO("bits " << bits);
    CHECK(worst <= 0.5 * step * 1.0001 + 1e-7);
    const std::vector<double> uv = scm::test::accessor_values(doc, glb.bin, attributes["TEXCOORD_0"]);
    CHECK(std::abs(uv[2 * 9] - level.attributes.texcoords[9][0]) <= 0.5 / 65535 + 1e-9);
  }
}

TEST_CASE("write_gltf quantize: texture coordinates outside [0, 1] stay float", "[gltf_write]") {
  TempDir dir;
  GltfWriteOptions options;
  options.quantize = true;
  scm::write_gltf(dir.file("tiled.glb"), {scm::test::textured_bump(6, 4, 3.0)}, nullptr, {}, options);
  const scm::test::Glb glb = parse_glb(dir.file("tiled.glb"));
  const json& attributes = glb.json["meshes"][0]["primitives"][0]["attributes"];
  CHECK(glb.json["accessors"][attributes["TEXCOORD_0"].get<int>()]["componentType"] == 5126);
  CHECK(glb.json["accessors"][attributes["POSITION"].get<int>()]["componentType"] == 5122);
}

TEST_CASE("write_gltf: a chain is one node with MSFT_lod naming the coarser ones, LOD0 alone in the scene",
          "[gltf_write]") {
  TempDir dir;
  std::vector<LodMesh> levels = scm::test::bump_chain(3);
  levels[1].name = "middle";
  const scm::Material material = scm::test::sample_material();
  scm::write_gltf(dir.file("chain.glb"), levels, &material, scm::test::sample_images());
  const json doc = parse_glb(dir.file("chain.glb")).json;
  CHECK(doc["extensionsUsed"] == json::array({"MSFT_lod"}));
  CHECK(doc.count("extensionsRequired") == 0);
  REQUIRE(doc["nodes"].size() == 3);
  CHECK(doc["nodes"][0]["extensions"]["MSFT_lod"]["ids"] == json::array({1, 2}));
  CHECK(doc["nodes"][0]["extras"]["MSFT_screencoverage"] == json::array({0.5, 0.125, 0.0}));
  CHECK(doc["nodes"][1]["name"] == "middle");
  CHECK(doc["nodes"][1].count("extensions") == 0);
  CHECK(doc["scenes"][0]["nodes"] == json::array({0}));
  REQUIRE(doc["meshes"].size() == 3);
  for (const json& mesh : doc["meshes"]) CHECK(mesh["primitives"][0]["material"] == 0);
  CHECK(doc["materials"].size() == 1);
  CHECK(doc["images"].size() == 5);  // shared, not repeated per level
  CHECK(doc["accessors"][doc["meshes"][2]["primitives"][0]["attributes"]["POSITION"].get<int>()]["count"] ==
        levels[2].mesh.points.size());
}

TEST_CASE("write_gltf refuses what it cannot write, saying so, and leaves no file behind", "[gltf_write]") {
  TempDir dir;
  const LodMesh level = scm::test::textured_bump(4, 3);
  const std::string glb = dir.file("x.glb"), gltf = dir.file("x.gltf");
  CHECK(throws_code([&] { scm::write_gltf(glb, {}, nullptr, {}); }, ErrorCode::InvalidArgument));
  LodMesh short_uv = level;
  short_uv.attributes.texcoords.pop_back();
  CHECK(throws_code([&] { scm::write_gltf(gltf, {short_uv}, nullptr, {}); }, ErrorCode::InvalidArgument));
  LodMesh bad_index = level;
  bad_index.mesh.triangles[0][1] = 1000;
  CHECK(throws_code([&] { scm::write_gltf(glb, {bad_index}, nullptr, {}); }, ErrorCode::InvalidArgument));
  LodMesh nan = level;
  nan.mesh.points[2][1] = std::nan("");
  CHECK(throws_code([&] { scm::write_gltf(gltf, {nan}, nullptr, {}); }, ErrorCode::InvalidGeometry));
  std::vector<LodMesh> rising = scm::test::bump_chain(3, 8);
  rising[2].screen_coverage = 0.9;
  CHECK(throws_code([&] { scm::write_gltf(glb, rising, nullptr, {}); }, ErrorCode::InvalidArgument));
  scm::Material material = scm::test::sample_material();
  CHECK(throws_code([&] { scm::write_gltf(gltf, {level}, &material, {}); }, ErrorCode::InvalidArgument));
  material.base_color.texcoord = 1;
  CHECK(throws_code([&] { scm::write_gltf(glb, {level}, &material, scm::test::sample_images()); },
                    ErrorCode::InvalidArgument));
  LodMesh no_uv = level;
  no_uv.attributes.texcoords.clear();
  material = scm::test::sample_material();
  CHECK(throws_code([&] { scm::write_gltf(glb, {no_uv}, &material, scm::test::sample_images()); },
                    ErrorCode::InvalidArgument));
  CHECK(throws_code([&] { scm::write_gltf(dir.file("x.obj"), {level}, nullptr, {}); }, ErrorCode::Io));
  GltfWriteOptions both;
  both.quantize = both.draco = true;
  CHECK(throws_code([&] { scm::write_gltf(glb, {level}, nullptr, {}, both); }, ErrorCode::InvalidArgument));
  CHECK(dir.entries().empty());

  // A .gltf whose JSON cannot be moved into place (a directory is there)
  // takes its .bin away again.
  fs::create_directory(gltf);
  CHECK(throws_code([&] { scm::write_gltf(gltf, {level}, nullptr, {}); }, ErrorCode::Io));
  CHECK(dir.entries() == std::vector<std::string>{"x.gltf"});
}

TEST_CASE("check_gltf_write_options: the ranges of the bits, the speed, and quantize against draco", "[gltf_write]") {
  GltfWriteOptions o;
  CHECK_NOTHROW(scm::check_gltf_write_options(o));
  auto refused = [](GltfWriteOptions options) {
    return throws_code([&] { scm::check_gltf_write_options(options); }, ErrorCode::InvalidArgument);
  };
  GltfWriteOptions x = o;
  x.position_bits = 0;
  CHECK(refused(x));
  x = o, x.position_bits = 31;
  CHECK(refused(x));
  x = o, x.normal_bits = 1;
  CHECK(refused(x));
  x = o, x.texcoord_bits = 40;
  CHECK(refused(x));
  x = o, x.color_bits = -1;
  CHECK(refused(x));
  x = o, x.draco_speed = 11;
  CHECK(refused(x));
  x = o, x.quantize = true, x.position_bits = 17;
  CHECK(refused(x));
  x = o, x.quantize = true, x.position_bits = 16;
  CHECK_FALSE(refused(x));
  x = o, x.quantize = true, x.draco = true;
  CHECK(refused(x));
}

TEST_CASE("screen_coverage_from_errors: one value per level, not increasing, from the projected error",
          "[gltf_write]") {
  scm::ScreenCoverageOptions o;  // 1080 px, 1 px tolerated, never culled
  const double d = 2.0;
  const std::vector<double> c = scm::screen_coverage_from_errors({0.0, 0.002, 0.008, 0.032}, d, o);
  REQUIRE(c.size() == 4);
  // LOD0 hands over where LOD1's error shows as one pixel: 1 * 2 / (0.002 * 1080).
  CHECK(c[0] == Approx(2.0 / (0.002 * 1080)).epsilon(1e-12));
  CHECK(c[1] == Approx(c[0] / 4));
  CHECK(c[2] == Approx(c[1] / 4));
  CHECK(c[3] == 0.0);
  for (std::size_t l = 1; l < c.size(); ++l) CHECK(c[l] <= c[l - 1]);
  // Scale-free: errors and diagonal in other units give the same values.
  const std::vector<double> in_mm = scm::screen_coverage_from_errors({0.0, 2.0, 8.0, 32.0}, 2000.0, o);
  for (std::size_t l = 0; l < c.size(); ++l) CHECK(in_mm[l] == Approx(c[l]).epsilon(1e-12));
  // Twice the tolerance: each hand-over at twice the coverage (still <= 1).
  o.tolerated_px = 2.0;
  CHECK(scm::screen_coverage_from_errors({0.0, 0.002, 0.008, 0.032}, d, o)[1] == Approx(2 * c[1]));
  // Clamped to 1; an error smaller than a finer level's counts as the finer one's.
  o = {};
  const std::vector<double> clamped = scm::screen_coverage_from_errors({0.0, 1e-9, 0.01, 0.005}, d, o);
  CHECK(clamped[0] == 1.0);
  CHECK(clamped[1] == Approx(2.0 / (0.01 * 1080)));
  CHECK(clamped[2] == clamped[1]);
  // Culling: the last value is the culled height's fraction, and no value below it.
  o.cull_below_px = 10.8;
  const std::vector<double> culled = scm::screen_coverage_from_errors({0.0, 1.0, 2.0}, d, o);
  CHECK(culled.back() == Approx(0.01));
  CHECK(culled[1] >= culled.back());
  CHECK(scm::screen_coverage_from_errors({0.1}, d, {}) == std::vector<double>{0.0});
  // The values are accepted by write_gltf as a chain's coverages.
  std::vector<LodMesh> levels = scm::test::bump_chain(4, 16);
  for (std::size_t l = 0; l < levels.size(); ++l) levels[l].screen_coverage = c[l];
  TempDir dir;
  CHECK_NOTHROW(scm::write_gltf(dir.file("c.glb"), levels, nullptr, {}));
  CHECK(throws_code([&] { scm::screen_coverage_from_errors({}, d, {}); }, ErrorCode::InvalidArgument));
  CHECK(throws_code([&] { scm::screen_coverage_from_errors({0.0, -1.0}, d, {}); }, ErrorCode::InvalidArgument));
  CHECK(throws_code([&] { scm::screen_coverage_from_errors({0.0, 1.0}, 0.0, {}); }, ErrorCode::InvalidArgument));
}

TEST_CASE("write_gltf: a name that is not UTF-8 is written with U+FFFD in its place", "[gltf_write]") {
  TempDir dir;
  LodMesh level = scm::test::textured_bump(3, 2);
  level.name = "bump\xff";
  scm::write_gltf(dir.file("name.glb"), {level}, nullptr, {});
  CHECK(parse_glb(dir.file("name.glb")).json["nodes"][0]["name"] == "bump\xEF\xBF\xBD");
}

TEST_CASE("write_gltf: TANGENT follows increasing u, its w makes cross(normal, tangent) * w point up the image",
          "[gltf_write]") {
  // glTF's normal maps are +Y up: the bitangent cross(N, T) * w points to
  // decreasing v (the image's top row is v = 0). On the bump seen from +z
  // with u = x / 2: v = 1 - y / 1.5 puts the image upright (up = +y, w = +1),
  // v = y / 1.5 mirrors it (w = -1).
  TempDir dir;
  const scm::Material material = scm::test::sample_material();  // has a normal texture
  for (const bool upright : {true, false}) {
    LodMesh level = scm::test::textured_bump(8, 6);
    if (upright)
      for (scm::Vec2& t : level.attributes.texcoords) t[1] = 1.0 - t[1];
    scm::write_gltf(dir.file("t.glb"), {level}, &material, scm::test::sample_images());
    const scm::test::Glb glb = parse_glb(dir.file("t.glb"));
    const json& attributes = glb.json["meshes"][0]["primitives"][0]["attributes"];
    const std::vector<double> t = scm::test::accessor_values(glb.json, glb.bin, attributes["TANGENT"]);
    const std::vector<double> n = scm::test::accessor_values(glb.json, glb.bin, attributes["NORMAL"]);
    REQUIRE(t.size() == 4 * level.mesh.points.size());
    for (std::size_t i = 0; i < level.mesh.points.size(); ++i) {
      const Vec3 tangent(t[4 * i], t[4 * i + 1], t[4 * i + 2]), normal(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
      INFO("point " << i << (upright ? " upright" : " mirrored"));
      REQUIRE(tangent.norm() == Approx(1.0).epsilon(1e-6));
      REQUIRE(std::abs(OpenMesh::dot(tangent, normal)) < 1e-5);
      REQUIRE(tangent[0] > 0.9);  // along +x, where u grows
      REQUIRE(t[4 * i + 3] == (upright ? 1.0 : -1.0));
      const Vec3 bitangent = OpenMesh::cross(normal, tangent) * t[4 * i + 3];
      REQUIRE((upright ? bitangent[1] : -bitangent[1]) > 0.9);  // up the image: +y upright, -y mirrored
    }
  }
}

#if !SCM_WITH_DRACO
TEST_CASE("write_gltf and write_drc in a build without Draco refuse Draco output, saying so", "[gltf_write]") {
  TempDir dir;
  GltfWriteOptions draco;
  draco.draco = true;
  try {
    scm::write_gltf(dir.file("d.glb"), {scm::test::textured_bump(3, 2)}, nullptr, {}, draco);
    FAIL("write_gltf wrote Draco without Draco");
  } catch (const scm::Error& e) {
    CHECK(e.code() == ErrorCode::InvalidArgument);
    CHECK(std::string(e.what()).find("no Draco") != std::string::npos);
  }
  CHECK(throws_code([&] { scm::write_drc(dir.file("d.drc"), scm::test::textured_bump(3, 2)); },
                    ErrorCode::InvalidArgument));
  CHECK(dir.entries().empty());
}
#endif
