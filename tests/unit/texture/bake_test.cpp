// bake_textures on disks whose true appearance is known everywhere: the
// seam disk (support/textured_disk.h: two UV islands of one texture holding
// a smooth function of the 3D point) must come out of the remesh with that
// function at every remesh vertex and inside every finest triangle, across
// the seam too; every level's triangles must lie over baked texels; the
// gutter must be filled. A flat disk with a constant tilted tangent-space
// normal on turned and mirrored islands must give, decoded in the new
// frame, the object-space normal the glTF convention defines.
#include "scm/texture/bake.h"

#include "scm/core/error.h"
#include "scm/io/gltf_read.h"
#include "scm/remesh.h"
#include "scm/texture/fidelity.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"
#include "support/textured_disk.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace scm;

namespace {

/// A remeshed disk and its bake, kept together (the chart points into the remesh).
struct Baked {
  RawMesh input;
  RemeshResult remesh;
  BakeChart chart;
  BakedTextures textures;
};

Baked remesh_and_bake(RawMesh input, int levels, const BakeOptions& options) {
  Baked b;
  b.input = std::move(input);
  RemeshOptions o;
  o.refine.levels = levels;
  b.remesh = remesh(require_disk(b.input), o);
  b.chart = bake_chart(*b.remesh.domain, b.remesh.remesh);
  b.textures = bake_textures(b.input, {b.chart}, options);
  return b;
}

/// The largest of the R, G, B differences, in 8-bit units.
double colour_error(const Vec4& a, const Vec4& b) {
  double d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return 255.0 * d;
}

Vec4 baked_colour(const BakedTextures& t, const Vec2& uv) {
  return sample_bilinear(t.images.at(t.material.base_color.image), uv, TextureWrap::ClampToEdge,
                         TextureWrap::ClampToEdge);
}

/// A point inside remesh triangle tri at barycentrics w: its new uv and the
/// input point of its interpolated parameter position.
struct InsidePoint {
  Vec2 uv;
  Location location;
};
InsidePoint inside_point(const Baked& b, const Triangle& tri, const double (&w)[3]) {
  const std::vector<Location>& loc = b.remesh.remesh.locations;
  Vec2 p(0, 0), uv(0, 0);
  for (int k = 0; k < 3; ++k) {
    p += w[k] * b.remesh.domain->uv(loc[tri[k]]);
    uv += w[k] * b.textures.texcoords[0][tri[k]];
  }
  return {uv, b.remesh.domain->walk(p, loc[tri[0]])};
}

}  // namespace

