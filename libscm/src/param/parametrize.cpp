#include "scm/param/parametrize.h"

#include "scm/core/error.h"
#include "scm/param/fixed_boundary.h"
#include "scm/param/mips_multilevel.h"

#include <chrono>
#include <cmath>
#include <limits>

namespace scm {

const char* to_string(ParamMethod method) {
  switch (method) {
    case ParamMethod::Uniform: return "uniform";
    case ParamMethod::Harmonic: return "harmonic";
    case ParamMethod::Mips: return "mips";
  }
  return "?";
}

ParamMethod parse_param_method(const std::string& name) {
  if (name == "uniform") return ParamMethod::Uniform;
  if (name == "harmonic") return ParamMethod::Harmonic;
  if (name == "mips") return ParamMethod::Mips;
  throw Error(ErrorCode::InvalidArgument, "unknown parametrization '" + name + "': use uniform, harmonic or mips");
}

namespace {

/// Scales and centres uv so that the parameter area equals the 3D area:
/// MIPS is scale invariant, and a domain in surface units makes an isometry
/// visible as such (and the SVG readable).
void normalize_to_surface_area(const TriangleMesh& disk, std::vector<Vec2>& uv) {
  double area3 = 0.0, area2 = 0.0;
  Vec2 centroid(0, 0);
  for (const Triangle& t : disk.triangles) {
    const Vec3 &p0 = disk.points[t[0]], &p1 = disk.points[t[1]], &p2 = disk.points[t[2]];
    area3 += 0.5 * cross(p1 - p0, p2 - p0).norm();
    const Vec2 e1 = uv[t[1]] - uv[t[0]], e2 = uv[t[2]] - uv[t[0]];
    const double a = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
    area2 += a;
    centroid += (uv[t[0]] + uv[t[1]] + uv[t[2]]) * (a / 3.0);
  }
  if (!(area2 > 0.0) || !(area3 > 0.0)) return;
  centroid /= area2;
  const double scale = std::sqrt(area3 / area2);
  for (Vec2& p : uv) p = (p - centroid) * scale;
}

}  // namespace

Parametrization parametrize(const TriangleMesh& disk, const ParametrizeOptions& options) {
  return parametrize(disk, options, MipsLevelCheck{});
}

Parametrization parametrize(const TriangleMesh& disk, const ParametrizeOptions& options,
                            const MipsLevelCheck& keep_going) {
  const auto start = std::chrono::steady_clock::now();
  Parametrization result;
  result.method = options.method;
  switch (options.method) {
    case ParamMethod::Uniform: result.uv = fixed_boundary_embedding(disk, EmbeddingWeights::Uniform); break;
    case ParamMethod::Harmonic: result.uv = fixed_boundary_embedding(disk, EmbeddingWeights::Cotangent); break;
    case ParamMethod::Mips: {
      if (options.multilevel) {
        MipsMultilevelOptions ml;
        ml.finest = options.mips;
        ml.conformal_start = options.conformal_start;
        ml.keep_going = keep_going;
        const MipsResult mips = mips_optimize_multilevel(disk, result.uv, ml);
        if (mips.stopped) {
          result.uv.clear();
          result.stopped = true;
          result.mean_energy = std::numeric_limits<double>::infinity();
          result.levels = mips.levels;
          result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          return result;
        }
        result.initial_mean_energy = mips.initial_mean_energy;
        result.sweeps = mips.sweeps;
        result.levels = mips.levels;
        result.converged = mips.converged;
        for (std::size_t k = 0; k < mips.level_sweeps.size(); ++k)
          result.full_sweep_equivalents += static_cast<double>(mips.level_sweeps[k]) * mips.level_vertices[k] /
                                           static_cast<double>(disk.points.size());
        break;
      }
      // Mean-value weights are positive, so the start is a valid embedding
      // (Floater); MIPS keeps it valid while it frees the boundary.
      result.uv = fixed_boundary_embedding(disk, EmbeddingWeights::MeanValue);
      if (count_flipped_triangles(disk, result.uv) > 0) {
        // Valid in exact arithmetic; round-off on sliver-ridden inputs can
        // still flip a needle. Tutte's uniform weights are better conditioned.
        result.uv = fixed_boundary_embedding(disk, EmbeddingWeights::Uniform);
      }
      const MipsResult mips = mips_optimize(disk, result.uv, options.mips);
      result.initial_mean_energy = mips.initial_mean_energy;
      result.sweeps = mips.sweeps;
      result.full_sweep_equivalents = mips.sweeps;
      result.converged = mips.converged;
      break;
    }
  }
  normalize_to_surface_area(disk, result.uv);
  result.mean_energy = mips_mean_energy(disk, result.uv);
  result.flipped_triangles = count_flipped_triangles(disk, result.uv);
  result.boundary_crossings = count_boundary_crossings(disk, result.uv);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace scm
