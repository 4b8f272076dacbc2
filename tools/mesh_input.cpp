#include "mesh_input.h"

#include "cli_common.h"
#include "scm/core/files.h"
#include "scm/io/mesh_io.h"

#include <cstdio>
#include <string>

namespace scm::cli {

void add_mesh_input_options(CLI::App& app, MeshInputOptions& options) {
  const char* group = "glTF and Draco input";
  app.add_option("--mesh", options.gltf.mesh,
                 "glTF: take the mesh of this name or index (default: every mesh of the default scene, merged)")
      ->type_name("NAME|INDEX")
      ->group(group);
  app.add_option("--primitive", options.gltf.primitive, "glTF: take only this primitive of the chosen mesh(es)")
      ->type_name("N")
      ->check(integer_in(0, 1 << 20))
      ->default_str("all")
      ->group(group);
  app.add_flag_callback(
         "--no-transforms", [&options] { options.gltf.apply_transforms = false; },
         "glTF: keep each mesh in its own space (default: world space of the default scene)")
      ->group(group);
  app.add_flag_callback(
         "--no-weld", [&options] { options.gltf.weld = false; },
         "glTF, Draco: keep the vertices as stored (split at UV and normal seams) instead of welding equal "
         "positions")
      ->group(group);
  const char* limits = "Input limits";
  app.add_option("--max-input-bytes", options.gltf.limits.max_bytes,
                 "refuse an input file (or a buffer or image file of a .gltf) larger than B bytes, before reading it")
      ->type_name("B")
      ->check(integer_in(1, (1ll << 32) - 1))  // tinygltf takes sizes as unsigned int
      ->default_str(std::to_string(options.gltf.limits.max_bytes))
      ->group(limits);
  app.add_option("--max-input-vertices", options.gltf.limits.max_vertices, "refuse an input of more than N vertices")
      ->type_name("N")
      ->check(integer_in(1, (1ll << 31) - 1))  // indices are int
      ->default_str(std::to_string(options.gltf.limits.max_vertices))
      ->group(limits);
  app.add_option("--max-input-triangles", options.gltf.limits.max_faces, "refuse an input of more than N faces")
      ->type_name("N")
      ->check(integer_in(1, (1ll << 31) - 1))  // indices are int
      ->default_str(std::to_string(options.gltf.limits.max_faces))
      ->group(limits);
}

bool is_mesh_extension(const std::string& ext) {
  for (const char* e : {"obj", "ply", "off", "stl", "gltf", "glb", "drc"})
    if (ext == e) return true;
  return false;
}

scm::RawMesh read_mesh_input(const std::string& path, const MeshInputOptions& options, const char* tool, bool quiet) {
  const std::string ext = scm::file_extension(path);
  scm::GltfReadReport report;
  scm::RawMesh raw;
  const bool gltf = ext == "gltf" || ext == "glb";
  if (gltf) raw = scm::read_gltf(path, options.gltf, &report);
  else if (ext == "drc") raw = scm::read_drc(path, options.gltf.weld, &report, options.gltf.limits);
  else raw = scm::read_raw_mesh(path, options.gltf.limits);
  if (!quiet && (gltf || ext == "drc")) {
    for (const std::string& line : report.taken) std::fprintf(stderr, "%s: took %s\n", tool, line.c_str());
    if (options.gltf.weld)
      std::fprintf(stderr, "%s: welded %zu stored vertices into %zu by position\n", tool, report.stored_vertices,
                   report.welded_vertices);
  }
  for (const std::string& w : raw.warnings) std::fprintf(stderr, "%s: warning: %s\n", tool, w.c_str());
  return raw;
}

}  // namespace scm::cli
