#include "scm/format/normal_lift.h"

#include "scm/core/error.h"
#include "scm/topology/boundary.h"

#include <algorithm>
#include <cmath>

namespace scm {

namespace {

Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return OpenMesh::cross(b - a, c - a); }

/// Barycentric weights of p (a point of the triangle's plane) in (a, b, c).
std::array<double, 3> barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = triangle_normal(a, b, c);
  const double area2 = OpenMesh::dot(n, n);
  if (!(area2 > 0.0)) return {1.0, 0.0, 0.0};
  const double w0 = OpenMesh::dot(triangle_normal(p, b, c), n) / area2;
  const double w1 = OpenMesh::dot(triangle_normal(a, p, c), n) / area2;
  return {w0, w1, 1.0 - w0 - w1};
}

/// How far c, if it lies between a and b along a -> b, is from the segment
/// (0 for a point before a or after b: the walk may start a little behind
/// the guide, at a loop point the slide does not pass).
double deviation_from_slide(const Vec3& c, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = OpenMesh::dot(ab, ab);
  const double t = length2 > 0.0 ? OpenMesh::dot(c - a, ab) / length2 : 0.0;
  return t > 0.0 && t < 1.0 ? (c - (a + t * ab)).norm() : 0.0;
}

}  // namespace

NormalLift::NormalLift(const TriangleMesh& surface, NormalLiftOptions options)
    : surface_(surface), index_(surface), options_(options) {
  if (surface.triangles.empty())
    throw Error(ErrorCode::InvalidArgument, "normal lifting needs a surface with triangles");
  try {
    loop_ = boundary_loop(surface_);
  } catch (const Error&) {
    loop_.clear();  // not one loop: boundary vertices stay where they are
  }
  loop_index_.assign(surface_.points.size(), -1);
  for (std::size_t k = 0; k < loop_.size(); ++k) loop_index_[loop_[k]] = static_cast<int>(k);
}

std::optional<Vec3> NormalLift::slide_along_boundary(const Vec3& guide, const Vec3& prediction, const Vec3& along,
                                                     double radius, double tolerance) const {
  if (loop_.size() < 3) return std::nullopt;
  // Start at the loop points of the input triangle nearest the guide
  // (which lies on the boundary) and walk both ways until the loop leaves
  // the radius: the crossing of the plane nearest the guide wins, if the
  // loop points passed on the way lie within `tolerance` of the straight
  // slide (so no corner or claw tip of the boundary is cut off).
  int triangle = -1;
  index_.distance(guide, &triangle);
  std::optional<Vec3> best;
  double best_distance = radius;
  const int n = static_cast<int>(loop_.size());
  std::vector<Vec3> passed;
  for (const int corner : surface_.triangles[triangle]) {
    const int start = loop_index_[corner];
    if (start < 0) continue;
    for (const int step : {1, -1}) {
      passed.clear();
      for (int walked = 0, k = start; walked < n; ++walked) {
        const int next = ((k + step) % n + n) % n;
        const Vec3& a = surface_.points[loop_[k]];
        const Vec3& b = surface_.points[loop_[next]];
        passed.push_back(a);
        const double da = OpenMesh::dot(a - prediction, along), db = OpenMesh::dot(b - prediction, along);
        if ((da <= 0.0) != (db <= 0.0)) {
          const Vec3 x = a + (da / (da - db)) * (b - a);
          const double d = (x - guide).norm();
          bool straight = true;
          for (const Vec3& c : passed) straight &= deviation_from_slide(c, guide, x) <= tolerance;
          if (d <= best_distance && straight) best_distance = d, best = x;
        }
        if ((a - guide).norm() > radius && (b - guide).norm() > radius) break;
        k = next;
      }
    }
  }
  return best;
}

NormalLift::~NormalLift() = default;

ScmVertexPlacement NormalLift::placement() {
  return [this](const ScmNewVertices& level, std::vector<Vec3>& targets) { place(level, targets); };
}

SurfaceSample NormalLift::sample_at(int triangle, const Vec3& q) const {
  const Triangle& f = surface_.triangles[triangle];
  return {triangle, barycentric(q, surface_.points[f[0]], surface_.points[f[1]], surface_.points[f[2]])};
}

SurfaceSample NormalLift::nearest_sample(const Vec3& x, Vec3& nearest) const {
  int triangle = -1;
  index_.distance(x, &triangle, &nearest);
  return sample_at(triangle, nearest);
}

std::optional<SurfaceSample> NormalLift::pierce(const Vec3& p, const Vec3& n, double t, double tolerance,
                                                double& offset) const {
  // Newton on the signed distance along the line p + t n: the nearest
  // surface point's triangle is the local plane the line is intersected
  // with (exact on a plane in one step).
  for (int it = 0; it < options_.max_iterations; ++it) {
    const Vec3 x = p + t * n;
    int triangle = -1;
    Vec3 q;
    index_.distance(x, &triangle, &q);
    const Vec3 off = x - q;
    if (off.norm() <= tolerance) {
      offset = t;
      return sample_at(triangle, q);
    }
    const Triangle& f = surface_.triangles[triangle];
    const Vec3 m = triangle_normal(surface_.points[f[0]], surface_.points[f[1]], surface_.points[f[2]]);
    const double length = m.norm();
    const double cosine = length > 0.0 ? OpenMesh::dot(m, n) / length : 0.0;
    // Where the line crosses that plane; if it runs nearly parallel to it,
    // the foot of the nearest point instead, which converges more slowly
    // but does not overshoot.
    t = std::abs(cosine) > 0.2 ? t - OpenMesh::dot(off, m) / (length * cosine) : OpenMesh::dot(q - p, n);
  }
  return std::nullopt;
}

