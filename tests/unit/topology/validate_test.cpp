// Input validation: tiny soups built here with hand-counted figures (V, E,
// F, loops, chi, genus), one per defect the remesher must refuse, plus a
// sweep over the shared corpus against its README table and stats.json.
#include "scm/topology/validate.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "support/robustness_record.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

using scm::ErrorCode;
using scm::RawMesh;
using scm::TopologyReport;
using scm::TriangleMesh;
using scm::Vec3;

namespace {


RawMesh tetrahedron() {
  RawMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

RawMesh octahedron() {
  RawMesh m;
  m.points = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  // Around the top vertex 4 and the bottom vertex 5, counter-clockwise seen from outside.
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

/// A ring of n quads (2n triangles) between an inner and an outer n-gon.
RawMesh annulus(int n) {
  RawMesh m;
  for (int i = 0; i < n; ++i) {
    double a = 2 * M_PI * i / n;
    m.points.push_back(Vec3(std::cos(a), std::sin(a), 0));          // inner: i
    m.points.push_back(Vec3(2 * std::cos(a), 2 * std::sin(a), 0));  // outer: i + n (fixed below)
  }
  // Reorder: inner ring 0..n-1, outer ring n..2n-1.
  RawMesh r;
  for (int i = 0; i < n; ++i) r.points.push_back(m.points[2 * i]);
  for (int i = 0; i < n; ++i) r.points.push_back(m.points[2 * i + 1]);
  for (int i = 0; i < n; ++i) {
    int j = (i + 1) % n;
    r.faces.push_back({i, i + n, j + n});
    r.faces.push_back({i, j + n, j});
  }
  return r;
}

/// A torus as an (n x m) periodic grid: closed, genus 1.
RawMesh torus(int n, int m) {
  RawMesh t;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.points.push_back(Vec3((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v)));
    }
  auto id = [&](int i, int j) { return (j % m) * n + (i % n); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

/// A Moebius strip of n quads: the last quad joins the top edge to the bottom one.
RawMesh moebius(int n) {
  RawMesh s;
  for (int i = 0; i < n; ++i) {
    double a = M_PI * i / n;  // half a turn of the band over the whole strip
    s.points.push_back(Vec3(std::cos(2 * a) * (2 + std::cos(a)), std::sin(2 * a) * (2 + std::cos(a)), std::sin(a)));
    s.points.push_back(Vec3(std::cos(2 * a) * (2 - std::cos(a)), std::sin(2 * a) * (2 - std::cos(a)), -std::sin(a)));
  }
  auto top = [&](int i) { return i < n ? 2 * i : 1; };         // top of n is bottom of 0
  auto bottom = [&](int i) { return i < n ? 2 * i + 1 : 0; };  // bottom of n is top of 0
  for (int i = 0; i < n; ++i) {
    s.faces.push_back({top(i), top(i + 1), bottom(i + 1)});
    s.faces.push_back({top(i), bottom(i + 1), bottom(i)});
  }
  return s;
}

ErrorCode require_disk_error(const RawMesh& raw, std::string* message = nullptr,
                             const scm::DiskCheckOptions& options = {}) {
  try {
    scm::require_disk(raw, options);
  } catch (const scm::Error& e) {
    if (message) *message = e.what();
    return e.code();
  }
  FAIL("require_disk accepted a mesh it should refuse");
  return ErrorCode::InvalidArgument;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

/// What validation said of a bad input, for a record: its first error and,
/// when the test asked, the code require_disk refused it with.
std::string named(const TopologyReport& r, std::optional<ErrorCode> refused = std::nullopt) {
  std::string said = r.errors.empty() ? "no error named" : "named: '" + scm::test::record_excerpt(r.errors[0]) + "'";
  if (refused) said += std::string("; require_disk refuses it (") + scm::to_string(*refused) + ")";
  return said;
}

/// Records what validation did with a bad input.
void record_defect(const std::string& bad_input_class, const std::string& case_name, const std::string& did) {
  scm::test::record_robustness("geometry", bad_input_class, case_name, did);
}

}  // namespace

// ---------------------------------------------------------------------------
// Surfaces with exact figures

TEST_CASE("a grid is a disk: one loop, chi 1, genus 0", "[topology]") {
  const TriangleMesh grid = scm::test::grid_mesh(3, 2);
  const RawMesh raw = scm::test::raw_of(grid);
  TopologyReport r;
  const TriangleMesh out = scm::require_disk(raw, {}, &r);
  CHECK(out.points == grid.points);
  CHECK(out.triangles == grid.triangles);
  CHECK(r.n_points == 12);
  CHECK(r.n_faces == 12);
  // 3 x 3 horizontal + 2 x 4 vertical + 6 diagonal edges; 2 (3 + 2) on the boundary.
  CHECK(r.n_edges == 23);
  CHECK(r.n_boundary_edges == 10);
  CHECK(r.n_boundary_loops == 1);
  CHECK(r.euler_characteristic == 1);
  CHECK(r.genus == 0);
  CHECK(r.n_components == 1);
  CHECK(r.is_manifold());
  CHECK(r.orientable);
  CHECK(r.bbox_diagonal == Approx(std::sqrt(2.0)));
  CHECK(r.errors.empty());
  CHECK(r.warnings.empty());
  CHECK(scm::summary(r) == "12 vertices, 12 faces, 1 boundary loop, chi 1, genus 0");
}

TEST_CASE("closed surfaces are refused: tetrahedron, octahedron (genus 0), torus (genus 1)", "[topology]") {
  struct Case {
    RawMesh mesh;
    std::size_t v, e, f;
    long chi;
    int genus;
  };
  const Case cases[] = {
      {tetrahedron(), 4, 6, 4, 2, 0}, {octahedron(), 6, 12, 8, 2, 0}, {torus(6, 4), 24, 72, 48, 0, 1}};
  for (const Case& c : cases) {
    const TopologyReport r = scm::analyze_mesh(c.mesh);
    CHECK(r.n_points == c.v);
    CHECK(r.n_edges == c.e);
    CHECK(r.n_faces == c.f);
    CHECK(r.n_boundary_edges == 0);
    CHECK(r.n_boundary_loops == 0);
    CHECK(r.euler_characteristic == c.chi);
    CHECK(r.genus == c.genus);
    CHECK(r.is_manifold());
    CHECK(r.n_misoriented_edges == 0);
    REQUIRE(r.errors.size() == 1);
    CHECK(r.errors[0] ==
          "closed surface (no boundary): cut it open into a disk first (genus " + std::to_string(c.genus) + ")");
    const ErrorCode code = require_disk_error(c.mesh);
    CHECK(code == ErrorCode::InvalidTopology);
    record_defect("a closed surface", std::to_string(c.f) + " faces, genus " + std::to_string(c.genus), named(r, code));
  }
}

TEST_CASE("an annulus has two boundary loops: holes are refused", "[topology]") {
  const RawMesh ring = annulus(8);
  const TopologyReport r = scm::analyze_mesh(ring);
  CHECK(r.n_points == 16);
  CHECK(r.n_faces == 16);
  CHECK(r.n_edges == 32);
  CHECK(r.n_boundary_edges == 16);
  CHECK(r.n_boundary_loops == 2);
  CHECK(r.euler_characteristic == 0);
  CHECK(r.genus == 0);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0] ==
        "2 boundary loops: holes are not supported yet (fill them or cut the mesh into a disk); "
        "loop lengths in edges: 8 (at vertex 0), 8 (at vertex 8)");
  CHECK(scm::summary(r) == "16 vertices, 16 faces, 2 boundary loops, chi 0, genus 0");
  record_defect("holes: more than one boundary loop", "an annulus of 16 triangles", named(r));
}

TEST_CASE("a Moebius strip is not orientable", "[topology]") {
  const TopologyReport r = scm::analyze_mesh(moebius(5));
  CHECK(r.n_points == 10);
  CHECK(r.n_edges == 20);
  CHECK(r.euler_characteristic == 0);
  CHECK(r.n_boundary_loops == 1);  // a Moebius strip has one boundary curve
  CHECK(r.is_manifold());
  CHECK(!r.orientable);
  CHECK(r.genus == -1);
  CHECK(r.n_misoriented_edges >= 1);
  REQUIRE(!r.errors.empty());
  CHECK(r.errors[0] == "not orientable (like a Moebius strip): no consistent orientation of the faces exists");
  record_defect("a surface that is not orientable", "a Moebius strip of 10 triangles", named(r));
}

// ---------------------------------------------------------------------------
// One defect each

TEST_CASE("three triangles on one edge: non-manifold edge", "[topology]") {
  RawMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0), Vec3(0.5, 0, 1)};
  m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_edges == 7);
  CHECK(r.n_nonmanifold_edges == 1);
  CHECK(r.n_boundary_edges == 6);
  CHECK(!r.is_manifold());
  CHECK(r.n_boundary_loops == -1);  // undefined with a 3-face edge
  CHECK(r.genus == -1);
  REQUIRE(!r.errors.empty());
  CHECK(r.errors[0] ==
        "non-manifold edge between vertices 0 and 1 (used by 3 faces: 0, 1 and 2; 1 such edge): "
        "every edge must be in one or two faces");
  std::string message;
  const ErrorCode code = require_disk_error(m, &message);
  CHECK(code == ErrorCode::InvalidTopology);
  CHECK(message == r.errors[0]);
  record_defect("a non-manifold edge", "three triangles on one edge", named(r, code));
}

