// What the chart stages share about the input: its adjacency and per-face
// geometry, computed once, and the exact disk test of a set of its faces.
#pragma once

#include "scm/core/mesh.h"
#include "topology/adjacency.h"

#include <algorithm>
#include <vector>

namespace scm::chart_detail {

struct SurfaceAdjacency {
  std::vector<int> twin;  ///< halfedge_twins(): -1 on the mesh boundary
  Csr vertex_faces;       ///< vertex_triangles()
  std::vector<Vec3> normal, centroid;
  std::vector<double> area;
};

SurfaceAdjacency surface_adjacency(const TriangleMesh& mesh);

inline int next_halfedge(int h) { return h - h % 3 + (h % 3 + 1) % 3; }

/// Whether the faces for which in_set(f) holds form a disk. `faces` lists
/// exactly those faces. Exact, from three counts: the faces of a manifold,
/// oriented mesh with no pinched vertex form a manifold, orientable surface,
/// and a connected one with chi = 2 - 2g - b = 1 has g = 0 and b = 1.
template <class InSet>
bool is_disk(const TriangleMesh& mesh, const SurfaceAdjacency& adj, const std::vector<int>& faces, InSet in_set) {
  if (faces.empty()) return false;
  std::vector<int> vertices, boundary_starts;
  vertices.reserve(3 * faces.size());
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      vertices.push_back(mesh.triangles[f][k]);
      const int t = adj.twin[3 * f + k];
      if (t < 0 || !in_set(t / 3)) boundary_starts.push_back(mesh.triangles[f][k]);
    }
  // A vertex with two outgoing boundary halfedges has two fans: pinched.
  std::sort(boundary_starts.begin(), boundary_starts.end());
  if (std::adjacent_find(boundary_starts.begin(), boundary_starts.end()) != boundary_starts.end()) return false;
  std::sort(vertices.begin(), vertices.end());
  const long n_vertices = std::unique(vertices.begin(), vertices.end()) - vertices.begin();
  const long n_faces = static_cast<long>(faces.size());
  const long n_edges = (3 * n_faces + static_cast<long>(boundary_starts.size())) / 2;
  if (n_vertices - n_edges + n_faces != 1) return false;
  // Connected through edges: a flood over the sorted face list.
  std::vector<int> sorted = faces;
  std::sort(sorted.begin(), sorted.end());
  std::vector<char> seen(sorted.size(), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  std::size_t reached = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      const int t = adj.twin[3 * sorted[i] + k];
      if (t < 0 || !in_set(t / 3)) continue;
      const int j = static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), t / 3) - sorted.begin());
      if (!seen[j]) seen[j] = 1, ++reached, stack.push_back(j);
    }
  }
  return reached == sorted.size();
}

}  // namespace scm::chart_detail
