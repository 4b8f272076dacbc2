// Per-vertex texture coordinates and normals in mesh files: round trips
// (exact for OBJ and PLY in ascii and binary), every PLY naming and type of
// texture coordinates, what is dropped with a warning (UV seams, corners
// without values, incomplete PLY sets) and what is an error (a vt / vn
// index naming no earlier line), and camel_b's per-vertex vt.
#include "scm/io/mesh_io.h"

#include "scm/core/error.h"
#include "scm/topology/validate.h"
#include "support/read_errors.h"
#include "support/temp_files.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using scm::ErrorCode;
using scm::RawMesh;
using scm::TriangleMesh;
using scm::Vec2;
using scm::Vec3;
using scm::VertexAttributes;

namespace {

using scm::test::read_bytes;
using scm::test::TempDir;
using scm::test::write_bytes;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
double as_float(double v) { return static_cast<double>(static_cast<float>(v)); }

/// A curved grid with texture coordinates and unit normals that need all 17
/// digits (thirds, sevenths, a large offset, a negative zero).
struct AttributedMesh {
  TriangleMesh mesh;
  VertexAttributes attributes;
};

AttributedMesh attributed_grid() {
  AttributedMesh m;
  m.mesh = scm::test::grid_mesh(4, 3, 1.0 / 3.0, 2.0 / 7.0);
  for (std::size_t v = 0; v < m.mesh.points.size(); ++v) {
    Vec3& p = m.mesh.points[v];
    p[2] = std::sin(static_cast<double>(v)) / 7.0;
    m.attributes.texcoords.emplace_back(p[0] * 3.0 + 1.0 / 3.0, 12345.678901234567 - p[1]);
    Vec3 n(std::cos(static_cast<double>(v)) / 11.0, -p[1], 1.0);
    m.attributes.normals.push_back(n / n.norm());
  }
  m.attributes.texcoords[0][1] = -0.0;
  return m;
}

std::vector<std::vector<int>> as_faces(const TriangleMesh& m) {
  std::vector<std::vector<int>> faces;
  for (const auto& t : m.triangles) faces.push_back({t[0], t[1], t[2]});
  return faces;
}

using scm::test::read_error_message;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Appends `value` as PLY scalar `type`: ascii text or little-endian binary.
void put_ply(std::string& out, bool ascii, const std::string& type, double value) {
  if (ascii) {
    std::ostringstream s;
    s.precision(17);
    if (type == "float" || type == "double") s << value;
    else s << static_cast<long long>(value);
    out += s.str() + " ";
    return;
  }
  auto put = [&](const auto& v) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);  // little-endian host assumed by this test
    out.append(reinterpret_cast<const char*>(bytes), sizeof v);
  };
  if (type == "float") put(static_cast<float>(value));
  else if (type == "double") put(value);
  else if (type == "uchar") put(static_cast<std::uint8_t>(value));
  else if (type == "short") put(static_cast<std::int16_t>(value));
  else put(static_cast<std::int32_t>(value));
}

struct PlyProperty {
  std::string type, name;
};

/// Two triangles on four points; vertex `v` gets x y z = points[v] and, for
/// every other listed property, value(v, property index).
std::string ply_with(bool ascii, const std::vector<PlyProperty>& properties, const Vec3 (&points)[4],
                     double (*value)(int v, int k)) {
  std::string out =
      std::string("ply\nformat ") + (ascii ? "ascii" : "binary_little_endian") + " 1.0\nelement vertex 4\n";
  for (const PlyProperty& p : properties) out += "property " + p.type + " " + p.name + "\n";
  out += "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < 4; ++v) {
    for (std::size_t k = 0; k < properties.size(); ++k) {
      const std::string& name = properties[k].name;
      const double x = name == "x"   ? points[v][0]
                       : name == "y" ? points[v][1]
                       : name == "z" ? points[v][2]
                                     : value(v, static_cast<int>(k));
      put_ply(out, ascii, properties[k].type, x);
    }
    if (ascii) out += "\n";
  }
  for (const std::vector<int>& f : {std::vector<int>{0, 1, 2}, std::vector<int>{0, 2, 3}}) {
    put_ply(out, ascii, "uchar", 3);
    for (int v : f) put_ply(out, ascii, "int", v);
    if (ascii) out += "\n";
  }
  return out;
}

