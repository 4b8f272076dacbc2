#include "scm/refine/smoothing.h"
#include "scm/core/geometry.h"
#include "topology/adjacency.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scm {

namespace {

// The parameter step of v whose image is nearest to the plain average of
// its neighbours on the surface, through the linear map J (uv -> 3D) fitted
// to its ring by least squares; false where the ring is degenerate.
bool surface_average_step(int v, const Csr& ring, const std::vector<Vec2>& uv, const std::vector<Vec3>& pos, Vec2& step,
                          Vec3& average_out) {
  Vec3 average(0, 0, 0), b0(0, 0, 0), b1(0, 0, 0);
  double a00 = 0.0, a01 = 0.0, a11 = 0.0;
  const int* begin = ring.row_begin(v);
  const int* end = ring.row_end(v);
  if (begin == end) return false;
  for (const int* n = begin; n != end; ++n) {
    const Vec2 du = uv[*n] - uv[v];
    const Vec3 dp = pos[*n] - pos[v];
    average += pos[*n];
    a00 += du[0] * du[0], a01 += du[0] * du[1], a11 += du[1] * du[1];
    b0 += dp * du[0], b1 += dp * du[1];
  }
  average /= static_cast<double>(end - begin);
  average_out = average;
  // J = [b0 b1] A^-1, A = sum du du^T; then the least-squares step
  // (J^T J)^-1 J^T (average - p_v), which drops the normal component.
  const double det = a00 * a11 - a01 * a01;
  if (!(det > 0.0)) return false;
  const Vec3 j0 = (b0 * a11 - b1 * a01) / det, j1 = (b1 * a00 - b0 * a01) / det;
  const double g00 = dot(j0, j0), g01 = dot(j0, j1), g11 = dot(j1, j1);
  const double g = g00 * g11 - g01 * g01;
  if (!(g > 0.0)) return false;
  const Vec3 d = average - pos[v];
  const double r0 = dot(j0, d), r1 = dot(j1, d);
  step = Vec2((g11 * r0 - g01 * r1) / g, (g00 * r1 - g01 * r0) / g);
  return std::isfinite(step[0]) && std::isfinite(step[1]);
}

// The squared sine of the triangle's smallest angle (which is opposite its
// shortest edge and at most 60 degrees, so this orders triangles as the
// angle does): |cross|^2 over the product of the two longer edges squared.
// Not quality.h's smallest_angle_deg: this runs twice per star per move, and
// only the order matters, so no atan2.
double smallest_angle_sine2(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, bc = c - b, ca = a - c;
  const double l[3] = {ab.sqrnorm(), bc.sqrnorm(), ca.sqrnorm()};
  const double shortest = std::min({l[0], l[1], l[2]});
  const double longer = l[0] * l[1] * l[2] / shortest;
  const double area4 = cross(ab, ca).sqrnorm();
  return longer > 0.0 && std::isfinite(longer) ? area4 / longer : 0.0;
}

}  // namespace

