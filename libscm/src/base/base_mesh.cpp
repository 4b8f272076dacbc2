// The base mesh of the paper's Sec. 5.1, in these steps (the numbers are
// those of the comments below):
//  1. corners: boundary vertices whose angle at the scale corner_scale * L is
//     below corner_angle_deg, non-maximum suppressed, at most max_corners;
//  2. counts: an edge length h such that target_triangles equilateral
//     triangles cover the 3D area, nb ~ L / h boundary vertices (clamped to
//     [max(3, corners), max(target + 2, corners)]) and ni interior ones from
//     F = 2 ni + nb - 2;
//  3. boundary vertices: the corners plus vertices at equal 3D arc length;
//  4. the chord polygon in the parameter domain is made simple and close to
//     the boundary by splitting chords at arc-length midpoints;
//  5. Steiner points by a CVT of the input's triangle centroids (at least as
//     many as the chord spacing needs), ear clipping plus point insertion,
//     Delaunay flips in the plane, max-min-angle flips, and an energy descent
//     (moves, including the density-weighted umbrella of eq. (2), and flips)
//     that makes the triangles close to equilateral and of about equal input
//     area;
//  6. a final check of every invariant the header promises.
//
// A disk's shapes are judged in the parameter domain, not between the
// lifted corners: MIPS is close to conformal, so the 4^k children of a base
// triangle take its parameter angles on the surface, while the straight
// chord between two lifted corners misjudges curved and cut-open parts (at
// a slit end of camel_b.obj the two sides of the cut coincide in 3D, so the
// chord triangle is a needle whose children are not). Judged on the chords,
// uniform level 4 of camel_b.obj had a 5th-percentile smallest angle of 7.1
// degrees; judged in the domain, 11.4. A chart's base mesh on its fixed
// boundary (build_base_mesh_with_boundary) is still judged on the chords:
// in the domain, bun_zipper.ply's level 4 went from 0.33% to 1.19%
// Hausdorff distance (docs/design/triangle_shapes.md).
#include "scm/base/base_mesh.h"
#include "scm/core/geometry.h"

#include "base/polygon.h"
#include "scm/base/corners.h"
#include "scm/core/error.h"
#include "topology/adjacency.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <unordered_map>

namespace scm {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
/// Weight of the shape term against the size term in the base mesh energy:
/// a mean ratio of 0.8 costs as much as covering 1.9 times the mean area.
constexpr double kShapeWeight = 10.0;
/// The optimisation may lower the smallest angle of the triangles it
/// changes only while that stays above this (or was below it already).
constexpr double kAngleFloor = 25.0 * kDegree;
/// Triangles with a smaller angle get an extra Steiner point, within a
/// budget (refine_bad_triangles).
constexpr double kBadAngle = 15.0 * kDegree;

/// Angle at o in the triangle (o, u, v), radians; 0 when an edge has no length.
double angle_at(const Vec3& o, const Vec3& u, const Vec3& v) {
  const Vec3 e = u - o, f = v - o;
  if (!(e.sqrnorm() > 0.0) || !(f.sqrnorm() > 0.0)) return 0.0;
  return std::atan2(cross(e, f).norm(), dot(e, f));
}

double angle_at_2d(const Vec2& o, const Vec2& u, const Vec2& v) {
  const Vec2 e = u - o, f = v - o;
  if (!(e.sqrnorm() > 0.0) || !(f.sqrnorm() > 0.0)) return 0.0;
  return std::atan2(std::abs(e[0] * f[1] - e[1] * f[0]), dot(e, f));
}

/// The smallest angle of triangle (a, b, c): the one opposite its shortest
/// edge (law of sines), so only corners whose opposite edge is within 0.1%
/// of the shortest are evaluated. The optimisation of base meshes judges
/// shapes millions of times, and the three atan2 calls per triangle were
/// two thirds of its time.
template <class V, class AngleAt>
double smallest_angle(const V& a, const V& b, const V& c, AngleAt angle_at_corner) {
  const double opposite_a = (b - c).sqrnorm(), opposite_b = (c - a).sqrnorm(), opposite_c = (a - b).sqrnorm();
  const double shortest = std::min({opposite_a, opposite_b, opposite_c});
  if (!std::isfinite(opposite_a + opposite_b + opposite_c))
    return std::min({angle_at_corner(a, b, c), angle_at_corner(b, c, a), angle_at_corner(c, a, b)});
  const double tie = shortest * (1.0 + 1e-3);
  double best = std::numeric_limits<double>::infinity();
  if (opposite_a <= tie) best = std::min(best, angle_at_corner(a, b, c));
  if (opposite_b <= tie) best = std::min(best, angle_at_corner(b, c, a));
  if (opposite_c <= tie) best = std::min(best, angle_at_corner(c, a, b));
  return best;
}

double min_angle_3d(const Vec3& a, const Vec3& b, const Vec3& c) { return smallest_angle(a, b, c, angle_at); }

double min_angle_2d(const Vec2& a, const Vec2& b, const Vec2& c) { return smallest_angle(a, b, c, angle_at_2d); }

/// > 0 when d lies inside the circumcircle of the counter-clockwise triangle
/// (a, b, c), by more than round-off relative to the points' spread.
double incircle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 u = a - d, v = b - d, w = c - d;
  const double uu = u.sqrnorm(), vv = v.sqrnorm(), ww = w.sqrnorm();
  const double det = u[0] * (v[1] * ww - vv * w[1]) - u[1] * (v[0] * ww - vv * w[0]) + uu * (v[0] * w[1] - v[1] * w[0]);
  const double scale = std::max({uu, vv, ww});
  return det > 1e-12 * scale * scale ? det : 0.0;
}

template <typename T>
void check_range(const char* name, T value, T lo, T hi, const char* why) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream msg;
    msg << "BaseMeshOptions::" << name << " = " << value << " is outside the valid range [" << lo << ", " << hi << "]"
        << (why[0] ? " (" : "") << why << (why[0] ? ")" : "");
    throw Error(ErrorCode::InvalidArgument, msg.str());
  }
}

void check_options_in_range(const BaseMeshOptions& o) {
  check_range("corner_angle_deg", o.corner_angle_deg, 0.0, 180.0, "degrees; 0 disables corners");
  check_range("corner_scale", o.corner_scale, 0.0, 0.25,
              "fraction of the boundary length; 0 measures between adjacent edges");
  check_range("target_triangles", o.target_triangles, 1, 1000, "a base mesh is coarse; refinement adds detail");
  check_range("max_corners", o.max_corners, 0, 1000, "");
  check_range("max_chord_deviation", o.max_chord_deviation, 1e-3, 1e3, "times the chord length");
  check_range("max_chord_outside_deviation", o.max_chord_outside_deviation, 1e-3, 1e3, "times the chord length");
}

/// Arc length covered by chord i of the boundary vertices at arc lengths `s`
/// (increasing, in [0, L)): from s[i] to s[i + 1], the last one wrapping to s[0].
double arc_of_chord(const std::vector<double>& s, std::size_t i, double L) {
  const std::size_t n = s.size();
  return i + 1 < n ? s[i + 1] - s[i] : s[0] + L - s[n - 1];
}

/// The stateful worker behind build_base_mesh().
class BaseMeshBuilder {
 public:
  BaseMeshBuilder(const ParamDomain& domain, const BaseMeshOptions& options) : domain_(domain), options_(options) {}

  BaseMesh run();
  /// run() with the boundary vertices given (ascending arc lengths) instead
  /// of chosen; `split` receives the chords that must be split first (then
  /// the result is empty).
  BaseMesh run_with_boundary(const std::vector<double>& boundary_s, std::vector<std::size_t>* split,
                             bool build = true);

 private:
  struct Sample {
    Vec2 uv;
    double weight;      // 3D area of the input triangle(s) it stands for
    double cvt_weight;  // weight * (3D area / parameter area): see place_steiner_points
    int triangle;       // input triangle, to start walks in the right sheet
    int base = -1;      // cached base triangle containing it
  };