TEST_CASE("bake_textures reproduces the seam disk's colour at every remesh vertex and inside the finest triangles",
          "[texture][bake]") {
  BakeOptions options;
  options.size = 512;
  const Baked b = remesh_and_bake(test::seam_disk(), 3, options);
  REQUIRE(b.textures.images.size() == 1);
  REQUIRE(b.textures.material.base_color.present());
  CHECK(b.textures.material.base_color.texcoord == 0);
  CHECK(b.textures.material.base_color.wrap_s == TextureWrap::ClampToEdge);
  CHECK(b.textures.material.base_color.wrap_t == TextureWrap::ClampToEdge);
  CHECK(b.textures.images[0].width == 512);
  const std::vector<Vec2>& uv = b.textures.texcoords.at(0);
  const ScmHierarchy& h = b.remesh.remesh.hierarchy;
  REQUIRE(uv.size() == h.positions.size());

  double worst_vertex = 0;
  for (std::size_t v = 0; v < uv.size(); ++v) {
    CHECK(uv[v][0] >= 0.0);
    CHECK(uv[v][0] <= 1.0);
    CHECK(uv[v][1] >= 0.0);
    CHECK(uv[v][1] <= 1.0);
    worst_vertex =
        std::max(worst_vertex, colour_error(baked_colour(b.textures, uv[v]), test::seam_disk_colour(h.positions[v])));
  }
  // Two 8-bit roundings and two bilinear resamplings of a smooth function
  // (measured: below 0.9).
  CHECK(worst_vertex < 1.5);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  const TriangleMesh finest = h.level_mesh(h.finest_level());
  double worst_inside = 0, worst_near_seam = 0;
  std::size_t near_seam = 0;
  for (const Triangle& tri : finest.triangles)
    for (int s = 0; s < 4; ++s) {
      const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
      const double w[3] = {1 - r1, r1 * (1 - r2), r1 * r2};
      const InsidePoint q = inside_point(b, tri, w);
      const Vec3 p = b.remesh.domain->lift(q.location);
      const double e = colour_error(baked_colour(b.textures, q.uv), test::seam_disk_colour(p));
      worst_inside = std::max(worst_inside, e);
      if (std::abs(p[0] - test::kSeamX) < 0.05) {
        ++near_seam;
        worst_near_seam = std::max(worst_near_seam, e);
      }
    }
  INFO("worst at vertices " << worst_vertex << ", inside " << worst_inside << ", near the seam " << worst_near_seam);
  CHECK(worst_inside < 1.5);
  REQUIRE(near_seam > 50);
  CHECK(worst_near_seam < 1.5);

  // The library's fidelity measure against the input texture agrees.
  const BakeFidelity f = measure_bake_fidelity(b.input, b.chart, finest.triangles, h.positions, uv, b.textures);
  INFO("fidelity mean " << f.mean << " p99 " << f.p99 << " max " << f.max);
  CHECK(f.points == uv.size() + 100000);
  CHECK(f.mean < 0.5);
  CHECK(f.p99 < 1.0);
  CHECK(f.max < 1.5);
}

TEST_CASE("every level's triangles lie over baked texels and the gutter around them is filled", "[texture][bake]") {
  BakeOptions options;
  options.size = 256;
  options.gutter = 4;
  const Baked b = remesh_and_bake(test::seam_disk(), 3, options);
  const int n = options.size;
  const std::vector<TexelState>& cover = b.textures.coverage;
  REQUIRE(cover.size() == static_cast<std::size_t>(n) * n);
  const std::vector<Vec2>& uv = b.textures.texcoords[0];
  const ScmHierarchy& h = b.remesh.remesh.hierarchy;

  // Any bilinear lookup inside any triangle of any level reads baked texels only.
  std::size_t lookups = 0, unbaked = 0;
  auto lookup = [&](const Vec2& at) {
    const double x = at[0] * n - 0.5, y = at[1] * n - 0.5;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const int tx = std::clamp(static_cast<int>(std::floor(x)) + dx, 0, n - 1);
        const int ty = std::clamp(static_cast<int>(std::floor(y)) + dy, 0, n - 1);
        ++lookups;
        if (cover[static_cast<std::size_t>(ty) * n + tx] != TexelState::Baked) ++unbaked;
      }
  };
  for (int l = 0; l <= h.finest_level(); ++l) {
    INFO("level " << l);
    unbaked = 0;
    for (const Triangle& t : h.level_mesh(l).triangles) {
      const Vec2 a = uv[t[0]], bb = uv[t[1]], c = uv[t[2]];
      for (int i = 0; i <= 6; ++i)
        for (int j = 0; i + j <= 6; ++j) lookup((i * a + j * bb + (6 - i - j) * c) / 6.0);
    }
    CHECK(unbaked == 0);
  }
  CHECK(lookups > 10000);

  // Chebyshev distance to the nearest baked texel, up to gutter + 1.
  const int g = options.gutter;
  std::size_t gutter_texels = 0, empty_texels = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      if (cover[i] == TexelState::Baked) continue;
      int d = g + 1;
      std::array<int, 3> lo{{255, 255, 255}}, hi{{0, 0, 0}};
      for (int dy = -g; dy <= g; ++dy)
        for (int dx = -g; dx <= g; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= n || ny >= n) continue;
          const std::size_t j = static_cast<std::size_t>(ny) * n + nx;
          if (cover[j] != TexelState::Baked) continue;
          d = std::min(d, std::max(std::abs(dx), std::abs(dy)));
          for (int k = 0; k < 3; ++k) {
            lo[k] = std::min<int>(lo[k], b.textures.images[0].rgba[4 * j + k]);
            hi[k] = std::max<int>(hi[k], b.textures.images[0].rgba[4 * j + k]);
          }
        }
      const std::uint8_t* texel = &b.textures.images[0].rgba[4 * i];
      if (d <= g) {
        INFO("texel " << x << ", " << y << " at distance " << d);
        REQUIRE(cover[i] == TexelState::Gutter);
        ++gutter_texels;
        // Averages of averages of baked texels around: inside their range.
        for (int k = 0; k < 3; ++k) {
          CHECK(texel[k] >= lo[k]);
          CHECK(texel[k] <= hi[k]);
        }
        CHECK(texel[3] == 255);
      } else {
        REQUIRE(cover[i] == TexelState::Empty);
        ++empty_texels;
        CHECK((texel[0] == 128 && texel[1] == 128 && texel[2] == 128 && texel[3] == 255));
      }
    }
  CHECK(gutter_texels > 0);
  CHECK(empty_texels > 0);
}

