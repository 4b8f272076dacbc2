// Benchmark: per-stage time and peak memory of the remesher on the largest
// disk of the shared corpus (igea_front.ply, 199k triangles) at level 6.
//
//   build/bench/remesh_bench [MESH] [--levels N] [--repeat K]
//
// Prints one line per stage and repetition, then the medians; the target is
// the whole run under 10 s for a 100k-triangle input on 2 cores.
#include "scm/io/mesh_io.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"
#include "support/corpus_registry.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = scm::corpus::path(*scm::corpus::find("igea_front"));  // the largest disk
  int levels = 6, repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) levels = std::atoi(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else path = a;
  }
  if (!std::filesystem::exists(path)) {
    std::printf("SKIPPED: %s not found (the shared corpus is absent)\n", path.c_str());
    return 0;
  }
  using Clock = std::chrono::steady_clock;
  std::vector<double> t_read, t_param, t_base, t_refine, t_total;
  std::size_t triangles_in = 0, triangles_out = 0, base_triangles = 0;
  int sweeps = 0;
  double energy = 0.0;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    const scm::TriangleMesh disk = scm::require_disk(scm::read_raw_mesh(path));
    const double read = std::chrono::duration<double>(Clock::now() - t0).count();
    scm::RemeshOptions options;
    options.refine.levels = levels;
    const scm::RemeshResult result = scm::remesh(disk, options);
    const double total = std::chrono::duration<double>(Clock::now() - t0).count();
    t_read.push_back(read);
    t_param.push_back(result.timings.parametrize);
    t_base.push_back(result.timings.base_mesh);
    t_refine.push_back(result.timings.refine);
    t_total.push_back(total);
    triangles_in = disk.triangles.size();
    triangles_out = result.remesh.hierarchy.levels.back().triangles.size();
    base_triangles = result.base.triangles.size();
    sweeps = result.param.sweeps;
    energy = result.param.mean_energy;
    std::printf(
        "run %d: read+validate %.2f s, parametrize %.2f s (%d sweeps, energy %.5f), base %.3f s, "
        "refine+lift %.2f s, total %.2f s\n",
        r + 1, read, result.timings.parametrize, sweeps, energy, result.timings.base_mesh, result.timings.refine,
        total);
  }
  std::printf("\n%s: %zu triangles in, base %zu, level %d: %zu triangles out\n", path.c_str(), triangles_in,
              base_triangles, levels, triangles_out);
  std::printf(
      "median of %d: read+validate %.2f s | parametrize %.2f s | base mesh %.3f s | refine+lift %.2f s | "
      "total %.2f s | peak RSS %.0f MiB\n",
      repeat, median(t_read), median(t_param), median(t_base), median(t_refine), median(t_total), peak_rss_mib());
  return 0;
}
