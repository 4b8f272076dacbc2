// Mesh files: exact round trips for every format on small meshes built here,
// every truncated prefix of a file rejected where the format can tell, the
// OBJ cases where it cannot, missing files, unknown extensions, and atomic
// writes that leave nothing behind.
#include "scm/io/mesh_io.h"

#include "scm/core/error.h"
#include "scm/topology/validate.h"
#include "support/read_errors.h"
#include "support/robustness_record.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>


#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using scm::ErrorCode;
using scm::RawMesh;
using scm::TriangleMesh;
using scm::Vec3;

namespace {

using scm::test::read_bytes;
using scm::test::TempDir;
using scm::test::write_bytes;

ErrorCode read_error(const std::string& path) {
  try {
    scm::read_raw_mesh(path);
  } catch (const scm::Error& e) {
    return e.code();
  }
  FAIL("read_raw_mesh(" << path << ") did not throw");
  return ErrorCode::InvalidArgument;
}

using scm::test::read_error_message;
using scm::test::record_robustness;

/// The first line of a message without `dir`'s path (a record reads the
/// same from run to run), cut for a record.
std::string excerpt(std::string message, const TempDir& dir) {
  const std::string prefix = dir.path().string() + "/";
  for (std::size_t at; (at = message.find(prefix)) != std::string::npos;) message.erase(at, prefix.size());
  message = message.substr(0, message.find('\n'));
  return message.size() > 100 ? message.substr(0, 100) + "..." : message;
}

/// Records a bad file of the readers' that read_raw_mesh refused with `message`.
void record_refused(const std::string& bad_input_class, const std::string& case_name, const std::string& message,
                    const TempDir& dir) {
  record_robustness("readers", bad_input_class, case_name, "Error(Io): '" + excerpt(message, dir) + "'");
}

/// Records a family of truncated files: `refused` of `lengths` prefixes were Error(Io).
void record_truncations(const std::string& case_name, std::size_t lengths, std::size_t refused) {
  record_robustness("readers", "a truncated file", case_name,
                    std::to_string(refused) + " of " + std::to_string(lengths) + " refused with Error(Io); 0 crashes");
}

/// A grid whose coordinates need all 17 digits: a large offset, thirds,
/// sevenths, a subnormal and a negative zero.
TriangleMesh awkward_mesh() {
  TriangleMesh m = scm::test::grid_mesh(4, 3, 1.0 / 3.0, 2.0 / 7.0);
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    m.points[v][0] += 12345.678901234567;
    m.points[v][2] = std::sin(static_cast<double>(v)) / 7.0;
  }
  m.points[1][2] = 4.9406564584124654e-324;  // smallest subnormal
  m.points[2][2] = -0.0;
  m.points[3][2] = 1e300;
  return m;
}

