// Which position coding of the .scm format to use, by measurement:
// per disk of the shared corpus, a uniform remesh (or an adaptive one with
// --max-error) written with every coding: lossless (XOR against the
// prediction), quantized in x, y, z, and quantized in the local frame of the
// parent edge, at each number of bits, all with the default predictor (the
// butterfly; scm_vs_draco compares predictors); bytes per level and in total.
//
//   build/bench/scm_coding_report [--levels 5] [--max-error E] [--bits 11,14] [MESH ...]
#include "bench_common.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Coding {
  const char* name;
  int bits;
  bool local_frame;
};

// Bytes per level: the level's chunk; the magic, HEAD and END go with the
// base level and the last level.
std::vector<std::size_t> bytes_per_level(const std::vector<std::uint8_t>& file) {
  scm::ScmDecoder d;
  d.feed(file);
  std::vector<std::size_t> out;
  std::size_t pending = 8;  // the magic
  for (const scm::ScmChunkInfo& c : d.chunks()) {
    pending += c.file_bytes;
    if (c.level >= 0) out.push_back(pending), pending = 0;
  }
  if (!out.empty()) out.back() += pending;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int levels = 5;
  double max_error = -1.0;
  std::vector<int> bits{11, 14};
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) levels = std::atoi(argv[++i]);
    else if (a == "--max-error" && i + 1 < argc) max_error = std::atof(argv[++i]);
    else if (a == "--bits" && i + 1 < argc) {
      bits.clear();
      std::stringstream ss(argv[++i]);
      for (std::string b; std::getline(ss, b, ',');) bits.push_back(std::atoi(b.c_str()));
    } else meshes.push_back(a);
  }
  if (meshes.empty()) meshes = scm::bench::shared_disks();
  std::vector<Coding> codings{{"lossless", 0, false}};
  for (int b : bits) {
    codings.push_back({"xyz", b, false});
    codings.push_back({"local frame", b, true});
  }
  std::printf("| mesh | vertices | coding | bits | total bytes | bits per vertex | bytes per level (0, 1, ...) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    if (!std::filesystem::exists(path)) {
      std::printf("| %s | SKIPPED: not found |\n", path.c_str());
      continue;
    }
    const scm::TriangleMesh input = scm::require_disk(scm::read_raw_mesh(path));
    scm::RemeshOptions o;
    o.refine.levels = levels;
    o.refine.adaptive = max_error > 0.0;
    o.refine.max_error = max_error * scm::bbox_diagonal(input);
    const scm::ScmHierarchy h = scm::remesh(input, o).remesh.hierarchy;
    std::fprintf(stderr, "%s: %zu vertices\n", path.c_str(), h.positions.size());
    for (const Coding& c : codings) {
      scm::ScmEncodeOptions e;
      e.quantization_bits = c.bits;
      e.local_frame = c.local_frame;
      const std::vector<std::uint8_t> file = scm::encode_scm(h, e);
      std::string per;
      for (std::size_t b : bytes_per_level(file)) per += (per.empty() ? "" : ", ") + std::to_string(b);
      std::printf("| %s | %zu | %s | %s | %zu | %.2f | %s |\n", std::filesystem::path(path).filename().c_str(),
                  h.positions.size(), c.name, c.bits ? std::to_string(c.bits).c_str() : "-", file.size(),
                  8.0 * static_cast<double>(file.size()) / static_cast<double>(h.positions.size()), per.c_str());
    }
  }
}
