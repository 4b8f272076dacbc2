// Remeshing surfaces of any topology through charts (atlas/atlas.h) on the
// shared corpus: per mesh the charts, base triangles, the worst chart's MIPS
// energy, the time, and per level what a watertight remesh must keep (edge
// manifold, the input's genus, boundary loops and components), whether its
// vertices lie on the input, the 5th-percentile smallest angle and the
// Hausdorff and RMS distances to the input (relative to the bounding-box
// diagonal).
//
//   build/bench/atlas_bench [--levels N] [--max-error E] [--obj DIR]
//                           [--charts N] [--max-area A] [--per-chart T] [--fill F] [--no-merge]
//                           [--check-tolerance T] [--no-smooth] [--omega W] [MESH ...]
//
// Without meshes: every file of other/ (each with --fix-orientation's turn
// of faces stored against their neighbours: lionstatue's two). --max-error E:
// adaptive refinement to E times the diagonal instead of uniform levels
// (default: uniform level 4). --obj DIR writes DIR/<name>_l<L>.obj of levels
// 0, half way and the finest. The other options set AtlasOptions and
// RefineOptions fields (named as in atlas/atlas.h and refine/refine.h). A second table
// gives each mesh's time by stage and, adaptive, the distance input to
// remesh against the bound. ATLAS_DEBUG=1 also prints, per level, the
// 5th-percentile smallest angle inside the charts and beside the curves,
// the bad triangles beside curves by how many curve vertices they have, and
// every pair of vertices at one position.
#include "bench_common.h"
#include "scm/atlas/atlas.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/topology/orientation.h"
#include "scm/topology/validate.h"

#include <array>
#include <chrono>
#include <map>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

scm::RawMesh raw_of(const scm::TriangleMesh& m) {
  scm::RawMesh raw;
  raw.points = m.points;
  for (const scm::Triangle& t : m.triangles) raw.faces.push_back({t[0], t[1], t[2]});
  return raw;
}

}  // namespace

