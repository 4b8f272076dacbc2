// segment_into_disks: every chart a disk (checked by require_disk on the
// extracted chart, not by the segmenter's own test), the charts a partition,
// the curves a cover of the chart boundaries, creases followed, disks kept.
#include "scm/chart/charts.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/param/mips.h"
#include "scm/param/parametrize.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

using scm::ChartOptions;
using scm::Charts;
using scm::ErrorCode;
using scm::TriangleMesh;
using scm::Vec3;

namespace {


/// The faces of a file as triangles, vertices no face uses dropped.
TriangleMesh read_referenced(const std::string& path) {
  scm::VertexAttributes unused;
  return scm::triangles_with_attributes(scm::read_raw_mesh(path), unused);
}

/// The unit cube, n x n quads per side, vertices shared, outward oriented.
TriangleMesh cube_mesh(int n) {
  TriangleMesh m;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](const std::array<int, 3>& key) {
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    m.points.push_back(Vec3(key[0], key[1], key[2]) / n);
    return index[key] = static_cast<int>(m.points.size()) - 1;
  };
  // origin, u, v with u x v outward.
  const int sides[6][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},
                              {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},
                              {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (const auto& s : sides) {
    auto at = [&](int i, int j) {
      std::array<int, 3> key;
      for (int c = 0; c < 3; ++c) key[c] = s[0][c] * n + i * s[1][c] + j * s[2][c];
      return vertex(key);
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return m;
}


using Edge = std::pair<int, int>;
Edge undirected(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

/// Everything segment_into_disks promises, checked from scratch.
void check_charts(const TriangleMesh& mesh, const Charts& charts) {
  REQUIRE(charts.chart_of_face.size() == mesh.triangles.size());
  REQUIRE(static_cast<int>(charts.charts.size()) == charts.count);
  CHECK(charts.disk_repairs == 0);  // every chart a disk as grown, the guard never needed
  // A partition: each face in exactly the chart chart_of_face names.
  std::vector<int> seen(mesh.triangles.size(), 0);
  for (int c = 0; c < charts.count; ++c)
    for (int f : charts.charts[c].faces) {
      CHECK(charts.chart_of_face[f] == c);
      ++seen[f];
    }
  CHECK(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));

  // Every chart a disk, as the remesher's own validation sees it.
  for (int c = 0; c < charts.count; ++c) {
    INFO("chart " << c << " of " << charts.count);
    const scm::ChartMesh cm = scm::extract_chart(mesh, charts, c);
    CHECK(cm.input_faces == charts.charts[c].faces);
    scm::TopologyReport report;
    CHECK_NOTHROW(scm::require_disk(scm::test::raw_of(cm.mesh), {}, &report));
    CHECK(report.errors.empty());
    CHECK(scm::is_disk_submesh(mesh, charts.charts[c].faces));
    CHECK(charts.charts[c].boundary.size() >= 3);
    // The map the check judged, which the atlas takes as the chart's map:
    // one position per chart vertex, and an embedding (counted again here).
    const scm::Parametrization& map = charts.charts[c].map;
    CHECK(map.uv.empty() == (charts.charts[c].mips_energy == 0.0));
    if (!map.uv.empty()) {
      REQUIRE(map.uv.size() == cm.mesh.points.size());
      CHECK(scm::count_flipped_triangles(cm.mesh, map.uv) == 0);
      CHECK(scm::count_boundary_crossings(cm.mesh, map.uv) == 0);
    }
  }

  // Chart boundary edges: mesh boundary, or faces of different charts.
  std::map<std::pair<int, int>, int> directed;  // halfedge -> face
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) directed[{mesh.triangles[f][k], mesh.triangles[f][(k + 1) % 3]}] = static_cast<int>(f);
  std::set<Edge> boundary_edges;
  for (const auto& [h, f] : directed) {
    auto twin = directed.find({h.second, h.first});
    if (twin == directed.end() || charts.chart_of_face[twin->second] != charts.chart_of_face[f])
      boundary_edges.insert(undirected(h.first, h.second));
  }
  // The curves cover them exactly once, end at corners, and name their sides.
  const std::set<int> corners(charts.corners.begin(), charts.corners.end());
  std::map<Edge, int> covered;
  for (const scm::ChartCurve& curve : charts.curves) {
    REQUIRE(curve.vertices.size() >= 2);
    CHECK(corners.count(curve.vertices.front()) == 1);
    CHECK(corners.count(curve.vertices.back()) == 1);
    CHECK(curve.left_chart != curve.right_chart);
    for (std::size_t i = 0; i + 1 < curve.vertices.size(); ++i) {
      const int a = curve.vertices[i], b = curve.vertices[i + 1];
      ++covered[undirected(a, b)];
      auto left = directed.find({a, b});
      REQUIRE(left != directed.end());
      CHECK(charts.chart_of_face[left->second] == curve.left_chart);
      auto right = directed.find({b, a});
      CHECK((right == directed.end() ? -1 : charts.chart_of_face[right->second]) == curve.right_chart);
      // No corner inside a curve.
      if (i > 0) CHECK(corners.count(a) == 0);
    }
  }
  CHECK(covered.size() == boundary_edges.size());
  for (const Edge& e : boundary_edges) CHECK(covered[e] == 1);
}

}  // namespace

TEST_CASE("charts: a cube gives few charts, each on one side (its boundaries follow the cube's edges)", "[chart]") {
  const TriangleMesh cube = cube_mesh(8);
  const Charts charts = scm::segment_into_disks(cube);
  check_charts(cube, charts);
  // One chart per side, the cube's 8 corners and 12 edges as corners and curves.
  CHECK(charts.count == 6);
  CHECK(charts.corners.size() == 8);
  CHECK(charts.curves.size() == 12);
  for (const scm::Chart& chart : charts.charts) {
    const scm::Triangle& t0 = cube.triangles[chart.faces.front()];
    const Vec3 n0 = OpenMesh::cross(cube.points[t0[1]] - cube.points[t0[0]], cube.points[t0[2]] - cube.points[t0[0]]);
    for (int f : chart.faces) {
      const scm::Triangle& t = cube.triangles[f];
      const Vec3 n = OpenMesh::cross(cube.points[t[1]] - cube.points[t[0]], cube.points[t[2]] - cube.points[t[0]]);
      CHECK(OpenMesh::dot(n, n0) > 0.99 * n.norm() * n0.norm());
    }
  }
}

TEST_CASE("charts: a torus (genus 1) is cut into disks", "[chart]") {
  const TriangleMesh torus = scm::test::torus_mesh(40, 16);
  const Charts charts = scm::segment_into_disks(torus);
  check_charts(torus, charts);
  CHECK(charts.count >= 2);
  CHECK(charts.count <= 16);
}

TEST_CASE("charts: a disk stays one chart", "[chart]") {
  TriangleMesh bump = scm::test::grid_mesh(20, 14, 2.0, 1.4);
  for (Vec3& p : bump.points) p[2] = 0.3 * std::sin(M_PI * p[0] / 2) * std::sin(M_PI * p[1] / 1.4);
  const Charts charts = scm::segment_into_disks(bump);
  check_charts(bump, charts);
  REQUIRE(charts.count == 1);
  CHECK(charts.charts[0].mips_energy >= 2.0);
  CHECK(charts.charts[0].mips_energy < 2.2);
  CHECK(charts.curves.size() == 4);   // the outline, from corner to corner
  CHECK(charts.corners.size() == 4);  // the grid's four right angles
}

TEST_CASE("charts: non-manifold or misoriented input is refused, naming the element", "[chart]") {
  auto message_of = [](const TriangleMesh& m) {
    try {
      scm::segment_into_disks(m);
    } catch (const scm::Error& e) {
      CHECK(e.code() == ErrorCode::InvalidTopology);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TriangleMesh fin;  // three triangles on the edge 0-1
  fin.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  CHECK_THAT(message_of(fin), Catch::Contains("non-manifold edge between vertices 0 and 1"));
  TriangleMesh bowtie;  // two triangles touching at vertex 0
  bowtie.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  bowtie.triangles = {{0, 1, 2}, {0, 3, 4}};
  CHECK_THAT(message_of(bowtie), Catch::Contains("non-manifold vertex 0"));
  TriangleMesh flipped;  // the edge 0-1 used twice in the same direction
  flipped.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
  flipped.triangles = {{0, 1, 2}, {0, 1, 3}};
  CHECK_THAT(message_of(flipped), Catch::Contains("oriented"));
}

TEST_CASE("charts: the teapot (non-manifold) is refused by name", "[chart][corpus]") {
  const std::string relative = "other/teapot.obj";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  const TriangleMesh teapot = read_referenced(*path);
  try {
    scm::segment_into_disks(teapot);
    FAIL("the teapot was segmented");
  } catch (const scm::Error& e) {
    CHECK(e.code() == ErrorCode::InvalidTopology);
    CHECK_THAT(std::string(e.what()), Catch::Contains("non-manifold vertex"));
  }
}

TEST_CASE("charts: every chart of the corpus' other topologies is a disk the remesher takes", "[chart][corpus]") {
  for (const std::string relative :
       {"other/spot.obj", "other/3holes.off", "other/fertility.off", "other/rocker-arm.obj", "other/human_neutral.obj",
        "other/beetle.off", "other/bun_zipper.ply"}) {
    const auto path = scm::test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    INFO(relative);
    const TriangleMesh mesh = read_referenced(*path);
    // The merge of checked charts parametrizes every pair it tries: on the
    // two biggest meshes it would take 9 of these 18 seconds (chart_bench
    // measures it); here it runs on the five smaller ones.
    ChartOptions options;
    options.merge_checked_charts =
        relative != std::string("other/beetle.off") && relative != std::string("other/bun_zipper.ply");
    const Charts charts = scm::segment_into_disks(mesh, options);
    check_charts(mesh, charts);
    CHECK(charts.count >= 2);
    CHECK(charts.count <= 40);
    for (const scm::Chart& chart : charts.charts) CHECK(chart.mips_energy <= ChartOptions().max_mips_energy);
    // The carried map is the chart's own map, solved again: the same bits.
    if (relative == std::string("other/spot.obj"))
      for (int c = 0; c < charts.count; ++c) {
        const scm::ChartMesh cm = scm::extract_chart(mesh, charts, c);
        const scm::Parametrization again = scm::parametrize(cm.mesh, options.check_param);
        CHECK(again.uv == charts.charts[c].map.uv);
      }
  }
}

TEST_CASE("charts: the same charts on one thread as on three", "[chart][corpus]") {
  // The merge checks one candidate pair per thread ahead of its turn; a
  // verdict found ahead must count only when the pair's turn comes, since
  // a failed pair is not tried again once one of its charts grows.
  // rocker-arm gave 5 charts on three threads and 4 on one or two when it
  // counted at once.
  const std::string relative = "other/rocker-arm.obj";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  const TriangleMesh mesh = read_referenced(*path);
  ChartOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const Charts a = scm::segment_into_disks(mesh, one), b = scm::segment_into_disks(mesh, three);
  CHECK(a.checked_merges > 0);
  CHECK(a.count == b.count);
  CHECK(a.checked_merges == b.checked_merges);
  CHECK(a.chart_of_face == b.chart_of_face);
}

TEST_CASE("charts: inside an atlas a disk component is seeded like the rest, and every chart's map embeds",
          "[chart][corpus]") {
  // human_neutral: a body (a disk, open at the neck) and two eyes. As one
  // chart the body maps with an area distortion of 2.4e7; bisected from
  // there, a 16-face strip too small to split kept a map that crossed its
  // own boundary, which no base mesh can follow.
  const std::string relative = "other/human_neutral.obj";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  const TriangleMesh mesh = read_referenced(*path);
  ChartOptions options;
  options.keep_disks_whole = false;
  const Charts charts = scm::segment_into_disks(mesh, options);
  check_charts(mesh, charts);  // every map an embedding
  CHECK(charts.count >= 3);
  CHECK(charts.count <= 40);
  for (const scm::Chart& chart : charts.charts) {
    REQUIRE_FALSE(chart.map.uv.empty());
    CHECK(chart.map.flipped_triangles == 0);
    CHECK(chart.map.boundary_crossings == 0);
    if (chart.faces.size() > options.min_split_faces) {
      CHECK(chart.mips_energy <= options.max_mips_energy);
      CHECK(chart.area_distortion <= options.max_area_distortion);
    }
  }
}

TEST_CASE("charts: a corpus disk stays one chart", "[chart][corpus]") {
  const std::string relative = "disk/hand_lowres.obj";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  const TriangleMesh hand = read_referenced(*path);
  const Charts charts = scm::segment_into_disks(hand);
  check_charts(hand, charts);
  CHECK(charts.count == 1);
}

TEST_CASE("charts: is_disk_submesh tells disks from annuli, pinched charts, spheres and pieces", "[chart]") {
  // grid_mesh(4, 4): quad (i, j) is faces 2 (j * 4 + i) and 2 (j * 4 + i) + 1.
  const TriangleMesh grid = scm::test::grid_mesh(4, 4);
  auto quads = [](std::vector<std::pair<int, int>> cells) {
    std::vector<int> faces;
    for (const auto& [i, j] : cells) faces.push_back(2 * (j * 4 + i)), faces.push_back(2 * (j * 4 + i) + 1);
    return faces;
  };
  std::vector<std::pair<int, int>> all, ring;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      all.push_back({i, j});
      if (!(i >= 1 && i <= 2 && j >= 1 && j <= 2)) ring.push_back({i, j});
    }
  CHECK(scm::is_disk_submesh(grid, quads(all)));
  CHECK(scm::is_disk_submesh(grid, {0}));
  CHECK_FALSE(scm::is_disk_submesh(grid, quads(ring)));              // an annulus: two boundary loops
  CHECK_FALSE(scm::is_disk_submesh(grid, quads({{0, 0}, {3, 3}})));  // two pieces
  // Two quads touching at one grid vertex only (chi 1 all the same).
  CHECK_FALSE(scm::is_disk_submesh(grid, quads({{0, 0}, {1, 1}})));
  // A strip of seven quads around the missing quad (1, 1) whose ends touch at
  // grid vertex (2, 2): connected through edges, pinched there.
  CHECK_FALSE(scm::is_disk_submesh(grid, quads({{2, 1}, {2, 0}, {1, 0}, {0, 0}, {0, 1}, {0, 2}, {1, 2}})));
  // The same strip without its last quad is a disk.
  CHECK(scm::is_disk_submesh(grid, quads({{2, 1}, {2, 0}, {1, 0}, {0, 0}, {0, 1}, {0, 2}})));
  const TriangleMesh cube = cube_mesh(2);
  std::vector<int> every(cube.triangles.size());
  for (std::size_t f = 0; f < every.size(); ++f) every[f] = static_cast<int>(f);
  CHECK_FALSE(scm::is_disk_submesh(cube, every));  // a sphere
  every.pop_back();
  CHECK(scm::is_disk_submesh(cube, every));  // a sphere minus a face
}

TEST_CASE("charts: without the MIPS check the charts are still disks, with no energy", "[chart]") {
  const TriangleMesh torus = scm::test::torus_mesh(40, 16);
  ChartOptions options;
  options.check_mips = false;
  const Charts charts = scm::segment_into_disks(torus, options);
  check_charts(torus, charts);
  CHECK(charts.mips_splits == 0);
  for (const scm::Chart& chart : charts.charts) {
    CHECK(chart.mips_energy == 0.0);
    CHECK(chart.map.uv.empty());
  }
}
