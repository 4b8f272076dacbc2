#include "scm/topology/boundary.h"

#include "scm/core/error.h"
#include "topology/adjacency.h"

namespace scm {

std::vector<int> boundary_loop(const TriangleMesh& disk) {
  // A directed edge a->b whose reverse no face uses is a boundary edge; in a
  // consistently oriented disk they chain into one loop with the surface on
  // the left.
  const std::size_t nv = vertex_count(disk.triangles);
  const std::vector<int> twins = halfedge_twins(disk.triangles, outgoing_halfedges(nv, disk.triangles));
  // next[a] = b for the boundary edge a->b; where a has several (not a
  // disk), the last in halfedge order.
  std::vector<int> next(nv, -1);
  std::size_t n_starts = 0;  // vertices with a boundary edge leaving them
  int start = -1;
  for (int h : boundary_halfedges(twins)) {
    const Triangle& t = disk.triangles[halfedge_triangle(h)];
    const int k = halfedge_edge(h);
    const int a = t[k];
    if (next[a] < 0) {
      ++n_starts;
      if (start < 0 || a < start) start = a;
    }
    next[a] = t[(k + 1) % 3];
  }
  if (n_starts == 0) throw Error(ErrorCode::InvalidTopology, "the surface has no boundary");
  std::vector<int> loop;
  int v = start;
  do {
    loop.push_back(v);
    if (next[v] < 0 || loop.size() > n_starts)
      throw Error(ErrorCode::InvalidTopology, "the boundary is not a single simple loop");
    v = next[v];
  } while (v != start);
  if (loop.size() != n_starts) throw Error(ErrorCode::InvalidTopology, "the surface has more than one boundary loop");
  return loop;
}

}  // namespace scm
