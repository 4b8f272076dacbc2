// The Draco coding of the base mesh: exact round trips in the original
// vertex, triangle and corner order; streams written here with libdraco
// directly (independently of the encoder's choices) that the decoder must
// read or refuse; truncated, corrupted and hostile bytes.
#include "format/draco_base.h"
#include "format/decode_failure.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <draco/compression/config/compression_shared.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>
#include <zlib.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace scm;

namespace {

using Bytes = std::vector<std::uint8_t>;

struct GridMesh {
  std::vector<GridPoint> points;
  std::vector<Triangle> triangles;
};

// n x n jittered quads over [0, 2^bits - 1]^2 with a wavy z, two triangles
// each (2 n^2 triangles, (n+1)^2 vertices). Shuffled: the vertex order, the
// triangle order and the first corner of every triangle are random (the
// orientation is kept), so nothing can come back in order by accident.
GridMesh grid_base(int n, int bits, bool shuffled, std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  const int side = n + 1;
  std::vector<int> id(static_cast<std::size_t>(side * side));
  std::iota(id.begin(), id.end(), 0);
  if (shuffled) std::shuffle(id.begin(), id.end(), rng);
  const double cell = (std::ldexp(1.0, bits) - 1.0) / n;
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  GridMesh m;
  m.points.resize(id.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = i == 0 || i == n ? i : i + jitter(rng), y = j == 0 || j == n ? j : j + jitter(rng);
      const double z = 0.5 + 0.4 * std::sin(0.7 * i) * std::cos(0.4 * j);
      m.points[static_cast<std::size_t>(id[static_cast<std::size_t>(j * side + i)])] = {
          static_cast<std::int32_t>(std::lround(x * cell)), static_cast<std::int32_t>(std::lround(y * cell)),
          static_cast<std::int32_t>(std::lround(z * n * cell))};
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      auto v = [&](int a, int b) { return id[static_cast<std::size_t>((j + b) * side + i + a)]; };
      m.triangles.push_back({v(0, 0), v(1, 0), v(1, 1)});
      m.triangles.push_back({v(0, 0), v(1, 1), v(0, 1)});
    }
  if (shuffled) {
    std::shuffle(m.triangles.begin(), m.triangles.end(), rng);
    for (Triangle& t : m.triangles) std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
  }
  return m;
}

std::size_t raw_size(const GridMesh& m) { return 12 * m.points.size() + 12 * m.triangles.size(); }

// The raw BASE arrays (i32[3] x V, u32[3] x F).
Bytes raw_arrays(const GridMesh& m) {
  Bytes raw;
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) raw.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  for (const GridPoint& p : m.points)
    for (std::int32_t q : p) u32(static_cast<std::uint32_t>(q));
  for (const Triangle& t : m.triangles)
    for (int v : t) u32(static_cast<std::uint32_t>(v));
  return raw;
}

std::size_t deflated(const Bytes& raw) {
  uLongf n = compressBound(static_cast<uLong>(raw.size()));
  Bytes out(n);
  REQUIRE(compress2(out.data(), &n, raw.data(), static_cast<uLong>(raw.size()), 9) == Z_OK);
  return n;
}

void check_round_trip(const GridMesh& m) {
  const Bytes bytes = encode_base_draco(m.points, m.triangles);
  const DracoGridBase back = decode_base_draco(bytes.data(), bytes.size(), static_cast<std::uint32_t>(m.points.size()),
                                               static_cast<std::uint32_t>(m.triangles.size()));
  CHECK(back.grid_points == m.points);
  CHECK(back.triangles == m.triangles);
}

// Decoding throws ScmDecodeFailure(CorruptChunk) (the BASE chunk's bytes
// are not a base mesh) whose message names the fault, `why`.
template <typename Decode>
void refused(Decode decode, const std::string& why) {
  INFO("expected: " << why);
  try {
    decode();
    FAIL("decoded without an error");
  } catch (const ScmDecodeFailure& e) {
    CHECK(e.code() == ScmDecodeError::CorruptChunk);
    CHECK_THAT(e.what(), Catch::Contains(why));
  }
}