TEST_CASE("two triangles touching at one vertex: a bowtie, non-manifold vertex", "[topology]") {
  RawMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  m.faces = {{0, 1, 2}, {0, 3, 4}};
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_nonmanifold_vertices == 1);
  CHECK(r.n_nonmanifold_edges == 0);
  CHECK(r.n_components == 1);      // connected through the shared vertex
  CHECK(r.n_boundary_loops == 2);  // counted on the fans: two triangles, two loops
  CHECK(r.genus == -1);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0] ==
        "non-manifold vertex 0: its faces form 2 separate fans (parts of the surface touch at a single vertex; "
        "1 such vertex): split the vertex or delete the faces of all but one fan");
  record_defect("a non-manifold vertex", "a bowtie: two triangles touching at a vertex", named(r));
}

TEST_CASE("two disks whose boundaries touch at a vertex: pinched boundary", "[topology]") {
  // Two grids sharing only a corner vertex: the boundary loops meet there.
  TriangleMesh a = scm::test::grid_mesh(2, 2);
  RawMesh m = scm::test::raw_of(a);
  const int corner = 8;  // (1, 1), the last vertex of the first grid
  const int base = static_cast<int>(m.points.size());
  TriangleMesh b = scm::test::grid_mesh(2, 2);
  for (auto& p : b.points) m.points.push_back(p + Vec3(1, 1, 0));
  for (auto t : b.triangles) {
    std::vector<int> f;
    for (int v : t) f.push_back(v == 0 ? corner : base + v);
    m.faces.push_back(f);
  }
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_nonmanifold_vertices == 1);
  CHECK(r.n_unreferenced_points == 1);  // b's own vertex 0 is replaced by the shared corner
  CHECK(r.n_components == 1);
  CHECK(r.n_boundary_loops == 2);
  REQUIRE(!r.errors.empty());
  CHECK(starts_with(r.errors[0], "non-manifold vertex 8: its faces form 2 separate fans"));
  record_defect("a non-manifold vertex", "two disks whose boundaries touch at a vertex", named(r));
}