  // ---- steps ----
  void choose_counts();
  void pick_corners();
  void place_boundary();
  void make_chord_polygon_valid();
  void measure_parameter_box();
  std::vector<char> chords_to_split(bool* any);
  bool chord_strays(std::size_t i) const;
  void start();
  BaseMesh triangulate_and_optimize();
  void collect_samples();
  std::vector<std::pair<Vec2, Location>> place_steiner_points() const;
  void triangulate(const std::vector<std::pair<Vec2, Location>>& steiner);
  bool insert_point(const Vec2& p, const Location& loc);
  /// Two triangles t1 = (a, b, c), t2 = (b, a, d) sharing the interior edge
  /// a-b whose flip to (a, d, c), (d, b, c) keeps both counter-clockwise.
  struct FlippableEdge {
    int t1, t2, a, b, c, d;
  };
  std::vector<FlippableEdge> flippable_edges() const;
  int flip_edges(bool in_plane);
  /// Moves the interior vertices (only those marked in `movable`, if given)
  /// and flips the edges next to them while the energy falls.
  void optimize(const std::vector<char>* movable = nullptr);
  void refine_bad_triangles();
  double worst_angle(int* worst) const;
  double triangle_energy(int a, int b, int c, double covered) const;
  void bin_samples(const std::vector<int>& ids, const std::vector<int>& candidates, std::vector<double>* area,
                   std::vector<int>* base) const;
  /// The samples of one vertex's ring, copied out for bin_ring_samples.
  struct RingSamples {
    std::vector<Vec2> uv;
    std::vector<double> weight;
    std::vector<int> slot;  ///< position in the ring of the triangle it is in, -1 if none
  };
  void bin_ring_samples(const RingSamples& rs, const std::vector<int>& ring, std::vector<double>* area,
                        std::vector<int>* slot) const;
  void verify() const;

  // ---- helpers ----
  int add_vertex(const Vec2& uv, const Location& loc, double s, bool corner);
  /// Steiner points planned for nb_ boundary vertices on the chord polygon.
  int interior_count() const;
  /// Steiner points that make F = 2 ni + nb - 2 the target (a chart's count).
  int interior_for_target() const;
  /// The smallest angle of triangle (a, b, c) as shapes are judged: in the
  /// parameter domain, or between the lifted corners (see the file comment).
  double tri_min_angle(int a, int b, int c) const {
    return shapes_in_domain_ ? min_angle_2d(uv_[a], uv_[b], uv_[c]) : min_angle_3d(pos_[a], pos_[b], pos_[c]);
  }
  double tri_area2(int a, int b, int c) const { return orient2d(uv_[a], uv_[b], uv_[c]); }
  /// On its edges too, unless `strictly`.
  bool sample_in_triangle(const Sample& s, int t, bool strictly = false) const;
  std::vector<double> covered_areas();

  const ParamDomain& domain_;
  const BaseMeshOptions& options_;
  double L_ = 0.0, A_ = 0.0;
  double nb_ideal_ = 0.0;
  int nb_target_ = 3, nb_ = 3, ni_ = 0;
  bool shapes_in_domain_ = true;  // false on a chart's fixed boundary
  std::vector<BoundaryCorner> corners_;
  int n_found_ = 0;

  std::vector<double> bs_;    // boundary arc lengths, increasing
  std::vector<int> bcorner_;  // per entry of bs_: loop index of its corner vertex, or -1
  std::vector<Vec2> poly_;    // chord polygon (uv of bs_)
  double diag_ = 1.0;         // diagonal of the parameter bounding box
  double area_tol2_ = 0.0;    // twice-area below which a parameter triangle is degenerate
  double len_tol_ = 0.0;      // distance below which parameter points coincide
  double h_plan_uv_ = 1.0;    // planned base edge length, from the parameter area and target
  double h_uv_ = 1.0;         // the same from the chord polygon and the final counts

  std::vector<Sample> samples_;
  // Input triangles sampled for the area and CVT terms: 20000 for a disk;
  // a chart of an atlas (run_with_boundary) takes fewer, 40 per planned
  // triangle over a floor: the optimisation's cost grows with the samples
  // per ring, and an atlas builds tens of base meshes.
  std::size_t sample_budget_ = 20000;
  mutable std::vector<Vec2> corners_uv_;  // bin_ring_samples' scratch
  double mean_area_ = 1.0;  // mean input area per base triangle

  std::vector<Vec2> uv_;
  std::vector<Location> loc_;
  std::vector<Vec3> pos_;
  std::vector<double> s_;
  std::vector<char> corner_;
  std::vector<Triangle> tris_;
};

int BaseMeshBuilder::add_vertex(const Vec2& uv, const Location& loc, double s, bool corner) {
  uv_.push_back(uv);
  loc_.push_back(loc);
  pos_.push_back(domain_.lift(loc));
  s_.push_back(s);
  corner_.push_back(corner ? 1 : 0);
  return static_cast<int>(uv_.size()) - 1;
}

// Step 2: the edge length h for which target_triangles equilateral triangles
// cover the surface area, and the boundary count L / h, clamped to
// [3, target + 2]: a triangulation with F triangles has at most F + 2
// boundary vertices, so a long or jagged boundary cannot blow the count up.
void BaseMeshBuilder::choose_counts() {
  const double T = options_.target_triangles;
  const double h = std::sqrt(4.0 * A_ / (T * std::sqrt(3.0)));
  nb_ideal_ = L_ / h;
  const int cap = options_.target_triangles + 2;
  nb_target_ = static_cast<int>(std::clamp<long>(std::lround(nb_ideal_), 3, cap));
  h_plan_uv_ = std::sqrt(4.0 * std::abs(domain_.param_area()) / (T * std::sqrt(3.0)));
}

// Step 1: corners at the scale of the base mesh.
void BaseMeshBuilder::pick_corners() {
  const double delta = options_.corner_scale * L_;
  std::vector<BoundaryCorner> candidates;
  if (options_.corner_angle_deg > 0.0) candidates = corner_candidates(domain_, options_.corner_angle_deg, delta, delta);
  n_found_ = static_cast<int>(candidates.size());
  // Corners closer than half the planned boundary spacing would make the
  // shortest base edges; they are left to border adaption.
  const double gap = std::max(delta, 0.5 * L_ / nb_target_);
  corners_ = select_corners(candidates, options_.max_corners, gap, L_);

  const int k = static_cast<int>(corners_.size());
  const int T = options_.target_triangles;
  const int lo = std::max(3, k), hi = std::max(T + 2, k);
  nb_ = static_cast<int>(std::clamp<long>(std::lround(nb_ideal_), lo, hi));
  // F = 2 ni + nb - 2: with T + 2 - nb odd no integer ni meets the target;
  // move nb by one (towards the ideal count) when the range allows.
  if (T + 2 - nb_ > 0 && (T + 2 - nb_) % 2 != 0) {
    const int down = nb_ - 1, up = nb_ + 1;
    const bool down_ok = down >= lo, up_ok = up <= hi;
    if (down_ok && up_ok) nb_ = std::abs(down - nb_ideal_) <= std::abs(up - nb_ideal_) ? down : up;
    else if (down_ok) nb_ = down;
    else if (up_ok) nb_ = up;
  }
}

// Step 3: corners plus vertices at equal arc length in between; the extra
// vertices go one by one to the segment whose spacing is currently the
// largest, which distributes them in proportion to the segment lengths.
void BaseMeshBuilder::place_boundary() {
  bs_.clear();
  bcorner_.clear();
  const int k = static_cast<int>(corners_.size());
  if (k == 0) {
    for (int q = 0; q < nb_; ++q) {
      bs_.push_back(L_ * q / nb_);
      bcorner_.push_back(-1);
    }
    return;
  }
  std::vector<double> length(k);
  for (int j = 0; j < k; ++j) {
    const double a = corners_[j].s, b = corners_[(j + 1) % k].s;
    length[j] = k == 1 ? L_ : domain_.boundary_forward_distance(a, b);
  }
  std::vector<int> extra(k, 0);
  for (int m = nb_ - k; m > 0; --m) {
    int best = 0;
    for (int j = 1; j < k; ++j)
      if (length[j] / (extra[j] + 1) > length[best] / (extra[best] + 1)) best = j;
    ++extra[best];
  }
  for (int j = 0; j < k; ++j) {
    bs_.push_back(corners_[j].s);
    bcorner_.push_back(static_cast<int>(corners_[j].loop_index));
    for (int q = 1; q <= extra[j]; ++q) {
      double s = corners_[j].s + length[j] * q / (extra[j] + 1);
      if (s >= L_) s -= L_;
      bs_.push_back(s);
      bcorner_.push_back(-1);
    }
  }
  // Sort by arc length (the segment that wraps past s = 0 is out of order).
  std::vector<int> order(bs_.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return bs_[a] < bs_[b]; });
  std::vector<double> s2;
  std::vector<int> c2;
  for (int i : order) {
    s2.push_back(bs_[i]);
    c2.push_back(bcorner_[i]);
  }
  bs_ = std::move(s2);
  bcorner_ = std::move(c2);
}