void refused(const Bytes& b, std::uint32_t v, std::uint32_t f, const std::string& why) {
  refused([&] { decode_base_draco(b.data(), b.size(), v, f); }, why);
}

// A Draco stream written here with libdraco, in shapes the encoder never
// writes (or does, chosen explicitly).
struct DracoShape {
  int method = draco::MESH_SEQUENTIAL_ENCODING;
  bool compress_connectivity = false;
  draco::DataType type = draco::DT_INT32;
  int components = 3;
  bool second_attribute = false;
  bool metadata = false;
  bool point_cloud = false;
};

Bytes draco_stream(const GridMesh& m, const DracoShape& s) {
  draco::Mesh mesh;
  const auto n = static_cast<std::uint32_t>(m.points.size());
  mesh.set_num_points(n);
  draco::GeometryAttribute ga;
  const int bytes = static_cast<int>(draco::DataTypeLength(s.type));
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, static_cast<std::uint8_t>(s.components), s.type, false,
          s.components * bytes, 0);
  draco::PointAttribute* att = mesh.attribute(mesh.AddAttribute(ga, true, n));
  for (std::uint32_t i = 0; i < n; ++i) {
    std::vector<std::uint8_t> value(static_cast<std::size_t>(s.components * bytes));
    for (int k = 0; k < s.components; ++k) {
      const std::int32_t q = k < 3 ? m.points[i][static_cast<std::size_t>(k)] : 0;
      const double d = q;
      const float f = static_cast<float>(q);
      const void* from = s.type == draco::DT_FLOAT64   ? static_cast<const void*>(&d)
                         : s.type == draco::DT_FLOAT32 ? static_cast<const void*>(&f)
                                                       : static_cast<const void*>(&q);
      std::memcpy(value.data() + k * bytes, from, static_cast<std::size_t>(bytes));
    }
    att->SetAttributeValue(draco::AttributeValueIndex(i), value.data());
  }
  if (s.second_attribute) {
    draco::GeometryAttribute g2;
    g2.Init(draco::GeometryAttribute::GENERIC, nullptr, 1, draco::DT_INT32, false, 4, 0);
    draco::PointAttribute* a2 = mesh.attribute(mesh.AddAttribute(g2, true, n));
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::int32_t v = static_cast<std::int32_t>(i);
      a2->SetAttributeValue(draco::AttributeValueIndex(i), &v);
    }
  }
  if (s.metadata) {
    auto md = std::make_unique<draco::GeometryMetadata>();
    md->AddEntryInt("level", 0);
    mesh.AddMetadata(std::move(md));
  }
  for (const Triangle& t : m.triangles)
    mesh.AddFace({draco::PointIndex(static_cast<std::uint32_t>(t[0])),
                  draco::PointIndex(static_cast<std::uint32_t>(t[1])),
                  draco::PointIndex(static_cast<std::uint32_t>(t[2]))});
  draco::EncoderBuffer out;
  if (s.point_cloud) {
    draco::ExpertEncoder e(static_cast<const draco::PointCloud&>(mesh));
    e.SetEncodingMethod(draco::POINT_CLOUD_SEQUENTIAL_ENCODING);
    REQUIRE(e.EncodeToBuffer(&out).ok());
  } else {
    draco::ExpertEncoder e(mesh);
    e.SetEncodingMethod(s.method);
    e.options().SetGlobalBool("compress_connectivity", s.compress_connectivity);
    const draco::Status st = e.EncodeToBuffer(&out);
    INFO(st.error_msg_string());
    REQUIRE(st.ok());
  }
  return Bytes(out.data(), out.data() + out.size());
}

}  // namespace

TEST_CASE("A single triangle comes back with its corners in order", "[format][draco]") {
  GridMesh m;
  m.points = {{5, -7, 1 << 20}, {0, 0, 0}, {-3, 9, 2}};
  m.triangles = {{1, 2, 0}};
  check_round_trip(m);
  m.triangles = {{2, 0, 1}};
  check_round_trip(m);
}