TEST_CASE("a flipped face: misoriented edges, and the face to reverse is named", "[topology]") {
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(2, 2));
  std::swap(m.faces[3][1], m.faces[3][2]);  // an interior triangle: all three edges are shared
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_misoriented_edges == 3);
  CHECK(r.orientable);
  CHECK(r.is_manifold());
  CHECK(r.n_boundary_loops == 1);
  CHECK(r.genus == 0);  // orientable, so the genus is still defined
  REQUIRE(r.errors.size() == 1);
  CHECK(starts_with(r.errors[0], "not consistently oriented: edge "));
  CHECK(r.errors[0].find(" is used twice in the same direction (faces ") != std::string::npos);
  CHECK(r.errors[0].find("; 3 such edges): reverse the corner order of face 3") != std::string::npos);
  const ErrorCode code = require_disk_error(m);
  CHECK(code == ErrorCode::InvalidTopology);
  record_defect("a misoriented face", "an interior face of a grid flipped", named(r, code));
}

TEST_CASE("two separate triangles: two components", "[topology]") {
  RawMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 0, 0), Vec3(6, 0, 0), Vec3(5, 1, 0)};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_components == 2);
  CHECK(r.n_boundary_loops == 2);
  CHECK(r.euler_characteristic == 2);
  CHECK(r.genus == 0);
  REQUIRE(!r.errors.empty());
  CHECK(r.errors[0] ==
        "2 connected components: the remesher takes one (the largest has 1 of 2 faces; split the file or "
        "delete the other parts)");
  CHECK(scm::summary(r) == "6 vertices, 2 faces, 2 boundary loops, chi 2, genus 0, 2 components");
  record_defect("more than one component", "two separate triangles", named(r));
}