// Whether chord i (from bs_[i] to the next boundary vertex) strays from its
// boundary arc: an input vertex of the arc farther from the chord than
// max_chord_deviation times the chord's length or the planned base edge
// length in the parameter domain, whichever is shorter (so a chord across a
// thin domain's concave side cannot enclose a wide empty region), or a
// crossing with an input boundary edge outside the arc (the chord cuts
// across a notch or a neighbouring arm of the domain). Chords shorter than
// twice the corner scale never stray.
bool BaseMeshBuilder::chord_strays(std::size_t i) const {
  // Boundary detail below the corner scale is left to border adaption, as
  // for corners: a saw-toothed boundary would otherwise be followed tooth by tooth.
  if (arc_of_chord(bs_, i, L_) < 2.0 * options_.corner_scale * L_) return false;
  const std::vector<int>& loop = domain_.boundary_loop();
  const auto& uv = domain_.uv();
  const std::size_t n = loop.size(), m = bs_.size();
  const Vec2 a = poly_[i], b = poly_[(i + 1) % m];
  const double len = (b - a).norm();
  const BoundaryPoint pa = domain_.boundary_point(bs_[i]);
  const BoundaryPoint pb = domain_.boundary_point(bs_[(i + 1) % m]);
  const std::size_t first = static_cast<std::size_t>(pa.segment);
  const std::size_t last = pb.t > 0.0 ? static_cast<std::size_t>(pb.segment) : (pb.segment + n - 1) % n;
  std::vector<char> in_arc(n, 0);
  // The domain lies left of the counter-clockwise loop, so arc points right
  // of the chord a -> b bulge outwards (the chord is inside the domain) and
  // arc points left of it mean the chord runs outside the domain.
  double bulge = 0.0, outside = 0.0;
  for (std::size_t e = first, steps = 0; steps < n; e = (e + 1) % n, ++steps) {
    in_arc[e] = 1;
    if (e == last) break;
    const Vec2& p = uv[loop[(e + 1) % n]];
    const double d = point_segment_distance(p, a, b);
    if (orient2d(a, b, p) > 0.0) outside = std::max(outside, d);
    else bulge = std::max(bulge, d);
  }
  const double scale = std::min(len, h_plan_uv_);
  if (bulge > options_.max_chord_deviation * scale) return true;
  if (outside > options_.max_chord_outside_deviation * scale) return true;
  // The chord without its end points, against every boundary edge off the arc.
  const Vec2 a1 = a + (b - a) * 1e-6, b1 = b - (b - a) * 1e-6;
  const Vec2 lo(std::min(a[0], b[0]), std::min(a[1], b[1])), hi(std::max(a[0], b[0]), std::max(a[1], b[1]));
  for (std::size_t e = 0; e < n; ++e) {
    if (in_arc[e]) continue;
    const Vec2& p = uv[loop[e]];
    const Vec2& q = uv[loop[(e + 1) % n]];
    if (std::max(p[0], q[0]) < lo[0] || std::min(p[0], q[0]) > hi[0] || std::max(p[1], q[1]) < lo[1] ||
        std::min(p[1], q[1]) > hi[1])
      continue;
    if (segment_segment_distance(a1, b1, p, q) <= 0.0) return true;
  }
  return false;
}

// Step 4: the straight chords in the parameter domain between consecutive
// boundary vertices must form a simple counter-clockwise polygon; the free
// MIPS boundary is not convex, so chords can cross each other, cut across
// other parts of the boundary, or stray far from their arc. Split every chord
// that strays (chord_strays) and the longer chord of every crossing pair at
// its arc-length midpoint until none is left: finer chords converge to the
// input boundary polygon, which is simple unless the parametrization
// overlaps itself globally.
void BaseMeshBuilder::measure_parameter_box() {
  const std::vector<int>& loop = domain_.boundary_loop();
  // Scale for tolerances: the parameter bounding box.
  Vec2 lo = domain_.uv()[loop[0]], hi = lo;
  for (int v : loop) {
    lo.minimize(domain_.uv()[v]);
    hi.maximize(domain_.uv()[v]);
  }
  diag_ = std::max((hi - lo).norm(), std::numeric_limits<double>::min());
  len_tol_ = 1e-9 * diag_;
  area_tol2_ = 1e-12 * diag_ * diag_;
}

// The chords of the current boundary vertices that must be split, one pass
// of step 4 (poly_ is set to the chord polygon): every chord that strays,
// else the longer chord of every crossing pair, else (simple but clockwise)
// the longest.
std::vector<char> BaseMeshBuilder::chords_to_split(bool* any) {
  const std::vector<int>& loop = domain_.boundary_loop();
  auto uv_of = [&](std::size_t i) {
    return bcorner_[i] >= 0 ? domain_.uv()[loop[bcorner_[i]]] : domain_.boundary_point(bs_[i]).uv;
  };
  poly_.resize(bs_.size());
  for (std::size_t i = 0; i < bs_.size(); ++i) poly_[i] = uv_of(i);
  const auto bad = polygon_self_intersections(poly_, len_tol_);
  std::vector<char> split(bs_.size(), 0);
  bool strays = false;
  for (std::size_t i = 0; i < bs_.size(); ++i)
    if (chord_strays(i)) split[i] = 1, strays = true;
  *any = true;
  const std::size_t n = bs_.size();
  if (strays) {
    // Split the straying chords first; crossings are checked again after.
  } else if (!bad.empty()) {
    for (const auto& [i, j] : bad) {
      const double ai = arc_of_chord(bs_, i, L_), aj = arc_of_chord(bs_, j, L_);
      split[ai >= aj ? i : j] = 1;
    }
  } else if (!(polygon_signed_area(poly_) > 0.0)) {
    // Simple but clockwise: only possible for very coarse chords; refine the longest.
    std::size_t longest = 0;
    for (std::size_t i = 1; i < n; ++i)
      if (arc_of_chord(bs_, i, L_) > arc_of_chord(bs_, longest, L_)) longest = i;
    split[longest] = 1;
  } else {
    *any = false;
  }
  return split;
}

// Step 4: the straight chords in the parameter domain between consecutive
// boundary vertices must form a simple counter-clockwise polygon; the free
// MIPS boundary is not convex, so chords can cross each other, cut across
// other parts of the boundary, or stray far from their arc. Split every chord
// that strays (chord_strays) and the longer chord of every crossing pair at
// its arc-length midpoint until none is left: finer chords converge to the
// input boundary polygon, which is simple unless the parametrization
// overlaps itself globally.
void BaseMeshBuilder::make_chord_polygon_valid() {
  const std::vector<int>& loop = domain_.boundary_loop();
  measure_parameter_box();
  const std::size_t limit = chord_split_limit(static_cast<std::size_t>(nb_), loop.size());
  int splits = 0;
  for (;;) {
    bool any = false;
    const std::vector<char> split = chords_to_split(&any);
    if (!any) break;
    if (bs_.size() >= limit) {
      std::vector<Vec2> boundary;
      for (int v : loop) boundary.push_back(domain_.uv()[v]);
      const bool overlaps = !polygon_self_intersections(boundary, 0.0, 1).empty();
      std::ostringstream msg;
      msg << "base mesh: the boundary chords in the parameter domain still cross each other or the "
             "boundary after "
          << splits << " splits (" << bs_.size() << " boundary vertices)";
      if (overlaps)
        msg << ": the boundary of the parametrization overlaps itself (paper, Fig. 5), which a planar "
               "base mesh cannot follow";
      throw Error(ErrorCode::NumericalFailure, msg.str());
    }
    const std::size_t n = bs_.size();
    std::vector<double> s2;
    std::vector<int> c2;
    for (std::size_t i = 0; i < n; ++i) {
      s2.push_back(bs_[i]);
      c2.push_back(bcorner_[i]);
      if (split[i]) {
        double s = bs_[i] + 0.5 * arc_of_chord(bs_, i, L_);
        if (s >= L_) s -= L_;
        s2.push_back(s);
        c2.push_back(-1);
        ++splits;
      }
    }
    // A split of the wrapping chord can land before s[0]: keep the order.
    std::vector<int> order(s2.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s2[a] < s2[b]; });
    bs_.clear();
    bcorner_.clear();
    for (int i : order) {
      bs_.push_back(s2[i]);
      bcorner_.push_back(c2[i]);
    }
  }
  nb_ = static_cast<int>(bs_.size());
  ni_ = interior_count();
}