TEST_CASE("Bases of 8 to 5000 triangles in shuffled order round trip exactly", "[format][draco]") {
  for (const int n : {2, 5, 16, 50})
    for (const int bits : {12, 16, 30})
      for (const bool shuffled : {false, true}) {
        INFO(2 * n * n << " triangles, " << bits << " bits, shuffled " << shuffled);
        const GridMesh m = grid_base(n, bits, shuffled, static_cast<std::uint32_t>(n * 100 + bits));
        check_round_trip(m);
        const Bytes bytes = encode_base_draco(m.points, m.triangles);
        CHECK(bytes.size() < raw_size(m));  // the raw BASE: 12 bytes a vertex and 12 a triangle
      }
}

TEST_CASE("Large, negative and extreme grid coordinates are exact", "[format][draco]") {
  GridMesh m = grid_base(5, 16, true, 7);
  const std::int32_t top = std::numeric_limits<std::int32_t>::max(), bottom = std::numeric_limits<std::int32_t>::min();
  // Draco's wrap transform takes a range (over all coordinates) below
  // 2^31 - 1: just inside, exactly at it, and the whole int32 range.
  for (const std::int64_t lo : {-(std::int64_t{1} << 30), std::int64_t{bottom}})
    for (const std::int64_t hi : {(std::int64_t{1} << 30) - 2, (std::int64_t{1} << 30) - 1, std::int64_t{top}}) {
      INFO("coordinates in [" << lo << ", " << hi << "]");
      std::mt19937 rng(3);
      std::uniform_int_distribution<std::int64_t> any(lo, hi);
      for (GridPoint& p : m.points)
        for (std::int32_t& q : p) q = static_cast<std::int32_t>(any(rng));
      m.points[0] = {static_cast<std::int32_t>(lo), static_cast<std::int32_t>(hi), 0};
      check_round_trip(m);
    }
  // Large values of a small range still predict well.
  GridMesh far = grid_base(16, 20, false);
  for (GridPoint& p : far.points)
    for (std::int32_t& q : p) q -= 1 << 30;
  check_round_trip(far);
  CHECK(encode_base_draco(far.points, far.triangles).size() < raw_size(far) * 3 / 4);
}

TEST_CASE("Streams written by libdraco directly decode in order, all index widths", "[format][draco]") {
  // Plain indices are u8 below 2^8 vertices, u16 below 2^16, varints below
  // 2^21, u32 above; compressed indices are deltas. Sequential coding keeps
  // every order, whatever the width.
  for (const int n : {5, 20, 265}) {  // 36, 441 and 70,756 vertices
    const GridMesh m = grid_base(n, 24, true, static_cast<std::uint32_t>(n));
    for (const bool compressed : {false, true}) {
      INFO(m.points.size() << " vertices, compressed indices " << compressed);
      DracoShape s;
      s.compress_connectivity = compressed;
      const Bytes b = draco_stream(m, s);
      const DracoGridBase back = decode_base_draco(b.data(), b.size(), static_cast<std::uint32_t>(m.points.size()),
                                                   static_cast<std::uint32_t>(m.triangles.size()));
      CHECK(back.grid_points == m.points);
      CHECK(back.triangles == m.triangles);
    }
  }
  // 2^21 vertices: u32 indices (a soup of disjoint triangles is enough).
  GridMesh soup;
  const std::uint32_t v = 1u << 21;
  std::mt19937 rng(5);
  std::vector<int> order(v);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  for (std::uint32_t i = 0; i < v; ++i)
    soup.points.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(rng() % 1000), -7});
  for (std::uint32_t i = 0; i + 2 < v; i += 3) soup.triangles.push_back({order[i], order[i + 1], order[i + 2]});
  soup.triangles.push_back({order[v - 2], order[v - 1], order[0]});
  const Bytes b = draco_stream(soup, DracoShape{});
  const DracoGridBase back =
      decode_base_draco(b.data(), b.size(), v, static_cast<std::uint32_t>(soup.triangles.size()));
  CHECK(back.grid_points == soup.points);
  CHECK(back.triangles == soup.triangles);
  check_round_trip(soup);
}