TEST_CASE("NaN and Inf coordinates are InvalidGeometry and come first", "[topology]") {
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(2, 2));
  m.points[4][1] = std::numeric_limits<double>::quiet_NaN();
  m.points[6][0] = std::numeric_limits<double>::infinity();
  m.faces.push_back({0, 1, 99});  // also a bad index: reported after the NaN
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_nonfinite_points == 2);
  CHECK(r.n_bad_indices == 1);
  REQUIRE(r.errors.size() >= 2);
  CHECK(r.errors[0] ==
        "vertex 4 has NaN coordinates (2 vertices with NaN or Inf coordinates in total): fix or remove them "
        "before remeshing");
  CHECK(r.errors[1] ==
        "face 8 references vertex 99, but there are only 9 vertices (indices are 0-based; 1 bad corner in total)");
  CHECK(r.bbox_diagonal == Approx(std::sqrt(2.0)));  // over the finite vertices only
  std::string message;
  const ErrorCode code = require_disk_error(m, &message);
  CHECK(code == ErrorCode::InvalidGeometry);
  CHECK(message == r.errors[0]);
  record_defect("NaN or Inf coordinates", "a NaN, an Inf and a bad index in one grid", named(r, code));

  RawMesh inf = scm::test::raw_of(scm::test::grid_mesh(1, 1));
  inf.points[3][2] = -std::numeric_limits<double>::infinity();
  const TopologyReport inf_report = scm::analyze_mesh(inf);
  CHECK(starts_with(inf_report.errors.at(0), "vertex 3 has infinite coordinates"));
  record_defect("NaN or Inf coordinates", "a -Inf coordinate", named(inf_report));
}

TEST_CASE("a NaN on an unreferenced vertex is only a warning and the vertex is dropped", "[topology]") {
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(1, 1));
  m.points.insert(m.points.begin(), Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  for (auto& f : m.faces)
    for (int& v : f) ++v;
  TopologyReport r;
  const TriangleMesh out = scm::require_disk(m, {}, &r);
  CHECK(r.n_nonfinite_points == 1);
  CHECK(r.n_unreferenced_points == 1);
  CHECK(r.warnings.size() == 2);
  CHECK(out.points == scm::test::grid_mesh(1, 1).points);
  CHECK(out.triangles == scm::test::grid_mesh(1, 1).triangles);
  record_defect("NaN or Inf coordinates", "a NaN on a vertex no face uses",
                "accepted, the vertex dropped, with " + std::to_string(r.warnings.size()) + " warnings: '" +
                    scm::test::record_excerpt(r.warnings.at(0)) + "'");
}

TEST_CASE("a quad face: only triangle meshes are supported", "[topology]") {
  RawMesh m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.faces = {{0, 1, 2, 3}};
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_non_triangles == 1);
  // The polygon still takes part in the topology: a disk with four sides.
  CHECK(r.n_edges == 4);
  CHECK(r.n_boundary_loops == 1);
  CHECK(r.euler_characteristic == 1);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0] ==
        "face 0 has 4 corners: only triangle meshes are supported (1 such face; triangulate the mesh first)");
  const ErrorCode code = require_disk_error(m);
  CHECK(code == ErrorCode::InvalidTopology);
  record_defect("a polygon face", "a quad", named(r, code));
}

TEST_CASE("a zero-area face is degenerate: InvalidGeometry unless only reported", "[topology]") {
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(2, 2));
  m.points[1] = Vec3(0.25, 0.25, 0);  // on the segment from vertex 0 to vertex 4: face 0 collapses
  TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_degenerate_faces == 1);
  CHECK(r.n_boundary_loops == 1);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0] == "face 0 is degenerate (zero area; 1 degenerate face): collapse or delete them");
  const ErrorCode code = require_disk_error(m);
  CHECK(code == ErrorCode::InvalidGeometry);
  record_defect("a zero-area face", "a grid vertex moved onto its neighbours' segment", named(r, code));

  scm::DiskCheckOptions report_only;
  report_only.reject_degenerate = false;
  const TriangleMesh out = scm::require_disk(m, report_only, &r);
  CHECK(out.triangles.size() == 8);
  CHECK(r.errors.empty());
  REQUIRE(r.warnings.size() == 1);
  CHECK(starts_with(r.warnings[0], "face 0 is degenerate (zero area"));
  record_defect("a zero-area face", "the same, with reject_degenerate off",
                "accepted (" + std::to_string(out.triangles.size()) + " triangles) with a warning: '" +
                    scm::test::record_excerpt(r.warnings[0]) + "'");

  // Relative to the bounding box: a tiny but proper triangle on a tiny mesh is fine.
  RawMesh small = scm::test::raw_of(scm::test::grid_mesh(2, 2, 1e-9, 1e-9));
  const std::size_t tiny_degenerate = scm::analyze_mesh(small).n_degenerate_faces;
  CHECK(tiny_degenerate == 0);
  record_defect("a zero-area face", "a proper grid 1e-9 across",
                "not taken for degenerate: " + std::to_string(tiny_degenerate) + " degenerate faces");
}

