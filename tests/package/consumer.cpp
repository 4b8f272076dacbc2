// Remeshes a generated height-field disk, writes the .scm file, streams it
// back a few bytes at a time and checks every level: what a user of the
// installed package does. Exits 0 only if every check holds.
#include <scm/scm.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "consumer: FAILED: %s\n", what.c_str());
    ++failures;
  }
}

// An n x n grid of quads on [0,1]^2 lifted to a gentle bump: a disk.
scm::RawMesh bump(int n) {
  scm::RawMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n;
      m.points.push_back({x, y, 0.2 * std::sin(3.0 * x) * std::cos(2.0 * y)});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "consumer.scm";
  const int levels = 3;
  scm::RemeshOptions options;
  options.refine.levels = levels;
  const scm::TriangleMesh disk = scm::require_disk(bump(24));
  const scm::RemeshResult r = scm::remesh(disk, options);
  const scm::ScmHierarchy& h = r.remesh.hierarchy;
  check(h.finest_level() == levels, "the remesh has the levels asked for");

  scm::ScmEncodeOptions encode;
  encode.quantization_bits = 14;
  scm::write_scm(path, h, encode);
  const scm::ScmFile file = scm::read_scm(path);
  check(file.status == scm::ScmDecoder::Status::Complete, "the file reads complete: " + file.error);
  const std::vector<std::uint8_t> bytes = scm::encode_scm(h, encode);
  check(file.file_bytes == bytes.size(), "the file holds what encode_scm returns");

  // Streamed in 97-byte pieces: levels appear in order, each complete.
  scm::ScmDecoder decoder;
  int shown = -1;
  for (std::size_t at = 0; at < bytes.size(); at += 97) {
    decoder.feed(bytes.data() + at, std::min<std::size_t>(97, bytes.size() - at));
    check(decoder.status() != scm::ScmDecoder::Status::Failed, "no prefix fails: " + decoder.error());
    check(decoder.levels_decoded() >= shown, "levels never disappear");
    shown = decoder.levels_decoded();
  }
  check(decoder.status() == scm::ScmDecoder::Status::Complete, "the stream ends complete");
  // Each coordinate of a quantized file is within half a grid step, each
  // position within sqrt(3)/2 steps; the step is the largest extent / (2^14 - 1).
  double extent = 0.0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, file.header.bbox_max[k] - file.header.bbox_min[k]);
  const double step = extent / ((1 << 14) - 1);
  for (int l = 0; l <= levels; ++l) {
    const scm::TriangleMesh a = h.level_mesh(l), b = decoder.hierarchy().level_mesh(l);
    check(a.triangles == b.triangles, "level " + std::to_string(l) + " has the remesh's triangles");
    check(a.triangles.size() == r.base.triangles.size() << (2 * l), "level " + std::to_string(l) + " is 4^l x base");
    double worst = 0.0;
    for (std::size_t v = 0; v < a.points.size(); ++v) worst = std::max(worst, (a.points[v] - b.points[v]).norm());
    check(worst <= step, "level " + std::to_string(l) + " positions within the 14-bit grid");
  }
  std::printf("consumer: %d levels, %zu bytes, %d failures\n", levels + 1, bytes.size(), failures);
  return failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
