#include "scm/param/mips_multilevel.h"
#include "scm/core/geometry.h"

#include "scm/core/error.h"
#include "scm/param/conformal.h"
#include "scm/param/fixed_boundary.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

namespace scm {

namespace {

/// Sine of the smallest angle of a 3D triangle: the smallest angle faces the
/// shortest edge, so it is 2 area / (product of the two longer edges).
double min_angle_sine(const Vec3& a, const Vec3& b, const Vec3& c) {
  double l[3] = {(b - c).sqrnorm(), (c - a).sqrnorm(), (a - b).sqrnorm()};
  std::sort(l, l + 3);
  const double denom = std::sqrt(l[1] * l[2]);
  return denom > 0.0 ? cross(b - a, c - a).norm() / denom : 0.0;
}

/// Rotates a triangle so that vertex v comes first (v must be a corner).
Triangle rotate_to(const Triangle& t, int v) {
  if (t[1] == v) return {t[1], t[2], t[0]};
  if (t[2] == v) return {t[2], t[0], t[1]};
  return t;
}

/// The triangles of one level with an incidence list per vertex, edited by
/// half-edge collapses. Dead triangles stay in the incidence lists and are
/// skipped.
class Coarsener {
 public:
  Coarsener(const TriangleMesh& disk, const std::vector<Triangle>& triangles, const MipsMultilevelOptions& options)
      : points_(disk.points),
        tris_(triangles),
        alive_(triangles.size(), 1),
        incident_(disk.points.size()),
        sin_min_angle_(std::sin(options.min_angle_degrees * M_PI / 180.0)),
        cos_max_turn_(std::cos(options.max_normal_turn_degrees * M_PI / 180.0)) {
    for (std::size_t t = 0; t < tris_.size(); ++t)
      for (int v : tris_[t]) incident_[v].push_back(static_cast<int>(t));
  }

