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
