#include "chart/curves.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scm::chart_detail {

void chart_curves(const TriangleMesh& mesh, const SurfaceAdjacency& adj, const ChartOptions& options, Charts& charts) {
  const std::vector<int>& chart = charts.chart_of_face;
  const int n_halfedges = static_cast<int>(3 * mesh.triangles.size());
  auto tail = [&](int h) { return mesh.triangles[h / 3][h % 3]; };
  auto head = [&](int h) { return mesh.triangles[h / 3][(h % 3 + 1) % 3]; };
  auto right_of = [&](int h) { return adj.twin[h] < 0 ? -1 : chart[adj.twin[h] / 3]; };
  auto on_boundary = [&](int h) { return right_of(h) != chart[h / 3]; };
  // The next halfedge of the same chart's boundary loop: turn around the head.
  auto next_on_loop = [&](int h) {
    int n = next_halfedge(h);
    while (adj.twin[n] >= 0 && chart[adj.twin[n] / 3] == chart[h / 3]) n = next_halfedge(adj.twin[n]);
    return n;
  };

  // Chart boundary edges per vertex (each edge once) and the other ends.
  const std::size_t n_vertices = adj.vertex_faces.rows();
  std::vector<int> degree(n_vertices, 0), mesh_boundary_degree(n_vertices, 0);
  std::vector<std::vector<int>> ends(n_vertices);
  for (int h = 0; h < n_halfedges; ++h) {
    if (!on_boundary(h)) continue;
    const int r = right_of(h);
    if (r != -1 && r < chart[h / 3]) continue;  // the other side counts it
    const int a = tail(h), b = head(h);
    ++degree[a], ++degree[b];
    if (r == -1) ++mesh_boundary_degree[a], ++mesh_boundary_degree[b];
    ends[a].push_back(b), ends[b].push_back(a);
  }
  std::vector<char> corner(n_vertices, 0);
  const double corner_cos = std::cos(options.curve_corner_angle_degrees * 3.14159265358979323846 / 180.0);
  for (std::size_t v = 0; v < n_vertices; ++v) {
    if (degree[v] == 0) continue;
    if (degree[v] != 2) {
      corner[v] = 1;
      continue;
    }
    // Angle at v between its two boundary edges: below the threshold, a
    // corner. Only on the mesh boundary, a given outline: chart boundaries
    // run along triangle edges and zigzag at every vertex.
    if (mesh_boundary_degree[v] != 2) continue;
    const Vec3 e0 = mesh.points[ends[v][0]] - mesh.points[v], e1 = mesh.points[ends[v][1]] - mesh.points[v];
    const double len = e0.norm() * e1.norm();
    if (len > 0 && OpenMesh::dot(e0, e1) / len > corner_cos) corner[v] = 1;
  }

  // Loops without a corner (a hole inside one chart, two charts sharing a
  // whole loop) start at their smallest vertex, the same from either side.
  std::vector<char> seen(n_halfedges, 0);
  std::vector<std::vector<int>> loops;
  for (int h = 0; h < n_halfedges; ++h) {
    if (seen[h] || !on_boundary(h)) continue;
    std::vector<int> loop;
    for (int g = h; !seen[g]; g = next_on_loop(g)) seen[g] = 1, loop.push_back(g);
    if (std::none_of(loop.begin(), loop.end(), [&](int g) { return corner[tail(g)]; })) {
      int smallest = tail(loop.front());
      for (int g : loop) smallest = std::min(smallest, tail(g));
      corner[smallest] = 1;
    }
    loops.push_back(std::move(loop));
  }

  charts.curves.clear();
  for (const std::vector<int>& loop : loops) {
    const std::size_t n = loop.size();
    std::size_t start = 0;
    while (!corner[tail(loop[start])]) ++start;
    ChartCurve curve;
    for (std::size_t i = 0; i < n; ++i) {
      const int h = loop[(start + i) % n];
      if (curve.vertices.empty()) {
        curve.vertices.push_back(tail(h));
        curve.left_chart = chart[h / 3];
        curve.right_chart = right_of(h);
      }
      curve.vertices.push_back(head(h));
      const bool last = i + 1 == n;
      const int next = loop[(start + i + 1) % n];
      if (last || corner[head(h)] || right_of(next) != curve.right_chart) {
        // Each shared edge once: from the side of the smaller chart.
        if (curve.right_chart == -1 || curve.left_chart < curve.right_chart) charts.curves.push_back(curve);
        curve = ChartCurve();
      }
    }
  }
  charts.corners.clear();
  for (std::size_t v = 0; v < n_vertices; ++v)
    if (corner[v]) charts.corners.push_back(static_cast<int>(v));
}

}  // namespace scm::chart_detail