TEST_CASE("Draco streams of other shapes are refused before libdraco decodes them", "[format][draco]") {
  const GridMesh m = grid_base(4, 16, true);
  const auto v = static_cast<std::uint32_t>(m.points.size()), f = static_cast<std::uint32_t>(m.triangles.size());
  DracoShape s;
  s.method = draco::MESH_EDGEBREAKER_ENCODING;
  refused(draco_stream(m, s), v, f, "only sequential coding (0) keeps the order");
  s = {};
  s.point_cloud = true;
  refused(draco_stream(m, s), v, f, "is not a triangle mesh");
  s = {};
  s.second_attribute = true;
  refused(draco_stream(m, s), v, f, "2 attributes");
  s = {};
  s.type = draco::DT_FLOAT32;
  refused(draco_stream(m, s), v, f, "expected 3 x INT32");
  s = {};
  s.components = 4;
  refused(draco_stream(m, s), v, f, "5 x 4");
  s = {};
  s.metadata = true;
  refused(draco_stream(m, s), v, f, "no metadata");
  const Bytes grid = encode_base_draco(m.points, m.triangles);
  // Not Draco at all; a future Draco bitstream.
  refused(Bytes{'P', 'L', 'Y', '\n', 0, 0, 0, 0, 0, 0, 0, 0}, v, f, "no DRACO magic");
  Bytes future = grid;
  future[6] = 3;
  refused(future, v, f, "version 2.3");
}

TEST_CASE("Counts other than the .scm header's are refused", "[format][draco]") {
  const GridMesh m = grid_base(3, 16, true);
  const Bytes b = encode_base_draco(m.points, m.triangles);
  const auto v = static_cast<std::uint32_t>(m.points.size()), f = static_cast<std::uint32_t>(m.triangles.size());
  refused(b, v + 1, f, "the .scm header says " + std::to_string(v + 1));
  refused(b, v - 1, f, "vertices, the .scm header says");
  refused(b, v, f + 1, "triangles, the .scm header says");
  refused(b, v, f - 1, "triangles, the .scm header says");
  refused(b, 0, f, "must be at least 1");
  refused(b, v, 0, "must be at least 1");
  refused(b, 3 * f + 1, f, "at most 3 vertices per triangle");
  refused(b, 1u << 24, 1u << 25, "the .scm header says");
  // A header claiming the largest base, with a few bytes behind it: refused
  // as truncated before anything is allocated.
  Bytes huge = {'D', 'R', 'A', 'C', 'O', 2, 2, 1, 0, 0, 0, 0x80, 0x80, 0x80, 0x10, 0x80, 0x80, 0x80, 0x08, 1, 0, 0};
  refused(huge, 1u << 24, 1u << 25, "truncated: 33554432 triangles need at least");
}

