#include "scm/topology/boundary.h"

#include "scm/core/error.h"
#include "scm/core/geometry.h"

#include <algorithm>
#include <unordered_map>

namespace scm {

std::vector<int> boundary_loop(const TriangleMesh& disk) {
  // A directed edge a->b whose reverse no face uses is a boundary edge; in a
  // consistently oriented disk they chain into one loop with the surface on
  // the left.
  std::unordered_map<std::uint64_t, char> directed;
  directed.reserve(disk.triangles.size() * 3);
  for (const Triangle& t : disk.triangles)
    for (int k = 0; k < 3; ++k) directed[directed_edge_key(t[k], t[(k + 1) % 3])] = 1;
  std::unordered_map<int, int> next;
  for (const Triangle& t : disk.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (!directed.count(directed_edge_key(b, a))) next[a] = b;
    }
  if (next.empty()) throw Error(ErrorCode::InvalidTopology, "the surface has no boundary");
  int start = next.begin()->first;
  for (const auto& kv : next) start = std::min(start, kv.first);
  std::vector<int> loop;
  int v = start;
  do {
    loop.push_back(v);
    auto it = next.find(v);
    if (it == next.end() || loop.size() > next.size())
      throw Error(ErrorCode::InvalidTopology, "the boundary is not a single simple loop");
    v = it->second;
  } while (v != start);
  if (loop.size() != next.size())
    throw Error(ErrorCode::InvalidTopology, "the surface has more than one boundary loop");
  return loop;
}

}  // namespace scm