// Steiner points for nb_ boundary vertices: as many as the target asks
// for, and at least as many as triangles with edges as long as the mean
// chord need to fill the chord polygon, counting at most 4 times the
// target's triangles. Keeping only the target's total, a boundary that
// needed many vertices to be followed (camel_b.obj's slits: 53 boundary
// vertices for a target of 32) got one Steiner point and a fan of long thin
// triangles across the domain (uniform level 5: 13.3 degrees 5th-percentile
// smallest angle, 17.1 with 121 base triangles).
int BaseMeshBuilder::interior_count() const {
  const int for_target = interior_for_target();
  if (poly_.size() < 3) return for_target;
  double perimeter = 0.0;
  for (std::size_t i = 0; i < poly_.size(); ++i) perimeter += (poly_[(i + 1) % poly_.size()] - poly_[i]).norm();
  const double h = perimeter / static_cast<double>(poly_.size());
  if (!(h > 0.0)) return for_target;
  // Whole triangles only (a square of 8 boundary vertices keeps its one
  // Steiner point), capped before the count becomes an int.
  const double triangles =
      std::min(std::abs(polygon_signed_area(poly_)) / (std::sqrt(3.0) / 4.0 * h * h), 4.0 * options_.target_triangles);
  const int for_spacing = static_cast<int>(std::floor(std::max(0.0, (triangles + 2 - nb_) / 2.0) + 1e-9));
  return std::max(for_target, for_spacing);
}

int BaseMeshBuilder::interior_for_target() const {
  return std::max(0, static_cast<int>(std::lround((options_.target_triangles + 2 - nb_) / 2.0)));
}

void BaseMeshBuilder::collect_samples() {
  const TriangleMesh& mesh = domain_.surface();
  const auto& uv = domain_.uv();
  const std::size_t nt = mesh.triangles.size();
  const std::size_t stride = std::max<std::size_t>(1, nt / sample_budget_);
  samples_.clear();
  for (std::size_t t = 0; t < nt; t += stride) {
    const Triangle& tri = mesh.triangles[t];
    const Vec2 c = (uv[tri[0]] + uv[tri[1]] + uv[tri[2]]) / 3.0;
    if (!point_in_polygon(poly_, c)) continue;
    const Vec3 &p0 = mesh.points[tri[0]], &p1 = mesh.points[tri[1]], &p2 = mesh.points[tri[2]];
    const double a3 = 0.5 * cross(p1 - p0, p2 - p0).norm();
    const double a2 = 0.5 * orient2d(uv[tri[0]], uv[tri[1]], uv[tri[2]]);
    const double w = a3 * static_cast<double>(stride);
    samples_.push_back({c, w, a2 > 0.0 ? w * a3 / a2 : w, static_cast<int>(t), -1});
  }
}

// Step 5a: Steiner points by a centroidal Voronoi tessellation of the input
// triangle centroids, with the boundary vertices as fixed generators: the
// free generators settle where the surface area is, away from the boundary
// and from each other. A CVT of density sigma puts points with a density
// proportional to sqrt(sigma) (Gersho), so cells of equal 3D area need sigma
// = rho^2, rho = 3D area per parameter area: a sample's weight is its 3D area
// times rho.
std::vector<std::pair<Vec2, Location>> BaseMeshBuilder::place_steiner_points() const {
  std::vector<std::pair<Vec2, Location>> out;
  if (ni_ <= 0 || samples_.empty()) return out;
  const std::size_t ns = samples_.size();
  std::vector<Vec2> gen(poly_.begin(), poly_.end());
  const std::size_t nfixed = gen.size();

  // Farthest-point initialisation, in the domain or, on the surface near
  // each sample, parameter distance squared times rho
  // (BaseMeshOptions::farthest_points_on_surface).
  std::vector<double> d2(ns, std::numeric_limits<double>::infinity());
  std::vector<double> rho(ns, 1.0);
  if (options_.farthest_points_on_surface)
    for (std::size_t i = 0; i < ns; ++i)
      if (samples_[i].weight > 0.0) rho[i] = samples_[i].cvt_weight / samples_[i].weight;
  for (std::size_t i = 0; i < ns; ++i)
    for (const Vec2& g : gen) d2[i] = std::min(d2[i], (samples_[i].uv - g).sqrnorm() * rho[i]);
  for (int q = 0; q < ni_; ++q) {
    const std::size_t far = static_cast<std::size_t>(std::max_element(d2.begin(), d2.end()) - d2.begin());
    if (!(d2[far] > 0.0)) break;
    const Vec2 g = samples_[far].uv;
    gen.push_back(g);
    for (std::size_t i = 0; i < ns; ++i) d2[i] = std::min(d2[i], (samples_[i].uv - g).sqrnorm() * rho[i]);
  }

  // Lloyd iterations.
  std::vector<int> owner(ns, 0);
  for (int iter = 0; iter < 30; ++iter) {
    for (std::size_t i = 0; i < ns; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t g = 0; g < gen.size(); ++g) {
        const double d = (samples_[i].uv - gen[g]).sqrnorm();
        if (d < best) {
          best = d;
          owner[i] = static_cast<int>(g);
        }
      }
    }
    std::vector<Vec2> sum(gen.size(), Vec2(0, 0));
    std::vector<double> wsum(gen.size(), 0.0);
    for (std::size_t i = 0; i < ns; ++i) {
      const double w = samples_[i].cvt_weight;
      sum[owner[i]] += samples_[i].uv * w;
      wsum[owner[i]] += w;
    }
    double moved = 0.0;
    for (std::size_t g = nfixed; g < gen.size(); ++g)
      if (wsum[g] > 0.0) {
        const Vec2 c = sum[g] / wsum[g];
        moved = std::max(moved, (c - gen[g]).norm());
        gen[g] = c;
      }
    if (moved < 1e-4 * h_uv_) break;
  }

  // Make each point usable: strictly inside the chord polygon, away from it
  // and from the other points, and on the surface (the cell centroid of a
  // non-convex cell can lie outside the domain). Otherwise fall back to the
  // nearest sample that is.
  const double margin = 0.03 * h_uv_;
  std::vector<std::size_t> by_distance(ns);
  for (std::size_t g = nfixed; g < gen.size(); ++g) {
    std::iota(by_distance.begin(), by_distance.end(), 0);
    const std::size_t keep = std::min<std::size_t>(ns, 512);
    std::partial_sort(by_distance.begin(), by_distance.begin() + keep, by_distance.end(),
                      [&](std::size_t a, std::size_t b) {
                        return (samples_[a].uv - gen[g]).sqrnorm() < (samples_[b].uv - gen[g]).sqrnorm();
                      });
    auto usable = [&](const Vec2& p, int start_triangle, Location* loc) {
      if (!point_in_polygon(poly_, p) || distance_to_polygon(poly_, p) < margin) return false;
      for (const auto& [q, l] : out)
        if ((q - p).norm() < margin) return false;
      Location start;
      start.triangle = start_triangle;
      bool clamped = false;
      *loc = domain_.walk(p, start, &clamped);
      return !clamped && (domain_.uv(*loc) - p).norm() <= len_tol_ * 10.0;
    };
    Location loc;
    if (usable(gen[g], samples_[by_distance[0]].triangle, &loc)) {
      out.emplace_back(domain_.uv(loc), loc);
      continue;
    }
    for (std::size_t r = 0; r < keep; ++r) {
      const Sample& smp = samples_[by_distance[r]];
      if (usable(smp.uv, smp.triangle, &loc)) {
        out.emplace_back(domain_.uv(loc), loc);
        break;
      }
    }
  }
  return out;
}