TEST_CASE("Every truncation and appended byte of a small stream is refused", "[format][draco]") {
  const GridMesh m = grid_base(2, 16, true);
  const auto v = static_cast<std::uint32_t>(m.points.size()), f = static_cast<std::uint32_t>(m.triangles.size());
  const Bytes b = encode_base_draco(m.points, m.triangles);
  for (std::size_t n = 0; n < b.size(); ++n) {
    INFO("prefix of " << n << " of " << b.size() << " bytes");
    const Bytes prefix(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    const std::uint8_t* data = n == 0 ? nullptr : prefix.data();
    refused([&] { decode_base_draco(data, n, v, f); }, "");
  }
  Bytes longer = b;
  longer.push_back(0);
  refused(longer, v, f, "1 bytes follow the Draco mesh");
}

TEST_CASE("Corrupted streams decode to a well-formed base or throw a CorruptChunk failure", "[format][draco]") {
  // The stream has no checksum of its own (the .scm chunk's CRC-32 comes
  // first): a flipped index byte can decode to another valid base. What
  // must hold: no crash, and any result has the expected counts, every
  // index in range.
  std::mt19937 rng(11);
  const GridMesh small = grid_base(2, 16, true), medium = grid_base(6, 20, false), shuffled = grid_base(6, 20, true);
  int decoded = 0, errors = 0;
  for (const GridMesh* m : {&small, &medium, &shuffled}) {
    const auto v = static_cast<std::uint32_t>(m->points.size()), f = static_cast<std::uint32_t>(m->triangles.size());
    const Bytes b = encode_base_draco(m->points, m->triangles);
    for (int trial = 0; trial < 1500; ++trial) {
      Bytes c = b;
      const int flips = 1 + trial % 3;
      for (int k = 0; k < flips; ++k) c[rng() % c.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      try {
        const DracoGridBase r = decode_base_draco(c.data(), c.size(), v, f);
        CHECK(r.grid_points.size() == v);
        bool in_range = r.triangles.size() == f;
        for (const Triangle& tri : r.triangles)
          for (int i : tri) in_range = in_range && i >= 0 && static_cast<std::uint32_t>(i) < v;
        REQUIRE(in_range);
        ++decoded;
      } catch (const ScmDecodeFailure& e) {
        CHECK(e.code() == ScmDecodeError::CorruptChunk);
        ++errors;
      }
    }
  }
  CHECK(errors > 0);
  CHECK(decoded > 0);
}

TEST_CASE("The encoders refuse what a base mesh cannot be", "[format][draco]") {
  auto invalid = [](auto encode, const std::string& why) {
    INFO("expected: " << why);
    try {
      encode();
      FAIL("encoded without an error");
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::InvalidArgument);
      CHECK_THAT(e.what(), Catch::Contains(why));
    }
  };
  const std::vector<GridPoint> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  invalid([&] { encode_base_draco(p, {}); }, "1 to 2^25 triangles");
  invalid([&] { encode_base_draco({}, {{0, 1, 2}}); }, "1 to 2^24 vertices");
  invalid([&] { encode_base_draco(p, {{0, 1, 4}, {0, 1, 2}}); }, "vertex index 4");
  invalid([&] { encode_base_draco(p, {{0, 1, 2}, {0, -1, 2}}); }, "vertex index -1");
  invalid([&] { encode_base_draco(p, {{0, 1, 2}}); }, "more than 3 per triangle");
}

// Not run by default (scm_tests "[draco-size]"): the byte counts of the
// report. For the grid (16 bits): the raw BASE arrays, what zlib level 9
// makes of them (the BASE chunk is deflated), the Draco stream, and the
// Draco stream deflated. Generated bases, then the
// bases of the project's and the shared corpus remeshed.
TEST_CASE("Sizes of Draco base meshes", "[.][draco-size]") {
  auto report = [](const std::string& name, const GridMesh& m) {
    check_round_trip(m);
    const Bytes draco = encode_base_draco(m.points, m.triangles);
    WARN(name << ": " << m.triangles.size() << " triangles, " << m.points.size() << " vertices | grid: raw "
              << raw_size(m) << ", zlib " << deflated(raw_arrays(m)) << ", Draco " << draco.size() << ", Draco+zlib "
              << deflated(draco));
  };
  for (const int n : {2, 5, 16, 50})
    for (const bool shuffled : {false, true}) {
      const GridMesh m = grid_base(n, 16, shuffled);
      report(std::string("grid ") + (shuffled ? "shuffled" : "in order"), m);
    }
  std::vector<std::pair<std::string, std::string>> files;  // name, path
  for (const char* name : {"heightfield_corners.obj", "hemisphere_cap.obj", "cone_patch.obj"})
    files.emplace_back(name, test::project_corpus_file(name));
  for (const std::string& name : test::shared_disk_meshes()) {
    if (const auto path = test::shared_corpus_file(name)) files.emplace_back(name, *path);
    else test::record_skip(test::shared_corpus_missing(name));
  }
  for (const auto& [name, path] : files) {
    const TriangleMesh input = require_disk(read_raw_mesh(path));
    RemeshOptions o;
    o.refine.levels = 1;
    const TriangleMesh base = remesh(input, o).remesh.hierarchy.level_mesh(0);
    Vec3 lo = base.points[0], hi = lo;
    for (const Vec3& q : base.points) lo.minimize(q), hi.maximize(q);
    const Vec3 ext = hi - lo;
    const double step = std::max({ext[0], ext[1], ext[2]}) / 65535.0;
    GridMesh m;
    for (const Vec3& q : base.points) {
      GridPoint g;
      for (int k = 0; k < 3; ++k)
        g[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(std::lround((q[k] - lo[k]) / step));
      m.points.push_back(g);
    }
    m.triangles = base.triangles;
    report(name + " base", m);
  }
}