  /// The ring of v: distinct neighbours, sorted.
  void neighbours(int v, std::vector<int>& out) const {
    out.clear();
    for (int t : incident_[v]) {
      if (!alive_[t]) continue;
      for (int w : tris_[t])
        if (w != v) out.push_back(w);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  int valence(int v) const {
    neighbours(v, scratch_a_);
    return static_cast<int>(scratch_a_.size());
  }

  int live_triangle_count(int v) const {
    int n = 0;
    for (int t : incident_[v]) n += alive_[t];
    return n;
  }

  double star_area(int v) const {
    double a = 0.0;
    for (int t : incident_[v])
      if (alive_[t]) {
        const Triangle& tri = tris_[t];
        a += cross(points_[tri[1]] - points_[tri[0]], points_[tri[2]] - points_[tri[0]]).norm();
      }
    return a;
  }

  /// The best target u for removing the interior vertex v (largest smallest
  /// angle of the new triangles), or -1 when no collapse is admissible.
  int best_target(int v) const {
    neighbours(v, scratch_a_);
    const std::vector<int> ring = scratch_a_;
    double old_min = 1.0;
    for (int t : incident_[v])
      if (alive_[t]) {
        const Triangle& tri = tris_[t];
        old_min = std::min(old_min, min_angle_sine(points_[tri[0]], points_[tri[1]], points_[tri[2]]));
      }
    const double floor = std::min(sin_min_angle_, old_min);
    int best = -1;
    double best_score = -1.0;
    for (int u : ring) {
      // Exactly two triangles hold the edge (v, u) of an interior vertex.
      int opposite[2], n_opp = 0;
      for (int t : incident_[v]) {
        if (!alive_[t]) continue;
        const Triangle r = rotate_to(tris_[t], v);
        if (r[1] == u || r[2] == u) {
          if (n_opp < 2) opposite[n_opp] = r[1] == u ? r[2] : r[1];
          ++n_opp;
        }
      }
      if (n_opp != 2 || opposite[0] == opposite[1]) continue;
      // Link condition on the current connectivity.
      neighbours(u, scratch_b_);
      int common = 0;
      bool link_ok = true;
      for (std::size_t i = 0, j = 0; i < ring.size() && j < scratch_b_.size();) {
        if (ring[i] < scratch_b_[j]) {
          ++i;
        } else if (scratch_b_[j] < ring[i]) {
          ++j;
        } else {
          if (ring[i] != opposite[0] && ring[i] != opposite[1]) link_ok = false;
          ++common, ++i, ++j;
        }
      }
      if (!link_ok || common != 2) continue;
      // Shape of the new triangles.
      double score = 1.0;
      for (int t : incident_[v]) {
        if (!alive_[t]) continue;
        const Triangle r = rotate_to(tris_[t], v);
        if (r[1] == u || r[2] == u) continue;
        const Vec3 &pu = points_[u], &pv = points_[v], &pa = points_[r[1]], &pb = points_[r[2]];
        const Vec3 n_new = cross(pa - pu, pb - pu), n_old = cross(pa - pv, pb - pv);
        if (!(dot(n_new, n_old) >= cos_max_turn_ * n_new.norm() * n_old.norm())) {
          score = -1.0;
          break;
        }
        score = std::min(score, min_angle_sine(pu, pa, pb));
        if (score < floor || !(score > 0.0)) {
          score = -1.0;
          break;
        }
      }
      if (score > best_score) {
        best_score = score;
        best = u;
      }
    }
    return best_score > 0.0 ? best : -1;
  }

  void collapse(int v, int u) {
    for (int t : incident_[v]) {
      if (!alive_[t]) continue;
      Triangle& tri = tris_[t];
      if (tri[0] == u || tri[1] == u || tri[2] == u) {
        alive_[t] = 0;
        continue;
      }
      for (int& w : tri)
        if (w == v) w = u;
      incident_[u].push_back(t);
    }
    incident_[v].clear();
  }

  std::vector<Triangle> live_triangles() const {
    std::vector<Triangle> out;
    out.reserve(tris_.size());
    for (std::size_t t = 0; t < tris_.size(); ++t)
      if (alive_[t]) out.push_back(tris_[t]);
    return out;
  }

 private:
  const std::vector<Vec3>& points_;
  std::vector<Triangle> tris_;
  std::vector<char> alive_;
  std::vector<std::vector<int>> incident_;
  double sin_min_angle_, cos_max_turn_;
  mutable std::vector<int> scratch_a_, scratch_b_;
};

/// A level as a compact mesh: local vertex i is global vertex local_to_global[i].
struct CompactLevel {
  TriangleMesh mesh;
  std::vector<int> local_to_global;
};

CompactLevel compact(const TriangleMesh& disk, const std::vector<Triangle>& triangles) {
  CompactLevel c;
  std::vector<int> global_to_local(disk.points.size(), -1);
  c.mesh.triangles.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    Triangle local;
    for (int k = 0; k < 3; ++k) {
      int& id = global_to_local[t[k]];
      if (id < 0) {
        id = static_cast<int>(c.local_to_global.size());
        c.local_to_global.push_back(t[k]);
        c.mesh.points.push_back(disk.points[t[k]]);
      }
      local[k] = id;
    }
    c.mesh.triangles.push_back(local);
  }
  return c;
}

/// A valid start for a level from scratch: the least-squares conformal map
/// if asked for and it embeds with its boundary too (MIPS keeps a boundary
/// crossing it starts with: on human_neutral's charts none of 44 went away,
/// where from the circle 39 of 66 solves ended without one), else Floater's
/// mean-value embedding (Tutte's if round-off flipped a needle).
std::vector<Vec2> embed_from_scratch(const TriangleMesh& mesh, bool conformal) {
  if (conformal) {
    std::vector<Vec2> uv = least_squares_conformal_map(mesh);
    if (!uv.empty() && count_flipped_triangles(mesh, uv) == 0 && count_boundary_crossings(mesh, uv) == 0) return uv;
  }
  std::vector<Vec2> uv = fixed_boundary_embedding(mesh, EmbeddingWeights::MeanValue);
  if (count_flipped_triangles(mesh, uv) > 0) uv = fixed_boundary_embedding(mesh, EmbeddingWeights::Uniform);
  if (count_flipped_triangles(mesh, uv) > 0)
    throw Error(ErrorCode::NumericalFailure, "multilevel MIPS: no valid embedding of a hierarchy level");
  return uv;
}

/// Puts the removed vertex v, whose star `star` (triangles rotated to start
/// at v) has only placed vertices, inside the kernel of its star polygon.
/// Returns false if no position was found (then the caller re-embeds).
bool place_vertex(const TriangleMesh& disk, int v, int u, const std::vector<Triangle>& star, std::vector<Vec2>& uv) {
  auto valid = [&](const Vec2& p) {
    for (const Triangle& t : star)
      if (!(cross2(uv[t[1]] - p, uv[t[2]] - p) > 0.0)) return false;
    return true;
  };
  // 1. v's 3D point in barycentric coordinates of the coarse triangle
  // (u, a, b) that replaced (v, a, b) and that it projects into best.
  {
    double best = -std::numeric_limits<double>::infinity();
    Vec2 guess(0, 0);
    const Vec3& pv = disk.points[v];
    for (const Triangle& t : star) {
      if (t[1] == u || t[2] == u) continue;
      const Vec3 &pu = disk.points[u], &pa = disk.points[t[1]], &pb = disk.points[t[2]];
      const Vec3 n = cross(pa - pu, pb - pu);
      const double n2 = n.sqrnorm();
      if (!(n2 > 0.0)) continue;
      const double la = dot(cross(pv - pu, pb - pu), n) / n2;
      const double lb = dot(cross(pa - pu, pv - pu), n) / n2;
      const double lu = 1.0 - la - lb;
      const double m = std::min({lu, la, lb});
      if (m > best) {
        best = m;
        // Clamped into the triangle, away from u so v does not sit on it.
        double cu = std::max(lu, 0.05), ca = std::max(la, 0.05), cb = std::max(lb, 0.05);
        const double s = cu + ca + cb;
        guess = (uv[u] * cu + uv[t[1]] * ca + uv[t[2]] * cb) / s;
      }
    }
    if (best > -std::numeric_limits<double>::infinity() && valid(guess)) {
      uv[v] = guess;
      return true;
    }
  }
  // 2. The centroid of the ring (valid for convex-ish stars).
  {
    Vec2 c(0, 0);
    for (const Triangle& t : star) c += uv[t[1]];
    c /= static_cast<double>(star.size());
    if (valid(c)) {
      uv[v] = c;
      return true;
    }
  }
  // 3. Along the bisector of the cone at u that v's fan fills: around v the
  // ring runs r, u, l counter-clockwise, so at u the coarse triangles
  // (u, a, b) run counter-clockwise from l to r.
  int l = -1;
  double cone = 0.0, reach = std::numeric_limits<double>::infinity();
  for (const Triangle& t : star) {
    if (t[1] == u) l = t[2];
    if (t[1] == u || t[2] == u) continue;
    const Vec2 a = uv[t[1]] - uv[u], b = uv[t[2]] - uv[u];
    cone += std::atan2(cross2(a, b), dot(a, b));
    reach = std::min({reach, a.norm(), b.norm()});
  }
  if (l < 0 || !(cone > 0.0) || !(cone < 2.0 * M_PI - 1e-9) || !std::isfinite(reach)) return false;
  const Vec2 e = uv[l] - uv[u];
  const double en = e.norm();
  if (!(en > 0.0)) return false;
  const double c = std::cos(0.5 * cone), s = std::sin(0.5 * cone);
  const Vec2 d(c * e[0] / en - s * e[1] / en, s * e[0] / en + c * e[1] / en);
  double eps = 0.5 * reach;
  for (int i = 0; i < 80; ++i, eps *= 0.5) {
    const Vec2 p = uv[u] + d * eps;
    if (valid(p)) {
      uv[v] = p;
      return true;
    }
  }
  return false;
}

}  // namespace

MipsHierarchy build_mips_hierarchy(const TriangleMesh& disk, const MipsMultilevelOptions& options) {
  MipsHierarchy h;
  h.levels.push_back({disk.triangles, {}});
  const std::size_t nv = disk.points.size();

  // Boundary vertices: an interior fan has as many triangles as neighbours.
  std::vector<char> interior(nv, 0);
  std::size_t n_interior = 0, n_boundary = 0;
  {
    const Coarsener c(disk, disk.triangles, options);
    for (std::size_t v = 0; v < nv; ++v) {
      const int nt = c.live_triangle_count(static_cast<int>(v));
      if (nt == 0) continue;
      if (c.valence(static_cast<int>(v)) == nt) {
        interior[v] = 1;
        ++n_interior;
      } else {
        ++n_boundary;
      }
    }
  }
  const std::size_t target = std::max<std::size_t>(std::max(options.coarsest_interior_vertices, 0), n_boundary);

  std::vector<int> candidates, ring;
  std::vector<double> key(nv);
  std::vector<char> blocked(nv);
  while (n_interior > target && static_cast<int>(h.levels.size()) < options.max_levels) {
    Coarsener c(disk, h.levels.back().triangles, options);
    candidates.clear();
    for (std::size_t v = 0; v < nv; ++v)
      if (interior[v]) {
        candidates.push_back(static_cast<int>(v));
        // Small stars first: keeps the coarse triangles evenly sized.
        key[v] = c.star_area(static_cast<int>(v));
      }
    std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) { return key[a] < key[b]; });
    std::fill(blocked.begin(), blocked.end(), 0);
    std::vector<std::pair<int, int>> collapses;
    for (int v : candidates) {
      if (blocked[v]) continue;
      const int u = c.best_target(v);
      if (u < 0) continue;
      c.neighbours(v, ring);
      for (int w : ring) blocked[w] = 1;
      blocked[v] = 1;
      c.collapse(v, u);
      collapses.emplace_back(v, u);
    }
    if (collapses.empty() ||
        static_cast<double>(collapses.size()) < options.min_removed_fraction * static_cast<double>(n_interior))
      break;
    for (const auto& vu : collapses) interior[vu.first] = 0;
    n_interior -= collapses.size();
    h.levels.back().collapses = std::move(collapses);
    h.levels.push_back({c.live_triangles(), {}});
  }
  return h;
}

