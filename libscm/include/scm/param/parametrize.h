// The parametrization stage as one call: the three methods the paper compares
// in Fig. 10, selectable as --param uniform|harmonic|mips.
#pragma once

#include "scm/core/mesh.h"
#include "scm/core/progress.h"
#include "scm/param/mips.h"
#include "scm/param/mips_multilevel.h"

#include <cstddef>
#include <string>
#include <vector>

namespace scm {

enum class ParamMethod {
  Uniform,   ///< Tutte embedding, circle boundary
  Harmonic,  ///< discrete harmonic (cotangent) embedding, circle boundary
  Mips       ///< mean-value embedding (valid by construction), then free-boundary MIPS
};

/// "uniform", "harmonic", "mips".
const char* to_string(ParamMethod method);
/// Inverse of to_string; throws Error(InvalidArgument) naming the valid values.
ParamMethod parse_param_method(const std::string& name);

struct ParametrizeOptions {
  ParamMethod method = ParamMethod::Mips;
  MipsOptions mips;  ///< used by ParamMethod::Mips (on the finest level when multilevel)
  /// ParamMethod::Mips only: solve coarse-to-fine (mips_multilevel.h), which
  /// needs one to two orders of magnitude fewer full-mesh sweeps and starts
  /// from a mean-value embedding of the coarsest level instead of the input.
  /// false = the paper's single-level sweeps from a mean-value embedding.
  bool multilevel = true;
  /// Multilevel MIPS only: MipsMultilevelOptions::conformal_start.
  bool conformal_start = false;
};

struct Parametrization {
  std::vector<Vec2> uv;  ///< per vertex; scaled so that its area equals the 3D area
  ParamMethod method = ParamMethod::Mips;
  double mean_energy = 0.0;          ///< eq. (1) per triangle; 2 = isometric up to scale
  double initial_mean_energy = 0.0;  ///< of the start embedding (MIPS only)
  int sweeps = 0;                    ///< MIPS Gauss-Seidel sweeps (on the finest level if multilevel)
  int levels = 1;                    ///< MIPS hierarchy levels (1 = single level)
  /// Work of all levels in sweeps of the full mesh: sum over levels of
  /// sweeps * level vertices / input vertices (= sweeps if single level).
  double full_sweep_equivalents = 0.0;
  bool converged = true;
  double seconds = 0.0;
  std::size_t flipped_triangles = 0;
  std::size_t boundary_crossings = 0;  ///< global overlap (Fig. 5), handled by lifting
  /// The level check of parametrize(disk, options, keep_going) stopped the
  /// solve on a coarser level: uv is empty, mean_energy +inf, the counts 0.
  bool stopped = false;
};

/// Parametrizes a validated disk. Uniform and MIPS always give an embedding
/// without flipped triangles; harmonic may flip triangles on meshes with
/// obtuse angles (that is reported in flipped_triangles, and the remesher
/// refuses such a domain with a clear error).
Parametrization parametrize(const TriangleMesh& disk, const ParametrizeOptions& options = {});

/// The same, for a caller that needs only a verdict on the map: with
/// ParamMethod::Mips and multilevel, `keep_going` is asked after each
/// coarser level whether to go on (MipsLevelCheck); a stop leaves
/// Parametrization::stopped. Other methods never ask it.
Parametrization parametrize(const TriangleMesh& disk, const ParametrizeOptions& options,
                            const MipsLevelCheck& keep_going);

}  // namespace scm