/// The same faces, as corner lists.
std::vector<std::vector<int>> as_faces(const TriangleMesh& m) {
  std::vector<std::vector<int>> faces;
  for (const auto& t : m.triangles) faces.push_back({t[0], t[1], t[2]});
  return faces;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

// ---------------------------------------------------------------------------
// Round trips

TEST_CASE("OBJ and OFF round trips keep every double bit for bit", "[io]") {
  TempDir dir;
  const TriangleMesh mesh = awkward_mesh();
  for (const char* name : {"m.obj", "m.off", "UPPER.OBJ"}) {
    INFO(name);
    const std::string path = dir.file(name);
    scm::write_mesh(path, mesh);
    const RawMesh back = scm::read_raw_mesh(path);
    REQUIRE(back.points.size() == mesh.points.size());
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
      for (int k = 0; k < 3; ++k) CHECK(same_bits(back.points[v][k], mesh.points[v][k]));
    CHECK(back.faces == as_faces(mesh));
  }
}

TEST_CASE("PLY round trip keeps counts, faces and every bit of the positions", "[io]") {
  TempDir dir;
  const TriangleMesh mesh = awkward_mesh();
  const std::string path = dir.file("m.ply");
  scm::write_mesh(path, mesh);
  CHECK(read_bytes(path).find("property double x") != std::string::npos);
  const RawMesh back = scm::read_raw_mesh(path);
  REQUIRE(back.points.size() == mesh.points.size());
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    for (int k = 0; k < 3; ++k) CHECK(same_bits(back.points[v][k], mesh.points[v][k]));
  CHECK(back.faces == as_faces(mesh));
}

TEST_CASE("STL round trip: float32 positions, corners merged at equal positions only", "[io]") {
  TempDir dir;
  TriangleMesh mesh = scm::test::grid_mesh(3, 2, 2.0, 1.0);
  for (auto& p : mesh.points) p[2] = 0.1 * p[0] * p[1];
  const std::string path = dir.file("m.stl");
  scm::write_mesh(path, mesh);
  CHECK(fs::file_size(path) == 84 + 50 * mesh.triangles.size());
  const RawMesh back = scm::read_raw_mesh(path);
  // STL has no indices: each triangle stores its corners, equal positions are
  // merged (all grid positions are distinct, so the counts are kept).
  REQUIRE(back.points.size() == mesh.points.size());
  REQUIRE(back.faces.size() == mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    REQUIRE(back.faces[t].size() == 3);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        CHECK(back.points[back.faces[t][c]][k] ==
              static_cast<double>(static_cast<float>(mesh.points[mesh.triangles[t][c]][k])));
  }
  // ... so the topology survives: still one disk.
  const scm::TopologyReport report = scm::analyze_mesh(back);
  CHECK(report.is_disk());
  CHECK(report.n_boundary_loops == 1);
}

TEST_CASE("ASCII STL is read, including several solids and a binary header starting with 'solid'", "[io]") {
  TempDir dir;
  const std::string ascii =
      "solid first part\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 1 0\n"
      "    endloop\n  endfacet\n"
      "endsolid first part\n"
      "solid second\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 1 0 0\n      vertex 1 1 0\n      vertex 0 1 "
      "0.3333333333333333\n"
      "    endloop\n  endfacet\n"
      "endsolid second\n";
  write_bytes(dir.file("a.stl"), ascii);
  const RawMesh a = scm::read_raw_mesh(dir.file("a.stl"));
  CHECK(a.points.size() == 5);  // (1,0,0) is shared; (0,1,0) and (0,1,1/3) are not
  CHECK(a.faces == std::vector<std::vector<int>>{{0, 1, 2}, {1, 3, 4}});
  CHECK(a.points[4][2] == 0.3333333333333333);  // ASCII values are parsed as double

  // A binary file whose 80-byte header happens to begin with "solid".
  std::string binary = "solid but binary";
  binary.resize(80, ' ');
  const std::uint32_t n = 1;
  binary.append(reinterpret_cast<const char*>(&n), 4);  // little-endian host assumed by this test
  const float record[12] = {0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 2, 0};
  binary.append(reinterpret_cast<const char*>(record), sizeof record);
  binary.append(2, '\0');
  write_bytes(dir.file("b.stl"), binary);
  const RawMesh b = scm::read_raw_mesh(dir.file("b.stl"));
  CHECK(b.points.size() == 3);
  CHECK(b.faces == std::vector<std::vector<int>>{{0, 1, 2}});
  CHECK(b.points[1] == Vec3(2, 0, 0));
}

TEST_CASE("write_obj_with_uv writes one vt per vertex and a/a face corners", "[io]") {
  TempDir dir;
  const TriangleMesh mesh = scm::test::grid_mesh(2, 1);
  std::vector<scm::Vec2> uv;
  for (const Vec3& p : mesh.points) uv.emplace_back(p[0] / 3.0, p[1]);
  const std::string path = dir.file("uv.obj");
  scm::write_obj_with_uv(path, mesh, uv);
  const std::string text = read_bytes(path);
  std::size_t vt = 0;
  for (std::size_t at = text.find("\nvt "); at != std::string::npos; at = text.find("\nvt ", at + 1)) ++vt;
  CHECK(vt == mesh.points.size());
  CHECK(text.find("\nf 1/1 2/2 5/5\n") != std::string::npos);             // grid_mesh's first triangle is (0, 1, 4)
  CHECK(text.find("\nvt 0.16666666666666666 0\n") != std::string::npos);  // (1/2)/3 at full precision
  const RawMesh back = scm::read_raw_mesh(path);
  CHECK(back.points.size() == mesh.points.size());
  CHECK(back.faces == as_faces(mesh));

  uv.pop_back();
  try {
    scm::write_obj_with_uv(dir.file("bad.obj"), mesh, uv);
    FAIL("no error for a uv array of the wrong size");
  } catch (const scm::Error& e) {
    CHECK(e.code() == ErrorCode::InvalidArgument);
  }
  CHECK(!fs::exists(dir.file("bad.obj")));
}

TEST_CASE("a NaN coordinate survives OBJ writing and reading so validation can name it", "[io]") {
  TempDir dir;
  TriangleMesh mesh = scm::test::grid_mesh(1, 1);
  mesh.points[2][1] = std::numeric_limits<double>::quiet_NaN();
  scm::write_mesh(dir.file("nan.obj"), mesh);
  const RawMesh back = scm::read_raw_mesh(dir.file("nan.obj"));
  CHECK(std::isnan(back.points[2][1]));
  const scm::TopologyReport report = scm::analyze_mesh(back);
  REQUIRE(!report.errors.empty());
  CHECK(report.errors[0] == "vertex 2 has NaN coordinates: fix or remove them before remeshing");
  record_robustness("readers", "a NaN coordinate", "nan.obj, written and read back",
                    "read as NaN, for validation to name: '" + excerpt(report.errors[0], dir) + "'");
}

// ---------------------------------------------------------------------------
// What the OBJ reader keeps (unlike OpenMesh's OBJ reader, see readers.h)

TEST_CASE("OBJ reader keeps every face as written and resolves all index forms", "[io]") {
  TempDir dir;
  const std::string path = dir.file("forms.obj");
  write_bytes(path,
              "# comment line\r\n"
              "mtllib x.mtl\n"
              "v 0 0 0\n"
              "v +1 0 0 1.0\n"         // optional w, leading '+'
              "v 0 1 0 0.5 0.5 0.5\n"  // vertex colour
              "vt 0 0\nvn 0 0 1\n"
              "g group\ns 1\nusemtl m\n"
              "v 1 1 1e-3 # trailing comment\n"
              "f 1/1/1 2//1 3/1\n"  // all corner forms
              "f -3 -2 -1\n"        // relative indices
              "f 1 2 2\n"           // repeated index: kept for validation
              "f 1 2 3 \\\n 4\n"    // continued line: one quad
              "f 1 2 9\n");         // out of range: kept for validation
  const RawMesh raw = scm::read_raw_mesh(path);
  REQUIRE(raw.points.size() == 4);
  CHECK(raw.points[3] == Vec3(1, 1, 1e-3));
  CHECK(raw.faces == std::vector<std::vector<int>>{{0, 1, 2}, {1, 2, 3}, {0, 1, 1}, {0, 1, 2, 3}, {0, 1, 8}});
  const scm::TopologyReport report = scm::analyze_mesh(raw);
  CHECK(report.n_repeated_index_faces == 1);
  CHECK(report.n_bad_indices == 1);
  CHECK(report.n_non_triangles == 1);
  record_robustness(
      "readers", "OBJ faces that only validation can judge", "a repeated, an out-of-range and a quad face",
      "kept as written (" + std::to_string(raw.faces.size()) + " faces); validation counts " +
          std::to_string(report.n_repeated_index_faces) + " repeated-index, " + std::to_string(report.n_bad_indices) +
          " bad-index, " + std::to_string(report.n_non_triangles) + " non-triangle");
}

TEST_CASE("OBJ lines cut off or malformed are Error(Io) naming file and line", "[io]") {
  TempDir dir;
  const std::string good = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::vector<scm::test::BadFileCase> cases = {
      {"v 0.5 1", "line 4: vertex 3 has only 2 coordinates"},
      {"v 0.5 1 abc", "line 4: cannot parse 'abc' as a coordinate"},
      {"f 1 2", "line 4: face 0 has only 2 corners"},
      {"f 1 2 ", "line 4: face 0 has only 2 corners"},
      {"f 1 2 x", "line 4: cannot parse face corner 'x'"},
      {"f 0 1 2", "vertex index 0 (OBJ indices start at 1)"},
      {"f 1 2 99999999999", "out of the supported index range"},
  };
  scm::test::check_read_errors(dir, "cut.obj", good, cases);
  for (const scm::test::BadFileCase& c : cases)
    record_robustness("readers", "an OBJ line cut off or malformed", std::string("'") + c.tail + "' as line 4",
                      std::string("Error(Io) naming the file, with '") + c.message_part + "'");
}

TEST_CASE("text files with a byte-order mark, long continued statements and unknown keywords", "[io]") {
  TempDir dir;
  const std::string bom = "\xEF\xBB\xBF";
  // A byte-order mark read as part of the first keyword would drop the
  // first vertex and shift every index after it.
  write_bytes(dir.file("bom.obj"), bom + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const RawMesh obj = scm::read_raw_mesh(dir.file("bom.obj"));
  CHECK(obj.points.size() == 3);
  CHECK(obj.faces == std::vector<std::vector<int>>{{0, 1, 2}});
  CHECK(obj.warnings.empty());
  record_robustness("readers", "a byte-order mark", "bom.obj",
                    "read as without it: " + std::to_string(obj.points.size()) + " vertices, " +
                        std::to_string(obj.faces.size()) + " face, " + std::to_string(obj.warnings.size()) +
                        " warnings");
  write_bytes(dir.file("bom.off"), bom + "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::size_t off_faces = scm::read_raw_mesh(dir.file("bom.off")).faces.size();
  CHECK(off_faces == 1);
  record_robustness("readers", "a byte-order mark", "bom.off",
                    "read as without it: " + std::to_string(off_faces) + " face");
  write_bytes(dir.file("bom.stl"), bom +
                                       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                       "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n");
  const std::size_t stl_faces = scm::read_raw_mesh(dir.file("bom.stl")).faces.size();
  CHECK(stl_faces == 1);
  record_robustness("readers", "a byte-order mark", "bom.stl (ASCII)",
                    "read as without it: " + std::to_string(stl_faces) + " face");

  // One face of 200,000 corners continued over 200,000 lines (joined in
  // linear time: quadratic joining took 45 s on 800 KB).
  const int n = 200000;
  std::string big = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (int i = 0; i < n; ++i) big += std::string(" ") + std::to_string(1 + i % 3) + " \\\n";
  big += "\n";
  write_bytes(dir.file("long.obj"), big);
  const RawMesh joined = scm::read_raw_mesh(dir.file("long.obj"));
  REQUIRE(joined.faces.size() == 1);
  CHECK(joined.faces[0].size() == static_cast<std::size_t>(n));
  CHECK(joined.faces[0][n - 1] == (n - 1) % 3);
  record_robustness("readers", "an OBJ statement continued over many lines", "one face over 200000 lines",
                    "read as one face of " + std::to_string(joined.faces[0].size()) + " corners");

  // A keyword OBJ does not define is skipped with a warning naming it.
  write_bytes(dir.file("odd.obj"), "v 0 0 0\nv 1 0 0\nvv 0 1 0\nv 0 1 0\nf 1 2 3\nfrobnicate\n");
  const RawMesh odd = scm::read_raw_mesh(dir.file("odd.obj"));
  CHECK(odd.points.size() == 3);
  REQUIRE(odd.warnings.size() == 1);
  CHECK(odd.warnings[0] == "2 line(s) with a keyword OBJ does not define skipped ('vv' on line 3)");
  record_robustness("readers", "an unknown OBJ keyword", "'vv' and 'frobnicate'",
                    "skipped with a warning: '" + excerpt(odd.warnings[0], dir) + "'");
}

TEST_CASE("counts that do not match the data are Error(Io): OFF with more faces, binary STL headed 'solid'", "[io]") {
  TempDir dir;
  write_bytes(dir.file("more.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n");
  const std::string more = read_error_message(dir.file("more.off"));
  CHECK(more.find("line 7: more data after the 3 vertices and 1 faces") != std::string::npos);
  record_refused("counts that do not match the data", "OFF declaring 1 face, holding 2", more, dir);
  write_bytes(dir.file("trailing_comment.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n# end\n\n");
  CHECK(scm::read_raw_mesh(dir.file("trailing_comment.off")).faces.size() == 1);

  // A binary STL whose header begins with "solid", one byte short: the
  // size is what is wrong, not ASCII syntax.
  std::string binary = "solid exported by a CAD tool";
  binary.resize(80, ' ');
  const std::uint32_t one = 1;
  binary.append(reinterpret_cast<const char*>(&one), 4);  // little-endian host assumed by this test
  binary.append(49, '\0');
  write_bytes(dir.file("short.stl"), binary);
  const std::string short_stl = read_error_message(dir.file("short.stl"));
  CHECK(short_stl.find("binary STL of the wrong size") != std::string::npos);
  record_refused("counts that do not match the data", "binary STL headed 'solid', one byte short", short_stl, dir);
}

// ---------------------------------------------------------------------------
// Truncated files

TEST_CASE("every truncated prefix of an OFF file is Error(Io)", "[io]") {
  // All indices of grid_mesh(2, 2) are single digits: a prefix can only end
  // in the middle of a value that is not the last face's last index, so
  // every prefix but the whole file (with or without its final newline) is
  // detectably incomplete.
  TempDir dir;
  const std::string full_path = dir.file("full.off");
  scm::write_mesh(full_path, scm::test::grid_mesh(2, 2));
  const std::string full = read_bytes(full_path);
  REQUIRE(full.back() == '\n');
  std::size_t lengths = 0, refused = 0;
  for (std::size_t n = 0; n + 1 < full.size(); ++n) {
    INFO("prefix of " << n << " bytes");
    const std::string path = dir.file("cut.off");
    write_bytes(path, full.substr(0, n));
    const ErrorCode code = read_error(path);
    CHECK(code == ErrorCode::Io);
    ++lengths;
    if (code == ErrorCode::Io) ++refused;
  }
  write_bytes(dir.file("no_newline.off"), full.substr(0, full.size() - 1));
  CHECK(scm::read_raw_mesh(dir.file("no_newline.off")).faces.size() == 8);
  record_truncations(
      "every truncation of an OFF file short of its last newline (" + std::to_string(lengths) + " lengths)", lengths,
      refused);
}

TEST_CASE("every truncated prefix of a binary PLY file is Error(Io)", "[io]") {
  TempDir dir;
  const std::string full_path = dir.file("full.ply");
  scm::write_mesh(full_path, scm::test::grid_mesh(2, 2));
  const std::string full = read_bytes(full_path);
  std::size_t lengths = 0, refused = 0;
  for (std::size_t n = 0; n < full.size(); ++n) {
    INFO("prefix of " << n << " bytes");
    const std::string path = dir.file("cut.ply");
    write_bytes(path, full.substr(0, n));
    const ErrorCode code = read_error(path);
    CHECK(code == ErrorCode::Io);
    ++lengths;
    if (code == ErrorCode::Io) ++refused;
  }
  record_truncations("every truncation of a binary PLY file (" + std::to_string(lengths) + " lengths)", lengths,
                     refused);
}

TEST_CASE("every truncated prefix of an ASCII PLY file is Error(Io)", "[io]") {
  // Written by hand: write_mesh writes binary PLY.
  TempDir dir;
  const std::string full =
      "ply\nformat ascii 1.0\ncomment by hand\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 255\n1 0 0 255\n1 1 0 255\n0 1 0 255\n3 0 1 2\n3 0 2 3\n";
  write_bytes(dir.file("full.ply"), full);
  const RawMesh raw = scm::read_raw_mesh(dir.file("full.ply"));
  CHECK(raw.points.size() == 4);
  CHECK(raw.faces == std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}});
  std::size_t lengths = 0, refused = 0;
  for (std::size_t n = 0; n + 1 < full.size(); ++n) {
    INFO("prefix of " << n << " bytes");
    const std::string path = dir.file("cut.ply");
    write_bytes(path, full.substr(0, n));
    const ErrorCode code = read_error(path);
    CHECK(code == ErrorCode::Io);
    ++lengths;
    if (code == ErrorCode::Io) ++refused;
  }
  record_truncations(
      "every truncation of an ASCII PLY file short of its last newline (" + std::to_string(lengths) + " lengths)",
      lengths, refused);
}

TEST_CASE("every truncated prefix of an STL file is Error(Io)", "[io]") {
  TempDir dir;
  const TriangleMesh mesh = scm::test::grid_mesh(1, 1);
  scm::write_mesh(dir.file("full.stl"), mesh);
  const std::string binary = read_bytes(dir.file("full.stl"));
  std::size_t lengths = 0, refused = 0;
  for (std::size_t n = 0; n < binary.size(); ++n) {
    INFO("binary prefix of " << n << " bytes");
    write_bytes(dir.file("cut.stl"), binary.substr(0, n));
    const ErrorCode code = read_error(dir.file("cut.stl"));
    CHECK(code == ErrorCode::Io);
    ++lengths;
    if (code == ErrorCode::Io) ++refused;
  }
  record_truncations("every truncation of a binary STL file (" + std::to_string(lengths) + " lengths)", lengths,
                     refused);
  const std::string ascii =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "endsolid s\n";
  write_bytes(dir.file("full_ascii.stl"), ascii);
  CHECK(scm::read_raw_mesh(dir.file("full_ascii.stl")).faces.size() == 1);
  lengths = refused = 0;
  for (std::size_t n = 0; n < ascii.find("endsolid") + 3; ++n) {
    INFO("ASCII prefix of " << n << " bytes");
    write_bytes(dir.file("cut.stl"), ascii.substr(0, n));
    const ErrorCode code = read_error(dir.file("cut.stl"));
    CHECK(code == ErrorCode::Io);
    ++lengths;
    if (code == ErrorCode::Io) ++refused;
  }
  record_truncations(
      "every truncation of an ASCII STL file short of its 'endsolid' (" + std::to_string(lengths) + " lengths)",
      lengths, refused);
}

TEST_CASE("a big-endian binary PLY is read", "[io]") {
  TempDir dir;
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put_be = [&](std::uint32_t bits) {
    for (int i = 3; i >= 0; --i) bytes.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
  };
  const float coords[9] = {0.5f, 0, 0, 1, 0.25f, 0, 0, 1, -2};
  for (float c : coords) {
    std::uint32_t bits;
    std::memcpy(&bits, &c, 4);
    put_be(bits);
  }
  bytes.push_back(3);
  for (std::uint32_t v : {0u, 1u, 2u}) put_be(v);
  write_bytes(dir.file("be.ply"), bytes);
  const RawMesh raw = scm::read_raw_mesh(dir.file("be.ply"));
  REQUIRE(raw.points.size() == 3);
  CHECK(raw.points[0] == Vec3(0.5, 0, 0));
  CHECK(raw.points[1] == Vec3(1, 0.25, 0));
  CHECK(raw.points[2] == Vec3(0, 1, -2));
  CHECK(raw.faces == std::vector<std::vector<int>>{{0, 1, 2}});
}

namespace {

/// Appends `value` as PLY scalar `type` in the given format ("ascii",
/// "binary_little_endian", "binary_big_endian").
void put_ply_value(std::string& out, const std::string& format, const std::string& type, double value) {
  if (format == "ascii") {
    std::ostringstream s;
    s.precision(17);
    if (type == "float" || type == "float32" || type == "double" || type == "float64") s << value;
    else s << static_cast<long long>(value);
    out += s.str() + " ";
    return;
  }
  unsigned char bytes[8];
  int size = 0;
  auto store = [&](const auto& v) {
    size = sizeof v;
    std::memcpy(bytes, &v, sizeof v);
  };
  if (type == "char" || type == "int8") store(static_cast<std::int8_t>(value));
  else if (type == "uchar" || type == "uint8") store(static_cast<std::uint8_t>(value));
  else if (type == "short" || type == "int16") store(static_cast<std::int16_t>(value));
  else if (type == "ushort" || type == "uint16") store(static_cast<std::uint16_t>(value));
  else if (type == "int" || type == "int32") store(static_cast<std::int32_t>(value));
  else if (type == "uint" || type == "uint32") store(static_cast<std::uint32_t>(value));
  else if (type == "float" || type == "float32") store(static_cast<float>(value));
  else store(value);
  const bool host_little = [] {
    const std::uint16_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 1;
  }();
  const bool want_little = format == "binary_little_endian";
  for (int i = 0; i < size; ++i) out.push_back(static_cast<char>(bytes[host_little == want_little ? i : size - 1 - i]));
}

const char* const kPlyTypes[] = {"char", "uchar", "int8",  "uint8",  "short", "ushort",  "int16",  "uint16",
                                 "int",  "uint",  "int32", "uint32", "float", "float32", "double", "float64"};
const char* const kPlyFormats[] = {"ascii", "binary_little_endian", "binary_big_endian"};

/// Two triangles on four points, with `extra` scalar properties of type
/// `extra_type` around the coordinates and after the face list, and the face
/// list stored with the given count and index types.
std::string ply_file(const std::string& format, const std::string& extra_type, const std::string& count_type,
                     const std::string& index_type, const Vec3 (&points)[4]) {
  std::string out = "ply\r\nformat " + format + " 1.0\ncomment  odd   spacing, CRLF and a trailing space \n" +
                    "element vertex 4\nproperty " + extra_type + " quality\nproperty float x\nproperty " + extra_type +
                    " s\nproperty double y\nproperty float z \nproperty " + extra_type +
                    " red\nelement face 2\nproperty list " + count_type + " " + index_type +
                    " vertex_indices\nproperty " + extra_type + " flags\nend_header\n";
  for (const Vec3& p : points) {
    put_ply_value(out, format, extra_type, 7);
    put_ply_value(out, format, "float", p[0]);
    put_ply_value(out, format, extra_type, 9);
    put_ply_value(out, format, "double", p[1]);
    put_ply_value(out, format, "float", p[2]);
    put_ply_value(out, format, extra_type, 100);
    if (format == "ascii") out += "\n";
  }
  for (const std::vector<int>& f : {std::vector<int>{0, 1, 2}, std::vector<int>{0, 2, 3}}) {
    put_ply_value(out, format, count_type, 3);
    for (int v : f) put_ply_value(out, format, index_type, v);
    put_ply_value(out, format, extra_type, 1);
    if (format == "ascii") out += "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("PLY layouts come back exactly, in ascii and both byte orders", "[io]") {
  // Extra properties of every type are read past, the face list takes any
  // integer type for its count and indices, and the header's odd spacing
  // does not shift the binary data.
  TempDir dir;
  const Vec3 points[4] = {Vec3(0.5, 0, 0), Vec3(1, 0.25, 0), Vec3(1, 1, -2), Vec3(0, 1, 4)};
  const std::vector<std::vector<int>> faces = {{0, 1, 2}, {0, 2, 3}};
  const std::string path = dir.file("layout.ply");
  for (const char* format : kPlyFormats) {
    for (const char* extra : kPlyTypes) {
      INFO(format << ", extra properties of type " << extra);
      write_bytes(path, ply_file(format, extra, "uchar", "int", points));
      const RawMesh raw = scm::read_raw_mesh(path);
      REQUIRE(raw.points.size() == 4);
      for (int v = 0; v < 4; ++v) CHECK(raw.points[v] == points[v]);
      CHECK(raw.faces == faces);
    }
    for (const char* count : {"uchar", "uint8", "char", "int8", "int", "uint", "int32", "uint32"})
      for (const char* index :
           {"char", "uchar", "int8", "uint8", "short", "ushort", "int16", "uint16", "int", "uint", "int32", "uint32"}) {
        INFO(format << ", face list " << count << " " << index);
        write_bytes(path, ply_file(format, "uchar", count, index, points));
        const RawMesh raw = scm::read_raw_mesh(path);
        CHECK(raw.points.size() == 4);
        CHECK(raw.faces == faces);
      }
  }
}

TEST_CASE("PLY layouts beyond the usual one are read: lists, integer coordinates, elements in any order", "[io]") {
  // A face element that lists its vertices after other properties and
  // comes first, integer coordinates, a list property on the vertices, an
  // element of edges after the faces.
  TempDir dir;
  for (const char* format : kPlyFormats) {
    INFO(format);
    std::string out = std::string("ply\nformat ") + format +
                      " 1.0\nelement face 2\nproperty ushort flags\nproperty list ushort uint vertex_indices\n"
                      "element vertex 4\nproperty short x\nproperty int y\nproperty list int double weights\n"
                      "property uchar z\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    for (const std::vector<int>& f : {std::vector<int>{0, 1, 2}, std::vector<int>{0, 2, 3}}) {
      put_ply_value(out, format, "ushort", 7);
      put_ply_value(out, format, "ushort", 3);
      for (int v : f) put_ply_value(out, format, "uint", v);
    }
    const int xyz[4][3] = {{0, 0, 0}, {-300, 2, 1}, {4, 70000, 255}, {1, 1, 9}};
    for (int v = 0; v < 4; ++v) {
      put_ply_value(out, format, "short", xyz[v][0]);
      put_ply_value(out, format, "int", xyz[v][1]);
      put_ply_value(out, format, "int", v);  // v weights
      for (int k = 0; k < v; ++k) put_ply_value(out, format, "double", 0.5);
      put_ply_value(out, format, "uchar", xyz[v][2]);
    }
    put_ply_value(out, format, "int", 0);
    put_ply_value(out, format, "int", 1);
    write_bytes(dir.file("m.ply"), out);
    const RawMesh raw = scm::read_raw_mesh(dir.file("m.ply"));
    REQUIRE(raw.points.size() == 4);
    for (int v = 0; v < 4; ++v) CHECK(raw.points[v] == Vec3(xyz[v][0], xyz[v][1], xyz[v][2]));
    CHECK(raw.faces == std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}});
  }
}

TEST_CASE("malformed PLY files are refused with Error(Io) naming the problem", "[io]") {
  TempDir dir;
  const std::string start = "ply\nformat binary_little_endian 1.0\n";
  const std::string ascii = "ply\nformat ascii 1.0\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string triangle = std::string(36, '\0');  // three vertices at the origin
  struct Case {
    std::string header;
    const char* message_part;
  };
  const Case cases[] = {
      // OpenMesh's reader crashed on this one and hung on the next.
      {start + "property float x\nelement vertex 1\n" + xyz + "end_header\n", "a property before any element"},
      {start + "element vertex 1\n" + xyz, "no 'end_header'"},
      {start + "element vertex 1\n" + xyz + "property float x\nend_header\n", "declares 'x' twice"},
      {start + "element vertex 1\n" + xyz + "element vertex 1\n" + xyz + "end_header\n",
       "the element 'vertex' is declared twice"},
      {start + "element vertex 1\n" + xyz + "frobnicate\nend_header\n", "unknown keyword 'frobnicate'"},
      {start + "element vertex 1 2\n" + xyz + "end_header\n", "expected 'element <name> <count>'"},
      {start + "element vertex 99999999999\n" + xyz + "end_header\n", "bad element count"},
      {start + "element vertex 2\n" + xyz + "end_header\n" + std::string(12, '\0'),
       "need at least 24 bytes, but the data has 12"},
      {"ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format"},
      {"plyx\n", "not a PLY file"},
      {start + "element vertex 3\n" + xyz + "element tristrips 1\nproperty list int int vertex_indices\nend_header\n",
       "triangle strips"},
      {start + "element vertex 3\nproperty float x\nproperty float y\nend_header\n",
       "lacks one of the properties x, y, z"},
      // Counts the bytes left cannot hold: refused before anything is sized by them.
      {start + "element vertex 3\n" + xyz + "element face 2000000000\nproperty list uchar int vertex_indices\n" +
           "end_header\n" + triangle + "\3" + std::string(12, '\0'),
       "declares 2000000000 'face' items, which need at least 26000000000 bytes, but the data has 13"},
      {start + "element vertex 3\n" + xyz + "element face 1\nproperty list int int vertex_indices\nend_header\n" +
           triangle + std::string("\x00\x94\x35\x77", 4) + std::string(12, '\0'),
       "a list of 2000000000 entries, but only 12 bytes are left"},
      {start + "element vertex 3\n" + xyz + "element face 1\nproperty list int int vertex_indices\nend_header\n" +
           triangle + "\xff\xff\xff\xff" + std::string(12, '\0'),
       "negative list count -1"},
      {ascii + "element vertex 3\n" + xyz + face + "end_header\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n",
       "PLY line 13: truncated: a list of 2000000000 entries"},
      {ascii + "element vertex 4294967295\n" + xyz + "end_header\n0 0 0\n", "more than a mesh index can hold"},
      {ascii + "element vertex 3\n" + xyz + "element points 4000000000\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
       "declares 4000000000 items but no properties"},
      // Values and counts that do not match the header.
      {ascii + "element vertex 3\n" + xyz + face + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n",
       "PLY line 14: data after the last element the header declares"},
      {start + "element vertex 3\n" + xyz + face + "end_header\n" + triangle + "\3" + std::string(12, '\0') + "x",
       "1 bytes after the last element the header declares"},
      {ascii + "element vertex 3\n" + xyz + face + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n",
       "PLY line 13: bad vertex index '1.5' (the header declares an integer type)"},
      {ascii + "element vertex 3\n" + xyz + face + "end_header\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
       "PLY line 11: bad value 'zero'"},
      {ascii + "element vertex 3\n" + xyz + "element face 1\nproperty list uchar float vertex_indices\nend_header\n",
       "face indices are floating point"},
      {ascii + "element vertex 3\n" + xyz + "element face 1\nproperty list float int vertex_indices\nend_header\n",
       "floating-point count type"},
      {ascii + "element vertex 3\n" + xyz + "element face 1\nproperty int flags\nend_header\n",
       "no list property 'vertex_indices'"},
      {ascii + "element vertex 3\n" + xyz + face + "end_header\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "PLY line 13: face 0 has 2 corners"},
  };
  for (const Case& c : cases) {
    INFO(c.header);
    write_bytes(dir.file("bad.ply"), c.header);
    const std::string message = read_error_message(dir.file("bad.ply"));
    INFO(message);
    CHECK(message.find(c.message_part) != std::string::npos);
    record_refused("a malformed PLY file", c.message_part, message, dir);
  }
}

TEST_CASE("OFF variants: header on one line, comments, colours, CRLF; binary and 4D refused", "[io]") {
  TempDir dir;
  write_bytes(dir.file("c.off"),
              "COFF 3 1 0 # counts on the header line\r\n"
              "# a comment\r\n"
              "0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\r\n\r\n0 1 0 0 0 255 255\r\n"
              "3 0 1 2 0.5 0.5 0.5\r\n");
  const RawMesh raw = scm::read_raw_mesh(dir.file("c.off"));
  CHECK(raw.points.size() == 3);
  CHECK(raw.points[1] == Vec3(1, 0, 0));
  CHECK(raw.faces == std::vector<std::vector<int>>{{0, 1, 2}});

  write_bytes(dir.file("b.off"), "OFF BINARY\n");
  const std::string binary = read_error_message(dir.file("b.off"));
  CHECK(binary.find("binary OFF is not supported") != std::string::npos);
  write_bytes(dir.file("4.off"), "4OFF\n1 0 0\n0 0 0 0\n");
  const std::string four_d = read_error_message(dir.file("4.off"));
  CHECK(four_d.find("only 3D OFF") != std::string::npos);
  write_bytes(dir.file("x.off"), "OFX\n1 0 0\n0 0 0\n");
  const std::string not_off = read_error_message(dir.file("x.off"));
  CHECK(not_off.find("not an OFF file") != std::string::npos);
  write_bytes(dir.file("f.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  const std::string two_corners = read_error_message(dir.file("f.off"));
  CHECK(two_corners.find("face 0 has 2 corners") != std::string::npos);
  record_refused("an unsupported or malformed OFF file", "binary OFF", binary, dir);
  record_refused("an unsupported or malformed OFF file", "4D OFF", four_d, dir);
  record_refused("an unsupported or malformed OFF file", "header 'OFX'", not_off, dir);
  record_refused("an unsupported or malformed OFF file", "a face of 2 corners", two_corners, dir);
}

// ---------------------------------------------------------------------------
// Files that are not there or not meshes

TEST_CASE("missing files, directories, empty files and unknown extensions are Error(Io) naming the path", "[io]") {
  TempDir dir;
  const std::string missing = dir.file("missing.obj");
  const std::string message = read_error_message(missing);
  CHECK(message == missing + ": no such file");

  const std::string directory = read_error_message(dir.file(""));
  CHECK(directory.find("is a directory") != std::string::npos);

  write_bytes(dir.file("empty.ply"), "");
  const std::string empty = read_error_message(dir.file("empty.ply"));
  CHECK(empty == dir.file("empty.ply") + ": the file is empty (0 bytes)");

  write_bytes(dir.file("mesh.xyz"), "v 0 0 0\n");
  const std::string unknown = read_error_message(dir.file("mesh.xyz"));
  CHECK(unknown ==
        dir.file("mesh.xyz") + ": unknown mesh format '.xyz': use .obj, .ply, .off, .stl, .gltf, .glb or .drc");
  write_bytes(dir.file("noext"), "v 0 0 0\n");
  const std::string no_extension = read_error_message(dir.file("noext"));
  CHECK(no_extension.find("no file extension") != std::string::npos);
  const std::string not_a_mesh = "a path that is no mesh file: missing, a directory, empty, of no known format";
  record_refused(not_a_mesh, "missing.obj", message, dir);
  // Its message names only the directory, whose path changes from run to run: what follows the path.
  record_robustness("readers", not_a_mesh, "a directory",
                    "Error(Io): '" + directory.substr(directory.rfind(": ") + 2) + "'");
  record_refused(not_a_mesh, "empty.ply (0 bytes)", empty, dir);
  record_refused(not_a_mesh, "mesh.xyz", unknown, dir);
  record_refused(not_a_mesh, "noext", no_extension, dir);

  std::string refused_output;
  try {
    scm::write_mesh(dir.file("out.xyz"), scm::test::grid_mesh(1, 1));
    FAIL("write_mesh accepted .xyz");
  } catch (const scm::Error& e) {
    CHECK(e.code() == ErrorCode::Io);
    refused_output = e.what();
  }
  std::vector<std::string> names = dir.entries();
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"empty.ply", "mesh.xyz", "noext"});  // nothing for out.xyz
  record_robustness("outputs", "an output of no known format", "write_mesh to out.xyz",
                    "Error(Io), nothing written: '" + excerpt(refused_output, dir) + "'");
}

TEST_CASE("file_extension is the lower-case suffix without the dot", "[io]") {
  CHECK(scm::file_extension("a/b/mesh.OBJ") == "obj");
  CHECK(scm::file_extension("mesh.Ply") == "ply");
  CHECK(scm::file_extension("archive.tar.gz") == "gz");
  CHECK(scm::file_extension("noext") == "");
  CHECK(scm::file_extension("dir.d/noext") == "");
  CHECK(scm::file_extension(".hidden") == "");
  CHECK(scm::file_extension("") == "");
}

// ---------------------------------------------------------------------------
// Atomic writes

TEST_CASE("a successful write leaves only the target, no temporary file", "[io]") {
  TempDir dir;
  for (const char* name : {"m.obj", "m.off", "m.ply", "m.stl"}) scm::write_mesh(dir.file(name), awkward_mesh());
  std::vector<std::string> names = dir.entries();
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"m.obj", "m.off", "m.ply", "m.stl"});
  // Overwriting replaces the old file.
  scm::write_mesh(dir.file("m.obj"), scm::test::grid_mesh(1, 1));
  CHECK(scm::read_raw_mesh(dir.file("m.obj")).faces.size() == 2);
  CHECK(dir.entries().size() == 4);
}

TEST_CASE("a failed write leaves no target and no temporary file", "[io]") {
  TempDir dir;
  SECTION("into a directory that does not exist") {
    const std::string target = dir.file("no/such/dir/m.obj");
    std::string message;
    try {
      scm::write_mesh(target, scm::test::grid_mesh(1, 1));
      FAIL("no error");
    } catch (const scm::Error& e) {
      CHECK(e.code() == ErrorCode::Io);
      CHECK(std::string(e.what()).find(target) == 0);  // names the target, not the temporary
      message = e.what();
    }
    CHECK(dir.entries().empty());
    record_robustness("outputs", "a write that fails", "into a directory that does not exist",
                      "Error(Io) naming the target, nothing left behind: '" + excerpt(message, dir) + "'");
  }
  SECTION("a writer that throws after writing part of the file") {
    write_bytes(dir.file("keep.obj"), "old content");
    std::string seen_temporary, message;
    try {
      scm::write_file_atomically(dir.file("keep.obj"), [&](const std::string& temporary) {
        seen_temporary = temporary;
        write_bytes(temporary, "half");
        throw std::runtime_error("disk full");
      });
      FAIL("no error");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "disk full");  // rethrown as it was
      message = e.what();
    }
    CHECK(fs::path(seen_temporary).parent_path() == fs::path(dir.file("keep.obj")).parent_path());
    CHECK(!fs::exists(seen_temporary));
    CHECK(read_bytes(dir.file("keep.obj")) == "old content");  // the old file is untouched
    CHECK(dir.entries() == std::vector<std::string>{"keep.obj"});
    record_robustness(
        "outputs", "a write that fails", "a writer that throws after writing part of the file",
        "its exception passed on as it was ('" + message + "'); the old file untouched, the temporary removed");
  }
  SECTION("a mesh with an index out of range is refused before anything is written") {
    TriangleMesh bad = scm::test::grid_mesh(1, 1);
    bad.triangles[1][2] = 7;
    std::string message;
    try {
      scm::write_mesh(dir.file("bad.ply"), bad);
      FAIL("no error");
    } catch (const scm::Error& e) {
      CHECK(e.code() == ErrorCode::InvalidArgument);
      CHECK(std::string(e.what()) == "write_mesh: triangle 1 references vertex 7, but the mesh has 4 vertices");
      message = e.what();
    }
    CHECK(dir.entries().empty());
    record_robustness("outputs", "a write that fails", "a mesh with an index out of range",
                      "Error(InvalidArgument) before anything is written: '" + excerpt(message, dir) + "'");
  }
}
