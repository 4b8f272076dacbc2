// Where the small angles of a remesh come from: per mesh, the finest
// level's triangles below 15 degrees (the bar of the 5th-percentile
// smallest angle) split by what they are and where they sit:
//
//   * green halves (the closure of a leaf whose neighbour is finer) against
//     red triangles;
//   * at a boundary: a corner on the surface boundary or, through charts,
//     on a curve between two charts (a "seam");
//   * for the red ones, whether they were born thin (a parent of 15 degrees
//     or more, all on final positions) or inherited it from a thin parent;
//
// and the 5th percentile of the leaves before the green closure splits
// them (a green pair counted once, as its red leaf): what the closure costs.
//
//   build/bench/angle_report [--max-error E | --levels N] [--base-triangles T] [MESH ...]
//
// Default: --max-error 0.001 (relative to the bounding-box diagonal) on
// every disk of the shared corpus. Any manifold mesh works (through charts
// if it is not a disk). Markdown on stdout.
#include "bench_common.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

constexpr double kThinDeg = 15.0;

struct Row {
  std::size_t triangles = 0, thin = 0, thin_green = 0, thin_boundary = 0, thin_red_born = 0, thin_red_inherited = 0;
  double p05 = 0.0;
  double p05_leaves = 0.0;  // of the leaves before their green split: what the closure costs
};

Row measure(const scm::RemeshResult& r) {
  const scm::ScmHierarchy& h = r.remesh.hierarchy;
  const int finest = h.finest_level();
  std::vector<std::vector<int>> parent(finest + 1);
  for (int l = 1; l <= finest; ++l) parent[l] = scm::parent_triangles(h, l);
  const std::vector<scm::LeafTriangle> leaves = h.leaf_triangles(finest);

  // A vertex is on a boundary when it is on the surface's, or when leaves
  // of two charts meet at it.
  std::vector<char> boundary(h.on_boundary.begin(), h.on_boundary.end());
  std::vector<int> chart_of_vertex(h.positions.size(), -1);
  if (r.atlas)
    for (const scm::LeafTriangle& t : leaves) {
      int red = t.red;
      for (int l = t.level; l > 0; --l) red = parent[l][red];
      const int chart = r.atlas->base_chart[red];
      for (int v : t.vertices) {
        if (chart_of_vertex[v] >= 0 && chart_of_vertex[v] != chart) boundary[v] = 1;
        chart_of_vertex[v] = chart;
      }
    }

  auto angle_of = [&](const scm::Triangle& t) {
    return scm::smallest_angle_deg(h.positions[t[0]], h.positions[t[1]], h.positions[t[2]]);
  };
  Row row;
  for (const scm::LeafTriangle& t : leaves) {
    const double a = angle_of(t.vertices);
    if (a >= kThinDeg) continue;
    ++row.thin;
    if (boundary[t.vertices[0]] || boundary[t.vertices[1]] || boundary[t.vertices[2]]) ++row.thin_boundary;
    if (t.green_half >= 0) {
      ++row.thin_green;
    } else if (t.level > 0) {
      const int p = parent[t.level][t.red];
      (angle_of(h.levels[t.level - 1].triangles[p]) >= kThinDeg ? row.thin_red_born : row.thin_red_inherited)++;
    }
  }
  row.triangles = leaves.size();
  row.p05 = scm::triangle_quality(h.level_mesh(finest)).min_angle_p05_deg;
  // Each green pair counted once, as the red leaf it halves.
  scm::TriangleMesh unsplit{h.positions, {}};
  for (const scm::LeafTriangle& t : leaves)
    if (t.green_half <= 0) unsplit.triangles.push_back(h.levels[t.level].triangles[t.red]);
  row.p05_leaves = scm::triangle_quality(unsplit).min_angle_p05_deg;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  double max_error = 0.001;
  int levels = -1, base_triangles = 0;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max-error" && i + 1 < argc) max_error = std::atof(argv[++i]);
    else if (a == "--levels" && i + 1 < argc) levels = std::atoi(argv[++i]);
    else if (a == "--base-triangles" && i + 1 < argc) base_triangles = std::atoi(argv[++i]);
    else meshes.push_back(a);
  }
  if (meshes.empty()) meshes = scm::bench::shared_disks();
  if (meshes.empty()) {
    std::printf("no meshes: the shared corpus (../shared/corpus) is absent\n");
    return 0;
  }
  if (levels >= 0) std::printf("Uniform level %d.\n\n", levels);
  else std::printf("Adaptive, --max-error %g.\n\n", max_error);
  std::printf(
      "| mesh | triangles | min angle p05 | p05 of the leaves, unsplit | below 15 deg | green halves | at a boundary | "
      "red, born thin | red, inherited |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    const std::string name = std::filesystem::path(path).stem().string();
    try {
      const scm::TriangleMesh input = scm::require_manifold(scm::read_raw_mesh(path));
      scm::RemeshOptions o;
      if (base_triangles > 0) o.base.target_triangles = base_triangles;
      if (levels >= 0) {
        o.refine.levels = levels;
      } else {
        o.refine.adaptive = true;
        o.refine.max_error = max_error * scm::bbox_diagonal(input);
      }
      const Row r = measure(scm::remesh_surface(input, o));
      auto share = [&](std::size_t n) { return r.thin ? 100.0 * n / r.thin : 0.0; };
      std::printf("| %s | %zu | %.1f | %.1f | %zu (%.1f%%) | %.0f%% | %.0f%% | %.0f%% | %.0f%% |\n", name.c_str(),
                  r.triangles, r.p05, r.p05_leaves, r.thin, 100.0 * r.thin / r.triangles, share(r.thin_green),
                  share(r.thin_boundary), share(r.thin_red_born), share(r.thin_red_inherited));
    } catch (const std::exception& e) {
      std::printf("| %s | refused: %s |\n", name.c_str(), e.what());
    }
    std::fflush(stdout);
  }
}