bool BaseMeshBuilder::insert_point(const Vec2& p, const Location& loc) {
  for (std::size_t t = 0; t < tris_.size(); ++t) {
    const Triangle tri = tris_[t];
    double dist[3];
    for (int k = 0; k < 3; ++k) {
      const Vec2& a = uv_[tri[(k + 1) % 3]];
      const Vec2& b = uv_[tri[(k + 2) % 3]];
      const double len = (b - a).norm();
      dist[k] = len > 0.0 ? orient2d(a, b, p) / len : 0.0;  // signed distance, > 0 inside
    }
    if (std::min({dist[0], dist[1], dist[2]}) < -len_tol_) continue;
    int on_edge = -1, n_on = 0;
    for (int k = 0; k < 3; ++k)
      if (dist[k] <= len_tol_) {
        on_edge = k;
        ++n_on;
      }
    if (n_on >= 2) return false;  // at a vertex
    if (n_on == 0) {
      const int v = add_vertex(p, loc, -1.0, false);
      tris_[t] = {tri[0], tri[1], v};
      tris_.push_back({tri[1], tri[2], v});
      tris_.push_back({tri[2], tri[0], v});
      return true;
    }
    // On the edge opposite corner on_edge: split it and the triangle across.
    const int a = tri[(on_edge + 1) % 3], b = tri[(on_edge + 2) % 3], c = tri[on_edge];
    for (std::size_t u = 0; u < tris_.size(); ++u) {
      if (u == t) continue;
      const Triangle& o = tris_[u];
      for (int k = 0; k < 3; ++k)
        if (o[k] == b && o[(k + 1) % 3] == a) {
          const int d = o[(k + 2) % 3];
          const int v = add_vertex(p, loc, -1.0, false);
          tris_[t] = {c, a, v};
          tris_.push_back({b, c, v});
          tris_[u] = {a, d, v};
          tris_.push_back({d, b, v});
          return true;
        }
    }
    return false;  // on a boundary chord
  }
  return false;
}

void BaseMeshBuilder::triangulate(const std::vector<std::pair<Vec2, Location>>& steiner) {
  uv_.clear();
  loc_.clear();
  pos_.clear();
  s_.clear();
  corner_.clear();
  const std::vector<int>& loop = domain_.boundary_loop();
  for (std::size_t i = 0; i < bs_.size(); ++i) {
    const BoundaryPoint bp = domain_.boundary_point(bs_[i]);
    if (bcorner_[i] >= 0) {
      // Corners sit exactly on their input vertex (bp.t == 0 there).
      const int v = loop[bcorner_[i]];
      add_vertex(domain_.uv()[v], bp.location, bs_[i], true);
      pos_.back() = domain_.surface().points[v];
    } else {
      add_vertex(bp.uv, bp.location, bs_[i], false);
    }
  }
  const auto quality = [&](int a, int b, int c) { return tri_min_angle(a, b, c); };
  try {
    tris_ = ear_clip(poly_, quality, area_tol2_);
  } catch (const Error& e) {
    throw Error(ErrorCode::NumericalFailure, std::string("base mesh: could not triangulate the boundary polygon of ") +
                                                 std::to_string(poly_.size()) + " vertices: " + e.what());
  }
  // A point that cannot be inserted (on an edge, or outside every triangle
  // after round-off) is skipped: the base mesh has one Steiner point fewer,
  // and the final Euler check counts the points actually inserted.
  for (const auto& [p, l] : steiner) insert_point(p, l);
}

std::vector<BaseMeshBuilder::FlippableEdge> BaseMeshBuilder::flippable_edges() const {
  std::unordered_map<std::uint64_t, std::pair<int, int>> edge_tris;  // edge -> (t1, t2)
  for (std::size_t t = 0; t < tris_.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] =
          edge_tris.try_emplace(undirected_edge_key(tris_[t][k], tris_[t][(k + 1) % 3]), static_cast<int>(t), -1);
      if (!fresh) it->second.second = static_cast<int>(t);
    }
  std::vector<FlippableEdge> out;
  for (const auto& [key, pair] : edge_tris) {
    const auto [t1, t2] = pair;
    if (t2 < 0) continue;
    const int ea = static_cast<int>(key >> 32), eb = static_cast<int>(key & 0xffffffffu);
    // Orient: t1 = (a, b, c) with a -> b, t2 = (b, a, d).
    int a = -1, b = -1, c = -1, d = -1;
    for (int k = 0; k < 3; ++k) {
      const int x = tris_[t1][k], y = tris_[t1][(k + 1) % 3];
      if ((x == ea && y == eb) || (x == eb && y == ea)) {
        a = x;
        b = y;
        c = tris_[t1][(k + 2) % 3];
      }
    }
    for (int k = 0; k < 3; ++k)
      if (tris_[t2][k] != a && tris_[t2][k] != b) d = tris_[t2][k];
    if (c == d || !(tri_area2(a, d, c) > area_tol2_) || !(tri_area2(d, b, c) > area_tol2_)) continue;  // not convex
    out.push_back({t1, t2, a, b, c, d});
  }
  return out;
}