int main(int argc, char** argv) {
  int levels = 4;
  double max_error = 0.0;
  std::string obj_dir;
  scm::AtlasOptions atlas;
  scm::RefineOptions refine_base;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) levels = std::atoi(argv[++i]);
    else if (a == "--max-error" && i + 1 < argc) max_error = std::atof(argv[++i]);
    else if (a == "--obj" && i + 1 < argc) obj_dir = argv[++i];
    else if (a == "--charts" && i + 1 < argc) atlas.charts.target_charts = std::atoi(argv[++i]);
    else if (a == "--max-area" && i + 1 < argc) atlas.charts.max_area_distortion = std::atof(argv[++i]);
    else if (a == "--per-chart" && i + 1 < argc) atlas.base_triangles_per_chart = std::atof(argv[++i]);
    else if (a == "--fill" && i + 1 < argc) atlas.min_chart_fill = std::atof(argv[++i]);
    else if (a == "--no-merge") atlas.charts.merge_checked_charts = false;
    else if (a == "--no-smooth") refine_base.smooth = false;
    else if (a == "--omega" && i + 1 < argc) refine_base.smoothing.omega = std::atof(argv[++i]);
    else if (a == "--check-tolerance" && i + 1 < argc)
      atlas.charts.check_param.mips.relative_tolerance = std::atof(argv[++i]);
    else meshes.push_back(a);
  }
  if (meshes.empty())
    for (const scm::corpus::Entry& e : scm::corpus::with_tags(0))
      if (std::string(e.file).rfind("other/", 0) == 0) meshes.push_back(scm::corpus::path(e));

  std::vector<std::string> summaries;
  std::printf("| mesh | faces | genus / loops / components | charts | base triangles | worst chart MIPS | rounds | "
              "seconds | level | triangles | manifold, same topology | duplicate positions (input's) | vertex off surface | "
              "min angle p05 | Hausdorff | RMS |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    const std::string name = std::filesystem::path(path).stem().string();
    try {
      scm::RawMesh raw = scm::read_raw_mesh(path);
      const std::size_t flipped = scm::fix_orientation(raw);
      scm::TopologyReport in_report;
      const scm::TriangleMesh input = scm::require_manifold(raw, {}, &in_report);
      const double diagonal = in_report.bbox_diagonal;
      scm::RefineOptions ro = refine_base;
      ro.levels = levels;
      if (max_error > 0.0) {
        ro.adaptive = true;
        ro.max_error = max_error * diagonal;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const scm::AtlasRemesh a = scm::remesh_atlas(input, {}, {}, ro, atlas);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double worst_mips = 0.0;
      for (const scm::AtlasChart& c : a.chart) worst_mips = std::max(worst_mips, c.param.mean_energy);
      const scm::ScmHierarchy& h = a.remesh.hierarchy;
      scm::DistanceReference reference(input);
      const int finest = h.finest_level();
      for (int l : {0, finest / 2, finest}) {
        const scm::TriangleMesh level = h.level_mesh(l);
        const scm::TopologyReport r = scm::analyze_mesh(raw_of(level));
        const bool same = r.is_manifold() && r.n_misoriented_edges == 0 && r.genus == in_report.genus &&
                          r.n_boundary_loops == in_report.n_boundary_loops &&
                          r.n_components == in_report.n_components;
        const scm::SurfaceDistance d = reference.compare(level);
        const double off = reference.max_vertex_distance(level) / diagonal;
        const scm::TriangleQuality q = scm::triangle_quality(level);
        if (std::getenv("ATLAS_DEBUG")) {
          std::vector<char> seam(h.positions.size(), 0);
          for (const scm::AtlasChart& c : a.chart)
            for (std::size_t v = 0; v < c.atlas_vertex.size(); ++v)
              if (c.atlas_vertex[v] >= 0 && c.remesh.hierarchy.on_boundary[v]) seam[c.atlas_vertex[v]] = 1;
          scm::TriangleMesh inner = level, near = level;
          inner.triangles.clear(), near.triangles.clear();
          for (const scm::Triangle& t : level.triangles)
            (seam[t[0]] || seam[t[1]] || seam[t[2]] ? near : inner).triangles.push_back(t);
          {
            std::map<std::array<double, 3>, int> at;
            for (std::size_t v = 0; v < level.points.size(); ++v) {
              const std::array<double, 3> key{level.points[v][0], level.points[v][1], level.points[v][2]};
              const auto [it, fresh] = at.emplace(key, static_cast<int>(v));
              if (fresh) continue;
              int la = 0, lb = 0;
              for (int k = 0; k <= l; ++k) {
                if (static_cast<std::size_t>(it->second) >= h.levels[k].first_new_vertex) la = k;
                if (v >= h.levels[k].first_new_vertex) lb = k;
              }
              std::printf("   duplicate: vertices %d (level %d, seam %d) and %zu (level %d, seam %d)\n", it->second, la,
                          seam[it->second], v, lb, seam[v]);
            }
          }
          std::size_t bad_by_seam[4] = {0, 0, 0, 0};
          for (const scm::Triangle& t : near.triangles) {
            scm::TriangleMesh one;
            one.points = level.points;
            one.triangles = {t};
            if (scm::triangle_quality(one).min_angle_deg < 10.0)
              ++bad_by_seam[seam[t[0]] + seam[t[1]] + seam[t[2]]];
          }
          std::printf("   bad (<10 deg) seam triangles by seam vertices: 1: %zu, 2: %zu, 3: %zu\n", bad_by_seam[1],
                      bad_by_seam[2], bad_by_seam[3]);
          std::printf("   inner p05 %.1f (%zu), at seams p05 %.1f (%zu); dup positions %zu misoriented %zu nm %zu/%zu\n",
                      scm::triangle_quality(inner).min_angle_p05_deg, inner.triangles.size(),
                      scm::triangle_quality(near).min_angle_p05_deg, near.triangles.size(), r.n_duplicate_positions,
                      r.n_misoriented_edges, r.n_nonmanifold_edges, r.n_nonmanifold_vertices);
        }
        std::printf("| %s | %zu | %d / %d / %d%s | %d | %zu | %.3f | %d | %.2f | %d | %zu | %s | %zu (%zu) | %.1e | %.1f | "
                    "%.3f%% | %.4f%% |\n",
                    name.c_str(), input.triangles.size(), in_report.genus, in_report.n_boundary_loops,
                    in_report.n_components, flipped ? (" (" + std::to_string(flipped) + " turned)").c_str() : "",
                    a.charts.count, h.levels[0].triangles.size(), worst_mips, a.consistency_rounds, seconds, l,
                    level.triangles.size(), same ? "yes" : ("NO: " + scm::summary(r)).c_str(), r.n_duplicate_positions,
                    in_report.n_duplicate_positions, off,
                    q.min_angle_p05_deg, 100.0 * d.hausdorff / diagonal, 100.0 * d.rms / diagonal);
        if (!obj_dir.empty()) scm::write_mesh(obj_dir + "/" + name + "_l" + std::to_string(l) + ".obj", level);
      }
      char row[512];
      const double bound_met =
          max_error > 0.0 ? scm::one_sided_distance(input, h.level_mesh(finest)).max / diagonal : 0.0;
      std::snprintf(row, sizeof row, "| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %d | %d | %s |", name.c_str(), seconds,
                    a.seconds_segment, a.seconds_parametrize, a.seconds_base, a.seconds_refine, a.chord_splits,
                    a.consistency_rounds,
                    max_error > 0.0 ? (std::to_string(100.0 * bound_met).substr(0, 6) + "% (bound " +
                                       std::to_string(100.0 * max_error).substr(0, 5) + "%, " +
                                       std::to_string(a.remesh.error_samples) + " points, " +
                                       std::to_string(a.remesh.over_bound_at_max_level) + " over at the max level)")
                                          .c_str()
                                    : "-");
      summaries.push_back(row);
    } catch (const scm::Error& e) {
      std::printf("| %s | refused: %s |\n", name.c_str(), e.what());
    }
    std::fflush(stdout);
  }
  std::printf("\n| mesh | seconds | segment | parametrize | base meshes | refine | chord splits | rounds | input to "
              "remesh (adaptive) |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& r : summaries) std::printf("%s\n", r.c_str());
}
