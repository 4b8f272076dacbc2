// The remesh and .scm coding options of the tools that remesh (scm-remesh,
// scm-convert): one place that maps flags onto the library's
// RemeshToScmOptions, whose defaults are the library's.
#pragma once

#include "scm/io/gltf_write.h"
#include "scm/remesh_to_scm.h"

#include <CLI/CLI.hpp>

namespace scm::cli {

/// The options whose combinations check_remesh_options rules on.
struct RemeshOptionHandles {
  CLI::Option* levels = nullptr;
  CLI::Option* max_error = nullptr;
  CLI::Option* max_error_abs = nullptr;
  CLI::Option* max_level = nullptr;
  CLI::Option* triangles = nullptr;
};

/// Refinement, .scm coding, textures, parametrization and base mesh,
/// smoothing. `also`, when given, gets --texcoord-bits, --normal-bits and
/// --color-bits as well (a tool whose output may be Draco instead).
/// `budget`: also --triangles N, a triangle budget for the refinement (a
/// tool whose --triangles chooses a level leaves it out).
RemeshOptionHandles add_remesh_options(CLI::App& app, scm::RemeshToScmOptions& options,
                                       scm::GltfWriteOptions* also = nullptr, bool budget = true);

/// Whether `o` is one of add_remesh_options' options that only a remesh
/// uses (not the attribute bits, which glTF and Draco output share).
bool is_remesh_only(const CLI::Option& o);

/// The rules between the options (uniform or adaptive, and the library's
/// check_remesh_to_scm_options); `scm_output` false: options that only a
/// .scm file uses are refused. Throws UsageError.
void check_remesh_options(const RemeshOptionHandles& h, const scm::RemeshToScmOptions& options, bool scm_output);

}  // namespace scm::cli