TEST_CASE("bake_textures gives the same texels with one thread and with two", "[texture][bake]") {
  BakeOptions one;
  one.size = 128;
  one.threads = 1;
  BakeOptions two = one;
  two.threads = 2;
  std::vector<double> fractions;
  two.progress = [&](const std::string&, double f) { fractions.push_back(f); };
  const Baked a = remesh_and_bake(test::seam_disk(128), 2, one);
  const BakedTextures b = bake_textures(a.input, {a.chart}, two);
  REQUIRE(a.textures.images.size() == b.images.size());
  CHECK(a.textures.images[0].rgba == b.images[0].rgba);
  CHECK(a.textures.coverage == b.coverage);
  REQUIRE(!fractions.empty());
  CHECK(fractions.back() == 1.0);
  CHECK(std::is_sorted(fractions.begin(), fractions.end()));
}

TEST_CASE("bake options out of range and inputs without a texture are refused by name", "[texture][bake]") {
  auto code = [](const BakeOptions& o) {
    try {
      check_bake_options(o);
    } catch (const Error& e) {
      return e.code();
    }
    return ErrorCode::Io;  // "did not throw"
  };
  BakeOptions o;
  CHECK_NOTHROW(check_bake_options(o));
  for (int size : {8, 15, 8193}) {
    o = {};
    o.size = size;
    CHECK(code(o) == ErrorCode::InvalidArgument);
  }
  for (int gutter : {-1, 65}) {
    o = {};
    o.gutter = gutter;
    CHECK(code(o) == ErrorCode::InvalidArgument);
  }
  o = {};
  o.size = 16;
  o.gutter = 4;  // 4 + 2 texels on each side of 16: no room
  CHECK(code(o) == ErrorCode::InvalidArgument);
  o = {};
  o.threads = 0;
  CHECK(code(o) == ErrorCode::InvalidArgument);

  RawMesh plain = test::seam_disk(16);
  RemeshOptions ro;
  ro.refine.levels = 1;
  const RemeshResult r = remesh(require_disk(plain), ro);
  const BakeChart chart = bake_chart(*r.domain, r.remesh);
  auto bake_message = [&](const RawMesh& m) -> std::string {
    try {
      bake_textures(m, {chart});
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::InvalidArgument);
      return e.what();
    }
    return "did not throw";
  };
  RawMesh untextured = plain;
  untextured.materials[0].base_color = TextureRef{};
  CHECK_THAT(bake_message(untextured), Catch::Contains("no material of the input has a texture"));
  RawMesh no_material = plain;
  no_material.materials.clear();
  CHECK_THAT(bake_message(no_material), Catch::Contains("no material"));
  RawMesh second_set = plain;
  second_set.materials[0].base_color.texcoord = 1;
  CHECK_THAT(bake_message(second_set), Catch::Contains("TEXCOORD_1"));
  RawMesh no_image = plain;
  no_image.images.clear();
  CHECK_THAT(bake_message(no_image), Catch::Contains("image 0"));
}

