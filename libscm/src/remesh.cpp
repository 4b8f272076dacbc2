#include "scm/remesh.h"

#include "scm/core/error.h"
#include "scm/io/svg.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

namespace scm {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string decimal(double x, const char* format = "%.3g") {
  char text[32];
  std::snprintf(text, sizeof text, format, x);
  return text;
}

/// options with their progress callback made to stop the run once it is
/// past options.time_limit_seconds (counted from `start`), and the MIPS
/// solver's time limit at most half of it.
RemeshOptions with_time_limit(const RemeshOptions& options, std::chrono::steady_clock::time_point start) {
  if (!(options.time_limit_seconds >= 0.0) || !std::isfinite(options.time_limit_seconds))
    throw Error(ErrorCode::InvalidArgument, "the time limit must be a finite number of seconds >= 0");
  if (options.time_limit_seconds == 0.0) return options;
  RemeshOptions limited = options;
  double& mips = limited.param.mips.time_limit_seconds;
  if (!(mips > 0.0 && mips <= 0.5 * options.time_limit_seconds)) mips = 0.5 * options.time_limit_seconds;
  limited.progress = [limit = options.time_limit_seconds, start, forward = options.progress](const std::string& stage,
                                                                                             double fraction) {
    if (seconds_since(start) > limit)
      throw Error(ErrorCode::NumericalFailure, "the remesh took longer than its time limit of " + decimal(limit) +
                                                   " s (it was at: " + stage +
                                                   "): raise the limit (scm-remesh --time-limit), or ask for less "
                                                   "(fewer levels, a larger error bound)");
    if (forward) forward(stage, fraction);
  };
  return limited;
}

/// What the solvers of a run left unfinished (RemeshResult::notes).
void note_unconverged(RemeshResult& result, const RemeshOptions& options) {
  const Parametrization& p = result.param;
  if (!p.converged && p.method == ParamMethod::Mips) {
    const MipsOptions& mips = options.param.mips;
    const bool timed_out = mips.time_limit_seconds > 0.0 && p.seconds >= mips.time_limit_seconds;
    result.notes.push_back("the MIPS parametrization stopped before converging, " +
                           (timed_out ? "at its time limit of " + decimal(mips.time_limit_seconds) + " s"
                                      : "at its sweep cap (" + std::to_string(p.sweeps) + " sweeps)") +
                           ", with mean energy " + decimal(p.mean_energy, "%.4f") +
                           ": the map is valid but more distorted than it could be (raise --mips-max-sweeps, "
                           "--mips-time-limit, or --time-limit, of which MIPS gets half)");
  }
  const SmoothingOptions& s = options.refine.smoothing;
  std::string levels;
  double worst = 0.0;
  for (std::size_t l = 0; l < result.remesh.levels.size(); ++l) {
    const SmoothingStats& st = result.remesh.levels[l].smoothing;
    if (st.iterations < s.max_iterations || !(st.last_max_move > 10.0 * s.tolerance)) continue;
    levels += (levels.empty() ? "" : ", ") + std::to_string(l);
    worst = std::max(worst, st.last_max_move);
  }
  if (!levels.empty())
    result.notes.push_back("smoothing stopped at its cap of " + std::to_string(s.max_iterations) +
                           " iterations on level(s) " + levels + " with vertices still moving up to " + decimal(worst) +
                           " of an edge per iteration: the vertices are spread less evenly than they could be "
                           "(raise --smoothing-iterations)");
}

/// Per level of h (base first), per red triangle: the chart of the base
/// triangle it descends from.
std::vector<std::vector<int>> red_charts(const ScmHierarchy& h, const std::vector<int>& base_chart) {
  std::vector<std::vector<int>> chart(h.levels.size());
  chart[0] = base_chart;
  for (int l = 1; l <= h.finest_level(); ++l) {
    const std::vector<int> parent = parent_triangles(h, l);
    chart[l].resize(parent.size());
    for (std::size_t t = 0; t < parent.size(); ++t) chart[l][t] = chart[l - 1][parent[t]];
  }
  return chart;
}

/// Counts every level's folds into result.folds, in each triangle's own
/// parameter domain (the disk's, or its chart's), and refuses them when asked.
void check_folds(RemeshResult& result, const RemeshOptions& options) {
  const ScmHierarchy& h = result.remesh.hierarchy;
  result.folds.clear();
  std::vector<std::vector<int>> chart_of_red;
  // Atlas: per chart, every merged vertex of it at its place in the chart's domain.
  std::vector<std::vector<std::pair<int, Vec2>>> chart_uv;
  if (result.atlas) {
    chart_of_red = red_charts(h, result.atlas->base_chart);
    for (const AtlasChart& c : result.atlas->chart) {
      std::vector<std::pair<int, Vec2>> uv;
      for (std::size_t v = 0; v < c.atlas_vertex.size(); ++v)
        uv.emplace_back(c.atlas_vertex[v], c.domain->uv(c.remesh.locations[v]));
      std::sort(uv.begin(), uv.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      chart_uv.push_back(std::move(uv));
    }
  }
  std::string worst;
  for (int l = 0; l <= h.finest_level(); ++l) {
    const TriangleMesh mesh = h.level_mesh(l);
    FoldCount f;
    if (!result.atlas) {
      const ParamDomain& d = *result.domain;
      f = count_folds(mesh, [&](std::size_t t, int k) { return d.uv(result.remesh.locations[mesh.triangles[t][k]]); });
    } else {
      const std::vector<LeafTriangle> leaves = h.leaf_triangles(l);
      f = count_folds(mesh, [&](std::size_t t, int k) {
        const std::vector<std::pair<int, Vec2>>& uv = chart_uv[chart_of_red[leaves[t].level][leaves[t].red]];
        const int v = mesh.triangles[t][k];
        const auto it = std::lower_bound(uv.begin(), uv.end(), v, [](const auto& x, int w) { return x.first < w; });
        if (it == uv.end() || it->first != v)
          throw Error(ErrorCode::NumericalFailure, "the merged remesh has a triangle with a vertex of another chart");
        return it->second;
      });
    }
    result.folds.push_back(f);
    if (f.total() > 0 && worst.empty())
      worst = "level " + std::to_string(l) + " has " + std::to_string(f.turned_over) + " triangle(s) turned over and " +
              std::to_string(f.zero_area) + " without area";
  }
  if (options.refuse_folds && !worst.empty())
    throw Error(ErrorCode::NumericalFailure,
                "the remesh folds over: " + worst +
                    " (the parameter domain has a long thin or sharply pointed part, and refinement squeezes "
                    "vertices across it; --param harmonic maps the boundary onto a circle, which removes thin parts)");
}


// A run's peak memory, measured with scm-remesh writing a .scm (face.obj
// and igea_front.ply to level 1; 2 base triangles to level 9): about 16 MB
// of its own, 400 bytes per input triangle (parametrization, domain,
// distance index) and 300 per finest triangle.
constexpr double kBytesOfItsOwn = 16e6, kBytesPerInputTriangle = 400.0, kBytesPerRemeshTriangle = 300.0;

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string megabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f MB", bytes / 1e6);
  return text;
}

// options.refine with max_triangles lowered to what the memory limit leaves
// after the input's share; an input that alone needs more is refused.
RefineOptions refine_within_memory(const RemeshOptions& options, std::size_t input_triangles) {
  RefineOptions refine = options.refine;
  const bool machine = options.max_memory_bytes == 0;
  const double limit = machine ? physical_memory_bytes() : static_cast<double>(options.max_memory_bytes);
  if (!(limit > 0.0)) return refine;  // the machine's memory unknown: no limit
  const std::string name = "the memory limit of " + megabytes(limit) + (machine ? ", this machine's memory (" : " (") +
                           "RemeshOptions::max_memory_bytes; scm-remesh --max-memory)";
  const double input = kBytesOfItsOwn + kBytesPerInputTriangle * static_cast<double>(input_triangles);
  if (input > limit)
    throw Error(ErrorCode::InvalidArgument, "the input's " + std::to_string(input_triangles) +
                                                " triangles need about " + megabytes(input) + ", more than " + name +
                                                ": simplify the input first, or raise the limit");
  const double allowed = (limit - input) / kBytesPerRemeshTriangle;
  if (allowed < static_cast<double>(refine.max_triangles)) {
    refine.max_triangles = std::max<std::size_t>(1, static_cast<std::size_t>(allowed));
    refine.limit_name = name;
  }
  return refine;
}

}  // namespace