// Lawson edge flips. With `in_plane` the criterion is the empty
// circumcircle in the parameter domain: from any triangulation of the polygon
// this reaches its constrained Delaunay triangulation, the max-min-angle
// triangulation of the parameter points (a global optimum). Without, it is
// the smallest angle as shapes are judged (tri_min_angle): in the domain it
// repairs a triangulation after local changes; on the lifted chords it
// refines the Delaunay result towards shapes that are good in 3D but can
// only reach a local optimum, hence the two stages. Both never create a
// clockwise parameter triangle nor a parameter sliver below 1 degree that
// was not there before, and each flip raises a bounded quantity, so the loop
// ends. Returns the number of flips.
int BaseMeshBuilder::flip_edges(bool in_plane) {
  int total = 0;
  for (int pass = 0; pass < 500; ++pass) {
    std::vector<char> touched(tris_.size(), 0);
    int flips = 0;
    for (const auto& [t1, t2, a, b, c, d] : flippable_edges()) {
      if (touched[t1] || touched[t2]) continue;
      if (in_plane) {
        if (!(incircle(uv_[a], uv_[b], uv_[c], uv_[d]) > 0.0)) continue;
      } else {
        const double old_q = std::min(tri_min_angle(a, b, c), tri_min_angle(b, a, d));
        const double new_q = std::min(tri_min_angle(a, d, c), tri_min_angle(d, b, c));
        if (!(new_q > old_q + 1e-9)) continue;
        const double old_uv = std::min(min_angle_2d(uv_[a], uv_[b], uv_[c]), min_angle_2d(uv_[b], uv_[a], uv_[d]));
        const double new_uv = std::min(min_angle_2d(uv_[a], uv_[d], uv_[c]), min_angle_2d(uv_[d], uv_[b], uv_[c]));
        if (new_uv < std::min(old_uv, 1.0 * kDegree)) continue;
      }
      tris_[t1] = {a, d, c};
      tris_[t2] = {d, b, c};
      touched[t1] = touched[t2] = 1;
      ++flips;
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

bool BaseMeshBuilder::sample_in_triangle(const Sample& s, int t, bool strictly) const {
  const Triangle& tri = tris_[t];
  const auto inside = [strictly](double o) { return strictly ? o > 0.0 : o >= 0.0; };
  return inside(orient2d(uv_[tri[0]], uv_[tri[1]], s.uv)) && inside(orient2d(uv_[tri[1]], uv_[tri[2]], s.uv)) &&
         inside(orient2d(uv_[tri[2]], uv_[tri[0]], s.uv));
}

/// Input surface area covered by each base triangle (from the samples).
std::vector<double> BaseMeshBuilder::covered_areas() {
  std::vector<double> area(tris_.size(), 0.0);
  for (Sample& s : samples_) {
    if (s.base < 0 || s.base >= static_cast<int>(tris_.size()) || !sample_in_triangle(s, s.base)) {
      s.base = -1;
      for (std::size_t t = 0; t < tris_.size(); ++t)
        if (sample_in_triangle(s, static_cast<int>(t))) {
          s.base = static_cast<int>(t);
          break;
        }
    }
    if (s.base >= 0) area[s.base] += s.weight;
  }
  return area;
}

double BaseMeshBuilder::triangle_energy(int a, int b, int c, double covered) const {
  // Mean ratio 2 sqrt(3) |2 area| / (sum of squared edges): 1 = equilateral.
  const auto mean_ratio_of = [](const auto& p, const auto& q, const auto& r, double twice_area) {
    const double l2 = (q - p).sqrnorm() + (r - q).sqrnorm() + (p - r).sqrnorm();
    return l2 > 0.0 ? 2.0 * std::sqrt(3.0) * twice_area / l2 : 0.0;
  };
  const double mean_ratio =
      shapes_in_domain_ ? mean_ratio_of(uv_[a], uv_[b], uv_[c], std::abs(tri_area2(a, b, c)))
                        : mean_ratio_of(pos_[a], pos_[b], pos_[c], cross(pos_[b] - pos_[a], pos_[c] - pos_[a]).norm());
  const double ratio = std::max(covered, 1e-3 * mean_area_) / mean_area_;
  const double shape = 1.0 - mean_ratio, size = std::log(ratio);
  return kShapeWeight * shape * shape + size * size;
}

/// Sum of samples' weights per base triangle among `candidates`, for the
/// samples `ids`; `base` receives each sample's triangle (-1 if in none).
void BaseMeshBuilder::bin_samples(const std::vector<int>& ids, const std::vector<int>& candidates,
                                  std::vector<double>* area, std::vector<int>* base) const {
  area->assign(candidates.size(), 0.0);
  base->assign(ids.size(), -1);
  for (std::size_t q = 0; q < ids.size(); ++q) {
    const Sample& sample = samples_[ids[q]];
    // Most samples stay in the triangle they were in: strictly inside it,
    // it is the only candidate that holds them, as the scan below would
    // find (on an edge, the scan's order decides). Exactly so in exact
    // arithmetic; within round-off of a shared edge the two could differ,
    // which no output of the corpus shows (the same digests).
    const auto was = std::find(candidates.begin(), candidates.end(), sample.base);
    if (was != candidates.end() && sample_in_triangle(sample, *was, true)) {
      (*base)[q] = *was;
      (*area)[was - candidates.begin()] += sample.weight;
      continue;
    }
    for (std::size_t r = 0; r < candidates.size(); ++r)
      if (sample_in_triangle(sample, candidates[r])) {
        (*base)[q] = candidates[r];
        (*area)[r] += sample.weight;
        break;
      }
  }
}

/// bin_samples for the samples of a ring among the ring's triangles, on the
/// copies in `rs`: the same tests in the same order, so the same bins;
/// `slot` receives ring positions.
void BaseMeshBuilder::bin_ring_samples(const RingSamples& rs, const std::vector<int>& ring, std::vector<double>* area,
                                       std::vector<int>* slot) const {
  const std::size_t n = ring.size();
  corners_uv_.resize(3 * n);
  for (std::size_t r = 0; r < n; ++r)
    for (int k = 0; k < 3; ++k) corners_uv_[3 * r + k] = uv_[tris_[ring[r]][k]];
  const auto in = [&](std::size_t r, const Vec2& p, bool strictly) {
    const Vec2* c = &corners_uv_[3 * r];
    const auto inside = [strictly](double o) { return strictly ? o > 0.0 : o >= 0.0; };
    return inside(orient2d(c[0], c[1], p)) && inside(orient2d(c[1], c[2], p)) && inside(orient2d(c[2], c[0], p));
  };
  area->assign(n, 0.0);
  slot->assign(rs.uv.size(), -1);
  for (std::size_t q = 0; q < rs.uv.size(); ++q) {
    const int was = rs.slot[q];
    if (was >= 0 && in(static_cast<std::size_t>(was), rs.uv[q], true)) {
      (*slot)[q] = was;
      (*area)[was] += rs.weight[q];
      continue;
    }
    for (std::size_t r = 0; r < n; ++r)
      if (in(r, rs.uv[q], false)) {
        (*slot)[q] = static_cast<int>(r);
        (*area)[r] += rs.weight[q];
        break;
      }
  }
}

// Step 5c: the Steiner points and the interior edges are optimised for the
// two goals of Sec. 5.1 at once: triangles close to equilateral and
// about equal input area. Per triangle
//     E = 10 (1 - q)^2 + ln(a / mean)^2    (kShapeWeight = 10),
// q the mean ratio of the triangle as shapes are judged (1 = equilateral),
// a the input area it covers (from the samples). Each Steiner point tries
// the target of the density-weighted umbrella (paper, eq. (2): neighbour j
// pulls with d_j, the input area of the triangles around it) and a pattern
// of 8 moves with a shrinking radius, taking the best that lowers the energy
// of its ring; then every interior edge is flipped if that lowers the energy
// of its two triangles. Every move keeps the parameter triangles counter-clockwise,
// creates no parameter sliver below 1 degree, no angle (as judged) below
// kAngleFloor that was not there before, and stays in the domain (the walk
// from the old location is not clamped). The energy only decreases.
void BaseMeshBuilder::optimize(const std::vector<char>* movable) {
  const int nv = static_cast<int>(uv_.size());
  if (tris_.empty() || samples_.empty()) return;
  std::vector<double> area = covered_areas();
  mean_area_ = std::accumulate(area.begin(), area.end(), 0.0) / static_cast<double>(tris_.size());
  if (!(mean_area_ > 0.0)) return;
  std::vector<std::vector<int>> tri_samples(tris_.size());
  for (std::size_t i = 0; i < samples_.size(); ++i)
    if (samples_[i].base >= 0) tri_samples[samples_[i].base].push_back(static_cast<int>(i));
  auto energy_of = [&](int t) { return triangle_energy(tris_[t][0], tris_[t][1], tris_[t][2], area[t]); };

  for (int sweep = 0; sweep < 20; ++sweep) {
    bool improved = false;
    // The moves below change no triangle: one adjacency serves the sweep's
    // vertex loop (triangles of a vertex in triangle order, its neighbours
    // in vertex order).
    const Csr star = vertex_triangles(static_cast<std::size_t>(nv), tris_);
    const Csr one_ring = vertex_neighbors(tris_, star);

    for (int v = nb_; v < nv; ++v) {
      if (movable && !(*movable)[v]) continue;
      const std::vector<int> ring(star.row_begin(v), star.row_end(v));
      const std::vector<int> nbrs(one_ring.row_begin(v), one_ring.row_end(v));
      std::vector<int> ring_samples;
      double min_uv_angle = kPi, min_shape_angle = kPi, energy = 0.0;
      for (int t : ring) {
        const Triangle& tri = tris_[t];
        min_uv_angle = std::min(min_uv_angle, min_angle_2d(uv_[tri[0]], uv_[tri[1]], uv_[tri[2]]));
        min_shape_angle = std::min(min_shape_angle, tri_min_angle(tri[0], tri[1], tri[2]));
        energy += energy_of(t);
        ring_samples.insert(ring_samples.end(), tri_samples[t].begin(), tri_samples[t].end());
      }
      // The ring's samples side by side, with the ring position of the
      // triangle each is in: the trials below bin them hundreds of times,
      // and gathering them from the whole sample array each time was most
      // of the base mesh's cost.
      RingSamples rs;
      rs.uv.reserve(ring_samples.size());
      for (int id : ring_samples) {
        const Sample& sample = samples_[id];
        rs.uv.push_back(sample.uv);
        rs.weight.push_back(sample.weight);
        const auto at = std::find(ring.begin(), ring.end(), sample.base);
        rs.slot.push_back(at == ring.end() ? -1 : static_cast<int>(at - ring.begin()));
      }
      const double floor_uv = std::min(min_uv_angle, 1.0 * kDegree);
      const double floor_shape = std::min(min_shape_angle, kAngleFloor);
      double radius = 0.0;
      for (int j : nbrs) radius += (uv_[j] - uv_[v]).norm();
      radius *= 0.5 / static_cast<double>(std::max<std::size_t>(1, nbrs.size()));
      const double min_radius = 1e-3 * radius;

      // Evaluates v at p: the ring energy, or +inf if a guard fails.
      struct Trial {
        double energy = std::numeric_limits<double>::infinity();
        Vec2 uv;
        Location loc;
        Vec3 pos;
        std::vector<double> area;
        std::vector<int> slot;
      };
      auto evaluate = [&](const Vec2& p, Trial* out) {
        out->energy = std::numeric_limits<double>::infinity();
        bool clamped = false;
        const Location l = domain_.walk(p, loc_[v], &clamped);
        if (clamped) return;
        const Vec2 old_uv = uv_[v];
        const Vec3 old_pos = pos_[v];
        uv_[v] = domain_.uv(l);
        pos_[v] = domain_.lift(l);
        bool ok = true;
        for (int t : ring) {
          const Triangle& tri = tris_[t];
          if (!(tri_area2(tri[0], tri[1], tri[2]) > area_tol2_) ||
              min_angle_2d(uv_[tri[0]], uv_[tri[1]], uv_[tri[2]]) < floor_uv ||
              tri_min_angle(tri[0], tri[1], tri[2]) < floor_shape) {
            ok = false;
            break;
          }
        }
        if (ok) {
          // The ring's outline does not change: its samples stay in the ring.
          bin_ring_samples(rs, ring, &out->area, &out->slot);
          double e = 0.0;
          for (std::size_t r = 0; r < ring.size(); ++r)
            e += triangle_energy(tris_[ring[r]][0], tris_[ring[r]][1], tris_[ring[r]][2], out->area[r]);
          out->energy = e;
          out->uv = uv_[v];
          out->loc = l;
          out->pos = pos_[v];
        }
        uv_[v] = old_uv;
        pos_[v] = old_pos;
      };

      for (int iter = 0; iter < 60 && radius > min_radius; ++iter) {
        std::vector<Vec2> candidates;
        // The density-weighted umbrella target, eq. (2), with omega = 1/2.
        Vec2 sum(0, 0);
        double wsum = 0.0;
        for (int j : nbrs) {
          double d = 0.0;
          for (const int* t = star.row_begin(j); t != star.row_end(j); ++t) d += area[*t];
          sum += uv_[j] * d;
          wsum += d;
        }
        if (wsum > 0.0) candidates.push_back(uv_[v] + (sum / wsum - uv_[v]) * 0.5);
        for (int k = 0; k < 8; ++k) {
          const double phi = k * kPi / 4;
          candidates.push_back(uv_[v] + Vec2(std::cos(phi), std::sin(phi)) * radius);
        }
        Trial best, trial;
        for (const Vec2& p : candidates) {
          evaluate(p, &trial);
          if (trial.energy < best.energy) std::swap(best, trial);
        }
        if (best.energy < energy - 1e-12 * (1.0 + energy)) {
          uv_[v] = best.uv;
          loc_[v] = best.loc;
          pos_[v] = best.pos;
          for (int t : ring) tri_samples[t].clear();
          for (std::size_t r = 0; r < ring.size(); ++r) area[ring[r]] = best.area[r];
          for (std::size_t q = 0; q < ring_samples.size(); ++q) {
            const int slot = best.slot[q];
            rs.slot[q] = slot;
            samples_[ring_samples[q]].base = slot >= 0 ? ring[slot] : -1;
            if (slot >= 0) tri_samples[ring[slot]].push_back(ring_samples[q]);
          }
          energy = best.energy;
          improved = true;
        } else {
          radius *= 0.5;
        }
      }
    }

    // Energy-decreasing flips of interior edges.
    std::vector<char> touched(tris_.size(), 0);
    for (const auto& [t1, t2, a, b, c, d] : flippable_edges()) {
      if (touched[t1] || touched[t2]) continue;
      if (movable && !(*movable)[a] && !(*movable)[b] && !(*movable)[c] && !(*movable)[d]) continue;
      const double old_uv = std::min(min_angle_2d(uv_[a], uv_[b], uv_[c]), min_angle_2d(uv_[b], uv_[a], uv_[d]));
      const double new_uv = std::min(min_angle_2d(uv_[a], uv_[d], uv_[c]), min_angle_2d(uv_[d], uv_[b], uv_[c]));
      if (new_uv < std::min(old_uv, 1.0 * kDegree)) continue;
      const double old_shape = std::min(tri_min_angle(a, b, c), tri_min_angle(b, a, d));
      const double new_shape = std::min(tri_min_angle(a, d, c), tri_min_angle(d, b, c));
      if (new_shape < std::min(old_shape, kAngleFloor)) continue;
      const double old_e = energy_of(t1) + energy_of(t2);
      std::vector<int> ids = tri_samples[t1];
      ids.insert(ids.end(), tri_samples[t2].begin(), tri_samples[t2].end());
      const Triangle keep1 = tris_[t1], keep2 = tris_[t2];
      tris_[t1] = {a, d, c};
      tris_[t2] = {d, b, c};
      std::vector<double> new_area;
      std::vector<int> new_base;
      bin_samples(ids, {t1, t2}, &new_area, &new_base);
      const double new_e = triangle_energy(a, d, c, new_area[0]) + triangle_energy(d, b, c, new_area[1]);
      if (new_e < old_e - 1e-12 * (1.0 + old_e)) {
        area[t1] = new_area[0];
        area[t2] = new_area[1];
        tri_samples[t1].clear();
        tri_samples[t2].clear();
        for (std::size_t q = 0; q < ids.size(); ++q) {
          samples_[ids[q]].base = new_base[q];
          if (new_base[q] >= 0) tri_samples[new_base[q]].push_back(ids[q]);
        }
        touched[t1] = touched[t2] = 1;
        improved = true;
      } else {
        tris_[t1] = keep1;
        tris_[t2] = keep2;
      }
    }
    if (!improved) break;
  }
}

double BaseMeshBuilder::worst_angle(int* worst) const {
  double best = kPi;
  *worst = -1;
  for (std::size_t t = 0; t < tris_.size(); ++t) {
    const double a = tri_min_angle(tris_[t][0], tris_[t][1], tris_[t][2]);
    if (a < best) {
      best = a;
      *worst = static_cast<int>(t);
    }
  }
  return best;
}

// Step 5d: a triangle that stays thin needs another vertex. Judged on the
// chords, the typical case is a slit end (camel_b.obj): the boundary turns
// by 180 degrees there, the surface wraps all around the corner, but the
// only base triangle at it joins its two neighbours, which are mirror points
// on the two sides of the slit and coincide in 3D. Up to max(2, target / 4)
// times, the triangle with the smallest angle (if below kBadAngle) gets a
// Steiner point at the centroid of the input area it covers; the result is
// flipped and optimised again and kept only if the smallest angle of the
// whole base mesh improved by a degree. A split is first tried with only
// the new vertex's two rings optimised: on a chart of 770 base triangles,
// the whole-mesh optimisation of every trial took 2.9 s for splits none of
// which was kept.
void BaseMeshBuilder::refine_bad_triangles() {
  const int budget = std::max(2, options_.target_triangles / 4);
  std::vector<Triangle> tried;  // triangles whose split did not help
  for (int inserted = 0, attempts = 0; inserted < budget && attempts < 4 * budget; ++attempts) {
    int worst = -1;
    double before = kPi;
    // The worst triangle not tried yet.
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      if (std::find(tried.begin(), tried.end(), tris_[t]) != tried.end()) continue;
      const double a = tri_min_angle(tris_[t][0], tris_[t][1], tris_[t][2]);
      if (a < before) {
        before = a;
        worst = static_cast<int>(t);
      }
    }
    if (worst < 0 || before >= kBadAngle) return;
    int dummy = -1;
    const double global_before = worst_angle(&dummy);
    const Triangle tri = tris_[worst];
    tried.push_back(tri);

    // The centroid of the covered samples, or of the triangle.
    Vec2 sum(0, 0);
    double wsum = 0.0;
    int start_triangle = -1;
    for (const Sample& smp : samples_)
      if (sample_in_triangle(smp, worst)) {
        sum += smp.uv * smp.weight;
        wsum += smp.weight;
        start_triangle = smp.triangle;
      }
    const Vec2 p = wsum > 0.0 ? sum / wsum : (uv_[tri[0]] + uv_[tri[1]] + uv_[tri[2]]) / 3.0;
    const Location start = start_triangle >= 0 ? Location{start_triangle, {{1.0 / 3, 1.0 / 3, 1.0 / 3}}} : loc_[tri[0]];
    bool clamped = false;
    const Location loc = domain_.walk(p, start, &clamped);
    if (clamped) continue;
    const Vec2 q = domain_.uv(loc);
    // Strictly inside, away from the edges.
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const Vec2& e0 = uv_[tri[(k + 1) % 3]];
      const Vec2& e1 = uv_[tri[(k + 2) % 3]];
      const double height = tri_area2(tri[0], tri[1], tri[2]) / std::max((e1 - e0).norm(), len_tol_);
      if (!(orient2d(e0, e1, q) / std::max((e1 - e0).norm(), len_tol_) > 0.05 * height)) inside = false;
    }
    if (!inside) continue;

    struct State {
      std::vector<Vec2> uv;
      std::vector<Location> loc;
      std::vector<Vec3> pos;
      std::vector<double> s;
      std::vector<char> corner;
      std::vector<Triangle> tris;
      std::vector<Sample> samples;
      double mean_area;
    };
    const State saved{uv_, loc_, pos_, s_, corner_, tris_, samples_, mean_area_};
    const auto restore = [&] {
      uv_ = saved.uv;
      loc_ = saved.loc;
      pos_ = saved.pos;
      s_ = saved.s;
      corner_ = saved.corner;
      tris_ = saved.tris;
      samples_ = saved.samples;
      mean_area_ = saved.mean_area;
    };
    // The split, optimised around the new vertex (its two rings) or
    // everywhere; kept if the smallest angle of the whole base mesh rose.
    const auto split_improves = [&](bool local) {
      const int v = add_vertex(q, loc, -1.0, false);
      tris_[worst] = {tri[0], tri[1], v};
      tris_.push_back({tri[1], tri[2], v});
      tris_.push_back({tri[2], tri[0], v});
      flip_edges(false);
      if (local) {
        const Csr one_ring = vertex_neighbors(tris_, vertex_triangles(uv_.size(), tris_));
        std::vector<char> near(uv_.size(), 0);
        near[v] = 1;
        for (int ring = 0; ring < 2; ++ring) {
          const std::vector<char> inner = near;
          for (std::size_t u = 0; u < inner.size(); ++u)
            if (inner[u])
              for (const int* w = one_ring.row_begin(static_cast<int>(u)); w != one_ring.row_end(static_cast<int>(u));
                   ++w)
                near[*w] = 1;
        }
        optimize(&near);
      } else {
        optimize();
      }
      return worst_angle(&dummy) > global_before + 1.0 * kDegree;
    };
    // Most splits do not help (a thin triangle at the fixed boundary of a
    // chart stays thin): the cheap local trial screens them, and only a
    // split that passes it is made again with the whole mesh optimised,
    // which on a large chart costs as much as hundreds of local trials.
    const bool promising = split_improves(true);
    restore();
    if (promising && split_improves(false)) {
      ++inserted;
      tried.clear();
      continue;
    }
    restore();
  }
}

// Every parameter triangle counter-clockwise, every boundary chord an edge of
// exactly one triangle in loop direction, every other edge shared by two
// triangles in opposite directions, and F = 2 ni + nb - 2.
void BaseMeshBuilder::verify() const {
  const int nv = static_cast<int>(uv_.size());
  for (std::size_t t = 0; t < tris_.size(); ++t) {
    const Triangle& tri = tris_[t];
    if (!(tri_area2(tri[0], tri[1], tri[2]) > 0.0))
      throw Error(ErrorCode::NumericalFailure,
                  "base mesh: triangle " + std::to_string(t) + " is clockwise or degenerate in the parameter domain");
  }
  std::unordered_map<std::uint64_t, int> directed;
  for (const Triangle& tri : tris_)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key =
          (static_cast<std::uint64_t>(tri[k]) << 32) | static_cast<std::uint32_t>(tri[(k + 1) % 3]);
      if (++directed[key] > 1)
        throw Error(ErrorCode::NumericalFailure, "base mesh: an edge is used twice in the same direction");
    }
  std::size_t boundary_edges = 0;
  for (const auto& [key, count] : directed) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    const std::uint64_t twin = (static_cast<std::uint64_t>(b) << 32) | static_cast<std::uint32_t>(a);
    if (directed.count(twin)) continue;
    const bool chord = a < nb_ && b < nb_ && (a + 1) % nb_ == b;
    if (!chord)
      throw Error(ErrorCode::NumericalFailure, "base mesh: edge " + std::to_string(a) + "-" + std::to_string(b) +
                                                   " is on the boundary but is not a boundary chord");
    ++boundary_edges;
  }
  if (boundary_edges != static_cast<std::size_t>(nb_))
    throw Error(ErrorCode::NumericalFailure, "base mesh: not every boundary chord is an edge");
  const int ni = nv - nb_;
  if (static_cast<int>(tris_.size()) != 2 * ni + nb_ - 2)
    throw Error(ErrorCode::NumericalFailure, "base mesh: triangle count breaks the disk Euler formula");
}

