// Textured OBJ output: NAME.obj + NAME.mtl + NAME_<slot>.png, read back with
// the project's OBJ reader (positions exact, v flipped to OBJ's bottom-left
// origin, unit normals), the MTL naming each image, the metallic-roughness
// texture split into its channels, and nothing left behind on a refusal.
#include "scm/io/gltf_write.h"

#include "scm/core/error.h"
#include "scm/io/image.h"
#include "scm/io/mesh_io.h"
#include "support/gltf_samples.h"
#include "support/temp_files.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

using scm::LodMesh;
using scm::test::TempDir;

namespace {

std::vector<std::uint8_t> file_bytes(const std::string& path) {
  const std::string s = scm::test::read_bytes(path);
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

}  // namespace

TEST_CASE("write_obj_textured: the OBJ reads back with flipped v, the MTL names the images written beside it",
          "[gltf_write][obj]") {
  TempDir dir;
  const LodMesh level = scm::test::textured_bump(10, 7);
  const scm::Material material = scm::test::sample_material();
  const std::vector<scm::Image> images = scm::test::sample_images();
  scm::write_obj_textured(dir.file("bump.obj"), level, material, images);

  std::vector<std::string> entries = dir.entries();
  std::sort(entries.begin(), entries.end());
  CHECK(entries == std::vector<std::string>{"bump.mtl", "bump.obj", "bump_basecolor.png", "bump_emissive.png",
                                            "bump_metallic.png", "bump_normal.png", "bump_roughness.png"});

  const scm::RawMesh raw = scm::read_raw_mesh(dir.file("bump.obj"));
  CHECK(raw.warnings.empty());
  REQUIRE(raw.points.size() == level.mesh.points.size());
  REQUIRE(raw.faces.size() == level.mesh.triangles.size());
  REQUIRE(raw.texcoords.size() == raw.points.size());
  REQUIRE(raw.normals.size() == raw.points.size());
  for (std::size_t i = 0; i < raw.points.size(); ++i) {
    REQUIRE(raw.points[i] == level.mesh.points[i]);
    REQUIRE(raw.texcoords[i][0] == level.attributes.texcoords[i][0]);
    REQUIRE(raw.texcoords[i][1] == 1.0 - level.attributes.texcoords[i][1]);
    REQUIRE(raw.normals[i][0] == Approx(level.attributes.normals[i][0]).margin(1e-12));
    REQUIRE(raw.normals[i].norm() == Approx(1.0));
  }
  for (std::size_t f = 0; f < raw.faces.size(); ++f)
    REQUIRE(raw.faces[f] == std::vector<int>(level.mesh.triangles[f].begin(), level.mesh.triangles[f].end()));

  const std::string obj = scm::test::read_bytes(dir.file("bump.obj"));
  CHECK(obj.find("mtllib bump.mtl\n") != std::string::npos);
  CHECK(obj.find("usemtl sample\n") != std::string::npos);
  const std::string mtl = scm::test::read_bytes(dir.file("bump.mtl"));
  for (const char* line :
       {"newmtl sample\n", "Kd 0.9 0.8 0.7\n", "d 1\n", "Ke 1 0.5 0.25\n", "Pr 0.6\n", "Pm 0.2\n",
        "map_Kd bump_basecolor.png\n", "map_Bump -bm 0.8 bump_normal.png\n", "norm -bm 0.8 bump_normal.png\n",
        "map_Ke bump_emissive.png\n", "map_Pr bump_roughness.png\n", "map_Pm bump_metallic.png\n"})
    CHECK(mtl.find(line) != std::string::npos);

  // The images: the base colour as given, roughness and metallic from G and B.
  const scm::Image base = scm::decode_image(file_bytes(dir.file("bump_basecolor.png")), "basecolor");
  CHECK(base.rgba == images[0].rgba);
  const scm::Image roughness = scm::decode_image(file_bytes(dir.file("bump_roughness.png")), "roughness");
  const scm::Image metallic = scm::decode_image(file_bytes(dir.file("bump_metallic.png")), "metallic");
  REQUIRE(roughness.width == images[1].width);
  for (std::size_t i = 0; i < roughness.rgba.size(); i += 4) {
    REQUIRE(roughness.rgba[i] == images[1].rgba[i + 1]);
    REQUIRE(metallic.rgba[i] == images[1].rgba[i + 2]);
  }
}

TEST_CASE("write_obj_textured: a material without textures writes the OBJ and the MTL only, and refusals leave nothing",
          "[gltf_write][obj]") {
  TempDir dir;
  LodMesh level = scm::test::textured_bump(4, 3);
  scm::Material plain;
  plain.base_color_factor = {{0.5, 0.5, 0.5, 1.0}};
  scm::write_obj_textured(dir.file("plain.obj"), level, plain, {});
  std::vector<std::string> entries = dir.entries();
  std::sort(entries.begin(), entries.end());
  CHECK(entries == std::vector<std::string>{"plain.mtl", "plain.obj"});
  CHECK(scm::test::read_bytes(dir.file("plain.mtl")).find("newmtl plain\n") != std::string::npos);

  TempDir refused;
  const scm::Material textured = scm::test::sample_material();
  CHECK_THROWS_AS(scm::write_obj_textured(refused.file("a.obj"), level, textured, {}), scm::Error);
  CHECK_THROWS_AS(scm::write_obj_textured(refused.file("a.ply"), level, plain, {}), scm::Error);
  LodMesh no_uv = level;
  no_uv.attributes.texcoords.clear();
  CHECK_THROWS_AS(scm::write_obj_textured(refused.file("b.obj"), no_uv, textured, scm::test::sample_images()),
                  scm::Error);
  CHECK(refused.entries().empty());
}
