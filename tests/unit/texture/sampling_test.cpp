// sample_bilinear and input_base_color, the two reads of the input that the
// baker and the fidelity checks share: texel centres, wrap modes, and the
// glTF product of factor, texture and COLOR_0 in linear light.
#include "scm/core/error.h"
#include "scm/texture/bake.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace scm;

namespace {

/// A 2 x 1 image: left texel red 0, right texel red 255 (other channels
/// carry the column too, alpha 255).
Image two_texels() {
  Image image;
  image.width = 2;
  image.height = 1;
  image.rgba = {0, 0, 0, 255, 255, 255, 255, 255};
  return image;
}

double red(const Image& image, double u, TextureWrap wrap) {
  return sample_bilinear(image, Vec2(u, 0.5), wrap, TextureWrap::ClampToEdge)[0];
}

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

}  // namespace

TEST_CASE("sample_bilinear reads texel centres exactly and blends between them", "[texture][sampling]") {
  const Image image = two_texels();
  for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat}) {
    CHECK(red(image, 0.25, wrap) == Approx(0.0).margin(1e-12));  // centre of texel 0
    CHECK(red(image, 0.75, wrap) == Approx(1.0));                // centre of texel 1
    CHECK(red(image, 0.5, wrap) == Approx(0.5));                 // halfway
    CHECK(sample_bilinear(image, Vec2(0.5, 0.5), wrap, wrap)[3] == Approx(1.0));
  }
}

TEST_CASE("sample_bilinear applies the wrap modes outside the texel centres", "[texture][sampling]") {
  const Image image = two_texels();
  // At u = 0 the lookup sits between texel -1 and texel 0.
  CHECK(red(image, 0.0, TextureWrap::ClampToEdge) == Approx(0.0).margin(1e-12));     // -1 clamps to 0
  CHECK(red(image, 0.0, TextureWrap::Repeat) == Approx(0.5));                        // -1 is texel 1
  CHECK(red(image, 0.0, TextureWrap::MirroredRepeat) == Approx(0.0).margin(1e-12));  // -1 mirrors to 0
  // Whole periods.
  CHECK(red(image, 1.25, TextureWrap::Repeat) == Approx(0.0).margin(1e-12));
  CHECK(red(image, -0.25, TextureWrap::Repeat) == Approx(1.0));
  CHECK(red(image, 1.25, TextureWrap::MirroredRepeat) == Approx(1.0));  // the mirrored period reads backwards
  CHECK(red(image, 1.25, TextureWrap::ClampToEdge) == Approx(1.0));
  // Rows: v = 0 is the top row.
  Image column;
  column.width = 1;
  column.height = 2;
  column.rgba = {10, 0, 0, 255, 200, 0, 0, 255};
  CHECK(sample_bilinear(column, Vec2(0.5, 0.25), TextureWrap::ClampToEdge, TextureWrap::ClampToEdge)[0] ==
        Approx(10.0 / 255));
  CHECK(sample_bilinear(column, Vec2(0.5, 0.75), TextureWrap::ClampToEdge, TextureWrap::ClampToEdge)[0] ==
        Approx(200.0 / 255));
  // A bad image is refused, not read past its end.
  Image broken = two_texels();
  broken.rgba.pop_back();
  CHECK_THROWS_AS(sample_bilinear(broken, Vec2(0.5, 0.5), TextureWrap::Repeat, TextureWrap::Repeat), Error);
}

TEST_CASE("input_base_color multiplies factor, texture and COLOR_0 in linear light", "[texture][sampling]") {
  RawMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.faces = {{0, 1, 2}};
  m.corner_texcoords = {{Vec2(0.75, 0.5), Vec2(0.75, 0.5), Vec2(0.75, 0.5)}};
  Image image;
  image.width = 2;
  image.height = 1;
  image.rgba = {0, 0, 0, 255, 200, 100, 50, 128};  // texel 1 is read
  m.images.push_back(image);
  Material material;
  material.base_color.image = 0;
  m.materials.push_back(material);
  const std::array<double, 3> bary{{0.2, 0.3, 0.5}};

  // Factor 1, no COLOR_0: the texel as stored.
  Vec4 c = input_base_color(m, 0, bary);
  CHECK(c[0] == Approx(200.0 / 255));
  CHECK(c[1] == Approx(100.0 / 255));
  CHECK(c[2] == Approx(50.0 / 255));
  CHECK(c[3] == Approx(128.0 / 255));

  // A factor and COLOR_0: linear products, sRGB-encoded again; alpha linear.
  m.materials[0].base_color_factor = {0.5, 1.0, 1.0, 0.5};
  m.corner_colors = {Vec4(1, 0.25, 1, 1), Vec4(1, 0.25, 1, 1), Vec4(1, 0.25, 1, 1)};
  c = input_base_color(m, 0, bary);
  CHECK(c[0] == Approx(linear_to_srgb(srgb_to_linear(200.0 / 255) * 0.5)));
  CHECK(c[1] == Approx(linear_to_srgb(srgb_to_linear(100.0 / 255) * 0.25)));
  CHECK(c[2] == Approx(50.0 / 255));
  CHECK(c[3] == Approx(0.5 * 128.0 / 255));

  // No texture: the factor alone.
  m.materials[0].base_color = TextureRef{};
  m.corner_colors.clear();
  c = input_base_color(m, 0, bary);
  CHECK(c[0] == Approx(linear_to_srgb(0.5)));
  CHECK(c[3] == Approx(0.5));

  CHECK_THROWS_AS(input_base_color(m, 1, bary), Error);
}