const Vec3 kQuad[4] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};

/// Values no float holds exactly, different per vertex and property.
double odd_value(int v, int k) { return 0.1 * (v + 1) + k / 3.0; }

}  // namespace

// ---------------------------------------------------------------------------
// Round trips

TEST_CASE("OBJ round trip keeps texture coordinates and normals bit for bit", "[io][attributes]") {
  TempDir dir;
  const AttributedMesh m = attributed_grid();
  const std::string path = dir.file("m.obj");
  scm::write_mesh(path, m.mesh, m.attributes);
  CHECK(contains(read_bytes(path), "\nf 1/1/1 2/2/2 7/7/7\n"));  // grid_mesh(4, 3)'s first triangle is (0, 1, 6)
  const RawMesh back = scm::read_raw_mesh(path);
  CHECK(back.warnings.empty());
  CHECK(back.faces == as_faces(m.mesh));
  REQUIRE(back.texcoords.size() == m.mesh.points.size());
  REQUIRE(back.normals.size() == m.mesh.points.size());
  for (std::size_t v = 0; v < m.mesh.points.size(); ++v) {
    for (int k = 0; k < 2; ++k) CHECK(same_bits(back.texcoords[v][k], m.attributes.texcoords[v][k]));
    for (int k = 0; k < 3; ++k) CHECK(same_bits(back.normals[v][k], m.attributes.normals[v][k]));
  }
}

TEST_CASE("OBJ with one attribute: faces a/a for texture coordinates, a//a for normals", "[io][attributes]") {
  TempDir dir;
  const AttributedMesh m = attributed_grid();
  VertexAttributes only_uv, only_normals;
  only_uv.texcoords = m.attributes.texcoords;
  only_normals.normals = m.attributes.normals;

  scm::write_mesh(dir.file("uv.obj"), m.mesh, only_uv);
  const std::string uv_text = read_bytes(dir.file("uv.obj"));
  CHECK(contains(uv_text, "\nf 1/1 2/2 7/7\n"));
  CHECK(!contains(uv_text, "\nvn "));
  const RawMesh uv = scm::read_raw_mesh(dir.file("uv.obj"));
  CHECK(uv.texcoords == m.attributes.texcoords);
  CHECK(uv.normals.empty());

  scm::write_mesh(dir.file("n.obj"), m.mesh, only_normals);
  const std::string n_text = read_bytes(dir.file("n.obj"));
  CHECK(contains(n_text, "\nf 1//1 2//2 7//7\n"));
  CHECK(!contains(n_text, "\nvt "));
  const RawMesh n = scm::read_raw_mesh(dir.file("n.obj"));
  CHECK(n.normals == m.attributes.normals);
  CHECK(n.texcoords.empty());

  // No attributes: byte for byte what write_mesh without them writes.
  scm::write_mesh(dir.file("none.obj"), m.mesh, VertexAttributes{});
  scm::write_mesh(dir.file("plain.obj"), m.mesh);
  CHECK(read_bytes(dir.file("none.obj")) == read_bytes(dir.file("plain.obj")));
  CHECK(scm::read_raw_mesh(dir.file("plain.obj")).texcoords.empty());
}

TEST_CASE("binary PLY round trip: double properties written and read back exactly", "[io][attributes]") {
  TempDir dir;
  const AttributedMesh m = attributed_grid();
  const std::string path = dir.file("m.ply");
  scm::write_mesh(path, m.mesh, m.attributes);
  const std::string text = read_bytes(path);
  CHECK(contains(text, "property double nx\nproperty double ny\nproperty double nz\n"));
  CHECK(contains(text, "property double s\nproperty double t\n"));
  const RawMesh back = scm::read_raw_mesh(path);
  CHECK(back.warnings.empty());
  CHECK(back.faces == as_faces(m.mesh));
  REQUIRE(back.texcoords.size() == m.mesh.points.size());
  REQUIRE(back.normals.size() == m.mesh.points.size());
  for (std::size_t v = 0; v < m.mesh.points.size(); ++v) {
    for (int k = 0; k < 3; ++k) CHECK(same_bits(back.points[v][k], m.mesh.points[v][k]));
    for (int k = 0; k < 2; ++k) CHECK(same_bits(back.texcoords[v][k], m.attributes.texcoords[v][k]));
    for (int k = 0; k < 3; ++k) CHECK(same_bits(back.normals[v][k], m.attributes.normals[v][k]));
  }

  // Only one attribute: the other is neither written nor read.
  VertexAttributes only_normals;
  only_normals.normals = m.attributes.normals;
  scm::write_mesh(dir.file("n.ply"), m.mesh, only_normals);
  CHECK(!contains(read_bytes(dir.file("n.ply")), "property double s"));
  const RawMesh n = scm::read_raw_mesh(dir.file("n.ply"));
  CHECK(n.texcoords.empty());
  CHECK(n.normals.size() == m.mesh.points.size());
}

