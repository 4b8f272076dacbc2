// Segmentation into disk charts on the shared corpus: per mesh the charts,
// corners and curves, the worst and mean chart MIPS energy, and the time.
//
//   build/bench/chart_bench [--ply DIR] [--target N] [--max-mips E] [--crease DEG]
//                           [--compactness W] [--lloyd N]
//                           [--no-merge] [--retry-merges] [--atlas] [MESH ...]
// --atlas segments as the atlas does (a disk component seeded like the rest,
// the checks' maps from the conformal start, the mesh read and oriented as
// atlas_bench reads it).
//
// Without meshes: every file of other/ (lionstatue with its two flipped
// faces turned back, as the corpus README names them), then the disks.
// --ply DIR writes DIR/<name>_charts.ply with a colour per chart on split
// vertices (every face its own three vertices), for f3d.
#include "bench_common.h"
#include "scm/atlas/atlas.h"
#include "scm/chart/charts.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/topology/orientation.h"
#include "scm/topology/validate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

/// The faces of `raw` as triangles, unreferenced vertices dropped.
scm::TriangleMesh referenced_triangles(const scm::RawMesh& raw) {
  scm::VertexAttributes unused;
  return scm::triangles_with_attributes(raw, unused);
}

/// A colour per chart, neighbours in id order far apart on the hue circle.
void chart_colour(int chart, int& r, int& g, int& b) {
  const double h = std::fmod(chart * 0.618033988749895, 1.0) * 6.0;
  const double s = (chart % 3 == 0) ? 0.75 : (chart % 3 == 1 ? 0.55 : 0.95), v = (chart % 2 == 0) ? 0.95 : 0.8;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  r = static_cast<int>(255 * rgb[i % 6][0]), g = static_cast<int>(255 * rgb[i % 6][1]),
  b = static_cast<int>(255 * rgb[i % 6][2]);
}

void write_chart_ply(const std::string& path, const scm::TriangleMesh& m, const scm::Charts& charts) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << 3 * m.triangles.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\nelement face "
      << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    int r, g, b;
    chart_colour(charts.chart_of_face[f], r, g, b);
    for (int v : m.triangles[f]) {
      const scm::Vec3& p = m.points[v];
      out << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << r << ' ' << g << ' ' << b << '\n';
    }
  }
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    out << "3 " << 3 * f << ' ' << 3 * f + 1 << ' ' << 3 * f + 2 << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  std::string ply_dir;
  scm::ChartOptions options;
  bool atlas = false;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ply" && i + 1 < argc) ply_dir = argv[++i];
    else if (a == "--target" && i + 1 < argc) options.target_charts = std::atoi(argv[++i]);
    else if (a == "--max-mips" && i + 1 < argc) options.max_mips_energy = std::atof(argv[++i]);
    else if (a == "--crease" && i + 1 < argc) options.crease_angle_degrees = std::atof(argv[++i]);
    else if (a == "--compactness" && i + 1 < argc) options.compactness = std::atof(argv[++i]);
    else if (a == "--no-merge") options.merge_checked_charts = false;
    else if (a == "--retry-merges") options.retry_failed_merges = true;
    else if (a == "--atlas") {
      options.keep_disks_whole = false, atlas = true;
      options.check_param.conformal_start = options.check_param.conformal_start || scm::AtlasOptions{}.conformal_start;
    } else if (a == "--lloyd" && i + 1 < argc) options.lloyd_iterations = std::atoi(argv[++i]);
    else meshes.push_back(a);
  }
  if (meshes.empty()) {
    for (const scm::corpus::Entry& e : scm::corpus::with_tags(0))
      if (std::string(e.file).rfind("other/", 0) == 0) meshes.push_back(scm::corpus::path(e));
    for (const std::string& d : scm::bench::shared_disks()) meshes.push_back(d);
  }
  std::printf(
      "| mesh | faces | charts | corners | curves | worst MIPS | mean MIPS | worst area distortion | worst roundness | "
      "MIPS splits | "
      "leftover charts | seconds "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    const std::string name = std::filesystem::path(path).stem().string();
    scm::TriangleMesh m;
    try {
      if (atlas) {
        // Read as atlas_bench and the tools read it: the charts the atlas gets.
        scm::RawMesh raw = scm::read_raw_mesh(path);
        scm::fix_orientation(raw);
        m = scm::require_manifold(raw);
      } else {
        m = referenced_triangles(scm::read_raw_mesh(path));
      }
    } catch (const scm::Error& e) {
      std::printf("| %s | cannot read: %s |\n", name.c_str(), e.what());
      continue;
    }
    if (name == "lionstatue" && !atlas)
      for (int f : {63303, 63304}) std::swap(m.triangles[f][1], m.triangles[f][2]);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const scm::Charts c = scm::segment_into_disks(m, options);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double worst = 0, weighted = 0, area = 0, worst_area = 0;
      double worst_round = 0;
      for (const scm::Chart& ch : c.charts) {
        worst_area = std::max(worst_area, ch.area_distortion);
        // Roundness: perimeter^2 / (4 pi area), 1 for a flat disc; a thin strip is large.
        double perimeter = 0;
        for (std::size_t i = 0; i < ch.boundary.size(); ++i)
          perimeter += (m.points[ch.boundary[i]] - m.points[ch.boundary[(i + 1) % ch.boundary.size()]]).norm();
        worst_round = std::max(worst_round, perimeter * perimeter / (4 * M_PI * ch.area));
      }
      for (const scm::Chart& ch : c.charts)
        worst = std::max(worst, ch.mips_energy), weighted += ch.mips_energy * ch.area, area += ch.area;
      std::printf("| %s | %zu | %d | %zu | %zu | %.3f | %.3f | %.2f | %.1f | %d | %d | %.2f |\n", name.c_str(),
                  m.triangles.size(), c.count, c.corners.size(), c.curves.size(), worst, weighted / area, worst_area,
                  worst_round, c.mips_splits, c.topology_splits, s);
      if (!ply_dir.empty()) write_chart_ply(ply_dir + "/" + name + "_charts.ply", m, c);
    } catch (const scm::Error& e) {
      std::printf("| %s | %zu | refused: %s |\n", name.c_str(), m.triangles.size(), e.what());
    }
    std::fflush(stdout);
  }
}