BaseMeshOptions base_options_for(const RemeshOptions& options) {
  BaseMeshOptions base = options.base;
  const std::size_t budget = options.refine.target_triangles;
  if (budget > 0 && options.budget_base_divisor > 0.0) {
    const double wanted = std::min(1000.0, static_cast<double>(budget) / options.budget_base_divisor);
    base.target_triangles = std::max(kMinBudgetBaseTriangles, static_cast<int>(wanted));
  }
  return base;
}

RemeshResult remesh(const TriangleMesh& disk, const RemeshOptions& requested) {
  const auto start = std::chrono::steady_clock::now();
  const RemeshOptions options = with_time_limit(requested, start);
  // Options first: a typo should not cost a whole parametrization.
  check_base_mesh_options(options.base);
  check_refine_options(options.refine);
  RefineOptions refine_options = refine_within_memory(options, disk.triangles.size());
  check_refine_options(refine_options);  // a budget over what the memory leaves
  // Before the parametrization: a uniform request over the triangle limit
  // even with half the base mesh's target size fails here (the builder's
  // count varies around the target; the exact count is checked again on
  // the base mesh built).
  if (!refine_options.adaptive && refine_options.target_triangles == 0)
    check_uniform_size(static_cast<std::size_t>(std::max(1, base_options_for(options).target_triangles / 2)),
                       refine_options, true);
  if (!(options.budget_base_divisor >= 0.0))
    throw Error(ErrorCode::InvalidArgument, "the budget's base divisor must be >= 0");
  RemeshResult result;

  auto t = std::chrono::steady_clock::now();
  ParametrizeOptions param_options = options.param;
  if (!param_options.mips.progress) param_options.mips.progress = options.progress;
  result.param = parametrize(disk, param_options);
  result.timings.parametrize = seconds_since(t);
  if (result.param.flipped_triangles > 0)
    throw Error(ErrorCode::NumericalFailure,
                std::string("the ") + to_string(result.param.method) + " parametrization flips " +
                    std::to_string(result.param.flipped_triangles) +
                    " triangle(s), so points cannot be lifted through it: use --param mips or --param uniform "
                    "(both are valid by construction)");

  t = std::chrono::steady_clock::now();
  report(options.progress, "base mesh", 0.0);
  result.domain = std::make_unique<ParamDomain>(disk, result.param.uv);
  result.base = build_base_mesh(*result.domain, base_options_for(options));
  result.timings.base_mesh = seconds_since(t);
  report(options.progress, "base mesh", 1.0);

  t = std::chrono::steady_clock::now();
  if (!refine_options.progress) refine_options.progress = options.progress;
  result.remesh = refine(*result.domain, result.base, refine_options);
  result.timings.refine = seconds_since(t);
  check_folds(result, options);
  note_unconverged(result, options);
  result.timings.total = seconds_since(start);
  return result;
}