TEST_CASE("one far vertex is named as the outlier, not the good faces as degenerate", "[topology]") {
  // A 20 x 20 grid of the unit square with one more triangle out to 1e8:
  // against that bounding box every face of the grid is tiny, but well
  // shaped against its own edges.
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(20, 20));
  m.points.push_back(Vec3(1e8, 0, 0));
  m.faces.push_back({20, static_cast<int>(m.points.size()) - 1, 41});
  const TopologyReport r = scm::analyze_mesh(m);
  REQUIRE(r.errors.size() == 1);
  CHECK(starts_with(r.errors[0], "vertex 441 lies far from the rest (1e+08 from the points' median"));
  CHECK(r.errors[0].find("remove the stray vertex") != std::string::npos);
  const ErrorCode code = require_disk_error(m);
  CHECK(code == ErrorCode::InvalidGeometry);
  record_defect("a vertex far from the rest", "one triangle out to 1e8 beside a unit grid", named(r, code));
}

TEST_CASE("a duplicated face is named with the face it repeats", "[topology]") {
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(2, 2));
  m.faces.push_back({m.faces[2][1], m.faces[2][2], m.faces[2][0]});  // same vertices, rotated
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_duplicate_faces == 1);
  REQUIRE(!r.errors.empty());
  CHECK(r.errors[0] == "face 8 repeats the vertices of face 2 (1 duplicate face; delete the copies)");
  record_defect("a duplicate face", "a grid face repeated, rotated", named(r));
}

TEST_CASE("a face naming a vertex twice is counted and left out of the topology", "[topology]") {
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(1, 1));
  m.faces.push_back({0, 3, 3});
  const TopologyReport r = scm::analyze_mesh(m);
  CHECK(r.n_repeated_index_faces == 1);
  CHECK(r.n_edges == 5);  // the grid's own edges only
  CHECK(r.n_boundary_loops == 1);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0] == "face 2 names vertex 3 twice (1 such face; delete these collapsed faces)");
  record_defect("a face naming a vertex twice", "(0, 3, 3) added to a grid", named(r));
}

TEST_CASE("a disk slit open from its boundary: duplicate positions are a warning, still a disk", "[topology]") {
  // Split the edge from the bottom-middle vertex 1 to the centre 4 of a 2x2
  // grid: faces right of it get a copy (vertex 9) of vertex 1.
  RawMesh m = scm::test::raw_of(scm::test::grid_mesh(2, 2));
  m.points.push_back(m.points[1]);
  for (int f : {2, 3})
    for (int& v : m.faces[f])
      if (v == 1) v = 9;
  TopologyReport r;
  scm::require_disk(m, {}, &r);
  CHECK(r.n_duplicate_positions == 1);
  CHECK(r.n_edges == 17);
  CHECK(r.euler_characteristic == 1);
  CHECK(r.n_boundary_loops == 1);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0] ==
        "1 vertex has the position of an earlier vertex (e.g. vertices 1 and 9); they are kept apart, not welded "
        "(a cut seam looks like this)");
  record_defect("vertices at the same position", "a disk slit open from its boundary",
                "accepted as a disk, kept apart, with a warning: '" + scm::test::record_excerpt(r.warnings[0]) + "'");
}

namespace {

// A 2 x 1 grid with two vertices no face uses, at 0 and 4 (the others keep
// their order).
RawMesh grid_with_unreferenced_vertices() {
  const TriangleMesh grid = scm::test::grid_mesh(2, 1);
  RawMesh m;
  m.points = {Vec3(9, 9, 9)};
  for (std::size_t v = 0; v < grid.points.size(); ++v) {
    m.points.push_back(grid.points[v]);
    if (v == 2) m.points.push_back(Vec3(8, 8, 8));
  }
  for (const auto& t : grid.triangles) {
    std::vector<int> f;
    for (int v : t) f.push_back(v + 1 + (v > 2 ? 1 : 0));
    m.faces.push_back(f);
  }
  return m;
}

}  // namespace

