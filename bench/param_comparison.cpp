// Fig. 10 of the paper, as a table: the remesh quality that each
// parametrization gives, on every disk of the shared corpus.
//
//   build/bench/param_comparison [--levels N] [MESH ...]
//
// Per mesh and method: the 5th percentile of the per-triangle smallest
// angle (higher is better) and the area std/mean (lower is better) of the
// level-N remesh, plus its symmetric Hausdorff and RMS distance to the input
// relative to the bounding-box diagonal. The paper's claim is the order
// MIPS > harmonic > uniform on both quality figures.
#include "bench_common.h"
#include "scm/core/error.h"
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
  std::printf(
      "| mesh | method | MIPS energy | flipped | base F | p05 min angle | area cv | Hausdorff | RMS | order holds |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    if (!std::filesystem::exists(path)) {
      std::printf("SKIPPED: %s not found (the shared corpus is absent)\n", path.c_str());
      continue;
    }
    const scm::TriangleMesh input = scm::require_disk(scm::read_raw_mesh(path));
    const std::string name = std::filesystem::path(path).filename().string();
    double p05[3] = {0, 0, 0}, cv[3] = {0, 0, 0};
    bool ok[3] = {false, false, false};
    int i = 0;
    for (scm::ParamMethod m : {scm::ParamMethod::Uniform, scm::ParamMethod::Harmonic, scm::ParamMethod::Mips}) {
      scm::RemeshOptions o;
      o.param.method = m;
      o.refine.levels = levels;
      try {
        const scm::RemeshResult r = scm::remesh(input, o);
        const scm::TriangleMesh out = r.remesh.hierarchy.level_mesh(levels);
        const scm::TriangleQuality q = scm::triangle_quality(out);
        scm::DistanceOptions dopt;
        dopt.samples = 30000;
        const scm::SurfaceDistance d = scm::surface_distance(input, out, dopt);
        p05[i] = q.min_angle_p05_deg;
        cv[i] = q.area_cv;
        ok[i] = true;
        const bool last = m == scm::ParamMethod::Mips;
        const bool order =
            ok[0] && ok[1] && ok[2] && p05[2] > p05[1] && p05[1] > p05[0] && cv[2] < cv[1] && cv[1] < cv[0];
        std::printf("| %s | %s | %.4f | %zu | %zu | %.2f | %.3f | %.5f | %.6f | %s |\n", name.c_str(),
                    scm::to_string(m), r.param.mean_energy, r.param.flipped_triangles, r.base.triangles.size(),
                    q.min_angle_p05_deg, q.area_cv, d.hausdorff / d.diagonal, d.rms / d.diagonal,
                    last ? (order ? "yes" : "NO") : "");
      } catch (const scm::Error& e) {
        std::printf("| %s | %s | failed: %s | | | | | | | |\n", name.c_str(), scm::to_string(m), e.what());
      }
      std::fflush(stdout);
      ++i;
    }
  }
  return 0;
}
