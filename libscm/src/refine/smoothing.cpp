#include "scm/refine/smoothing.h"
#include "scm/core/geometry.h"
#include "topology/adjacency.h"

#include <algorithm>
#include <cmath>

namespace scm {

SmoothingStats smooth_density_weighted(const ParamDomain& domain, const std::vector<Triangle>& triangles,
                                       std::vector<Location>& locations, const std::vector<char>& movable,
                                       const SmoothingOptions& options, const std::vector<double>& density_scale) {
  SmoothingStats stats;
  const std::size_t nv = locations.size();
  // Each vertex's triangles in triangle order, its neighbours in vertex
  // order: the order of the weighted sums below.
  const Csr star = vertex_triangles(nv, triangles);
  const Csr ring = vertex_neighbors(triangles, star);
  std::vector<Vec2> uv(nv);
  std::vector<Vec3> pos(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    uv[v] = domain.uv(locations[v]);
    pos[v] = domain.lift(locations[v]);
  }
  double edge_sum = 0.0;
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) edge_sum += (uv[t[(k + 1) % 3]] - uv[t[k]]).norm();
  const double mean_edge = triangles.empty() ? 1.0 : edge_sum / (3.0 * triangles.size());
  std::vector<double> density(nv, 0.0);

  // Triangles around v that are not counter-clockwise with v at p.
  auto star_inverted = [&](int v, const Vec2& p) {
    int inverted = 0;
    for (const int* f = star.row_begin(v); f != star.row_end(v); ++f) {
      const Triangle& t = triangles[*f];
      Vec2 q[3];
      for (int k = 0; k < 3; ++k) q[k] = t[k] == v ? p : uv[t[k]];
      if (!(cross2(q[1] - q[0], q[2] - q[0]) > 0.0)) ++inverted;
    }
    return inverted;
  };

  for (int it = 0; it < options.max_iterations; ++it) {
    // Densities from the lifted triangles of the current positions.
    std::fill(density.begin(), density.end(), 0.0);
    for (std::size_t f = 0; f < triangles.size(); ++f) {
      const Triangle& t = triangles[f];
      double area = 0.5 * cross(pos[t[1]] - pos[t[0]], pos[t[2]] - pos[t[0]]).norm();
      if (!density_scale.empty()) area *= density_scale[f];
      for (int v : t) density[v] += area;
    }

    double max_move = 0.0;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!movable[v]) continue;
      Vec2 target(0, 0);
      double wsum = 0.0;
      for (const int* n = ring.row_begin(v); n != ring.row_end(v); ++n) {
        const int j = *n;
        target += uv[j] * density[j];
        wsum += density[j];
      }
      if (!(wsum > 0.0)) continue;
      target /= wsum;
      Vec2 step = (target - uv[v]) * options.omega;
      // Shorten the move until it inverts no more incident triangles than
      // there are now (none, where the star is valid; fewer, where border
      // adaption on a concave boundary left it tangled) and the target stays
      // inside the domain: an interior vertex pushed onto the boundary would
      // make slivers there.
      const int inverted_now = star_inverted(static_cast<int>(v), uv[v]);
      Location l;
      bool ok = false, shortened_for_flips = false, shortened_for_domain = false;
      for (int tries = 0; tries < 4 && !ok; ++tries, step *= 0.5) {
        const int inverted = star_inverted(static_cast<int>(v), uv[v] + step);
        if (inverted > 0 && inverted >= inverted_now) {
          shortened_for_flips = true;
          continue;
        }
        bool clamped = false;
        l = domain.walk(uv[v] + step, locations[v], &clamped);
        // A tangled star may slide along the boundary if that untangles it.
        if (clamped && !(inverted_now > 0 && star_inverted(static_cast<int>(v), domain.uv(l)) < inverted_now)) {
          shortened_for_domain = true;
          continue;
        }
        ok = true;
      }
      stats.rejected_moves += shortened_for_flips ? 1 : 0;
      stats.clamped_moves += shortened_for_domain ? 1 : 0;
      if (!ok) continue;
      const Vec2 p = domain.uv(l);
      max_move = std::max(max_move, (p - uv[v]).norm());
      uv[v] = p;
      locations[v] = l;
      pos[v] = domain.lift(l);
    }
    stats.iterations = it + 1;
    stats.last_max_move = max_move / mean_edge;
    if (stats.last_max_move < options.tolerance) break;
  }
  return stats;
}

}  // namespace scm
