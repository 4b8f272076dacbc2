// Writing levels of a hierarchy for a tool: which levels (one, every one, or
// a chain of levels of detail), and in which form (OBJ, PLY, OFF, STL,
// glTF, GLB, Draco; a chain as one GLB with MSFT_lod or as NAME_LOD<n>
// files), shared by scm-extract-lod, scm-convert and scm-remesh.
#pragma once

#include "cli_common.h"
#include "scm/core/material.h"
#include "scm/io/gltf_write.h"
#include "scm/refine/hierarchy.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace scm::cli {

struct LevelChoice {
  int level = -1;                    ///< --level N
  std::vector<int> levels;           ///< --levels A,B,...: a chain
  std::vector<double> max_error;     ///< --max-error E[,E...]: relative to the diagonal
  double max_error_abs = -1.0;       ///< --max-error-abs D
  std::vector<long long> triangles;  ///< --triangles N[,N...]
  bool all = false;                  ///< --all: every level, OUT_level<k>.EXT
  bool lod_chain = false;            ///< --lod-chain: one glTF, MSFT_lod
  bool lod_files = false;            ///< --lod-files: NAME_LOD0.EXT .. NAME_LODn.EXT
  bool chain() const { return lod_chain || lod_files; }
};

struct MeshOutputOptions {
  scm::GltfWriteOptions gltf;
  /// --fit: every level written is placed by least squares against the
  /// surface it stands for (scm/fit/fit.h): `fit_to` when set (the input of
  /// a remesh), else the hierarchy's finest level (a file's most faithful).
  bool fit = false;
  const scm::TriangleMesh* fit_to = nullptr;
};

/// The level options (group "Which levels").
void add_level_choice_options(CLI::App& app, LevelChoice& choice);
/// The output-form options (group "Output"); `attribute_bits` false leaves
/// --texcoord-bits, --normal-bits and --color-bits to the caller (scm-convert shares them
/// with the .scm coding).
void add_mesh_output_options(CLI::App& app, MeshOutputOptions& options, bool attribute_bits = true);
/// The rules between them for output extension `ext` (check_mesh_output
/// included); throws UsageError.
void check_level_choice(const LevelChoice& choice, const MeshOutputOptions& options, const std::string& ext);
/// The output form's own rules: --quantize or --draco, glTF only, Draco in
/// the build, bits in range. Throws UsageError.
void check_mesh_output(const MeshOutputOptions& options, const std::string& ext);

/// Whether the tools write this extension as a mesh.
bool is_mesh_output_extension(const std::string& ext);

/// What a file or a remesh offers to choose from, per level (base first).
struct LevelTable {
  std::vector<double> error;  ///< as the file states it (NaN: unknown)
  std::vector<std::size_t> triangles;
  double diagonal = 1.0;
};

/// The levels to write, finest first for a chain, or the one level. The
/// default: the finest level; a chain without a choice: default_lod_levels
/// (scm/io/gltf_write.h). Throws UsageError, or NoLevel when no level
/// is within a bound, with the message to print.
std::vector<int> choose_levels(const LevelChoice& choice, const LevelTable& table);

/// Thrown by choose_levels when no level meets a bound (exit 5).
class NoLevel : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes the chosen levels of `h` to `path` in the form the choice and the
/// extension say. `attributes` are per vertex of the finest level (each
/// empty when absent); `material` (may be null) and `images` go with every
/// level. Returns the paths written. Throws scm::Error.
std::vector<std::string> write_levels(const std::string& path, const scm::ScmHierarchy& h,
                                      const scm::VertexAttributes& attributes, const std::vector<int>& levels,
                                      const LevelChoice& choice, const LevelTable& table, const scm::Material* material,
                                      const std::vector<scm::Image>& images, const MeshOutputOptions& options);

/// Prints to stderr, per level written, "TOOL: LOD<i> = level <k>: N
/// triangles, error bound E -> FILE" (a chain) or "TOOL: level <k>: ...".
void report_levels(const char* tool, const std::vector<int>& levels, const LevelTable& table,
                   const std::vector<std::string>& written, const LevelChoice& choice, const std::string& output);

/// One mesh to `path` by extension (OBJ with a textured material gets its
/// MTL and images), fitted to options.fit_to first when options.fit asks
/// for it. Throws scm::Error.
void write_mesh_output(const std::string& path, const scm::LodMesh& mesh, const scm::Material* material,
                       const std::vector<scm::Image>& images, const MeshOutputOptions& options);

/// NAME_LOD<n>.EXT beside `path` (NAME: its stem).
std::string lod_path(const std::string& path, int lod);

/// Every file a level choice may write from OUTPUT (option "-o" named
/// `option`): OUTPUT itself, or with --all OUT_level<k>.EXT and with
/// --lod-files NAME_LOD<n>.EXT for every k, n a file can have (0..20), for
/// check_distinct_paths.
std::vector<NamedPath> written_paths(const LevelChoice& choice, const std::string& option, const std::string& output);

}  // namespace scm::cli
