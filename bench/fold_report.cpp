// Folds of the remeshes of the corpus: per mesh, uniform level 4 and
// adaptive to 0.1% of the diagonal, the triangles turned over in their
// parameter domain and those without area (metrics/quality.h:
// count_folds), on the finest level and the most on any level, with the
// smoothing's untangling (the default) and without it.
//
//   build/bench/fold_report [MESH ...]
//
// Default: every disk of the shared corpus and every manifold mesh of its
// other/ (lionstatue with its two flipped faces turned). Markdown on stdout.
#include "bench_common.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh.h"
#include "scm/topology/orientation.h"
#include "scm/topology/validate.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct Folds {
  scm::FoldCount finest, most;  // most: the level with the most of them
  double seconds = 0.0;
};

Folds measure(const scm::TriangleMesh& mesh, bool adaptive, bool untangle, double diagonal) {
  scm::RemeshOptions o;
  o.refine.smoothing.untangle_passes = untangle ? o.refine.smoothing.untangle_passes : 0;
  if (adaptive) {
    o.refine.adaptive = true;
    o.refine.max_error = 0.001 * diagonal;
  } else {
    o.refine.levels = 4;
  }
  const auto t0 = scm::bench::Clock::now();
  const scm::RemeshResult r = scm::remesh_surface(mesh, o);
  Folds f;
  f.seconds = scm::bench::seconds_since(t0);
  f.finest = r.folds.back();
  for (const scm::FoldCount& c : r.folds)
    if (c.total() > f.most.total()) f.most = c;
  return f;
}

std::string cell(const scm::FoldCount& c) {
  return std::to_string(c.turned_over) + " / " + std::to_string(c.zero_area);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes(argv + 1, argv + argc);
  if (meshes.empty()) {
    meshes = scm::bench::shared_disks();
    for (const scm::corpus::Entry& e : scm::corpus::with_tags(0))
      if (std::string(e.file).rfind("other/", 0) == 0) meshes.push_back(scm::corpus::path(e));
  }
  std::printf(
      "Folds: triangles turned over in their parameter domain / without area, on the finest level and on "
      "the level with the most; untangling (the default) against none.\n\n");
  std::printf(
      "| mesh | refinement | finest | most on a level | finest, no untangling | most, no untangling | "
      "seconds |\n|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    const std::string name = std::filesystem::path(path).stem().string();
    scm::TriangleMesh mesh;
    double diagonal = 0.0;
    try {
      scm::RawMesh raw = scm::read_raw_mesh(path);
      scm::fix_orientation(raw);
      scm::TopologyReport report;
      mesh = scm::require_manifold(raw, {}, &report);
      diagonal = report.bbox_diagonal;
    } catch (const scm::Error& e) {
      std::printf("| %s | refused: %s |||||| \n", name.c_str(), e.what());
      continue;
    }
    for (bool adaptive : {false, true}) {
      try {
        const Folds with = measure(mesh, adaptive, true, diagonal), without = measure(mesh, adaptive, false, diagonal);
        std::printf("| %s | %s | %s | %s | %s | %s | %.2f |\n", name.c_str(), adaptive ? "adaptive 0.1%" : "level 4",
                    cell(with.finest).c_str(), cell(with.most).c_str(), cell(without.finest).c_str(),
                    cell(without.most).c_str(), with.seconds);
      } catch (const scm::Error& e) {
        std::printf("| %s | %s | failed: %s |||||\n", name.c_str(), adaptive ? "adaptive 0.1%" : "level 4", e.what());
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