void BaseMeshBuilder::start() {
  check_base_mesh_options(options_);
  L_ = domain_.boundary_length();
  A_ = domain_.surface_area();
  if (!(L_ > 0.0) || !(A_ > 0.0) || !std::isfinite(L_) || !std::isfinite(A_))
    throw Error(ErrorCode::NumericalFailure, "base mesh: the surface has no area or no boundary length");
  choose_counts();
}

BaseMesh BaseMeshBuilder::run() {
  start();
  pick_corners();
  place_boundary();
  make_chord_polygon_valid();
  return triangulate_and_optimize();
}

BaseMesh BaseMeshBuilder::run_with_boundary(const std::vector<double>& boundary_s, std::vector<std::size_t>* split,
                                            bool build) {
  start();
  if (boundary_s.size() < 3)
    throw Error(ErrorCode::InvalidArgument, "base mesh: a fixed boundary needs at least 3 vertices, got " +
                                                std::to_string(boundary_s.size()));
  for (std::size_t i = 0; i < boundary_s.size(); ++i)
    if (!(boundary_s[i] >= 0.0 && boundary_s[i] < L_) || (i > 0 && !(boundary_s[i] > boundary_s[i - 1])))
      throw Error(ErrorCode::InvalidArgument,
                  "base mesh: fixed boundary arc lengths must increase within [0, boundary length)");
  // Vertices that sit on an input boundary vertex take its exact position.
  const std::vector<int>& loop = domain_.boundary_loop();
  bs_ = boundary_s;
  bcorner_.assign(bs_.size(), -1);
  for (std::size_t i = 0, j = 0; i < bs_.size(); ++i) {
    while (j + 1 < loop.size() && domain_.boundary_arclength(j + 1) <= bs_[i]) ++j;
    if (domain_.boundary_arclength(j) == bs_[i]) bcorner_[i] = static_cast<int>(j);
  }
  nb_ = static_cast<int>(bs_.size());
  measure_parameter_box();
  bool any = false;
  const std::vector<char> must = chords_to_split(&any);
  split->clear();
  for (std::size_t i = 0; i < must.size(); ++i)
    if (must[i]) split->push_back(i);
  if (any || !build) return {};
  shapes_in_domain_ = false;
  sample_budget_ = std::min<std::size_t>(20000, 4000 + 40 * static_cast<std::size_t>(options_.target_triangles));
  ni_ = interior_for_target();
  return triangulate_and_optimize();
}

