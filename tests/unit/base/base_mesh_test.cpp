// Base mesh (paper, Sec. 5.1): exact checks on planar shapes and height
// fields whose parametrization is uv = (x, y), then a sweep over the real
// disks of the shared corpus.
#include "scm/base/base_mesh.h"
#include "base/polygon.h"
#include "scm/base/corners.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/param/parametrize.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace {

using namespace scm;

constexpr double kPi = 3.14159265358979323846;

std::vector<Vec2> planar_uv(const TriangleMesh& m) {
  std::vector<Vec2> uv;
  for (const Vec3& p : m.points) uv.emplace_back(p[0], p[1]);
  return uv;
}

/// Keeps the triangles whose centroid passes `keep`, dropping unused vertices.
TriangleMesh filter_triangles(const TriangleMesh& m, const std::function<bool(const Vec3&)>& keep) {
  TriangleMesh out;
  std::vector<int> remap(m.points.size(), -1);
  for (const Triangle& t : m.triangles) {
    const Vec3 c = (m.points[t[0]] + m.points[t[1]] + m.points[t[2]]) / 3.0;
    if (!keep(c)) continue;
    Triangle u{};
    for (int k = 0; k < 3; ++k) {
      if (remap[t[k]] < 0) {
        remap[t[k]] = static_cast<int>(out.points.size());
        out.points.push_back(m.points[t[k]]);
      }
      u[k] = remap[t[k]];
    }
    out.triangles.push_back(u);
  }
  return out;
}

/// [0,2]^2 without the quadrant (1,2]^2: a non-convex planar disk with six corners.
TriangleMesh l_shape(int n = 12) {
  return filter_triangles(test::grid_mesh(n, n, 2.0, 2.0), [](const Vec3& c) { return !(c[0] > 1 && c[1] > 1); });
}

/// A polar grid: rings x sectors of quads between radii r0 (0 = a centre
/// vertex) and the outer radius, over the angles [a0, a0 + span]; a full
/// circle when span = 2 pi. `outer(k)` scales the outermost ring's vertex k.
TriangleMesh polar_mesh(int rings, int sectors, double r0, double r1, double a0, double span,
                        const std::function<double(int)>& outer = {}) {
  TriangleMesh m;
  const bool full = std::abs(span - 2 * kPi) < 1e-12;
  const int columns = full ? sectors : sectors + 1;
  const bool centre = r0 <= 0.0;
  if (centre) m.points.push_back(Vec3(0, 0, 0));
  const int first_ring = centre ? 1 : 0;
  auto id = [&](int ring, int k) { return (centre ? 1 : 0) + (ring - first_ring) * columns + (k % columns); };
  for (int ring = first_ring; ring <= rings; ++ring)
    for (int k = 0; k < columns; ++k) {
      double r = r0 + (r1 - r0) * ring / rings;
      if (ring == rings && outer) r *= outer(k);
      const double a = a0 + span * k / sectors;
      m.points.push_back(Vec3(r * std::cos(a), r * std::sin(a), 0.0));
    }
  for (int k = 0; k < sectors; ++k) {
    if (centre) m.triangles.push_back({0, id(1, k), id(1, k + 1)});
    for (int ring = first_ring; ring < rings; ++ring) {
      const int a = id(ring, k), b = id(ring, k + 1), c = id(ring + 1, k + 1), d = id(ring + 1, k);
      m.triangles.push_back({a, c, b});
      m.triangles.push_back({a, d, c});
    }
  }
  return m;
}

/// A jittered grid on [0,1]^2 lifted to the height field z = f(x, y): uv = (x, y).
TriangleMesh height_field(int n, const std::function<double(double, double)>& f, unsigned seed = 7) {
  TriangleMesh m = test::grid_mesh(n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 / n, 0.3 / n);
  for (Vec3& p : m.points) {
    const bool bx = p[0] == 0.0 || p[0] == 1.0, by = p[1] == 0.0 || p[1] == 1.0;
    if (!bx) p[0] += jitter(rng);
    if (!by) p[1] += jitter(rng);
    p[2] = f(p[0], p[1]);
  }
  return m;
}

