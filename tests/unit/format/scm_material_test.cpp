// Version 3.1 of the .scm format: per-vertex colours and the `mtrl` chunk
// (material and images), round trips, prefixes and damaged chunks.
#include "format/material_chunk.h"
#include "scm/core/error.h"
#include "scm/format/scm_file.h"
#include "scm/io/image.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <zlib.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace scm;

namespace {

using Bytes = std::vector<std::uint8_t>;

ScmHierarchy small_hierarchy() {
  const TriangleMesh input = require_disk(read_raw_mesh(test::project_corpus_file("heightfield_corners.obj")));
  RemeshOptions o;
  o.refine.levels = 3;
  return remesh(input, o).remesh.hierarchy;
}

VertexAttributes colours_of(const ScmHierarchy& h) {
  VertexAttributes a;
  for (const Vec3& p : h.positions)
    a.colors.push_back(Vec4(0.5 + 0.5 * std::sin(0.05 * p[0]), 0.5 + 0.5 * std::cos(0.04 * p[1]), 0.25, 1.0));
  return a;
}

Image checker(int w, int h) {
  Image image;
  image.width = w, image.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (std::uint8_t c : {std::uint8_t(((x / 4 + y / 4) % 2) * 200 + 20), std::uint8_t(x * 7), std::uint8_t(y * 5),
                             std::uint8_t(255)})
        image.rgba.push_back(c);
  return image;
}

// The byte range of the first chunk with this tag: [offset, end).
std::pair<std::size_t, std::size_t> find_chunk(const Bytes& file, const char* tag) {
  std::size_t at = 8;
  while (at + 16 <= file.size()) {
    std::uint32_t stored;
    std::memcpy(&stored, &file[at + 8], 4);
    const std::size_t end = at + 16 + stored + 4;
    if (std::memcmp(&file[at], tag, 4) == 0) return {at, end};
    at = end;
  }
  return {0, 0};
}

// Recomputes the CRC-32 of the chunk [at, end) after its payload was edited.
void fix_crc(Bytes& file, std::size_t at, std::size_t end) {
  const std::uint32_t crc = static_cast<std::uint32_t>(crc32(0L, &file[at], static_cast<uInt>(end - 4 - at)));
  for (int i = 0; i < 4; ++i) file[end - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

}  // namespace

TEST_CASE("Colours come back exactly (lossless) or within half their step (quantized), in a 3.1 file", "[format]") {
  const ScmHierarchy h = small_hierarchy();
  const VertexAttributes a = colours_of(h);
  ScmDecoder lossless;
  const Bytes file = encode_scm(h, {}, a);
  REQUIRE(lossless.feed(file) == ScmDecoder::Status::Complete);
  CHECK(lossless.header().has_colors());
  CHECK(lossless.header().version_minor == 1);
  CHECK(lossless.attributes().colors == a.colors);
  CHECK(lossless.attributes().texcoords.empty());

  ScmEncodeOptions o;
  o.quantization_bits = 12;
  for (int bits : {8, 12}) {
    o.color_bits = bits;
    ScmDecoder quantized;
    REQUIRE(quantized.feed(encode_scm(h, o, a)) == ScmDecoder::Status::Complete);
    REQUIRE(quantized.attributes().colors.size() == a.colors.size());
    double worst = 0.0;
    for (std::size_t v = 0; v < a.colors.size(); ++v)
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, std::abs(quantized.attributes().colors[v][c] - a.colors[v][c]));
    INFO(bits << " bits");
    CHECK(worst <= 0.5 / ((1 << bits) - 1) * (1 + 1e-9));
    CHECK(worst > 0.0);
  }
  // Without colours or a material the file stays version 3.0, byte for byte
  // what a 3.0 writer wrote.
  ScmDecoder plain;
  REQUIRE(plain.feed(encode_scm(h)) == ScmDecoder::Status::Complete);
  CHECK(plain.header().version_minor == 0);
  CHECK_FALSE(plain.material().has_value());
}

TEST_CASE("The material chunk carries factors, slots and image bytes through a .scm file", "[format]") {
  const ScmHierarchy h = small_hierarchy();
  Material m;
  m.name = "duck skin";
  m.base_color_factor = {{0.9, 0.8, 0.7, 1.0}};
  m.metallic_factor = 0.0;
  m.roughness_factor = 0.625;
  m.emissive_factor = {{0.1, 0.0, 0.2}};
  m.alpha_mode = AlphaMode::Mask;
  m.alpha_cutoff = 0.3;
  m.double_sided = true;
  m.base_color.image = 1;  // images[1]; images[0] is used by no slot and left out
  m.base_color.wrap_s = TextureWrap::ClampToEdge;
  m.normal.image = 2;
  m.normal.scale = 0.5;
  m.occlusion.image = 1;  // shares the base colour's image
  m.occlusion.scale = 0.75;
  const std::vector<Image> images = {checker(8, 8), checker(16, 8), checker(4, 12)};
  const ScmMaterial sm = make_scm_material(m, images);
  REQUIRE(sm.images.size() == 2);
  CHECK(sm.material.base_color.image == 0);
  CHECK(sm.material.occlusion.image == 0);
  CHECK(sm.material.normal.image == 1);

  VertexAttributes a;
  for (const Vec3& p : h.positions) a.texcoords.push_back(Vec2(0.01 * p[0], 0.01 * p[1]));
  const Bytes file = encode_scm(h, {}, a, &sm);
  ScmDecoder d;
  REQUIRE(d.feed(file) == ScmDecoder::Status::Complete);
  CHECK(d.header().version_minor == 1);
  REQUIRE(d.material().has_value());
  const Material& back = d.material()->material;
  CHECK(back.name == m.name);
  CHECK(back.base_color_factor == m.base_color_factor);
  CHECK(back.metallic_factor == 0.0);
  CHECK(back.roughness_factor == 0.625);
  CHECK(back.emissive_factor == m.emissive_factor);
  CHECK(back.alpha_mode == AlphaMode::Mask);
  CHECK(back.alpha_cutoff == 0.3);
  CHECK(back.double_sided);
  CHECK(back.base_color.wrap_s == TextureWrap::ClampToEdge);
  CHECK(back.base_color.wrap_t == TextureWrap::Repeat);
  CHECK(back.normal.scale == 0.5);
  CHECK(back.occlusion.scale == 0.75);
  CHECK_FALSE(back.emissive.present());
  const std::vector<Image> decoded = decode_scm_images(*d.material());
  REQUIRE(decoded.size() == 2);
  CHECK(decoded[0].rgba == images[1].rgba);
  CHECK(decoded[1].rgba == images[2].rgba);
  CHECK(decoded[1].name == "normal");

  // The chunk follows BASE: a prefix that ends with it has the base level
  // and the material, and every shorter prefix after BASE has no material.
  const auto [at, end] = find_chunk(file, "mtrl");
  REQUIRE(end > at);
  const auto [base_at, base_end] = find_chunk(file, "BASE");
  CHECK(base_end == at);
  ScmDecoder prefix;
  prefix.feed(file.data(), end);
  CHECK(prefix.status() == ScmDecoder::Status::NeedMore);
  CHECK(prefix.levels_decoded() == 0);
  CHECK(prefix.material().has_value());
  ScmDecoder shorter;
  shorter.feed(file.data(), end - 1);
  CHECK(shorter.levels_decoded() == 0);
  CHECK_FALSE(shorter.material().has_value());
}

TEST_CASE("A damaged material chunk is refused by class, with the CRC made to match", "[format]") {
  const ScmHierarchy h = small_hierarchy();
  Material m;
  m.base_color.image = 0;
  const ScmMaterial sm = make_scm_material(m, {checker(8, 8)});
  const Bytes file = encode_scm(h, {}, {}, &sm);
  const auto [at, end] = find_chunk(file, "mtrl");
  REQUIRE(end > at);
  const std::size_t payload = at + 16;
  std::uint32_t json_bytes;
  std::memcpy(&json_bytes, &file[payload], 4);
  const std::string text(file.begin() + payload + 4, file.begin() + payload + 4 + json_bytes);

  // Plain copies: a lambda may not capture structured bindings before C++20.
  auto refused = [&, at = at, end = end](Bytes bytes, ScmDecodeError code, const char* says) {
    fix_crc(bytes, at, end);
    ScmDecoder d;
    d.feed(bytes);
    INFO(to_string(d.error_code()) << ": " << d.error());
    CHECK(d.status() == ScmDecoder::Status::Failed);
    CHECK(d.error_code() == code);
    CHECK_THAT(d.error(), Catch::Contains(says));
    CHECK(d.levels_decoded() == 0);  // the base before it stays
  };
  Bytes syntax = file;
  syntax[payload + 4] = '[';  // '{' -> '[': not a JSON object
  refused(syntax, ScmDecodeError::CorruptChunk, "JSON object");
  Bytes length = file;
  length[payload] = static_cast<std::uint8_t>(json_bytes + 1);  // the description runs into the image
  refused(length, ScmDecodeError::CorruptChunk, "mtrl");
  // A factor outside [0, 1], same length: "1" of roughnessFactor -> "7".
  const std::size_t rough = text.find("\"roughnessFactor\":1");
  REQUIRE(rough != std::string::npos);
  Bytes factor = file;
  factor[payload + 4 + rough + 18] = '7';
  refused(factor, ScmDecodeError::InvalidValue, "roughness");
  // The image index of the base colour slot out of range.
  const std::size_t image = text.find("\"image\":0");
  REQUIRE(image != std::string::npos);
  Bytes slot = file;
  slot[payload + 4 + image + 8] = '5';
  refused(slot, ScmDecodeError::InvalidValue, "names image 5");
  // A second material chunk.
  Bytes twice(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(end));
  twice.insert(twice.end(), file.begin() + static_cast<std::ptrdiff_t>(at), file.end());
  ScmDecoder d;
  d.feed(twice);
  CHECK(d.error_code() == ScmDecodeError::CorruptChunk);
  CHECK_THAT(d.error(), Catch::Contains("second material"));
}

TEST_CASE("The writer refuses a material the chunk cannot hold", "[format]") {
  Material m;
  m.base_color_factor[1] = 1.5;
  CHECK_THROWS_AS(encode_material_chunk(ScmMaterial{m, {}}), Error);
  Material slot;
  slot.emissive.image = 3;
  CHECK_THROWS_AS(make_scm_material(slot, {}), Error);
  CHECK_THROWS_AS(encode_material_chunk(ScmMaterial{slot, {}}), Error);
}