BaseMesh BaseMeshBuilder::triangulate_and_optimize() {
  // Parameter-domain edge length of the planned triangles.
  const int F = std::max(1, 2 * ni_ + nb_ - 2);
  h_uv_ = std::sqrt(4.0 * std::abs(polygon_signed_area(poly_)) / (std::sqrt(3.0) * F));
  if (!(h_uv_ > 0.0)) h_uv_ = diag_;

  collect_samples();
  triangulate(place_steiner_points());
  flip_edges(true);
  flip_edges(false);
  optimize();
  refine_bad_triangles();
  verify();

  BaseMesh out;
  out.uv = uv_;
  out.location = loc_;
  out.triangles = tris_;
  out.boundary_s = s_;
  out.is_corner = corner_;
  out.n_corners_found = n_found_;
  return out;
}

}  // namespace

BaseMesh build_base_mesh(const ParamDomain& domain, const BaseMeshOptions& options) {
  return BaseMeshBuilder(domain, options).run();
}

BaseMesh build_base_mesh_with_boundary(const ParamDomain& domain, const std::vector<double>& boundary_s,
                                       const BaseMeshOptions& options, std::vector<std::size_t>* split_chords) {
  std::vector<std::size_t> split;
  BaseMesh out = BaseMeshBuilder(domain, options).run_with_boundary(boundary_s, &split);
  if (split_chords) *split_chords = split;
  else if (!split.empty())
    throw Error(ErrorCode::NumericalFailure, "base mesh: " + std::to_string(split.size()) +
                                                 " chord(s) of the fixed boundary stray from it or cross");
  return out;
}

std::size_t chord_split_limit(std::size_t vertices, std::size_t loop_vertices) {
  return 4 * vertices + 2 * loop_vertices + 64;
}

std::vector<std::size_t> chords_to_split(const ParamDomain& domain, const std::vector<double>& boundary_s,
                                         const BaseMeshOptions& options) {
  std::vector<std::size_t> split;
  BaseMeshBuilder(domain, options).run_with_boundary(boundary_s, &split, false);
  return split;
}

void check_base_mesh_options(const BaseMeshOptions& options) { check_options_in_range(options); }

}  // namespace scm