void NormalLift::place(const ScmNewVertices& level, std::vector<Vec3>& targets) {
  const ScmHierarchy& h = *level.hierarchy;
  const ScmLevel& L = h.levels[level.level];
  const std::vector<Vec3>& decoded = *level.decoded;
  // Level 1 starts an encode (scm-remesh runs two with one placement).
  if (level.level == 1 || moved_.size() != h.positions.size()) {
    levels_.clear();
    moved_.assign(h.positions.size(), SurfaceSample{});
  }
  NormalLiftLevel stats;
  stats.new_vertices = level.count;
  if (level.level < options_.first_level) {
    stats.kept = level.count;
    levels_.push_back(stats);
    return;
  }
  const std::vector<Vec3> unmoved(targets);  // the remesh's positions
  // Each interior vertex's guide: the remesh's vertex carried along with
  // its parent edge's ends (which may have moved). Off its normal line a
  // vertex goes to the input point nearest the guide, found when needed.
  std::vector<Vec3> guides(level.count);
  enum class Place : char { Remesh, OnLine, Nearest, Slid };
  std::vector<Place> where(level.count, Place::Remesh);
  auto to_nearest = [&](std::size_t i) {
    where[i] = Place::Nearest;
    moved_[L.first_new_vertex + i] = nearest_sample(guides[i], targets[i]);
  };

  for (std::size_t i = 0; i < level.count; ++i) {
    const std::size_t v = L.first_new_vertex + i;
    const int a = L.parent_edge[i][0], b = L.parent_edge[i][1];
    const double edge = (decoded[b] - decoded[a]).norm();
    const Vec3& p = level.predictions[i];
    if (h.on_boundary[v]) {
      // The remesh's vertex is on the input's boundary already, as are its
      // parent edge's ends (boundary vertices do not move otherwise).
      ++stats.boundary;
      const std::optional<Vec3> x = slide_along_boundary(targets[i], p, level.frames[i][0], options_.max_slide * edge,
                                                         options_.boundary_tolerance_steps * level.step);
      if (!x) continue;
      where[i] = Place::Slid;
      Vec3 q;
      moved_[v] = nearest_sample(*x, q);
      targets[i] = *x;
      continue;
    }
    guides[i] = targets[i] + 0.5 * ((decoded[a] - h.positions[a]) + (decoded[b] - h.positions[b]));
    const Vec3& n = level.frames[i][2];
    double t = 0.0;
    const std::optional<SurfaceSample> hit =
        pierce(p, n, OpenMesh::dot(guides[i] - p, n), options_.surface_tolerance_steps * level.step, t);
    const Vec3 x = p + t * n;
    if (hit && (x - guides[i]).norm() <= options_.max_slide * edge && std::abs(t) <= options_.max_offset * edge) {
      where[i] = Place::OnLine;
      targets[i] = x;
      moved_[v] = *hit;
    } else {
      hit ? ++stats.too_far : ++stats.no_hit;
      to_nearest(i);
    }
  }

  // Folds: a triangle of this level whose normal turned too far from its
  // parent's, or over against the remesh's own triangle, takes its
  // vertices off their normal lines (and slid boundary vertices back);
  // that can fold a neighbour in turn, so repeat until none changes (each
  // round moves at least one vertex back for good). The two reference
  // normals do not change from round to round.
  const double min_cosine = std::cos(options_.max_normal_turn_degrees * M_PI / 180.0);
  const std::vector<int> parents = parent_triangles(h, level.level);
  const std::vector<Triangle>& coarse = h.levels[level.level - 1].triangles;
  std::vector<Vec3> parent_normal(L.triangles.size()), remesh_normal(L.triangles.size());
  for (std::size_t k = 0; k < L.triangles.size(); ++k) {
    const Triangle& t = L.triangles[k];
    const Triangle& c = coarse[parents[k]];
    parent_normal[k] = triangle_normal(decoded[c[0]], decoded[c[1]], decoded[c[2]]);
    remesh_normal[k] = triangle_normal(h.positions[t[0]], h.positions[t[1]], h.positions[t[2]]);
  }
  auto position = [&](int v) -> const Vec3& {
    return static_cast<std::size_t>(v) < L.first_new_vertex ? decoded[v] : targets[v - L.first_new_vertex];
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < L.triangles.size(); ++k) {
      const Triangle& t = L.triangles[k];
      const Vec3 now = triangle_normal(position(t[0]), position(t[1]), position(t[2]));
      const double lengths = now.norm() * parent_normal[k].norm();
      const bool kept_shape = lengths > 0.0 && OpenMesh::dot(now, parent_normal[k]) >= min_cosine * lengths &&
                              OpenMesh::dot(now, remesh_normal[k]) > 0.0;
      if (kept_shape) continue;
      for (const int v : t) {
        if (static_cast<std::size_t>(v) < L.first_new_vertex) continue;
        const std::size_t i = v - L.first_new_vertex;
        if (where[i] == Place::Slid) {
          where[i] = Place::Remesh;
          targets[i] = unmoved[i];
          moved_[v] = SurfaceSample{};
          changed = true;
        } else if (where[i] == Place::OnLine) {
          to_nearest(i);
          ++stats.folded;
          changed = true;
        }
      }
    }
  }
  for (const Place w : where) stats.on_normal_line += w == Place::OnLine, stats.boundary_slid += w == Place::Slid;
  levels_.push_back(stats);
}

}  // namespace scm
