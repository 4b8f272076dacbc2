// Remesh quality per disk of the shared corpus:
// base mesh size, MIPS energy and sweeps, and per level the symmetric
// Hausdorff and RMS distance to the input (relative to the bounding-box
// diagonal) and the largest distance of a remesh vertex from the input.
//
//   build/bench/corpus_report [--levels N] [MESH ...]
#include "bench_common.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  int levels = 5;
  std::vector<std::string> meshes;
  scm::bench::parse_levels_and_meshes(argc, argv, levels, meshes);
  std::printf("| mesh | F in | base F | corners | MIPS energy | sweeps (finest) | flipped | param s | total s |");
  for (int l = 0; l <= levels; ++l) std::printf(" L%d Hausdorff / RMS |", l);
  std::printf(" max vertex-to-input | L%d p05 angle | L%d area cv |\n|---|---|---|---|---|---|---|---|---|", levels,
              levels);
  for (int l = 0; l <= levels + 3; ++l) std::printf("---|");
  std::printf("\n");
  for (const std::string& path : meshes) {
    if (!std::filesystem::exists(path)) {
      std::printf("SKIPPED: %s not found (the shared corpus is absent)\n", path.c_str());
      continue;
    }
    const scm::TriangleMesh input = scm::require_disk(scm::read_raw_mesh(path));
    scm::RemeshOptions o;
    o.refine.levels = levels;
    const scm::RemeshResult r = scm::remesh(input, o);
    std::size_t corners = 0;
    for (char c : r.base.is_corner) corners += c ? 1 : 0;
    std::printf("| %s | %zu | %zu | %zu | %.5f | %d | %zu | %.2f | %.2f |",
                std::filesystem::path(path).filename().c_str(), input.triangles.size(), r.base.triangles.size(),
                corners, r.param.mean_energy, r.param.sweeps, r.param.flipped_triangles, r.timings.parametrize,
                r.timings.total);
    double worst_vertex = 0.0;
    scm::DistanceOptions dopt;
    dopt.samples = 50000;
    const scm::DistanceReference reference(input, dopt);
    for (int l = 0; l <= levels; ++l) {
      const scm::TriangleMesh m = r.remesh.hierarchy.level_mesh(l);
      const scm::SurfaceDistance d = reference.compare(m);
      std::printf(" %.4f / %.5f |", d.hausdorff / d.diagonal, d.rms / d.diagonal);
      worst_vertex = std::max(worst_vertex, reference.max_vertex_distance(m) / d.diagonal);
    }
    const scm::TriangleQuality q = scm::triangle_quality(r.remesh.hierarchy.level_mesh(levels));
    std::printf(" %.1e | %.1f | %.3f |\n", worst_vertex, q.min_angle_p05_deg, q.area_cv);
    std::fflush(stdout);
  }
  return 0;
}
