// lift_attributes: a hand-checked triangle, then real remesh() runs. An
// attribute that is a linear function of the input positions must come out
// as the same function of every remesh vertex's position, a plane's constant
// normal must stay that normal, and camel_b's texture coordinates must stay
// inside the input's texture bounding box.
#include "scm/lift/attributes.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace scm;

namespace {

/// The linear map the tests use as texture coordinates: uv = A p + b, with
/// all three coordinates of p involved.
Vec2 linear_uv(const Vec3& p) {
  return Vec2(0.75 * p[0] - 0.5 * p[1] + 2.0 * p[2] + 0.125, 0.25 * p[0] + 1.5 * p[1] - p[2] - 3.0);
}

/// A curved disk: a grid lifted onto a smooth bump (so the remesh's
/// vertices are on curved input, not a plane).
TriangleMesh bump(int n) {
  TriangleMesh m = test::grid_mesh(n, n);
  for (Vec3& p : m.points) p[2] = 0.3 * std::sin(2.0 * p[0]) * std::cos(1.5 * p[1]);
  return m;
}

ErrorCode lift_error(const VertexAttributes& a, const TriangleMesh& m, const std::vector<Location>& l) {
  try {
    lift_attributes(a, m, l);
  } catch (const Error& e) {
    return e.code();
  }
  FAIL("lift_attributes did not throw");
  return ErrorCode::Io;
}

}  // namespace

TEST_CASE("lift_attributes interpolates a triangle's corner values barycentrically", "[lift][attributes]") {
  TriangleMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  VertexAttributes in;
  in.texcoords = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 2)};
  in.normals = {Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0, 1)};
  Location l;
  l.triangle = 0;
  l.bary = {0.25, 0.25, 0.5};
  const VertexAttributes out = lift_attributes(in, m, {l, l});
  REQUIRE(out.texcoords.size() == 2);
  REQUIRE(out.normals.size() == 2);
  CHECK(out.texcoords[0] == Vec2(0.25, 1.0));
  CHECK(out.normals[0] == Vec3(0, 0, 1));

  // Corner normals that cancel out: the interpolation has no direction, the
  // triangle's geometric normal (counter-clockwise: +z) is used.
  in.normals = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0)};
  l.bary = {0.5, 0.5, 0.0};
  CHECK(lift_attributes(in, m, {l}).normals[0] == Vec3(0, 0, 1));
  // Not normalized on input: the direction counts, not the length.
  in.normals = {Vec3(0, 0, 5), Vec3(0, 3, 0), Vec3(0, 0, 1)};
  const Vec3 n = lift_attributes(in, m, {l}).normals[0];
  CHECK(n.norm() == Approx(1.0));
  CHECK(n[1] / n[2] == Approx(3.0 / 5.0));

  // Only the attributes the input has come out.
  in.normals.clear();
  CHECK(lift_attributes(in, m, {l}).normals.empty());
  CHECK(lift_attributes(VertexAttributes{}, m, {l}).empty());
}

TEST_CASE("lift_attributes refuses misaligned attributes and invalid locations", "[lift][attributes]") {
  const TriangleMesh m = test::grid_mesh(1, 1);
  VertexAttributes in;
  in.texcoords.assign(m.points.size(), Vec2(0, 0));
  Location good;
  good.triangle = 1;
  CHECK_NOTHROW(lift_attributes(in, m, {good}));

  VertexAttributes short_uv = in;
  short_uv.texcoords.pop_back();
  CHECK(lift_error(short_uv, m, {good}) == ErrorCode::InvalidArgument);
  VertexAttributes long_normals = in;
  long_normals.normals.assign(m.points.size() + 1, Vec3(0, 0, 1));
  CHECK(lift_error(long_normals, m, {good}) == ErrorCode::InvalidArgument);

  Location none;  // triangle -1
  CHECK(lift_error(in, m, {good, none}) == ErrorCode::InvalidArgument);
  Location beyond;
  beyond.triangle = 2;
  CHECK(lift_error(in, m, {beyond}) == ErrorCode::InvalidArgument);
  Location nan = good;
  nan.bary[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK(lift_error(in, m, {nan}) == ErrorCode::InvalidArgument);
  try {
    lift_attributes(in, m, {good, good, beyond});
    FAIL("no error for a location outside the input");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("remesh vertex 2 lies in input triangle 2, but the input has 2") !=
          std::string::npos);
  }
}

