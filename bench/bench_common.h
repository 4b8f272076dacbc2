// What the corpus benchmarks share: their command line, the corpus disks,
// and running Draco's command-line tools beside them.
#pragma once

#include "scm/core/mesh.h"
#include "scm/io/mesh_io.h"
#include "support/corpus_registry.h"  // tests/support: the shared corpus' files

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

namespace scm::bench {

/// The paths of the disks of the shared corpus in the order of Fig. 10's
/// discussion: the registry's entries tagged disk.
inline std::vector<std::string> shared_disks() {
  std::vector<std::string> paths;
  for (const corpus::Entry& e : corpus::with_tags(corpus::kDisk)) paths.push_back(corpus::path(e));
  return paths;
}

/// `[--levels N] [MESH ...]`; without meshes, every shared corpus disk.
inline void parse_levels_and_meshes(int argc, char** argv, int& levels, std::vector<std::string>& meshes) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) levels = std::atoi(argv[++i]);
    else meshes.push_back(a);
  }
  if (meshes.empty()) meshes = shared_disks();
}

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs a command with its output discarded; true on exit status 0.
inline bool run_quiet(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }

inline std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// A triangle mesh as it was read (Draco's decoded OBJ), without the checks
/// of require_disk: only its surface is measured.
inline TriangleMesh triangles_of(const RawMesh& raw) {
  TriangleMesh m;
  m.points = raw.points;
  for (const std::vector<int>& f : raw.faces)
    if (f.size() == 3) m.triangles.push_back({f[0], f[1], f[2]});
  return m;
}

/// `mesh` through draco_encoder -qp bits (default settings otherwise) and,
/// if asked, back through draco_decoder; the files go to `dir` and are
/// removed. bytes is 0 if draco_encoder failed.
struct DracoRoundTrip {
  std::size_t bytes = 0;
  std::optional<TriangleMesh> decoded;
};
inline DracoRoundTrip draco_round_trip(const TriangleMesh& mesh, int bits, const std::filesystem::path& dir,
                                       bool decode) {
  const std::filesystem::path obj = dir / "draco_in.obj", drc = dir / "draco.drc", back = dir / "draco_out.obj";
  write_mesh(obj.string(), mesh);
  DracoRoundTrip r;
  if (run_quiet("draco_encoder -i " + quoted(obj) + " -o " + quoted(drc) + " -qp " + std::to_string(bits))) {
    r.bytes = read_bytes(drc).size();
    if (decode && run_quiet("draco_decoder -i " + quoted(drc) + " -o " + quoted(back)))
      r.decoded = triangles_of(read_raw_mesh(back.string()));
  }
  for (const auto& f : {obj, drc, back}) std::filesystem::remove(f);
  return r;
}

}  // namespace scm::bench