TEST_CASE("PLY texture coordinates under every name, normals, ascii and binary, of every type", "[io][attributes]") {
  // Properties the reader does not use sit between them to check that
  // everything stays aligned. Binary floats come back as floats, ASCII text
  // (17 digits here) and doubles exactly, integer types as their integers.
  TempDir dir;
  const char* const kPairs[][2] = {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  for (bool ascii : {true, false})
    for (const char* type : {"float", "double", "short", "uint"})
      for (const auto& pair : kPairs) {
        INFO((ascii ? "ascii" : "binary") << ", " << type << ", " << pair[0] << " " << pair[1]);
        const std::vector<PlyProperty> props = {
            {"float", "x"}, {type, pair[0]}, {"uchar", "red"},     {"double", "y"}, {type, "nx"},
            {"float", "z"}, {type, "ny"},    {"short", "quality"}, {type, pair[1]}, {type, "nz"}};
        const std::string path = dir.file("a.ply");
        write_bytes(path, ply_with(ascii, props, kQuad, odd_value));
        const RawMesh raw = scm::read_raw_mesh(path);
        CHECK(raw.warnings.empty());
        REQUIRE(raw.points.size() == 4);
        REQUIRE(raw.texcoords.size() == 4);
        REQUIRE(raw.normals.size() == 4);
        for (int v = 0; v < 4; ++v) {
          CHECK(raw.points[v] == kQuad[v]);
          // Component by component: GCC 12.2 at -O2 miscompiles the
          // float rounding of a whole vector (it drops the round trip).
          const auto stored = [&](double x) {
            const std::string t = type;
            return t == "short" || t == "uint" ? std::trunc(x) : t == "float" && !ascii ? as_float(x) : x;
          };
          const int uv_at[2] = {1, 8}, normal_at[3] = {4, 6, 9};
          for (int k = 0; k < 2; ++k) CHECK(same_bits(raw.texcoords[v][k], stored(odd_value(v, uv_at[k]))));
          for (int k = 0; k < 3; ++k) CHECK(same_bits(raw.normals[v][k], stored(odd_value(v, normal_at[k]))));
        }
        CHECK(raw.faces == std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}});
      }
}

TEST_CASE("incomplete PLY attributes are dropped with a warning, the geometry kept", "[io][attributes]") {
  // Half a texture pair or two of three normal components have nothing to
  // pair with.
  TempDir dir;
  struct Case {
    std::vector<PlyProperty> extra;
    bool texcoords, normals;
    const char* warning;
  };
  const Case cases[] = {
      {{{"float", "nx"}, {"float", "ny"}, {"float", "s"}, {"float", "t"}},
       true,
       false,
       "normals dropped: the PLY vertex element lacks one of nx, ny, nz"},
      {{{"float", "nx"}, {"float", "ny"}, {"float", "nz"}, {"float", "s"}},
       false,
       true,
       "texture coordinates dropped: the PLY vertex element has only one of 's', 't'"},
      {{{"float", "texture_u"}},
       false,
       false,
       "texture coordinates dropped: the PLY vertex element has only one of 'texture_u', 'texture_v'"},
  };
  for (bool ascii : {true, false})
    for (const Case& c : cases) {
      INFO((ascii ? "ascii: " : "binary: ") << c.warning);
      std::vector<PlyProperty> props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
      props.insert(props.end(), c.extra.begin(), c.extra.end());
      write_bytes(dir.file("w.ply"), ply_with(ascii, props, kQuad, odd_value));
      const RawMesh raw = scm::read_raw_mesh(dir.file("w.ply"));
      REQUIRE(raw.points.size() == 4);
      for (int v = 0; v < 4; ++v) CHECK(raw.points[v] == kQuad[v]);
      CHECK(raw.texcoords.size() == (c.texcoords ? 4u : 0u));
      CHECK(raw.normals.size() == (c.normals ? 4u : 0u));
      REQUIRE(raw.warnings.size() == 1);
      CHECK(contains(raw.warnings[0], c.warning));
      CHECK(contains(raw.warnings[0], "the remesh has none"));
    }
}