TEST_CASE("unreferenced vertices are dropped with the order of the others kept", "[topology]") {
  const TriangleMesh grid = scm::test::grid_mesh(2, 1);
  RawMesh m = grid_with_unreferenced_vertices();
  TopologyReport r;
  const TriangleMesh out = scm::require_disk(m, {}, &r);
  CHECK(r.n_points == 8);
  CHECK(r.n_unreferenced_points == 2);
  CHECK(r.bbox_diagonal == Approx(std::sqrt(2.0)));  // unreferenced (9,9,9) and (8,8,8) do not count
  CHECK(out.points == grid.points);
  CHECK(out.triangles == grid.triangles);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0] == "2 vertices are not used by any face (e.g. vertex 0); require_disk drops them");
  CHECK(scm::summary(r) == "6 vertices, 4 faces, 1 boundary loop, chi 1, genus 0");
  record_defect("vertices no face uses", "two, before and among a grid's vertices",
                "accepted, dropped with the order of the others kept, with a warning: '" +
                    scm::test::record_excerpt(r.warnings[0]) + "'");
}

TEST_CASE("disk_attributes drops the attributes of unreferenced vertices like require_disk drops them", "[topology]") {
  RawMesh m = grid_with_unreferenced_vertices();
  // Attributes that encode each raw point, so alignment is visible.
  for (const Vec3& p : m.points) {
    m.texcoords.emplace_back(p[0], p[1]);
    m.normals.push_back(p + Vec3(0, 0, 1));
  }
  const TriangleMesh disk = scm::require_disk(m);
  const scm::VertexAttributes a = scm::disk_attributes(m);
  REQUIRE(a.texcoords.size() == disk.points.size());
  REQUIRE(a.normals.size() == disk.points.size());
  for (std::size_t v = 0; v < disk.points.size(); ++v) {
    CHECK(a.texcoords[v] == scm::Vec2(disk.points[v][0], disk.points[v][1]));
    CHECK(a.normals[v] == disk.points[v] + Vec3(0, 0, 1));
  }

  m.normals.clear();  // an absent attribute stays absent
  CHECK(scm::disk_attributes(m).normals.empty());
  CHECK(scm::disk_attributes(m).texcoords.size() == disk.points.size());
  m.texcoords.pop_back();  // misaligned: not one per point
  try {
    scm::disk_attributes(m);
    FAIL("no error for texture coordinates that are not one per point");
  } catch (const scm::Error& e) {
    CHECK(e.code() == ErrorCode::InvalidArgument);
  }
}

TEST_CASE("errors come in order of how fundamental they are", "[topology]") {
  // A non-manifold edge, a second component and a closed part at once.
  RawMesh m = tetrahedron();
  m.faces.push_back({0, 1, 2});  // duplicate of face 0 reversed: edges 0-1, 1-2, 0-2 now in 3 faces
  const int base = static_cast<int>(m.points.size());
  for (const Vec3& p : tetrahedron().points) m.points.push_back(p + Vec3(5, 0, 0));
  for (auto f : tetrahedron().faces) {
    for (int& v : f) v += base;
    m.faces.push_back(f);
  }
  const TopologyReport r = scm::analyze_mesh(m);
  REQUIRE(r.errors.size() >= 3);
  CHECK(starts_with(r.errors[0], "face 4 repeats the vertices of face 0"));
  CHECK(starts_with(r.errors[1], "non-manifold edge between vertices 0 and 1 (used by 3 faces: 0, 1 and 4"));
  CHECK(starts_with(r.errors[2], "2 connected components"));
  record_defect("several defects at once", "a duplicated face, a non-manifold edge and a second closed part",
                std::to_string(r.errors.size()) + " errors, the most fundamental first: '" +
                    scm::test::record_excerpt(r.errors[0]) + "'");
}

TEST_CASE("an empty soup has no faces to remesh", "[topology]") {
  const TopologyReport r = scm::analyze_mesh(RawMesh{});
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0] == "no faces: there is no surface to remesh (a point cloud?)");
  const ErrorCode code = require_disk_error(RawMesh{});
  CHECK(code == ErrorCode::InvalidTopology);
  record_defect("no faces", "an empty soup", named(r, code));
}

TEST_CASE("a 180k-triangle grid is analysed with exact counts", "[topology]") {
  // The corpus goes up to 200k triangles: this must stay O(n log n).
  const int n = 300;
  const TopologyReport r = scm::analyze_mesh(scm::test::raw_of(scm::test::grid_mesh(n, n)));
  CHECK(r.n_faces == std::size_t(2) * n * n);
  CHECK(r.n_edges == std::size_t(3) * n * n + 2 * n);
  CHECK(r.n_boundary_edges == std::size_t(4) * n);
  CHECK(r.n_boundary_loops == 1);
  CHECK(r.euler_characteristic == 1);
  CHECK(r.errors.empty());
}

// ---------------------------------------------------------------------------
// The shared corpus