RemeshResult remesh_surface(const TriangleMesh& surface, const RemeshOptions& requested) {
  std::vector<int> all(surface.triangles.size());
  for (std::size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
  if (!all.empty() && is_disk_submesh(surface, all)) return remesh(surface, requested);
  const auto start = std::chrono::steady_clock::now();
  const RemeshOptions options = with_time_limit(requested, start);
  RemeshResult result;
  const RefineOptions refine_options = refine_within_memory(options, surface.triangles.size());
  result.atlas = std::make_unique<AtlasRemesh>(
      remesh_atlas(surface, options.param, options.base, refine_options, options.atlas, options.progress));
  AtlasRemesh& a = *result.atlas;
  // One hierarchy, not two copies of it: RemeshResult::remesh holds it.
  result.remesh = std::move(a.remesh);
  a.remesh = {};
  result.base.triangles = result.remesh.hierarchy.levels[0].triangles;
  result.param.method = options.param.method;
  for (const AtlasChart& c : a.chart) {
    result.param.mean_energy = std::max(result.param.mean_energy, c.param.mean_energy);
    result.param.initial_mean_energy = std::max(result.param.initial_mean_energy, c.param.initial_mean_energy);
    result.param.sweeps = std::max(result.param.sweeps, c.param.sweeps);
    result.param.levels = std::max(result.param.levels, c.param.levels);
    result.param.converged = result.param.converged && c.param.converged;
    result.param.boundary_crossings += c.param.boundary_crossings;
  }
  result.param.seconds = a.seconds_parametrize;
  result.timings.parametrize = a.seconds_segment + a.seconds_parametrize;
  result.timings.base_mesh = a.seconds_base;
  result.timings.refine = a.seconds_refine;
  check_folds(result, options);
  note_unconverged(result, options);
  result.timings.total = seconds_since(start);
  return result;
}

void write_param_svg(const std::string& path, const RemeshResult& r, const TriangleMesh& input) {
  if (!r.domain)
    throw Error(ErrorCode::InvalidArgument,
                "the surface was remeshed through " + std::to_string(r.atlas ? r.atlas->charts.count : 0) +
                    " charts, each with a parameter domain of its own: there is no one domain to draw");
  const ParamDomain& d = *r.domain;
  std::vector<SvgLayer> layers;
  // The domain as a filled outline, with the input's edges when there are
  // few enough to see (and to keep the file small).
  SvgLayer outline;
  outline.points = d.uv();
  outline.loop = d.boundary_loop();
  outline.fill = "#f4f4f0";
  outline.stroke = "#808080";
  outline.stroke_width = 0.8;
  layers.push_back(outline);
  if (input.triangles.size() <= 20000) {
    SvgLayer edges;
    edges.points = d.uv();
    edges.triangles = input.triangles;
    edges.stroke = "#b8b8b8";
    edges.stroke_width = 0.3;
    layers.push_back(edges);
  }
  // The remesh of level 2 (or the finest, if lower), to show how it fills
  // the domain; an adaptive remesh in full, to show where it refined.
  const bool adaptive = !r.remesh.hierarchy.is_uniform();
  const int shown = adaptive ? r.remesh.hierarchy.finest_level() : std::min(2, r.remesh.hierarchy.finest_level());
  if (shown > 0) {
    SvgLayer level;
    const ScmLevel& L = r.remesh.hierarchy.levels[shown];
    for (std::size_t v = 0; v < L.n_vertices; ++v) level.points.push_back(d.uv(r.remesh.locations[v]));
    level.triangles = r.remesh.hierarchy.level_mesh(shown).triangles;
    level.stroke = "#3070c0";
    level.stroke_width = adaptive ? 0.3 : 0.8;
    layers.push_back(level);
  }
  // Level 0 where it ended up: smoothing moves the base mesh's interior
  // vertices too, so r.base (as built) is not what --base-obj writes.
  SvgLayer base;
  const ScmLevel& L0 = r.remesh.hierarchy.levels[0];
  for (std::size_t v = 0; v < L0.n_vertices; ++v) base.points.push_back(d.uv(r.remesh.locations[v]));
  base.triangles = L0.triangles;
  base.stroke = "#d03020";
  base.stroke_width = 2.5;
  layers.push_back(base);
  write_svg(path, layers, 1000.0,
            "parameter domain (grey), base mesh (red), level " + std::to_string(shown) + " (blue)");
}

}  // namespace scm