namespace {

/// glTF's tangent frame of a triangle (the definition the tests hold the
/// baker to): tangent along +u, bitangent (green, +Y) up the image, i.e.
/// along -v, both orthonormalized against n; returns {t, b}.
std::array<Vec3, 2> gltf_frame(const std::array<Vec3, 3>& p, const std::array<Vec2, 3>& uv, const Vec3& n) {
  const Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const Vec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
  const double det = d1[0] * d2[1] - d2[0] * d1[1];
  const Vec3 dp_du = (e1 * d2[1] - e2 * d1[1]) / det, dp_dv = (e2 * d1[0] - e1 * d2[0]) / det;
  const Vec3 t = (dp_du - n * OpenMesh::dot(n, dp_du)).normalized();
  Vec3 b = OpenMesh::cross(n, t);
  if (OpenMesh::dot(b, dp_dv) > 0) b = -b;
  return {t, b};
}

double degrees_between(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(OpenMesh::dot(a.normalized(), b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

/// A flat disk (grid on [0, 2] x [0, 1.5], z = 0, corner normals +z) whose
/// UVs are three islands: x < 2/3 upright, 2/3 .. 4/3 turned by 90 degrees,
/// beyond mirrored; one constant normal map holds tangent-space normal n.
RawMesh flat_disk_with_normal_map(const Vec3& n) {
  RawMesh m;
  const TriangleMesh grid = test::grid_mesh(12, 9, 2.0, 1.5);
  m.points = grid.points;
  m.corner_texcoords.emplace_back();
  for (const Triangle& t : grid.triangles) {
    m.faces.push_back({t[0], t[1], t[2]});
    const double cx = (m.points[t[0]][0] + m.points[t[1]][0] + m.points[t[2]][0]) / 3;
    for (int v : t) {
      const double x = m.points[v][0], y = m.points[v][1];
      m.corner_texcoords[0].push_back(cx < 2.0 / 3   ? Vec2(0.1 + 0.2 * x, 0.5 - 0.2 * y)
                                      : cx < 4.0 / 3 ? Vec2(0.4 + 0.2 * y, 0.1 + 0.2 * x)
                                                     : Vec2(0.7 + 0.2 * x, 0.1 + 0.2 * y));
      m.corner_normals.push_back(Vec3(0, 0, 1));
    }
  }
  Image image;
  image.width = image.height = 8;
  image.name = "tilted_normal";
  for (int i = 0; i < 64; ++i)
    for (int k = 0; k < 4; ++k)
      image.rgba.push_back(k == 3 ? 255 : static_cast<std::uint8_t>(std::lround((n[k] + 1) * 0.5 * 255)));
  m.images.push_back(image);
  Material material;
  material.normal.image = 0;
  material.normal.scale = 0.8;
  m.materials.push_back(material);
  return m;
}

}  // namespace

TEST_CASE("a tangent-space normal map re-expressed in the new frame keeps every object-space normal",
          "[texture][bake][normal]") {
  const Vec3 n_ts = Vec3(0.35, -0.25, 0.9).normalized();
  // The object-space normal each island's UVs make of n_ts, by hand from the
  // glTF convention (green up the image, v down it): upright (t = +x, b =
  // +y), turned (u along +y, v along +x: t = +y, b = -x) and mirrored (t =
  // +x, b = -y).
  const Vec3 upright = n_ts, turned(-n_ts[1], n_ts[0], n_ts[2]), mirrored(n_ts[0], -n_ts[1], n_ts[2]);
  BakeOptions options;
  options.size = 256;
  const Baked b = remesh_and_bake(flat_disk_with_normal_map(n_ts), 3, options);
  const Material& out = b.textures.material;
  REQUIRE(out.normal.present());
  CHECK(!out.base_color.present());
  CHECK(out.normal.scale == 0.8);  // one material: carried, not baked in
  CHECK(out.normal.texcoord == 0);
  const Image& map = b.textures.images.at(out.normal.image);
  const std::vector<Vec2>& uv = b.textures.texcoords[0];
  const ScmHierarchy& h = b.remesh.remesh.hierarchy;

  double worst = 0;
  std::size_t checked[3] = {0, 0, 0};
  for (const Triangle& t : h.level_mesh(h.finest_level()).triangles) {
    const std::array<Vec3, 3> p{{h.positions[t[0]], h.positions[t[1]], h.positions[t[2]]}};
    const std::array<Vec2, 3> q{{uv[t[0]], uv[t[1]], uv[t[2]]}};
    const Vec3 n(0, 0, 1);
    const std::array<Vec3, 2> frame = gltf_frame(p, q, n);
    // The layout does not mirror: every new frame is right-handed.
    CHECK(OpenMesh::dot(OpenMesh::cross(frame[0], frame[1]), n) > 0.99);
    const double x = (p[0][0] + p[1][0] + p[2][0]) / 3;
    if (std::abs(x - 2.0 / 3) < 0.05 || std::abs(x - 4.0 / 3) < 0.05) continue;  // texels mix across the seam
    const int island = x < 2.0 / 3 ? 0 : x < 4.0 / 3 ? 1 : 2;
    const Vec4 c = sample_bilinear(map, (q[0] + q[1] + q[2]) / 3, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge);
    const Vec3 decoded(2 * c[0] - 1, 2 * c[1] - 1, 2 * c[2] - 1);
    const Vec3 object = decoded[0] * frame[0] + decoded[1] * frame[1] + decoded[2] * n;
    const double e = degrees_between(object, island == 0 ? upright : island == 1 ? turned : mirrored);
    worst = std::max(worst, e);
    ++checked[island];
  }
  INFO("worst angle " << worst << " degrees");
  CHECK(checked[0] > 100);
  CHECK(checked[1] > 100);
  CHECK(checked[2] > 100);
  CHECK(worst < 2.0);  // two 8-bit encodings: about half a degree each
}

TEST_CASE("occlusion, metallic-roughness and emissive are baked and their factors carried", "[texture][bake]") {
  RawMesh input = test::seam_disk(256);
  Material& m = input.materials[0];
  // One image in every slot: an occlusion-roughness-metallic texture packed
  // with the colour, the way exporters share one image between slots.
  m.metallic_roughness.image = m.occlusion.image = m.emissive.image = 0;
  m.occlusion.scale = 0.6;
  m.metallic_factor = 0.3;
  m.roughness_factor = 0.7;
  m.emissive_factor = {1.0, 0.8, 0.5};
  m.base_color_factor = {0.9, 0.9, 0.9, 1.0};
  BakeOptions options;
  options.size = 256;
  const Baked b = remesh_and_bake(input, 2, options);
  const Material& out = b.textures.material;
  for (const TextureRef* ref : {&out.base_color, &out.metallic_roughness, &out.occlusion, &out.emissive}) {
    REQUIRE(ref->present());
    CHECK(ref->texcoord == 0);
    CHECK(ref->wrap_s == TextureWrap::ClampToEdge);
    CHECK(ref->wrap_t == TextureWrap::ClampToEdge);
  }
  CHECK(!out.normal.present());
  CHECK(out.occlusion.scale == 0.6);
  CHECK(out.metallic_factor == 0.3);
  CHECK(out.roughness_factor == 0.7);
  CHECK(out.emissive_factor == std::array<double, 3>{{1.0, 0.8, 0.5}});
  CHECK(out.base_color_factor == std::array<double, 4>{{0.9, 0.9, 0.9, 1.0}});
  // Occlusion and metallic-roughness bake to the same texels: one image.
  CHECK(out.occlusion.image == out.metallic_roughness.image);
  CHECK(b.textures.images.size() == 3);
  const ScmHierarchy& h = b.remesh.remesh.hierarchy;
  const std::vector<Vec2>& uv = b.textures.texcoords[0];
  double worst = 0;
  for (std::size_t v = 0; v < uv.size(); ++v) {
    const Vec4 want = test::seam_disk_colour(h.positions[v]);
    for (const TextureRef* ref : {&out.base_color, &out.metallic_roughness, &out.emissive}) {
      const Vec4 got = sample_bilinear(b.textures.images[ref->image], uv[v], ref->wrap_s, ref->wrap_t);
      worst = std::max(worst, colour_error(got, want));
    }
  }
  CHECK(worst < 2.0);
}

TEST_CASE("materials that differ in their factors have them multiplied into the baked texels", "[texture][bake]") {
  RawMesh input = test::seam_disk(256);
  Material tinted = input.materials[0];
  tinted.name = "tinted";
  tinted.base_color_factor = {0.5, 0.8, 1.0, 1.0};
  input.materials.push_back(tinted);
  // The right island's faces use the tinted material.
  for (const std::vector<int>& face : input.faces) {
    const double cx = (input.points[face[0]][0] + input.points[face[1]][0] + input.points[face[2]][0]) / 3;
    input.face_materials.push_back(cx > test::kSeamX ? 1 : 0);
  }
  BakeOptions options;
  options.size = 256;
  const Baked b = remesh_and_bake(input, 2, options);
  CHECK(b.textures.material.base_color_factor == std::array<double, 4>{{1.0, 1.0, 1.0, 1.0}});
  const ScmHierarchy& h = b.remesh.remesh.hierarchy;
  const std::vector<Vec2>& uv = b.textures.texcoords[0];
  double worst = 0, tint_seen = 0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  for (const Triangle& t : h.level_mesh(h.finest_level()).triangles) {
    const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
    const double w[3] = {1 - r1, r1 * (1 - r2), r1 * r2};
    const InsidePoint q = inside_point(b, t, w);
    const Vec3 p = b.remesh.domain->lift(q.location);
    if (std::abs(p[0] - test::kSeamX) < 0.05) continue;  // the colour jumps at the seam
    const Vec4 want = input_base_color(b.input, q.location.triangle, q.location.bary);
    worst = std::max(worst, colour_error(baked_colour(b.textures, q.uv), want));
    if (p[0] > test::kSeamX) tint_seen = std::max(tint_seen, colour_error(want, test::seam_disk_colour(p)));
  }
  CHECK(tint_seen > 20);  // the tint is really there
  CHECK(worst < 2.0);
}

TEST_CASE("several charts are packed apart, with texels in proportion to their 3D area", "[texture][bake]") {
  // Two copies of the seam disk in one input, the second at half the size,
  // each remeshed on its own: two charts whose faces are the input's 0..F-1
  // and F..2F-1.
  const RawMesh one = test::seam_disk(256);
  RawMesh input = one;
  const int n_points = static_cast<int>(one.points.size()), n_faces = static_cast<int>(one.faces.size());
  RawMesh half = one;
  for (Vec3& p : half.points) p = 0.5 * p + Vec3(3, 0, 0);
  for (const Vec3& p : half.points) input.points.push_back(p);
  for (std::vector<int> f : half.faces) {
    for (int& v : f) v += n_points;
    input.faces.push_back(f);
  }
  for (const Vec2& uv : half.corner_texcoords[0]) input.corner_texcoords[0].push_back(uv);
  RemeshOptions o;
  o.refine.levels = 3;
  const RemeshResult ra = remesh(require_disk(one), o), rb = remesh(require_disk(half), o);
  std::vector<BakeChart> charts{bake_chart(*ra.domain, ra.remesh), bake_chart(*rb.domain, rb.remesh)};
  for (int t = 0; t < n_faces; ++t) {
    charts[0].input_faces.push_back(t);
    charts[1].input_faces.push_back(n_faces + t);
  }
  BakeOptions options;
  options.size = 512;
  const BakedTextures baked = bake_textures(input, charts, options);
  REQUIRE(baked.texcoords.size() == 2);

  const RemeshResult* results[2] = {&ra, &rb};
  double density[2];
  Vec2 lo[2], hi[2];
  for (int c = 0; c < 2; ++c) {
    const ScmHierarchy& h = results[c]->remesh.hierarchy;
    const TriangleMesh finest = h.level_mesh(h.finest_level());
    const std::vector<Vec2>& uv = baked.texcoords[c];
    double atlas_area = 0, surface_area = 0;
    for (const Triangle& t : finest.triangles) {
      atlas_area += 0.5 * std::abs((uv[t[1]][0] - uv[t[0]][0]) * (uv[t[2]][1] - uv[t[0]][1]) -
                                   (uv[t[1]][1] - uv[t[0]][1]) * (uv[t[2]][0] - uv[t[0]][0]));
      surface_area +=
          0.5 * OpenMesh::cross(h.positions[t[1]] - h.positions[t[0]], h.positions[t[2]] - h.positions[t[0]]).norm();
    }
    density[c] = atlas_area / surface_area;
    lo[c] = hi[c] = uv[0];
    for (const Vec2& p : uv) {
      lo[c].minimize(p);
      hi[c].maximize(p);
    }
    const BakeFidelity f = measure_bake_fidelity(input, charts[c], finest.triangles, h.positions, uv, baked);
    INFO("chart " << c << ": mean " << f.mean << ", p99 " << f.p99);
    CHECK(f.mean < 0.5);
    CHECK(f.p99 < 1.5);
  }
  CHECK(density[1] == Approx(density[0]).epsilon(0.02));
  // The boxes are at least two gutters apart (in texels), so no texel or
  // gutter of one chart reaches the other.
  const double gap_x = std::max(lo[1][0] - hi[0][0], lo[0][0] - hi[1][0]) * options.size;
  const double gap_y = std::max(lo[1][1] - hi[0][1], lo[0][1] - hi[1][1]) * options.size;
  CHECK(std::max(gap_x, gap_y) >= 2.0 * options.gutter);
}

TEST_CASE("Duck_front.glb baked at the default size keeps its colour: mean < 2 and p99 < 12 in 8-bit units",
          "[texture][bake][corpus]") {
  const auto path = test::shared_corpus_file("gltf/Duck_front.glb");
  SKIP_WITHOUT_SHARED_CORPUS(path, "gltf/Duck_front.glb");
  const RawMesh input = read_gltf(*path);
  REQUIRE(input.materials.size() == 1);
  REQUIRE(input.materials[0].base_color.present());
  TopologyReport report;
  const TriangleMesh disk = require_disk(input, {}, &report);
  for (bool adaptive : {false, true}) {
    INFO((adaptive ? "adaptive, 0.1% of the diagonal" : "uniform, level 4"));
    RemeshOptions o;
    o.refine.levels = 4;
    o.refine.adaptive = adaptive;
    o.refine.max_error = 0.001 * report.bbox_diagonal;
    const RemeshResult r = remesh(disk, o);
    const BakeChart chart = bake_chart(*r.domain, r.remesh);
    const BakedTextures baked = bake_textures(input, {chart});
    REQUIRE(baked.images.size() == 1);
    CHECK(baked.images[0].width == BakeOptions{}.size);
    // One material: its factors are carried (the duck is not metallic).
    CHECK(baked.material.metallic_factor == input.materials[0].metallic_factor);
    CHECK(baked.material.base_color_factor == input.materials[0].base_color_factor);
    const ScmHierarchy& h = r.remesh.hierarchy;
    const TriangleMesh finest = h.level_mesh(h.finest_level());
    const BakeFidelity f =
        measure_bake_fidelity(input, chart, finest.triangles, h.positions, baked.texcoords[0], baked);
    INFO("fidelity over " << f.points << " points: mean " << f.mean << ", p99 " << f.p99 << ", max " << f.max);
    CHECK(f.points == h.positions.size() + 100000);
    CHECK(f.mean < 2.0);
    CHECK(f.p99 < 12.0);
  }
}

TEST_CASE("a varying normal map on the curved seam disk decodes to the same object-space normals after the bake",
          "[texture][bake][normal]") {
  // The seam disk with corner normals of its bump and a normal map whose
  // tangent-space normal varies smoothly over the texture (both islands).
  RawMesh input = test::seam_disk(256);
  for (const std::vector<int>& face : input.faces)
    for (int v : face) {
      const double x = input.points[v][0], y = input.points[v][1];
      input.corner_normals.push_back(
          Vec3(-0.3 * std::cos(3 * x) * std::cos(2 * y), 0.2 * std::sin(3 * x) * std::sin(2 * y), 1.0).normalized());
    }
  Image map;
  map.width = map.height = 256;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const Vec3 n = Vec3(0.4 * std::sin(0.05 * x), 0.3 * std::cos(0.04 * y), 1.0).normalized();
      for (int k = 0; k < 3; ++k) map.rgba.push_back(static_cast<std::uint8_t>(std::lround((n[k] + 1) * 0.5 * 255)));
      map.rgba.push_back(255);
    }
  input.images.push_back(map);
  input.materials[0].normal.image = 1;
  BakeOptions options;
  options.size = 512;
  const Baked b = remesh_and_bake(input, 3, options);
  const Material& out = b.textures.material;
  REQUIRE(out.normal.present());
  const std::vector<Vec2>& uv = b.textures.texcoords[0];
  const ScmHierarchy& h = b.remesh.remesh.hierarchy;

  auto decode = [](const Vec4& c) { return Vec3(2 * c[0] - 1, 2 * c[1] - 1, 2 * c[2] - 1).normalized(); };
  double worst = 0, sum = 0;
  std::size_t n = 0;
  for (const Triangle& t : h.level_mesh(h.finest_level()).triangles) {
    const double w[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    const InsidePoint q = inside_point(b, t, w);
    const int f = q.location.triangle;
    const Vec3 p = b.remesh.domain->lift(q.location);
    if (std::abs(p[0] - test::kSeamX) < 0.03) continue;  // the input's islands do not meet in the normal map
    // The input's object-space normal there: its map in its own frame.
    std::array<Vec3, 3> in_p;
    std::array<Vec2, 3> in_uv;
    Vec3 shading(0, 0, 0);
    for (int k = 0; k < 3; ++k) {
      in_p[k] = input.points[input.faces[f][k]];
      in_uv[k] = input.corner_texcoords[0][3 * f + k];
      shading += q.location.bary[k] * input.corner_normals[3 * f + k];
    }
    shading.normalize();
    Vec2 in_at = q.location.bary[0] * in_uv[0] + q.location.bary[1] * in_uv[1] + q.location.bary[2] * in_uv[2];
    const std::array<Vec3, 2> in_frame = gltf_frame(in_p, in_uv, shading);
    const Vec3 ts_in = decode(sample_bilinear(map, in_at, TextureWrap::Repeat, TextureWrap::Repeat));
    const Vec3 want = ts_in[0] * in_frame[0] + ts_in[1] * in_frame[1] + ts_in[2] * shading;
    // The baked map decoded as a renderer would: in the frame of the remesh
    // triangle's positions and new coordinates.
    const std::array<Vec3, 3> re_p{{h.positions[t[0]], h.positions[t[1]], h.positions[t[2]]}};
    const std::array<Vec2, 3> re_uv{{uv[t[0]], uv[t[1]], uv[t[2]]}};
    const std::array<Vec3, 2> re_frame = gltf_frame(re_p, re_uv, shading);
    const Vec3 ts_out = decode(
        sample_bilinear(b.textures.images[out.normal.image], q.uv, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge));
    const Vec3 got = ts_out[0] * re_frame[0] + ts_out[1] * re_frame[1] + ts_out[2] * shading;
    const double e = degrees_between(got, want);
    worst = std::max(worst, e);
    sum += e;
    ++n;
  }
  INFO("mean " << sum / n << " degrees, worst " << worst);
  REQUIRE(n > 400);
  CHECK(sum / n < 1.0);
  CHECK(worst < 3.0);
}