double min_angle_3d(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto angle = [](const Vec3& o, const Vec3& u, const Vec3& v) {
    return std::atan2(cross(u - o, v - o).norm(), dot(u - o, v - o));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180.0 / kPi;
}

struct Summary {
  int nb = 0, ni = 0, corners = 0;
  double min_angle_deg = 180.0;
};

/// Every invariant the base mesh promises, checked from the outside.
Summary check_base_mesh(const ParamDomain& domain, const BaseMesh& base) {
  Summary sum;
  const std::size_t nv = base.uv.size();
  REQUIRE(base.location.size() == nv);
  REQUIRE(base.boundary_s.size() == nv);
  REQUIRE(base.is_corner.size() == nv);
  REQUIRE(!base.triangles.empty());
  const double L = domain.boundary_length();

  // Positions agree with their locations; vertices are used; triangles are CCW.
  std::vector<int> used(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    REQUIRE(base.location[v].valid());
    CHECK((domain.uv(base.location[v]) - base.uv[v]).norm() < 1e-9);
  }
  for (const Triangle& t : base.triangles) {
    for (int k = 0; k < 3; ++k) {
      REQUIRE(t[k] >= 0);
      REQUIRE(t[k] < static_cast<int>(nv));
      ++used[t[k]];
    }
    REQUIRE(orient2d(base.uv[t[0]], base.uv[t[1]], base.uv[t[2]]) > 0.0);
    sum.min_angle_deg =
        std::min(sum.min_angle_deg, min_angle_3d(domain.lift(base.location[t[0]]), domain.lift(base.location[t[1]]),
                                                 domain.lift(base.location[t[2]])));
  }
  for (std::size_t v = 0; v < nv; ++v) CHECK(used[v] > 0);

  // Boundary: directed edges without a twin form one loop through exactly the
  // vertices with boundary_s >= 0, along which boundary_s increases (one wrap).
  std::map<std::pair<int, int>, int> directed;
  for (const Triangle& t : base.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  std::map<int, int> next;
  for (const auto& [e, count] : directed) {
    REQUIRE(count == 1);
    if (!directed.count({e.second, e.first})) {
      REQUIRE(!next.count(e.first));
      next[e.first] = e.second;
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const bool on_boundary = base.boundary_s[v] >= 0.0;
    CHECK(static_cast<bool>(next.count(static_cast<int>(v))) == on_boundary);
    if (on_boundary) {
      ++sum.nb;
      CHECK(base.boundary_s[v] < L);
      CHECK((domain.boundary_point(base.boundary_s[v]).uv - base.uv[v]).norm() < 1e-9);
    } else {
      ++sum.ni;
      CHECK(base.boundary_s[v] == -1.0);
      CHECK(!base.is_corner[v]);
    }
    if (base.is_corner[v]) ++sum.corners;
  }
  REQUIRE(!next.empty());
  int steps = 0, descents = 0;
  int v = next.begin()->first;
  do {
    const int w = next.at(v);
    if (base.boundary_s[w] <= base.boundary_s[v]) ++descents;
    v = w;
    ++steps;
  } while (v != next.begin()->first && steps <= sum.nb);
  CHECK(steps == sum.nb);
  CHECK(descents == 1);

  // The chords form a simple counter-clockwise polygon.
  std::vector<Vec2> poly;
  v = next.begin()->first;
  do {
    poly.push_back(base.uv[v]);
    v = next.at(v);
  } while (v != next.begin()->first);
  CHECK(polygon_self_intersections(poly).empty());
  CHECK(polygon_signed_area(poly) > 0.0);

  // Corners sit exactly on input boundary vertices, at their arc length.
  const auto& loop = domain.boundary_loop();
  for (std::size_t c = 0; c < nv; ++c) {
    if (!base.is_corner[c]) continue;
    bool found = false;
    for (std::size_t i = 0; i < loop.size() && !found; ++i)
      found =
          domain.uv()[loop[i]] == base.uv[c] && std::abs(domain.boundary_arclength(i) - base.boundary_s[c]) < 1e-12 * L;
    CHECK(found);
  }

  // The disk Euler formula.
  CHECK(static_cast<int>(base.triangles.size()) == 2 * sum.ni + sum.nb - 2);
  return sum;
}

std::set<std::pair<double, double>> corner_points(const BaseMesh& base) {
  std::set<std::pair<double, double>> out;
  for (std::size_t v = 0; v < base.uv.size(); ++v)
    if (base.is_corner[v]) out.insert({base.uv[v][0], base.uv[v][1]});
  return out;
}

}  // namespace

TEST_CASE("a square grid gets its four corners and about the target count", "[base]") {
  const TriangleMesh grid = test::grid_mesh(16, 16);
  const ParamDomain domain(grid, planar_uv(grid));
  BaseMeshOptions eight;
  eight.target_triangles = 8;
  const BaseMesh base = build_base_mesh(domain, eight);
  const Summary s = check_base_mesh(domain, base);
  CHECK(base.n_corners_found == 4);
  CHECK(s.corners == 4);
  CHECK(corner_points(base) == std::set<std::pair<double, double>>{{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  // Target 8: nb = 8 (4 corners + 4 midpoints) and one Steiner point.
  CHECK(base.triangles.size() == 8);
  CHECK(s.nb == 8);
  CHECK(s.ni == 1);
  CHECK(s.min_angle_deg > 40.0);
}

TEST_CASE("an L-shaped domain keeps its six corners, the reflex one included", "[base]") {
  const TriangleMesh l = l_shape();
  const ParamDomain domain(l, planar_uv(l));
  BaseMeshOptions eight;
  eight.target_triangles = 8;
  const BaseMesh base = build_base_mesh(domain, eight);
  const Summary s = check_base_mesh(domain, base);
  CHECK(base.n_corners_found == 6);
  CHECK(corner_points(base) == std::set<std::pair<double, double>>{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  CHECK(s.corners == 6);
  CHECK(base.triangles.size() >= 6);
  CHECK(base.triangles.size() <= 12);
  CHECK(s.min_angle_deg > 20.0);

  SECTION("max_corners keeps the sharpest, spread out") {
    BaseMeshOptions o;
    o.max_corners = 3;
    const BaseMesh b3 = build_base_mesh(domain, o);
    check_base_mesh(domain, b3);
    CHECK(b3.n_corners_found == 6);
    CHECK(corner_points(b3).size() == 3);
    o.max_corners = 0;
    const BaseMesh b0 = build_base_mesh(domain, o);
    CHECK(check_base_mesh(domain, b0).corners == 0);
    CHECK(b0.n_corners_found == 6);
  }
  SECTION("corner_angle_deg = 0 disables corners") {
    BaseMeshOptions o;
    o.corner_angle_deg = 0.0;
    const BaseMesh b = build_base_mesh(domain, o);
    CHECK(check_base_mesh(domain, b).corners == 0);
    CHECK(b.n_corners_found == 0);
  }
}

TEST_CASE("target_triangles is roughly honoured on a curved height field", "[base]") {
  const TriangleMesh hf =
      height_field(24, [](double x, double y) { return 0.3 * std::sin(kPi * x) * std::sin(kPi * y); });
  const ParamDomain domain(hf, planar_uv(hf));
  for (int target : {1, 2, 4, 8, 12, 20, 40, 80}) {
    INFO("target_triangles = " << target);
    BaseMeshOptions o;
    o.target_triangles = target;
    const BaseMesh base = build_base_mesh(domain, o);
    const Summary s = check_base_mesh(domain, base);
    CHECK(s.corners == 4);
    const int f = static_cast<int>(base.triangles.size());
    if (target <= 2) {
      CHECK(f == 2);  // the four corners force two triangles
    } else {
      CHECK(f >= target / 2);
      CHECK(f <= target + target / 2 + 2);
    }
    CHECK(s.min_angle_deg > 15.0);
  }
}

TEST_CASE("the base triangles cover about equal surface area", "[base]") {
  // A bump in one corner of the square: uniform parameter triangles would
  // cover very different 3D areas there.
  const TriangleMesh hf = height_field(
      40, [](double x, double y) { return 0.6 * std::exp(-((x - 0.3) * (x - 0.3) + (y - 0.3) * (y - 0.3)) / 0.02); });
  const ParamDomain domain(hf, planar_uv(hf));
  BaseMeshOptions o;
  o.target_triangles = 24;
  const BaseMesh base = build_base_mesh(domain, o);
  check_base_mesh(domain, base);
  // Input area per base triangle, from the input triangle centroids.
  std::vector<double> area(base.triangles.size(), 0.0);
  for (const Triangle& t : hf.triangles) {
    const Vec2 c = (planar_uv(hf)[t[0]] + planar_uv(hf)[t[1]] + planar_uv(hf)[t[2]]) / 3.0;
    const double a = 0.5 * cross(hf.points[t[1]] - hf.points[t[0]], hf.points[t[2]] - hf.points[t[0]]).norm();
    for (std::size_t b = 0; b < base.triangles.size(); ++b) {
      const Triangle& bt = base.triangles[b];
      if (orient2d(base.uv[bt[0]], base.uv[bt[1]], c) >= 0 && orient2d(base.uv[bt[1]], base.uv[bt[2]], c) >= 0 &&
          orient2d(base.uv[bt[2]], base.uv[bt[0]], c) >= 0) {
        area[b] += a;
        break;
      }
    }
  }
  const auto [lo, hi] = std::minmax_element(area.begin(), area.end());
  INFO("covered area per base triangle: min " << *lo << " max " << *hi);
  CHECK(*hi < 4.0 * *lo);
}

TEST_CASE("a saw-toothed boundary has no corners at the default scale", "[base]") {
  // A disk whose outer ring alternates radius 1 and 0.97: every boundary
  // vertex turns by ~117 degrees, a corner by the per-edge angle.
  const TriangleMesh saw = polar_mesh(6, 128, 0.0, 1.0, 0.0, 2 * kPi, [](int k) { return k % 2 ? 0.97 : 1.0; });
  const ParamDomain domain(saw, planar_uv(saw));
  BaseMeshOptions eight;
  eight.target_triangles = 8;
  const BaseMesh base = build_base_mesh(domain, eight);
  const Summary s = check_base_mesh(domain, base);
  CHECK(base.n_corners_found == 0);
  CHECK(s.corners == 0);
  CHECK(base.triangles.size() >= 4);
  CHECK(base.triangles.size() <= 12);

  BaseMeshOptions per_edge;
  per_edge.corner_scale = 0.0;
  const std::vector<double> angles = boundary_angles(domain, 0.0);
  CHECK(std::count_if(angles.begin(), angles.end(), [](double a) { return a < 120.0; }) == 128);
  const BaseMesh jagged = build_base_mesh(domain, per_edge);
  CHECK(jagged.n_corners_found == 128);
  CHECK(check_base_mesh(domain, jagged).corners == per_edge.max_corners);
}

TEST_CASE("crossing chords of a thin curved strip are split until the polygon is simple", "[base]") {
  // A 340-degree annular sector of width 0.05: chords between ten boundary
  // vertices cut deep into the hole and cross each other.
  const TriangleMesh c = polar_mesh(2, 136, 0.95, 1.0, 10.0 * kPi / 180, 340.0 * kPi / 180);
  const ParamDomain domain(c, planar_uv(c));
  const BaseMesh base = build_base_mesh(domain);
  const Summary s = check_base_mesh(domain, base);
  CHECK(s.nb > 10);  // more than the planned count: chords were split
  CHECK(base.triangles.size() <= 40);
}

/// How far (in the parameter plane) the base boundary chords get outside the
/// domain, relative to each chord's length: the worst chord.
double worst_chord_excursion(const ParamDomain& domain, const BaseMesh& base) {
  std::vector<int> boundary;
  for (std::size_t v = 0; v < base.uv.size(); ++v)
    if (base.boundary_s[v] >= 0.0) boundary.push_back(static_cast<int>(v));
  double worst = 0.0;
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    const int a = boundary[i], b = boundary[(i + 1) % boundary.size()];
    const double len = (base.uv[b] - base.uv[a]).norm();
    for (int k = 1; k < 32; ++k) {
      const Vec2 p = base.uv[a] + (base.uv[b] - base.uv[a]) * (k / 32.0);
      const Location l = domain.locate(p);  // the nearest domain point when p is outside
      worst = std::max(worst, (domain.uv(l) - p).norm() / len);
    }
  }
  return worst;
}

TEST_CASE("a boundary that needs many vertices gets Steiner points for their spacing", "[base]") {
  // A planar disk with a narrow, deep notch (a slit opened a little): the
  // chords must follow it, so the boundary gets far more vertices than a
  // target of 8 triangles plans. With the target's count alone (F = 8 =
  // 2 ni + nb - 2) there would be no Steiner point and a fan of long
  // triangles from the notch across the disk.
  TriangleMesh m = polar_mesh(16, 512, 0.0, 1.0, 0.0, 2 * kPi);
  for (Vec3& p : m.points) {
    const double d = std::remainder(std::atan2(p[1], p[0]) - 0.25 * kPi, 2 * kPi);
    p *= 1.0 - 0.85 * std::exp(-d * d / 0.002);
  }
  const ParamDomain domain(m, planar_uv(m));
  BaseMeshOptions eight;
  eight.target_triangles = 8;
  eight.corner_angle_deg = 0.0;  // only the chord rule places boundary vertices
  eight.corner_scale = 0.002;
  const BaseMesh base = build_base_mesh(domain, eight);
  const Summary s = check_base_mesh(domain, base);
  // The chord polygon's area over the equilateral area of its mean chord.
  std::vector<Vec2> chords;
  for (int i = 0; i < s.nb; ++i) chords.push_back(base.uv[static_cast<std::size_t>(i)]);
  double perimeter = 0.0, area2 = 0.0;
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const Vec2 &p = chords[i], &q = chords[(i + 1) % chords.size()];
    perimeter += (q - p).norm();
    area2 += p[0] * q[1] - p[1] * q[0];
  }
  const double h = perimeter / static_cast<double>(chords.size());
  const double fill = std::min(0.5 * area2 / (std::sqrt(3.0) / 4.0 * h * h), 4.0 * eight.target_triangles);
  INFO("nb " << s.nb << ", ni " << s.ni << ", " << base.triangles.size() << " triangles, fill " << fill
             << ", smallest angle " << s.min_angle_deg);
  CHECK(s.nb > eight.target_triangles + 2);
  // The target alone gives none (its F = 8 is below nb - 2); the spacing
  // rule gives at least this many (refine_bad_triangles may add a few).
  CHECK(s.ni >= static_cast<int>(std::floor((fill + 2 - s.nb) / 2.0)));
  CHECK(s.ni >= 4);
  // No needle from the notch across the disk: 3.4 degrees at the notch's
  // tip, where the target's count alone left 0.3.
  CHECK(s.min_angle_deg > 2.0);
}

TEST_CASE("boundary chords that leave a concave domain are split", "[base]") {
  // A planar disk with a deep round notch: a chord across the notch runs
  // outside the domain, where no remesh vertex could be lifted.
  TriangleMesh m = polar_mesh(10, 96, 0.0, 1.0, 0.0, 2 * kPi);
  for (Vec3& p : m.points) {
    const double a = std::atan2(p[1], p[0]);
    const double d = std::remainder(a - 0.125 * kPi, 2 * kPi);
    p *= 1.0 - 0.55 * std::exp(-d * d / 0.08);
  }
  const ParamDomain domain(m, planar_uv(m));
  // No corners, so that only the chord rule decides where boundary vertices
  // go, and a small corner scale: chords whose arc is shorter than twice it
  // are exempt from the rule (saw-tooth boundaries).
  BaseMeshOptions strict;
  strict.target_triangles = 8;  // few boundary vertices, so that a chord can cut the notch
  strict.corner_angle_deg = 0.0;
  strict.corner_scale = 0.002;
  BaseMeshOptions loose = strict;
  loose.max_chord_outside_deviation = 1e3;
  loose.max_chord_deviation = 1e3;
  const BaseMesh crossing = build_base_mesh(domain, loose);
  check_base_mesh(domain, crossing);
  const BaseMesh base = build_base_mesh(domain, strict);
  check_base_mesh(domain, base);

  // Without the rule some chord cuts across the notch; with it every chord
  // stays within the documented fraction of its length of the domain.
  CHECK(worst_chord_excursion(domain, crossing) > 0.2);
  CHECK(worst_chord_excursion(domain, base) <= BaseMeshOptions{}.max_chord_outside_deviation);
  CHECK(base.triangles.size() > crossing.triangles.size());
}

TEST_CASE("options out of range are rejected with the option's name", "[base]") {
  const TriangleMesh grid = test::grid_mesh(4, 4);
  const ParamDomain domain(grid, planar_uv(grid));
  auto rejects = [&](BaseMeshOptions o, const std::string& name) {
    try {
      build_base_mesh(domain, o);
      FAIL("accepted a bad " << name);
    } catch (const Error& e) {
      CHECK(e.code() == ErrorCode::InvalidArgument);
      CHECK(std::string(e.what()).find(name) != std::string::npos);
      CHECK(std::string(e.what()).find("range") != std::string::npos);
    }
  };
  BaseMeshOptions o;
  o.corner_angle_deg = -1;
  rejects(o, "corner_angle_deg");
  o.corner_angle_deg = 181;
  rejects(o, "corner_angle_deg");
  o.corner_angle_deg = std::numeric_limits<double>::quiet_NaN();
  rejects(o, "corner_angle_deg");
  o = {};
  o.corner_scale = -0.01;
  rejects(o, "corner_scale");
  o.corner_scale = 0.5;
  rejects(o, "corner_scale");
  o = {};
  o.target_triangles = 0;
  rejects(o, "target_triangles");
  o.target_triangles = 100000;
  rejects(o, "target_triangles");
  o = {};
  o.max_corners = -1;
  rejects(o, "max_corners");
  o = {};
  o.max_chord_deviation = 0.0;
  rejects(o, "max_chord_deviation");
}

TEST_CASE("polygon helpers: simplicity and ear clipping", "[base]") {
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  CHECK(polygon_self_intersections(square).empty());
  CHECK(polygon_signed_area(square) == Approx(1.0));
  const std::vector<Vec2> bowtie{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  CHECK(!polygon_self_intersections(bowtie).empty());
  const std::vector<Vec2> fold{{0, 0}, {2, 0}, {1, 0}, {1, 1}};  // edge 1 folds back onto edge 0
  CHECK(!polygon_self_intersections(fold).empty());
  CHECK(point_in_polygon(square, Vec2(0.5, 0.5)));
  CHECK(!point_in_polygon(square, Vec2(1.5, 0.5)));

  // A comb: non-convex, with collinear vertices along the bottom.
  const std::vector<Vec2> comb{{0, 0},   {1, 0}, {2, 0}, {3, 0},   {3, 2},     {2.5, 2}, {2.5, 0.5},
                               {2, 0.5}, {2, 2}, {1, 2}, {1, 0.5}, {0.5, 0.5}, {0.5, 2}, {0, 2}};
  REQUIRE(polygon_self_intersections(comb).empty());
  const std::vector<Triangle> tris = ear_clip(comb);
  CHECK(tris.size() == comb.size() - 2);
  double area = 0.0;
  for (const Triangle& t : tris) {
    const double a2 = orient2d(comb[t[0]], comb[t[1]], comb[t[2]]);
    CHECK(a2 > 0.0);
    area += 0.5 * a2;
  }
  CHECK(area == Approx(polygon_signed_area(comb)));
  CHECK_THROWS_AS(ear_clip(bowtie), Error);
}

TEST_CASE("scale angles: straight, right-angled and saw-toothed boundaries", "[base]") {
  const TriangleMesh grid = test::grid_mesh(10, 10);
  const ParamDomain domain(grid, planar_uv(grid));
  const std::vector<double> a = boundary_angles(domain, 0.02 * domain.boundary_length());
  const auto& loop = domain.boundary_loop();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3& p = grid.points[loop[i]];
    const bool corner = (p[0] == 0 || p[0] == 1) && (p[1] == 0 || p[1] == 1);
    CHECK(a[i] == Approx(corner ? 90.0 : 180.0).margin(1e-9));
  }
  const auto cands = corner_candidates(domain, 120.0, 0.08, 0.08);
  CHECK(cands.size() == 4);
  const auto two = select_corners(cands, 2, 0.5, domain.boundary_length());
  REQUIRE(two.size() == 2);
  // Spread: two corners at least 0.5 apart along the boundary.
  CHECK(std::abs(two[0].s - two[1].s) >= 0.5);
}

TEST_CASE("a globally overlapping parametrization is refused with a clear error", "[base]") {
  // A helical ramp over 420 degrees: locally a valid embedding, but the
  // parameter domain uv = (x, y) overlaps itself (paper, Fig. 5).
  TriangleMesh ramp = polar_mesh(3, 84, 0.7, 1.0, 0.0, 420.0 * kPi / 180);
  const int columns = 85;
  for (int ring = 0; ring <= 3; ++ring)
    for (int k = 0; k < columns; ++k) ramp.points[ring * columns + k][2] = 0.2 * (420.0 * kPi / 180) * k / 84;
  const ParamDomain domain(ramp, planar_uv(ramp));
  try {
    build_base_mesh(domain);
    FAIL("built a base mesh on an overlapping domain");
  } catch (const Error& e) {
    CHECK(e.code() == ErrorCode::NumericalFailure);
    CHECK(std::string(e.what()).find("overlaps itself") != std::string::npos);
  }
}

TEST_CASE("base meshes of the real corpus disks are small and valid", "[base][corpus]") {
  std::ostringstream table;
  table << "mesh | base triangles | boundary | Steiner | corners kept / found | min lifted angle";
  for (const std::string& relative : test::shared_disk_meshes()) {
    const auto path = test::shared_corpus_file(relative);
    SKIP_WITHOUT_SHARED_CORPUS(path, relative);
    INFO(relative);
    const TriangleMesh disk = require_disk(read_raw_mesh(*path));
    ParametrizeOptions po;
    // The base mesh must be valid for any valid parametrization; a bounded
    // MIPS keeps the sweep fast.
    po.mips.time_limit_seconds = 5.0;
    const Parametrization param = parametrize(disk, po);
    const ParamDomain domain(disk, param.uv);
    const BaseMesh base = build_base_mesh(domain);
    const Summary s = check_base_mesh(domain, base);
    // Small: about the target (32; the paper has 4 and 10) where the
    // boundary needs few vertices; up to about 4 times it where it needs
    // many and the interior as many again to keep the triangles' shape
    // (camel_b.obj, a whole camel cut open, legs and all: 53 boundary
    // vertices, 121 triangles).
    const std::size_t target = static_cast<std::size_t>(BaseMeshOptions{}.target_triangles);
    if (static_cast<std::size_t>(s.nb) <= target + 2) CHECK(base.triangles.size() <= target + 8);
    CHECK(base.triangles.size() <= 4 * target + target / 2);
    CHECK(s.corners <= BaseMeshOptions{}.max_corners);
    table << "\n"
          << relative << " | " << base.triangles.size() << " | " << s.nb << " | " << s.ni << " | " << s.corners << " / "
          << base.n_corners_found << " | " << s.min_angle_deg;
  }
  WARN(table.str());
}
