#include "scm/remesh.h"

#include "scm/core/error.h"
#include "scm/io/svg.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace scm {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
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

RemeshResult remesh(const TriangleMesh& disk, const RemeshOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Options first: a typo should not cost a whole parametrization.
  check_base_mesh_options(options.base);
  check_refine_options(options.refine);
  // Before the parametrization: a uniform request over the triangle limit
  // even with half the base mesh's target size fails here (the builder's
  // count varies around the target; the exact count is checked again on
  // the base mesh built).
  if (!options.refine.adaptive && options.refine.target_triangles == 0)
    check_uniform_size(static_cast<std::size_t>(std::max(1, base_options_for(options).target_triangles / 2)),
                       options.refine, true);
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
  RefineOptions refine_options = options.refine;
  if (!refine_options.progress) refine_options.progress = options.progress;
  result.remesh = refine(*result.domain, result.base, refine_options);
  result.timings.refine = seconds_since(t);
  check_folds(result, options);
  result.timings.total = seconds_since(start);
  return result;
}

RemeshResult remesh_surface(const TriangleMesh& surface, const RemeshOptions& options) {
  std::vector<int> all(surface.triangles.size());
  for (std::size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
  if (!all.empty() && is_disk_submesh(surface, all)) return remesh(surface, options);
  const auto start = std::chrono::steady_clock::now();
  RemeshResult result;
  result.atlas = std::make_unique<AtlasRemesh>(
      remesh_atlas(surface, options.param, options.base, options.refine, options.atlas, options.progress));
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
