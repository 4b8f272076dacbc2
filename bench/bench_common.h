// What the corpus benchmarks share: their command line, the corpus disks,
// and running Draco's command-line tools beside them.
#pragma once

#include "scm/core/error.h"
#include "scm/core/mesh.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "support/corpus_registry.h"  // tests/support: the shared corpus' files

#if defined(SCM_DRACO_LIB)
#include "draco/compression/decode.h"
#include "draco/core/decoder_buffer.h"
#include "draco/mesh/mesh.h"
#endif

#include <chrono>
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

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// One timed decode of all levels, split where the time goes.
struct ScmDecodeTime {
  double feed = 0.0;    ///< seconds of ScmDecoder::feed
  double meshes = 0.0;  ///< then every level's mesh: level_view, level_mesh where there is none (adaptive)
  double copies = 0.0;  ///< instead, level_mesh (an owning copy) of every level
};

/// Decoding all levels, as a client of the format does it: the whole file
/// from memory, then every level's mesh as the hierarchy holds it (views:
/// nested numbering makes level l's vertices a prefix of the finest
/// level's), and, timed apart, as owning copies. `triangles` gets the sum
/// over the levels (and keeps the work from being optimized away).
inline ScmDecodeTime time_scm_decode(const std::vector<std::uint8_t>& bytes, std::size_t& triangles) {
  ScmDecodeTime t;
  const auto t0 = Clock::now();
  ScmDecoder d;
  if (d.feed(bytes) != ScmDecoder::Status::Complete) throw Error(ErrorCode::Io, d.error());
  t.feed = seconds_since(t0);
  const ScmHierarchy& h = d.hierarchy();
  const auto t1 = Clock::now();
  triangles = 0;
  for (int l = 0; l <= h.finest_level(); ++l) {
    const std::optional<LevelMeshView> view = h.level_view(l);
    triangles += view ? view->n_triangles : h.level_mesh(l).triangles.size();
  }
  t.meshes = seconds_since(t1);
  const auto t2 = Clock::now();
  std::size_t copied = 0;
  for (int l = 0; l <= h.finest_level(); ++l) copied += h.level_mesh(l).triangles.size();
  t.copies = seconds_since(t2);
  if (copied != triangles) throw Error(ErrorCode::Io, "level views and level meshes differ");
  return t;
}

#if defined(SCM_DRACO_LIB)
/// Draco's own decoder on the bytes in memory: seconds; `faces` gets the
/// decoded face count, 0 if decoding failed.
inline double time_draco_library(const std::vector<std::uint8_t>& drc, std::size_t& faces) {
  const auto t0 = Clock::now();
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(drc.data()), drc.size());
  draco::Decoder decoder;
  auto mesh = decoder.DecodeMeshFromBuffer(&buffer);
  const double s = seconds_since(t0);
  faces = mesh.ok() ? mesh.value()->num_faces() : 0;
  return s;
}
#endif

}  // namespace scm::bench