MipsResult mips_optimize_multilevel(const TriangleMesh& disk, std::vector<Vec2>& uv,
                                    const MipsMultilevelOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  if (options.level_relative_tolerance < 0.0 || options.level_max_sweeps < 0 ||
      options.coarsest_relative_tolerance < 0.0 || options.coarsest_max_sweeps < 0 || options.max_levels < 1 ||
      !(options.min_angle_degrees >= 0.0 && options.min_angle_degrees < 60.0) ||
      !(options.max_normal_turn_degrees > 0.0 && options.max_normal_turn_degrees <= 180.0))
    throw Error(ErrorCode::InvalidArgument,
                "multilevel MIPS options: tolerances and sweep caps >= 0, max_levels >= 1, "
                "min_angle_degrees in [0, 60), max_normal_turn_degrees in (0, 180] are required");

  const MipsHierarchy h = build_mips_hierarchy(disk, options);
  const int n_levels = static_cast<int>(h.levels.size());
  uv.assign(disk.points.size(), Vec2(0, 0));

  MipsResult result;
  result.levels = n_levels;
  result.level_sweeps.assign(n_levels, 0);
  result.level_vertices.assign(n_levels, 0);

  MipsOptions level_options = options.finest;
  level_options.progress = nullptr;
  level_options.time_limit_seconds = 0.0;

  std::vector<int> removed_index(disk.points.size(), -1);
  for (int k = n_levels - 1; k >= 0; --k) {
    const MipsLevel& level = h.levels[k];
    CompactLevel c = compact(disk, level.triangles);
    result.level_vertices[k] = static_cast<int>(c.local_to_global.size());
    std::vector<Vec2> local;
    bool placed = k < n_levels - 1;
    if (placed) {
      // Prolongation: every removed vertex into the kernel of its star.
      for (std::size_t i = 0; i < level.collapses.size(); ++i)
        removed_index[level.collapses[i].first] = static_cast<int>(i);
      std::vector<std::vector<Triangle>> stars(level.collapses.size());
      for (const Triangle& t : level.triangles)
        for (int w : t)
          if (removed_index[w] >= 0) stars[removed_index[w]].push_back(rotate_to(t, w));
      for (std::size_t i = 0; i < level.collapses.size() && placed; ++i)
        placed = place_vertex(disk, level.collapses[i].first, level.collapses[i].second, stars[i], uv);
      for (const auto& vu : level.collapses) removed_index[vu.first] = -1;
      if (placed) {
        local.resize(c.local_to_global.size());
        for (std::size_t i = 0; i < local.size(); ++i) local[i] = uv[c.local_to_global[i]];
        placed = count_flipped_triangles(c.mesh, local) == 0;
      }
    }
    // The coarsest level, or a failed prolongation (rare; from the circle, as
    // conformal_start promises the conformal map to the coarsest level only).
    if (!placed) local = embed_from_scratch(c.mesh, options.conformal_start && k == n_levels - 1);

    MipsOptions o = level_options;
    if (k == 0) {
      o = options.finest;
    } else if (k == n_levels - 1) {
      o.relative_tolerance = options.coarsest_relative_tolerance;
      o.max_sweeps = options.coarsest_max_sweeps;
    } else {
      o.relative_tolerance = options.level_relative_tolerance;
      o.max_sweeps = options.level_max_sweeps;
    }
    if (options.finest.time_limit_seconds > 0.0) {
      // One deadline for the whole hierarchy: each level gets what is left
      // (none left: the level is only prolonged, which keeps it valid).
      const double left =
          options.finest.time_limit_seconds - std::chrono::duration<double>(Clock::now() - start).count();
      if (left <= 0.0) o.max_sweeps = 0;
      else o.time_limit_seconds = left;
    }
    const MipsResult r = mips_optimize(c.mesh, local, o);
    result.level_sweeps[k] = r.sweeps;
    if (k == 0) {
      result.initial_mean_energy = r.initial_mean_energy;
      result.mean_energy = r.mean_energy;
      result.sweeps = r.sweeps;
      result.converged = r.converged;
    }
    for (std::size_t i = 0; i < local.size(); ++i) uv[c.local_to_global[i]] = local[i];
    report(options.finest.progress, "MIPS levels", static_cast<double>(n_levels - k) / n_levels);
    if (k > 0 && options.keep_going && !options.keep_going(k, c.mesh, local)) {
      result.stopped = true;
      result.mean_energy = std::numeric_limits<double>::infinity();
      result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      return result;
    }
  }
  assert(count_flipped_triangles(disk, uv) == 0);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace scm
