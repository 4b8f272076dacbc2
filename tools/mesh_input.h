// Reading a mesh for a tool: OBJ, PLY, OFF, STL as stored; glTF, GLB and
// Draco welded by position, with the glTF selection options and a line per
// primitive taken.
#pragma once

#include "scm/core/mesh.h"
#include "scm/io/gltf_read.h"

#include <CLI/CLI.hpp>

#include <string>

namespace scm::cli {

struct MeshInputOptions {
  scm::GltfReadOptions gltf;  ///< gltf.limits hold for every format
};

/// --mesh, --primitive, --no-transforms, --no-weld (group "glTF and Draco
/// input"); --max-input-bytes, --max-input-vertices, --max-input-triangles
/// (group "Input limits").
void add_mesh_input_options(CLI::App& app, MeshInputOptions& options);

/// Whether the tools read this extension as a mesh (case-insensitive).
bool is_mesh_extension(const std::string& ext);

/// Reads `path` by its extension; for glTF and Draco prints what was taken
/// and the welding (unless quiet), and every reader warning. Throws
/// scm::Error as the readers do.
scm::RawMesh read_mesh_input(const std::string& path, const MeshInputOptions& options, const char* tool, bool quiet);

}  // namespace scm::cli
