// remesh_to_scm with glTF input: which texture transfer each input gets,
// what is refused before any work, and the colours interpolated onto the
// remesh (corpus/textured_cap.glb, whose COLOR_0 is a known linear function
// of its mesh coordinates, corpus/README.md).
#include "scm/io/gltf_read.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh_to_scm.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace scm;

namespace {

RemeshToScmStage stage_of(const RawMesh& raw, const RemeshToScmOptions& o) {
  try {
    remesh_disk(raw, o);
  } catch (const RemeshToScmError& e) {
    CHECK(e.code() == ErrorCode::InvalidArgument);
    return e.stage();
  }
  FAIL("not refused");
  return RemeshToScmStage::Options;
}

// The cap's node: world = t + R p, R the rotation of unit quaternion (x, y, z, w).
Vec3 mesh_coordinates(const Vec3& world) {
  const double x = 1.0 / 6, y = 1.0 / 3, z = 1.0 / 3, w = std::cos(M_PI / 6);
  const Vec3 d = world - Vec3(0.5, -0.25, 2.0);
  // R^T d (the inverse rotation), rows of R as columns.
  const Vec3 c0(1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w));
  const Vec3 c1(2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w));
  const Vec3 c2(2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y));
  return Vec3(OpenMesh::dot(c0, d), OpenMesh::dot(c1, d), OpenMesh::dot(c2, d));
}

}  // namespace

TEST_CASE("remesh_to_scm bakes a textured glTF, interpolates its colours and refuses what cannot work",
          "[format][texture]") {
  const RawMesh cap = read_gltf(test::project_corpus_file("textured_cap.glb"));
  RemeshToScmOptions o;
  o.remesh.refine.levels = 3;
  o.bake.size = 128;

  // Auto: a textured material over coordinates with a seam is baked.
  const RemeshToScmResult r = remesh_disk(cap, o);
  CHECK(r.texture == TextureTransfer::Bake);
  REQUIRE(r.material.has_value());
  CHECK(r.material->base_color.present());
  CHECK(r.material->roughness_factor == Approx(0.8));  // the factors are carried
  REQUIRE(r.images.size() == 1);
  CHECK(r.images[0].width == 128);
  const std::size_t n = r.remesh.remesh.hierarchy.positions.size();
  REQUIRE(r.attributes.texcoords.size() == n);
  REQUIRE(r.attributes.normals.size() == n);
  REQUIRE(r.attributes.colors.size() == n);
  // COLOR_0 is linear in the mesh coordinates and every remesh vertex lies on
  // an input triangle: the interpolated colour is exact up to 8-bit storage.
  double worst = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 p = mesh_coordinates(r.remesh.remesh.hierarchy.positions[v]);
    const Vec4 expected(0.5 + 0.5 * p[0] / 0.8, 0.5 + 0.5 * p[1] / 0.8, p[2] / 0.8, 1.0);
    for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(r.attributes.colors[v][c] - expected[c]));
  }
  CHECK(worst < 0.6 / 255);
  // The sphere's normals, interpolated and normalized: unit length.
  for (const Vec3& nrm : r.attributes.normals) CHECK(nrm.norm() == Approx(1.0).epsilon(1e-9));

  // Interpolating across the seam is refused before the remesh, as is
  // baking an input without a texture.
  RemeshToScmOptions interpolate = o;
  interpolate.texture = TextureTransfer::Interpolate;
  CHECK(stage_of(cap, interpolate) == RemeshToScmStage::Attributes);
  const RawMesh obj = read_raw_mesh(test::project_corpus_file("heightfield_corners.obj"));
  RemeshToScmOptions bake = o;
  bake.texture = TextureTransfer::Bake;
  CHECK(stage_of(obj, bake) == RemeshToScmStage::Attributes);

  // None: no coordinates, no material, and a note says so; colours stay.
  RemeshToScmOptions none = o;
  none.texture = TextureTransfer::None;
  const RemeshToScmResult plain = remesh_disk(cap, none);
  CHECK(plain.attributes.texcoords.empty());
  CHECK(plain.attributes.colors.size() == n);
  CHECK_FALSE(plain.material.has_value());
  REQUIRE(plain.notes.size() == 1);
  CHECK_THAT(plain.notes[0], Catch::Contains("as asked"));

  // The same hierarchy either way: textures never change the remesh.
  CHECK(plain.remesh.remesh.hierarchy.positions == r.remesh.remesh.hierarchy.positions);

  // The file holds the material and the colours.
  const RemeshToScmResult file = remesh_to_scm(cap, o);
  ScmDecoder d;
  REQUIRE(d.feed(file.bytes) == ScmDecoder::Status::Complete);
  CHECK(d.header().has_colors());
  CHECK(d.material().has_value());
}
