// Headers that claim far more than their files hold: every reader refuses
// them at once, naming the count, without allocating by it. Checked on the
// tool a pipeline would run (scm-remesh), with its peak memory measured.
#include "support/robustness_record.h"
#include "support/run_tool.h"
#include "support/temp_files.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <string>

namespace {

using scm::test::TempDir;

std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}

std::string floats(std::initializer_list<float> values) {
  std::string s;
  for (float f : values) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    s += le32(bits);
  }
  return s;
}

}  // namespace

TEST_CASE("headers claiming 2^31 elements are refused at once, in little memory, by every reader", "[io][tools]") {
  const std::string tool = scm::test::tool_path("scm-remesh");
  REQUIRE(std::filesystem::exists(tool));
  TempDir dir;
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string triangle = floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const std::string ply = "ply\nformat binary_little_endian 1.0\n";
  const std::string gltf_buffer =
      "\"buffers\":[{\"byteLength\":44,\"uri\":\"data:application/octet-stream;base64,"
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=\"}],"
      "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},{\"buffer\":0,\"byteOffset\":36,\"byteLength\":6}],";
  auto gltf = [&](const std::string& position_count, const std::string& index_count) {
    return "{\"asset\":{\"version\":\"2.0\"}," + gltf_buffer +
           "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" + position_count +
           ",\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]},{\"bufferView\":1,\"componentType\":5123,\"count\":" +
           index_count +
           ",\"type\":\"SCALAR\"}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
           "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0}";
  };
  struct Case {
    const char* name;
    std::string bytes;
    const char* message_part;
  };
  const Case cases[] = {
      {"faces.ply",
       ply + "element vertex 3\n" + xyz + "element face 2147483647\nproperty list uchar int vertex_indices\n" +
           "end_header\n" + triangle + "\3" + le32(0) + le32(1) + le32(2),
       "declares 2147483647 'face' items"},
      {"minus_one.ply",
       ply + "element vertex 3\n" + xyz + "element face 1\nproperty list uint int vertex_indices\nend_header\n" +
           triangle + le32(0xFFFFFFFFu) + le32(0) + le32(1) + le32(2),
       "list count 4294967295 is out of range"},
      {"corners.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
           "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n",
       "a list of 2000000000 entries"},
      {"vertices.ply", ply + "element vertex 2147483647\n" + xyz + "end_header\n" + triangle,
       "declares 2147483647 'vertex' items"},
      {"counts.off", "OFF\n2147483647 2147483647 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "the header declares 2147483647 vertices and 2147483647 faces"},
      {"count.stl", std::string(80, ' ') + le32(0x80000000u) + floats({0, 0, 1}) + triangle + std::string(2, '\0'),
       "the header declares 2147483648 triangles"},
      {"positions.gltf", gltf("2147483648", "3"), "2147483648 elements"},
      {"indices.gltf", gltf("3", "2147483648"), "2147483648 elements"},
  };
  // The tool's own footprint, on a file it refuses at its first byte: the
  // bound below is over that (a sanitizer build's shadow memory alone is
  // some 50 MB).
  const std::string tiny = dir.file("tiny.off"), tiny_err = dir.file("tiny_err.txt");
  { std::ofstream(tiny, std::ios::binary) << "x"; }
  const long baseline_kb = scm::test::run_tool_measured(tool, {tiny, "-o", dir.file("out.obj")}, tiny_err).peak_rss_kb;
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string in = dir.file(c.name), err = dir.file("stderr.txt");
    { std::ofstream(in, std::ios::binary) << c.bytes; }
    const scm::test::MeasuredRun run = scm::test::run_tool_measured(tool, {in, "-o", dir.file("out.obj")}, err);
    const std::string message = scm::test::read_bytes(err);
    INFO(message);
    CHECK(run.exit_code == 3);
    CHECK(message.find(c.message_part) != std::string::npos);
    // The tool itself takes about 7 MB; a read sized by the header would
    // take gigabytes.
    CHECK(run.peak_rss_kb < baseline_kb + 24 * 1024);
    CHECK(!std::filesystem::exists(dir.file("out.obj")));
    const long over_mb = (run.peak_rss_kb - baseline_kb) / 1024;
    scm::test::record_robustness("limits", "a header claiming about 2^31 elements", c.name,
                                 "exit " + std::to_string(run.exit_code) + ", nothing written: '" +
                                     scm::test::record_excerpt(message) + "'; peak RSS " + (over_mb >= 0 ? "+" : "") +
                                     std::to_string(over_mb) + " MB over the tool's baseline");
  }
}
