#include "scm/topology/orientation.h"

#include "scm/core/error.h"

#include <algorithm>
#include <array>
#include <queue>
#include <string>
#include <vector>

namespace scm {

namespace {

// One face side: the undirected edge (lo, hi), the face, and whether the face
// runs it lo -> hi.
struct EdgeUse {
  int lo, hi, face;
  bool forward;
};

bool usable(const std::vector<int>& f, std::size_t n_points) {
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f[k] < 0 || static_cast<std::size_t>(f[k]) >= n_points) return false;
    for (std::size_t j = 0; j < k; ++j)
      if (f[j] == f[k]) return false;
  }
  return f.size() >= 3;
}

// Reverses face f's corner order, keeping its first corner, and its corners'
// attributes with it.
void reverse_face(RawMesh& raw, std::size_t f, std::size_t first_corner) {
  std::vector<int>& face = raw.faces[f];
  std::reverse(face.begin() + 1, face.end());
  auto reverse_corners = [&](auto& values) {
    if (values.empty()) return;
    std::reverse(values.begin() + static_cast<std::ptrdiff_t>(first_corner + 1),
                 values.begin() + static_cast<std::ptrdiff_t>(first_corner + face.size()));
  };
  for (auto& set : raw.corner_texcoords) reverse_corners(set);
  reverse_corners(raw.corner_normals);
  reverse_corners(raw.corner_colors);
}

}  // namespace

std::size_t fix_orientation(RawMesh& raw) {
  const std::size_t n_faces = raw.faces.size();
  std::vector<EdgeUse> uses;
  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::vector<int>& face = raw.faces[f];
    if (!usable(face, raw.points.size())) continue;
    for (std::size_t k = 0; k < face.size(); ++k) {
      const int a = face[k], b = face[(k + 1) % face.size()];
      uses.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f), a < b});
    }
  }
  std::sort(uses.begin(), uses.end(),
            [](const EdgeUse& x, const EdgeUse& y) { return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi; });
  // Per face, its manifold neighbours and whether they agree with it: two
  // faces agree when they run their shared edge in opposite directions.
  struct Link {
    int face;
    bool same_direction;
  };
  std::vector<std::vector<Link>> links(n_faces);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i == 2) {
      const EdgeUse &x = uses[i], &y = uses[i + 1];
      const bool same = x.forward == y.forward;
      links[x.face].push_back({y.face, same});
      links[y.face].push_back({x.face, same});
    }
    i = j;
  }
  // Breadth first: flip[f] says whether f must turn to agree with its seed.
  std::vector<int> flip(n_faces, -1);
  std::vector<std::size_t> first_corner(n_faces, 0);
  for (std::size_t f = 1; f < n_faces; ++f) first_corner[f] = first_corner[f - 1] + raw.faces[f - 1].size();
  std::size_t reversed = 0;
  for (std::size_t seed = 0; seed < n_faces; ++seed) {
    if (flip[seed] >= 0 || !usable(raw.faces[seed], raw.points.size())) continue;
    std::vector<int> component{static_cast<int>(seed)};
    std::size_t flipped = 0;
    flip[seed] = 0;
    std::queue<int> queue;
    queue.push(static_cast<int>(seed));
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (const Link& l : links[f]) {
        const int want = flip[f] ^ (l.same_direction ? 1 : 0);
        if (flip[l.face] < 0) {
          flip[l.face] = want;
          flipped += want;
          component.push_back(l.face);
          queue.push(l.face);
        } else if (flip[l.face] != want) {
          throw Error(ErrorCode::InvalidTopology,
                      "not orientable: turning faces to agree with their neighbours runs into face " +
                          std::to_string(l.face) + " from both sides (a Moebius-like surface)");
        }
      }
    }
    // Keep the orientation most faces of the component have.
    const bool turn_flagged = 2 * flipped <= component.size();
    for (int f : component)
      if ((flip[f] == 1) == turn_flagged) reverse_face(raw, static_cast<std::size_t>(f), first_corner[f]), ++reversed;
  }
  return reversed;
}

}  // namespace scm