TEST_CASE("a linear function of the input positions is lifted to the same function of the remesh's",
          "[lift][attributes]") {
  const TriangleMesh input = bump(8);
  VertexAttributes in;
  for (const Vec3& p : input.points) in.texcoords.push_back(linear_uv(p));
  for (bool adaptive : {false, true}) {
    INFO((adaptive ? "adaptive" : "uniform level 3"));
    RemeshOptions o;
    o.refine.levels = 3;
    o.refine.adaptive = adaptive;
    o.refine.max_error = 1e-3;
    o.refine.max_level = 4;
    o.refine.error_samples = 2000;
    const RemeshResult r = remesh(input, o);
    const std::vector<Location>& locations = r.remesh.locations;
    const VertexAttributes out = lift_attributes(in, input, locations);
    REQUIRE(out.texcoords.size() == r.remesh.hierarchy.positions.size());
    REQUIRE(out.texcoords.size() == locations.size());
    CHECK(out.normals.empty());
    for (std::size_t v = 0; v < locations.size(); ++v) {
      INFO("remesh vertex " << v);
      // The vertex's surface point, and its stored position (the same point).
      const Vec3 p = r.domain->lift(locations[v]);
      CHECK((p - r.remesh.hierarchy.positions[v]).norm() < 1e-12);
      const Vec2 expected = linear_uv(p);
      CHECK(out.texcoords[v][0] == Approx(expected[0]).margin(1e-12));
      CHECK(out.texcoords[v][1] == Approx(expected[1]).margin(1e-12));
    }
  }
}

TEST_CASE("a plane's constant normal stays that normal on the remesh", "[lift][attributes]") {
  // The unit square grid tilted into the plane with normal (0.6, 0, 0.8).
  TriangleMesh input = test::grid_mesh(6, 6);
  for (Vec3& p : input.points) p = Vec3(0.8 * p[0], p[1], -0.6 * p[0]);
  const Vec3 normal(0.6, 0.0, 0.8);
  VertexAttributes in;
  in.normals.assign(input.points.size(), normal);
  RemeshOptions o;
  o.refine.levels = 3;
  const RemeshResult r = remesh(input, o);
  const VertexAttributes out = lift_attributes(in, input, r.remesh.locations);
  REQUIRE(out.normals.size() == r.remesh.hierarchy.positions.size());
  CHECK(out.texcoords.empty());
  double worst = 0.0;
  for (const Vec3& n : out.normals) worst = std::max(worst, (n - normal).norm());
  CHECK(worst < 1e-15);

  // Level meshes take the attributes of their first vertices, ready to write.
  const int coarse = 1;
  const TriangleMesh level = r.remesh.hierarchy.level_mesh(coarse);
  const VertexAttributes level_attributes = first_vertices(out, level.points.size());
  CHECK(level_attributes.normals.size() == level.points.size());
  CHECK(std::equal(level_attributes.normals.begin(), level_attributes.normals.end(), out.normals.begin()));
  CHECK_THROWS_AS(first_vertices(out, out.normals.size() + 1), Error);
}

TEST_CASE("camel_b's texture coordinates, lifted onto a uniform level-3 remesh, stay in their bounding box",
          "[lift][attributes][corpus]") {
  const std::string relative = "disk/camel_b.obj";
  const auto path = test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  const RawMesh raw = read_raw_mesh(*path);
  const TriangleMesh input = require_disk(raw);
  const VertexAttributes in = disk_attributes(raw);
  REQUIRE(in.texcoords.size() == input.points.size());

  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec2& t : in.texcoords)
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], t[k]);
      hi[k] = std::max(hi[k], t[k]);
    }

  RemeshOptions o;
  o.refine.levels = 3;
  const RemeshResult r = remesh(input, o);
  const VertexAttributes out = lift_attributes(in, input, r.remesh.locations);
  REQUIRE(out.texcoords.size() == r.remesh.hierarchy.positions.size());
  std::size_t outside = 0;
  for (const Vec2& t : out.texcoords)
    for (int k = 0; k < 2; ++k)
      if (!(t[k] >= lo[k] && t[k] <= hi[k])) ++outside;
  CHECK(outside == 0);
  // The remesh covers the whole surface, so its texture coordinates span
  // most of the input's range (not a collapsed or shifted copy).
  Vec2 out_lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), out_hi = -out_lo;
  for (const Vec2& t : out.texcoords)
    for (int k = 0; k < 2; ++k) {
      out_lo[k] = std::min(out_lo[k], t[k]);
      out_hi[k] = std::max(out_hi[k], t[k]);
    }
  for (int k = 0; k < 2; ++k) CHECK(out_hi[k] - out_lo[k] > 0.9 * (hi[k] - lo[k]));
}