SmoothingStats smooth_density_weighted(const ParamDomain& domain, const std::vector<Triangle>& triangles,
                                       std::vector<Location>& locations, const std::vector<char>& movable,
                                       const SmoothingOptions& options, const std::vector<double>& density_scale,
                                       const std::vector<Triangle>& keep_valid) {
  SmoothingStats stats;
  const std::size_t nv = locations.size();
  // Each vertex's triangles in triangle order, its neighbours in vertex
  // order: the order of the weighted sums below.
  const Csr star = vertex_triangles(nv, triangles);
  const Csr ring = vertex_neighbors(triangles, star);
  // What a move must keep counter-clockwise: the vertex's triangles, and
  // those of the coarser levels it belongs to (keep_valid).
  std::vector<Triangle> checked;
  if (!keep_valid.empty()) {
    checked = triangles;
    checked.insert(checked.end(), keep_valid.begin(), keep_valid.end());
  }
  const std::vector<Triangle>& guarded = keep_valid.empty() ? triangles : checked;
  const Csr guarded_star = keep_valid.empty() ? Csr{} : vertex_triangles(nv, guarded);
  const Csr& star_checked = keep_valid.empty() ? star : guarded_star;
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
    for (const int* f = star_checked.row_begin(v); f != star_checked.row_end(v); ++f) {
      const Triangle& t = guarded[*f];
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
      // Shorten a move until it inverts no more incident triangles than
      // there are now (none, where the star is valid; fewer, where border
      // adaption on a concave boundary left it tangled) and the target stays
      // inside the domain: an interior vertex pushed onto the boundary would
      // make slivers there.
      const int inverted_now = star_inverted(static_cast<int>(v), uv[v]);
      // One candidate move: where it lands, its lifted point, and whether
      // it was shortened for flips or for the domain.
      struct Move {
        Location at;
        Vec3 lifted;
        bool ok = false, shortened_for_flips = false, shortened_for_domain = false;
      };
      auto try_move = [&](Vec2 step) {
        Move m;
        for (int tries = 0; tries < 4; ++tries, step *= 0.5) {
          const int inverted = star_inverted(static_cast<int>(v), uv[v] + step);
          if (inverted > 0 && inverted >= inverted_now) {
            m.shortened_for_flips = true;
            continue;
          }
          bool clamped = false;
          m.at = domain.walk(uv[v] + step, locations[v], &clamped);
          // A tangled star may slide along the boundary if that untangles it.
          if (clamped && !(inverted_now > 0 && star_inverted(static_cast<int>(v), domain.uv(m.at)) < inverted_now)) {
            m.shortened_for_domain = true;
            continue;
          }
          m.ok = true;
          m.lifted = domain.lift(m.at);
          break;
        }
        return m;
      };
      // The smallest 3D angle of v's star with v at q (as its sine squared).
      auto star_angle = [&](const Vec3& q) {
        double worst = 1.0;
        for (const int* f = star.row_begin(v); f != star.row_end(v); ++f) {
          const Triangle& t = triangles[*f];
          Vec3 x[3];
          for (int k = 0; k < 3; ++k) x[k] = t[k] == static_cast<int>(v) ? q : pos[t[k]];
          worst = std::min(worst, smallest_angle_sine2(x[0], x[1], x[2]));
        }
        return worst;
      };
      Move chosen = try_move((target - uv[v]) * options.omega);
      Vec2 surface_step;
      Vec3 average;
      if (options.surface_candidate &&
          surface_average_step(static_cast<int>(v), ring, uv, pos, surface_step, average)) {
        const Move surface = try_move(surface_step * options.omega);
        if (surface.ok &&
            (!options.surface_candidate_must_approach ||
             (surface.lifted - average).sqrnorm() < (pos[v] - average).sqrnorm()) &&
            (!chosen.ok || star_angle(surface.lifted) > star_angle(chosen.lifted)))
          chosen = surface;
      }
      stats.rejected_moves += chosen.shortened_for_flips ? 1 : 0;
      stats.clamped_moves += chosen.shortened_for_domain ? 1 : 0;
      if (!chosen.ok) continue;
      const Vec2 p = domain.uv(chosen.at);
      max_move = std::max(max_move, (p - uv[v]).norm());
      uv[v] = p;
      locations[v] = chosen.at;
      pos[v] = chosen.lifted;
    }
    stats.iterations = it + 1;
    stats.last_max_move = max_move / mean_edge;
    if (stats.last_max_move < options.tolerance) break;
  }

  // Untangling: a vertex whose star is still inverted (border adaption
  // across a notch of the boundary, squeezed thin parts) goes to the point
  // of a small search that inverts the fewest of its triangles and, among
  // those, makes the smallest one largest: the umbrella's average alone
  // need not lie in the star's kernel.
  auto score = [&](int v, const Vec2& p, int& inverted) {
    inverted = 0;
    double worst = std::numeric_limits<double>::infinity();
    for (const int* f = star_checked.row_begin(v); f != star_checked.row_end(v); ++f) {
      const Triangle& t = guarded[*f];
      Vec2 q[3];
      for (int k = 0; k < 3; ++k) q[k] = t[k] == v ? p : uv[t[k]];
      const double a = cross2(q[1] - q[0], q[2] - q[0]);
      if (!(a > 0.0)) ++inverted;
      worst = std::min(worst, a);
    }
    return worst;
  };
  for (int pass = 0; pass < options.untangle_passes; ++pass) {
    bool changed = false;
    for (std::size_t vi = 0; vi < nv; ++vi) {
      const int v = static_cast<int>(vi);
      if (!movable[v] || star_inverted(v, uv[v]) == 0) continue;
      int best_inverted = 0;
      double best_area = score(v, uv[v], best_inverted);
      Vec2 lo = uv[v], hi = uv[v], centroid(0, 0);
      int n = 0;
      for (const int* r = ring.row_begin(v); r != ring.row_end(v); ++r, ++n) {
        const Vec2& q = uv[*r];
        centroid += q;
        lo = Vec2(std::min(lo[0], q[0]), std::min(lo[1], q[1]));
        hi = Vec2(std::max(hi[0], q[0]), std::max(hi[1], q[1]));
      }
      if (n == 0) continue;
      centroid /= static_cast<double>(n);
      Vec2 best = uv[v];
      auto consider = [&](const Vec2& p) {
        int inverted = 0;
        const double area = score(v, p, inverted);
        if (inverted < best_inverted || (inverted == best_inverted && area > best_area)) {
          bool clamped = false;
          domain.walk(p, locations[v], &clamped);
          if (clamped) return;
          best = p, best_inverted = inverted, best_area = area;
        }
      };
      consider(centroid);
      constexpr int kGrid = 8;
      for (int i = 0; i <= kGrid; ++i)
        for (int j = 0; j <= kGrid; ++j)
          consider(Vec2(lo[0] + (hi[0] - lo[0]) * i / kGrid, lo[1] + (hi[1] - lo[1]) * j / kGrid));
      if (best == uv[v]) continue;
      const Location l = domain.walk(best, locations[v]);
      uv[v] = domain.uv(l);
      locations[v] = l;
      pos[v] = domain.lift(l);
      ++stats.untangled_moves;
      changed = true;
    }
    if (!changed) break;
  }
  return stats;
}

}  // namespace scm
