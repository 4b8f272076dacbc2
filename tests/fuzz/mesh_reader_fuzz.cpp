// libFuzzer target for the mesh readers (OBJ, PLY, OFF, STL, glTF, GLB,
// Draco) and the validation behind them.
//
// An input is one format byte (its value mod 7 picks the extension the
// file gets: obj, ply, off, stl, gltf, glb, drc) followed by the file's
// bytes. They are written to a private scratch file and read with
// read_raw_mesh, as the tools read them, then analysed and validated as a
// remesh would be. A reader may refuse any input, but only with
// scm::Error: any other exception (std::bad_alloc from an allocation sized
// by a header, std::length_error, ...) escapes and libFuzzer reports it,
// as it does crashes, leaks and sanitizer reports. What a reader accepts
// must be consistent: faces index the points they come with or are named
// by validation, and attributes have one value per vertex.
//
// Built and run by scripts/fuzz.sh (clang, ASan, UBSan).
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/topology/validate.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {

inline void require(bool ok) {
  if (!ok) __builtin_trap();
}

const char* const kExtensions[] = {"obj", "ply", "off", "stl", "gltf", "glb", "drc"};

/// One scratch file per extension, in a folder of this process's own.
const std::string& scratch_path(int format) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("scm_mesh_reader_fuzz." + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  static std::string paths[7];
  if (paths[format].empty()) paths[format] = (dir / (std::string("input.") + kExtensions[format])).string();
  return paths[format];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int format = data[0] % 7;
  const std::string& path = scratch_path(format);
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    require(f != nullptr);
    require(std::fwrite(data + 1, 1, size - 1, f) == size - 1);
    std::fclose(f);
  }
  scm::RawMesh raw;
  try {
    raw = scm::read_raw_mesh(path);
  } catch (const scm::Error&) {
    return 0;  // refused with a message: what a reader should do
  }
  require(raw.texcoords.empty() || raw.texcoords.size() == raw.points.size());
  require(raw.normals.empty() || raw.normals.size() == raw.points.size());
  std::size_t corners = 0;
  for (const auto& face : raw.faces) corners += face.size();
  for (const auto& set : raw.corner_texcoords) require(set.empty() || set.size() == corners);
  require(raw.corner_normals.empty() || raw.corner_normals.size() == corners);
  require(raw.face_materials.empty() || raw.face_materials.size() == raw.faces.size());

  const scm::TopologyReport report = scm::analyze_mesh(raw);
  (void)report;
  try {
    const scm::TriangleMesh mesh = scm::require_manifold(raw);
    for (const scm::Triangle& t : mesh.triangles)
      for (int v : t) require(v >= 0 && static_cast<std::size_t>(v) < mesh.points.size());
  } catch (const scm::Error&) {
  }
  return 0;
}
