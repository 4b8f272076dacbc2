// Remeshing surfaces of any topology through charts (atlas/atlas.h) on the
// shared corpus: per mesh the charts, base triangles, the worst chart's MIPS
// energy, the time, and per level what a watertight remesh must keep (edge
// manifold, the input's genus, boundary loops and components), whether its
// vertices lie on the input, the 5th-percentile smallest angle and the
// Hausdorff and RMS distances to the input (relative to the bounding-box
// diagonal).
//
//   build/bench/atlas_bench [--levels N] [--max-error E] [--obj DIR] [MESH ...]
//
// Without meshes: every file of other/ (lionstatue with --fix-orientation's
// turn of its two flipped faces). --max-error E: adaptive refinement to E
// times the diagonal instead of uniform levels (default: uniform level 4).
// --obj DIR writes DIR/<name>_l<L>.obj of levels 0, 2 and the finest.
#include "bench_common.h"
#include "scm/atlas/atlas.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/topology/orientation.h"
#include "scm/topology/validate.h"

#include <chrono>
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
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) levels = std::atoi(argv[++i]);
    else if (a == "--max-error" && i + 1 < argc) max_error = std::atof(argv[++i]);
    else if (a == "--obj" && i + 1 < argc) obj_dir = argv[++i];
    else if (a == "--max-area" && i + 1 < argc) atlas.charts.max_area_distortion = std::atof(argv[++i]);
    else if (a == "--per-chart" && i + 1 < argc) atlas.base_triangles_per_chart = std::atof(argv[++i]);
    else if (a == "--fill" && i + 1 < argc) atlas.min_chart_fill = std::atof(argv[++i]);
    else meshes.push_back(a);
  }
  if (meshes.empty())
    for (const scm::corpus::Entry& e : scm::corpus::with_tags(0))
      if (std::string(e.file).rfind("other/", 0) == 0) meshes.push_back(scm::corpus::path(e));

  std::printf("| mesh | faces | genus / loops / components | charts | base triangles | worst chart MIPS | rounds | "
              "seconds | level | triangles | manifold, same topology | vertex off surface | min angle p05 | "
              "Hausdorff | RMS |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    const std::string name = std::filesystem::path(path).stem().string();
    try {
      scm::RawMesh raw = scm::read_raw_mesh(path);
      const std::size_t flipped = scm::fix_orientation(raw);
      scm::TopologyReport in_report;
      const scm::TriangleMesh input = scm::require_manifold(raw, {}, &in_report);
      const double diagonal = in_report.bbox_diagonal;
      scm::RefineOptions ro;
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
                          r.n_components == in_report.n_components && r.n_duplicate_positions == 0;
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
          std::printf("   inner p05 %.1f (%zu), at seams p05 %.1f (%zu); dup positions %zu misoriented %zu nm %zu/%zu\n",
                      scm::triangle_quality(inner).min_angle_p05_deg, inner.triangles.size(),
                      scm::triangle_quality(near).min_angle_p05_deg, near.triangles.size(), r.n_duplicate_positions,
                      r.n_misoriented_edges, r.n_nonmanifold_edges, r.n_nonmanifold_vertices);
        }
        std::printf("| %s | %zu | %d / %d / %d%s | %d | %zu | %.3f | %d | %.2f | %d | %zu | %s | %.1e | %.1f | %.3f%% | "
                    "%.4f%% |\n",
                    name.c_str(), input.triangles.size(), in_report.genus, in_report.n_boundary_loops,
                    in_report.n_components, flipped ? (" (" + std::to_string(flipped) + " turned)").c_str() : "",
                    a.charts.count, h.levels[0].triangles.size(), worst_mips, a.consistency_rounds, seconds, l,
                    level.triangles.size(), same ? "yes" : ("NO: " + scm::summary(r)).c_str(), off,
                    q.min_angle_p05_deg, 100.0 * d.hausdorff / diagonal, 100.0 * d.rms / diagonal);
        if (!obj_dir.empty()) scm::write_mesh(obj_dir + "/" + name + "_l" + std::to_string(l) + ".obj", level);
      }
      if (max_error > 0.0)
        std::printf("| %s | bound %.3f%%: input to remesh %.4f%% (%zu points checked, %zu over at max level) |\n",
                    name.c_str(), 100.0 * max_error,
                    100.0 * scm::one_sided_distance(input, h.level_mesh(finest)).max / diagonal,
                    a.remesh.error_samples, a.remesh.over_bound_at_max_level);
    } catch (const scm::Error& e) {
      std::printf("| %s | refused: %s |\n", name.c_str(), e.what());
    }
    std::fflush(stdout);
  }
}
