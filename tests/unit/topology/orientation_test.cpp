// fix_orientation: flipped faces turned to agree with their neighbours, the
// majority orientation kept, attributes turned with their faces, and a
// Moebius strip refused.
#include "scm/topology/orientation.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace scm;

namespace {


void turn(RawMesh& raw, std::size_t f) { std::swap(raw.faces[f][1], raw.faces[f][2]); }

}  // namespace

TEST_CASE("fix_orientation turns the flipped faces back and keeps the orientation most faces have", "[topology]") {
  const RawMesh good = scm::test::raw_of(test::grid_mesh(6, 5));
  RawMesh raw = good;
  turn(raw, 3);
  turn(raw, 17);
  REQUIRE(analyze_mesh(raw).n_misoriented_edges > 0);
  CHECK(fix_orientation(raw) == 2);
  CHECK(analyze_mesh(raw).n_misoriented_edges == 0);
  CHECK(raw.faces == good.faces);
  CHECK(fix_orientation(raw) == 0);  // consistent already

  // All but two faces turned: the two are the minority and turn instead.
  RawMesh mostly = good;
  for (std::size_t f = 0; f < mostly.faces.size(); ++f)
    if (f != 3 && f != 17) turn(mostly, f);
  CHECK(fix_orientation(mostly) == 2);
  CHECK(analyze_mesh(mostly).n_misoriented_edges == 0);
  CHECK(mostly.faces[0] != good.faces[0]);  // the surface as most faces had it: reversed

  // Per-corner attributes go with their corners.
  RawMesh attributed = good;
  turn(attributed, 5);
  attributed.corner_texcoords.resize(1);
  for (const std::vector<int>& f : attributed.faces)
    for (int v : f) attributed.corner_texcoords[0].push_back(Vec2(v, 0.5 * v));
  REQUIRE(fix_orientation(attributed) == 1);
  for (std::size_t f = 0; f < attributed.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) CHECK(attributed.corner_texcoords[0][3 * f + k][0] == attributed.faces[f][k]);
}

TEST_CASE("fix_orientation refuses a surface that cannot be oriented", "[topology]") {
  // A Moebius strip: a band of 8 quads whose ends are glued with a half twist.
  RawMesh strip;
  const int n = 8;
  for (int i = 0; i < n; ++i)
    for (int side : {0, 1}) {
      const double a = 2 * M_PI * i / n, w = side ? 0.3 : -0.3;
      strip.points.push_back(
          Vec3((1 + w * std::cos(a / 2)) * std::cos(a), (1 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)));
    }
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    // The last quad joins the first column with its sides swapped.
    const int b0 = i + 1 < n ? 2 * (i + 1) : 1, b1 = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    strip.faces.push_back({a0, b0, b1});
    strip.faces.push_back({a0, b1, a1});
  }
  CHECK_THROWS_AS(fix_orientation(strip), Error);
  try {
    fix_orientation(strip);
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::InvalidTopology);
    CHECK_THAT(e.what(), Catch::Contains("not orientable"));
  }
}

TEST_CASE("fix_orientation turns lionstatue's two flipped faces", "[topology][corpus]") {
  const auto path = test::shared_corpus_file("other/lionstatue.obj");
  SKIP_WITHOUT_SHARED_CORPUS(path, "other/lionstatue.obj");
  RawMesh raw = read_raw_mesh(*path);
  REQUIRE(analyze_mesh(raw).n_misoriented_edges == 4);
  const std::vector<int> f63303 = raw.faces[63303];
  CHECK(fix_orientation(raw) == 2);
  CHECK(raw.faces[63303] != f63303);
  const TopologyReport r = analyze_mesh(raw);
  CHECK(r.n_misoriented_edges == 0);
  CHECK(r.genus == 3);
}