TEST_CASE("OFF and STL cannot hold the attributes: geometry only, as without them", "[io][attributes]") {
  TempDir dir;
  const AttributedMesh m = attributed_grid();
  for (const char* ext : {"off", "stl"}) {
    INFO(ext);
    const std::string with = dir.file(std::string("with.") + ext), without = dir.file(std::string("without.") + ext);
    scm::write_mesh(with, m.mesh, m.attributes);
    scm::write_mesh(without, m.mesh);
    CHECK(read_bytes(with) == read_bytes(without));
    const RawMesh back = scm::read_raw_mesh(with);
    CHECK(back.texcoords.empty());
    CHECK(back.normals.empty());
  }
}

TEST_CASE("write_mesh refuses attributes that are not one per vertex, and writes nothing", "[io][attributes]") {
  TempDir dir;
  AttributedMesh m = attributed_grid();
  m.attributes.normals.pop_back();
  for (const char* name : {"bad.obj", "bad.ply", "bad.off"}) {
    INFO(name);
    try {
      scm::write_mesh(dir.file(name), m.mesh, m.attributes);
      FAIL("no error for normals that are not one per vertex");
    } catch (const scm::Error& e) {
      CHECK(e.code() == ErrorCode::InvalidArgument);
      CHECK(contains(e.what(), "19 normals for 20 vertices"));
    }
    CHECK(!fs::exists(dir.file(name)));
  }
}

// ---------------------------------------------------------------------------
// OBJ: per-vertex or not

TEST_CASE("OBJ vt / vn are per-vertex when values agree, whatever the indices", "[io][attributes]") {
  // One vt per corner with equal values (as many exporters write), vn by
  // relative index, and "vt u" with v defaulting to 0.
  TempDir dir;
  write_bytes(dir.file("c.obj"),
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
              "vt 0.1 0.2\nvt 0.3 0.4\nvt 0.5 0.6\n"
              "vn 0 0 1\nvn 0 0.6 0.8\n"
              "vt 0.1 0.2\nvt 0.5 0.6\nvt 0.7\n"
              "f 1/1/1 2/2/1 3/3/2\n"
              "f 1/-3/-2 3/-2/-1 4/-1/-2\n");
  const RawMesh raw = scm::read_raw_mesh(dir.file("c.obj"));
  CHECK(raw.warnings.empty());
  CHECK(raw.texcoords == std::vector<Vec2>{Vec2(0.1, 0.2), Vec2(0.3, 0.4), Vec2(0.5, 0.6), Vec2(0.7, 0)});
  CHECK(raw.normals == std::vector<Vec3>{Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0.6, 0.8), Vec3(0, 0, 1)});
}

TEST_CASE("an OBJ UV seam drops the texture coordinates with a warning, not the file", "[io][attributes]") {
  TempDir dir;
  // Vertex 2 (0-based) has vt (0.5, 0.5) in the first face and (0.9, 0.5) in
  // the second: a seam. The normals are per-vertex and stay.
  write_bytes(dir.file("seam.obj"),
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
              "vt 0 0\nvt 1 0\nvt 0.5 0.5\nvt 0.9 0.5\nvt 0 1\n"
              "vn 0 0 1\n"
              "f 1/1/1 2/2/1 3/3/1\n"
              "f 1/1/1 3/4/1 4/5/1\n");
  const RawMesh raw = scm::read_raw_mesh(dir.file("seam.obj"));
  CHECK(raw.points.size() == 4);
  CHECK(raw.faces == std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}});
  CHECK(raw.texcoords.empty());
  CHECK(raw.normals.size() == 4);
  REQUIRE(raw.warnings.size() == 1);
  CHECK(raw.warnings[0] ==
        "texture coordinates dropped: vertex 2 has 2 different ones (a UV seam); the remesh has none");
  scm::require_disk(raw);  // the geometry is a valid disk all the same

  // Split normals (a crease) are dropped the same way.
  write_bytes(dir.file("crease.obj"),
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 1 0\nvn 1 0 0\n"
              "f 1//1 2//1 3//1\nf 1//2 3//3 4//2\n");
  const RawMesh crease = scm::read_raw_mesh(dir.file("crease.obj"));
  CHECK(crease.normals.empty());
  REQUIRE(crease.warnings.size() == 1);
  CHECK(contains(crease.warnings[0], "normals dropped: vertex 0 has 2 different ones"));
}