namespace {

/// A number from ../shared/corpus/stats.json: the top-level entry `file`,
/// its direct member `key` (the file is written with one-space indentation
/// per level, which this relies on).
std::optional<double> corpus_stat(const std::string& file, const std::string& key) {
  static const std::string json = [] {
    std::ifstream in(scm::corpus::path("stats.json"));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  const std::size_t start = json.find("\n \"" + file + "\": {");
  if (start == std::string::npos) return std::nullopt;
  const std::size_t end = json.find("\n }", start);
  const std::size_t at = json.find("\n  \"" + key + "\": ", start);
  if (at == std::string::npos || at > end) return std::nullopt;
  return std::strtod(json.c_str() + at + key.size() + 6, nullptr);
}

/// Every figure stats.json has for `relative` and TopologyReport computes.
void check_against_stats(const std::string& relative, const TopologyReport& r) {
  INFO(relative);
  auto expect = [&](const char* key, double value) {
    const std::optional<double> stat = corpus_stat(relative, key);
    if (!stat) {
      WARN("stats.json has no " << key << " for " << relative);
      return;
    }
    INFO(key);
    CHECK(value == *stat);
  };
  expect("V_total", static_cast<double>(r.n_points));
  expect("V", static_cast<double>(r.n_points - r.n_unreferenced_points));
  expect("F", static_cast<double>(r.n_faces));
  expect("E", static_cast<double>(r.n_edges));
  expect("boundary_edges", static_cast<double>(r.n_boundary_edges));
  expect("chi", static_cast<double>(r.euler_characteristic));
  expect("components", static_cast<double>(r.n_components));
  expect("duplicate_vertices", static_cast<double>(r.n_duplicate_positions));
  expect("unreferenced_vertices", static_cast<double>(r.n_unreferenced_points));
  expect("nonmanifold_edges", static_cast<double>(r.n_nonmanifold_edges));
  expect("nonmanifold_vertices", static_cast<double>(r.n_nonmanifold_vertices));
  expect("inconsistently_oriented_edges", static_cast<double>(r.n_misoriented_edges));
  expect("faces_repeated_index", static_cast<double>(r.n_repeated_index_faces));
  expect("duplicate_faces", static_cast<double>(r.n_duplicate_faces));
  expect("zero_area_faces", static_cast<double>(r.n_degenerate_faces));
  if (r.is_manifold()) {
    // stats.json counts loops on a non-manifold mesh another way (teapot:
    // 22 there, 25 here, where loops touching at a vertex count separately).
    expect("boundary_loops", static_cast<double>(r.n_boundary_loops));
    expect("genus", static_cast<double>(r.genus));
  }
  const std::optional<double> diag = corpus_stat(relative, "bbox_diag");
  // PLY goes through OpenMesh's reader, which rounds every coordinate to
  // float (bun_zipper.ply is ASCII with 6-7 digits: off by ~1e-8 relative).
  const double tolerance = scm::file_extension(relative) == "ply" ? 1e-6 : 1e-12;
  if (diag) CHECK(r.bbox_diagonal == Approx(*diag).epsilon(tolerance));
}

struct DiskRow {
  const char* file;
  std::size_t v, f;
};

// The disk/ table of ../shared/corpus/README.md: every row has bd 1, chi 1,
// genus 0, one component.
const DiskRow kDiskTable[] = {
    {"disk/camelhead.off", 11381, 22704},
    {"disk/face.obj", 25905, 51712},
    {"disk/demosthenes-low-res.obj", 8394, 16719},
    {"disk/mountain.obj", 25600, 50562},
    {"disk/inspired_mesh.obj", 2244, 4288},
    {"disk/hand_lowres.obj", 810, 1602},
    {"disk/alligator.obj", 3208, 5981},
    {"disk/camel_b.obj", 2032, 3576},
    {"disk/igea_front.ply", 99819, 199054},
};

void check_disk(const DiskRow& row) {
  const std::string relative = row.file;
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  INFO(relative);
  const RawMesh raw = scm::read_raw_mesh(*path);
  TopologyReport r;
  TriangleMesh mesh;
  REQUIRE_NOTHROW(mesh = scm::require_disk(raw, {}, &r));
  CHECK(mesh.points.size() == row.v);
  CHECK(mesh.triangles.size() == row.f);
  CHECK(r.n_boundary_loops == 1);
  CHECK(r.euler_characteristic == 1);
  CHECK(r.genus == 0);
  CHECK(r.n_components == 1);
  CHECK(r.errors.empty());
  CHECK(scm::summary(r) ==
        std::to_string(row.v) + " vertices, " + std::to_string(row.f) + " faces, 1 boundary loop, chi 1, genus 0");
  check_against_stats(relative, r);
}

struct OtherRow {
  const char* file;
  const char* first_error;  // errors[0] starts with this
};

const OtherRow kOtherTable[] = {
    {"other/spot.obj", "closed surface (no boundary): cut it open into a disk first (genus 0)"},
    {"other/fertility.off", "closed surface (no boundary): cut it open into a disk first (genus 4)"},
    {"other/rocker-arm.obj", "closed surface (no boundary): cut it open into a disk first (genus 1)"},
    {"other/3holes.off", "closed surface (no boundary): cut it open into a disk first (genus 3)"},
    {"other/bun_zipper.ply", "5 boundary loops: holes are not supported yet (fill them or cut the mesh into a disk)"},
    {"other/beetle.off", "11 boundary loops: holes are not supported yet (fill them or cut the mesh into a disk)"},
    {"other/human_neutral.obj", "3 connected components: the remesher takes one (the largest has 18732 of 20908"},
    {"other/teapot.obj", "non-manifold vertex "},
    {"other/lionstatue.obj", "not consistently oriented: edge "},
};

void check_other(const OtherRow& row) {
  const std::string relative = row.file;
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  INFO(relative);
  const RawMesh raw = scm::read_raw_mesh(*path);
  TopologyReport r;
  std::optional<ErrorCode> code;
  try {
    scm::require_disk(raw, {}, &r);
    FAIL("accepted as a disk");
  } catch (const scm::Error& e) {
    CHECK(e.code() == ErrorCode::InvalidTopology);
    CHECK(std::string(e.what()) == r.errors.at(0));
    code = e.code();
  }
  REQUIRE(!r.errors.empty());
  CHECK(starts_with(r.errors[0], row.first_error));
  check_against_stats(relative, r);
  record_defect("a real mesh that is no disk (shared corpus other/)", relative, named(r, code));
}

}  // namespace

TEST_CASE("every disk of the shared corpus passes require_disk with the README's counts", "[topology][corpus]") {
  for (const DiskRow& row : kDiskTable) check_disk(row);
}

TEST_CASE("camel_b.obj is a disk with 243 duplicated positions along its cut", "[topology][corpus]") {
  const std::string relative = "disk/camel_b.obj";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  TopologyReport r;
  scm::require_disk(scm::read_raw_mesh(*path), {}, &r);
  CHECK(r.n_duplicate_positions == 243);
  REQUIRE(r.warnings.size() == 1);
  CHECK(starts_with(r.warnings[0], "243 vertices have the position of an earlier vertex"));
}

TEST_CASE("every file of the corpus' other/ is refused for the right reason", "[topology][corpus]") {
  for (const OtherRow& row : kOtherTable) check_other(row);
}

TEST_CASE("corpus specifics: bunny's unreferenced vertices, teapot's pinches, lionstatue's flipped faces",
          "[topology][corpus]") {
  SECTION("bun_zipper.ply") {
    const std::string relative = "other/bun_zipper.ply";
    const auto path = scm::test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    const TopologyReport r = scm::analyze_mesh(scm::read_raw_mesh(*path));
    CHECK(r.n_unreferenced_points == 1113);
    CHECK(r.n_boundary_loops == 5);
    CHECK(r.genus == 0);
    CHECK(r.euler_characteristic == -3);
  }
  SECTION("teapot.obj") {
    const std::string relative = "other/teapot.obj";
    const auto path = scm::test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    const TopologyReport r = scm::analyze_mesh(scm::read_raw_mesh(*path));
    CHECK(!r.is_manifold());
    CHECK(r.n_nonmanifold_edges == 0);
    CHECK(r.n_nonmanifold_vertices == 38);
    CHECK(r.n_components == 4);
    CHECK(r.n_duplicate_positions == 403);
    CHECK(r.genus == -1);
    CHECK(r.euler_characteristic == -34);
  }
  SECTION("lionstatue.obj") {
    const std::string relative = "other/lionstatue.obj";
    const auto path = scm::test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    const TopologyReport r = scm::analyze_mesh(scm::read_raw_mesh(*path));
    CHECK(r.n_misoriented_edges == 4);
    CHECK(r.orientable);
    CHECK(r.genus == 3);
    CHECK(r.n_boundary_loops == 1);
    REQUIRE(r.errors.size() == 2);
    CHECK(r.errors[0].find("reverse the corner order of faces 63303 and 63304") != std::string::npos);
    CHECK(r.errors[1] == "genus 3 with one boundary loop: not a disk (cut its handles open first)");
  }
}