TEST_CASE("OBJ corners without a vt while others have one: texture coordinates dropped", "[io][attributes]") {
  TempDir dir;
  write_bytes(dir.file("mixed.obj"),
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
              "f 1/1 2/2 3/3\nf 1 3 4\n");
  const RawMesh raw = scm::read_raw_mesh(dir.file("mixed.obj"));
  CHECK(raw.texcoords.empty());
  REQUIRE(raw.warnings.size() == 1);
  CHECK(raw.warnings[0] ==
        "texture coordinates dropped: face 1 gives none at its corner 0 while other corners do; the remesh has none");

  // vt lines no face uses: nothing to attach them to.
  write_bytes(dir.file("unused.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nf 1 2 3\n");
  const RawMesh unused = scm::read_raw_mesh(dir.file("unused.obj"));
  CHECK(unused.texcoords.empty());
  REQUIRE(unused.warnings.size() == 1);
  CHECK(contains(unused.warnings[0], "2 'vt' lines are not used by any face"));
}

TEST_CASE("OBJ vt / vn indices naming no earlier line are Error(Io) with the line", "[io][attributes]") {
  TempDir dir;
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvn 0 0 1\n";
  scm::test::check_read_errors(
      dir, "bad.obj", head,
      {
          {"f 1/1 2/2 3/3\n",
           "line 7: face corner '3/3' references texture coordinate 3, but 2 'vt' lines come before"},
          {"f 1/1 2/2 3/-3\n", "line 7: face corner '3/-3' references texture coordinate -3"},
          {"f 1//1 2//1 3//2\n", "line 7: face corner '3//2' references normal 2, but 1 'vn' lines come before"},
          {"f 1/0 2/1 3/1\n", "cannot parse the texture coordinate index of face corner '1/0'"},
          {"f 1/1/x 2/1 3/1\n", "cannot parse the normal index of face corner '1/1/x'"},
          {"f 1/1/ 2/1 3/1\n", "a '/' with no normal index after it"},
          {"vt\n", "line 7: texture coordinate 2 has no values"},
          {"vt 0.5 abc\n", "line 7: cannot parse 'abc' as a texture coordinate"},
          {"vn 0 1\n", "line 7: normal 1 has only 2 coordinates"},
      });
  // A vt defined only after the face that uses it is out of range too.
  write_bytes(dir.file("late.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\nvt 0 0\n");
  CHECK(
      contains(read_error_message(dir.file("late.obj")), "line 4: face corner '1/1' references texture coordinate 1"));
}

// ---------------------------------------------------------------------------
// The shared corpus

TEST_CASE("camel_b.obj comes with 2032 per-vertex texture coordinates", "[io][attributes][corpus]") {
  const std::string relative = "disk/camel_b.obj";
  const auto path = scm::test::shared_corpus_file(relative);
  SKIP_WITHOUT_SHARED_CORPUS(path, relative);
  const RawMesh raw = scm::read_raw_mesh(*path);
  CHECK(raw.warnings.empty());
  CHECK(raw.points.size() == 2032);
  CHECK(raw.texcoords.size() == 2032);
  CHECK(raw.normals.empty());
  CHECK(raw.texcoords[0] == Vec2(68.389594, -2.440819));  // the file's first vt line
  // require_disk keeps every vertex of camel_b: the attributes stay aligned.
  const TriangleMesh disk = scm::require_disk(raw);
  const VertexAttributes a = scm::disk_attributes(raw);
  CHECK(a.texcoords.size() == disk.points.size());
  CHECK(a.texcoords == raw.texcoords);
}
