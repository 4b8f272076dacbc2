// Multiresolution MIPS: planar and developable patches where the optimum
// (mean energy 2) is known, agreement with the single-level solver, and the
// invariants of the coarsening hierarchy on real disks of the shared corpus.
#include "scm/param/mips_multilevel.h"

#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/param/fixed_boundary.h"
#include "scm/param/parametrize.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

using scm::Triangle;
using scm::TriangleMesh;
using scm::Vec2;
using scm::Vec3;

namespace {

/// A planar grid whose interior vertices are jittered by up to 30% of a cell.
TriangleMesh jittered_grid(int n, std::uint32_t seed) {
  TriangleMesh m = scm::test::grid_mesh(n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 / n, 0.3 / n);
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      Vec3& p = m.points[j * (n + 1) + i];
      p[0] += jitter(rng);
      p[1] += jitter(rng);
    }
  return m;
}

/// The jittered grid rolled onto a quarter cylinder: developable, so a
/// similarity to the plane exists and the optimum is exactly 2.
TriangleMesh cylinder_patch(int n) {
  TriangleMesh m = jittered_grid(n, 7);
  for (Vec3& p : m.points) {
    const double a = p[0] * 0.5 * M_PI;
    p = Vec3(std::cos(a), std::sin(a), p[1]);
  }
  return m;
}

scm::MipsOptions single_options(double tolerance) {
  scm::MipsOptions o;
  o.relative_tolerance = tolerance;
  return o;
}

double single_level_energy(const TriangleMesh& m, double tolerance) {
  std::vector<Vec2> uv = scm::fixed_boundary_embedding(m, scm::EmbeddingWeights::MeanValue);
  scm::mips_optimize(m, uv, single_options(tolerance));
  return scm::mips_mean_energy(m, uv);
}

using Edge = std::pair<int, int>;

/// Checks that `tris` is an oriented manifold disk: every directed edge once,
/// every undirected edge in one or two triangles, Euler characteristic 1, no
/// duplicate triangle. Returns its boundary edges (directed).
std::set<Edge> check_disk(const std::vector<Triangle>& tris) {
  std::map<Edge, int> directed;
  std::set<std::array<int, 3>> sorted_tris;
  std::set<int> vertices;
  for (const Triangle& t : tris) {
    std::array<int, 3> s = t;
    std::sort(s.begin(), s.end());
    CHECK(s[0] != s[1]);
    CHECK(s[1] != s[2]);
    CHECK(sorted_tris.insert(s).second);
    for (int k = 0; k < 3; ++k) {
      ++directed[{t[k], t[(k + 1) % 3]}];
      vertices.insert(t[k]);
    }
  }
  std::set<Edge> boundary;
  std::size_t undirected = 0;
  for (const auto& [e, count] : directed) {
    CHECK(count == 1);
    if (!directed.count({e.second, e.first})) {
      boundary.insert(e);
      ++undirected;
    } else if (e.first < e.second) {
      ++undirected;
    }
  }
  const long chi = static_cast<long>(vertices.size()) - static_cast<long>(undirected) + static_cast<long>(tris.size());
  CHECK(chi == 1);
  // One boundary loop: follow it from any boundary edge.
  if (!boundary.empty()) {
    std::map<int, int> next;
    for (const Edge& e : boundary) {
      CHECK(next.count(e.first) == 0);
      next[e.first] = e.second;
    }
    std::size_t steps = 0;
    int v = boundary.begin()->first;
    do {
      v = next[v];
      ++steps;
    } while (v != boundary.begin()->first && steps <= boundary.size());
    CHECK(steps == boundary.size());
  }
  return boundary;
}

TriangleMesh read_disk(const std::string& path) { return scm::require_disk(scm::read_raw_mesh(path)); }

}  // namespace

TEST_CASE("multilevel MIPS reaches the optimum 2 on a planar jittered grid", "[param]") {
  const TriangleMesh m = jittered_grid(40, 1);
  scm::MipsMultilevelOptions o;
  o.finest.relative_tolerance = 1e-8;
  std::vector<Vec2> uv;
  const scm::MipsResult r = scm::mips_optimize_multilevel(m, uv, o);
  REQUIRE(uv.size() == m.points.size());
  CHECK(r.levels > 3);
  CHECK(r.level_sweeps.size() == static_cast<std::size_t>(r.levels));
  CHECK(r.level_vertices.size() == static_cast<std::size_t>(r.levels));
  CHECK(r.level_vertices.front() == static_cast<int>(m.points.size()));
  CHECK(std::is_sorted(r.level_vertices.rbegin(), r.level_vertices.rend()));
  CHECK(r.converged);
  CHECK(scm::count_flipped_triangles(m, uv) == 0);
  CHECK(scm::count_boundary_crossings(m, uv) == 0);
  const double e = scm::mips_mean_energy(m, uv);
  CHECK(e >= 2.0);
  CHECK(e < 2.0 + 1e-4);
  CHECK(r.mean_energy == Approx(e).epsilon(1e-12));
}

TEST_CASE("multilevel MIPS is at least as good as single-level MIPS, with fewer fine sweeps", "[param]") {
  for (const TriangleMesh& m : {jittered_grid(30, 3), cylinder_patch(30)}) {
    const double tolerance = 1e-6;
    std::vector<Vec2> start = scm::fixed_boundary_embedding(m, scm::EmbeddingWeights::MeanValue);
    const scm::MipsResult single = scm::mips_optimize(m, start, single_options(tolerance));
    scm::MipsMultilevelOptions o;
    o.finest.relative_tolerance = tolerance;
    std::vector<Vec2> uv;
    const scm::MipsResult multi = scm::mips_optimize_multilevel(m, uv, o);
    CHECK(scm::count_flipped_triangles(m, uv) == 0);
    CHECK(multi.mean_energy <= single.mean_energy + 1e-4);
    CHECK(multi.sweeps < single.sweeps);
  }
}

TEST_CASE("multilevel MIPS is isometric up to 1e-3 on a developable cylinder patch", "[param]") {
  const TriangleMesh m = cylinder_patch(40);
  std::vector<Vec2> uv;
  scm::MipsMultilevelOptions o;
  o.finest.relative_tolerance = 1e-6;
  const scm::MipsResult r = scm::mips_optimize_multilevel(m, uv, o);
  CHECK(r.levels > 1);
  CHECK(scm::count_flipped_triangles(m, uv) == 0);
  CHECK(scm::mips_mean_energy(m, uv) < 2.0 + 1e-3);
  CHECK(scm::mips_mean_energy(m, uv) <= single_level_energy(m, 1e-6) + 1e-4);
}

TEST_CASE("multilevel MIPS on a mesh too small to coarsen is single-level MIPS", "[param]") {
  const TriangleMesh m = scm::test::grid_mesh(3, 3);
  std::vector<Vec2> uv;
  const scm::MipsResult r = scm::mips_optimize_multilevel(m, uv);
  CHECK(r.levels == 1);
  CHECK(scm::count_flipped_triangles(m, uv) == 0);
  CHECK(r.mean_energy == Approx(2.0).margin(1e-6));
}

TEST_CASE("multilevel MIPS rejects options out of range", "[param]") {
  const TriangleMesh m = scm::test::grid_mesh(4, 4);
  std::vector<Vec2> uv;
  scm::MipsMultilevelOptions o;
  o.max_levels = 0;
  CHECK_THROWS_AS(scm::mips_optimize_multilevel(m, uv, o), scm::Error);
  o = {};
  o.min_angle_degrees = 60.0;
  CHECK_THROWS_AS(scm::mips_optimize_multilevel(m, uv, o), scm::Error);
  o = {};
  o.finest.newton_steps = 0;
  CHECK_THROWS_AS(scm::mips_optimize_multilevel(m, uv, o), scm::Error);
}

TEST_CASE("the MIPS hierarchy keeps manifold disks, the boundary and independent sets", "[param]") {
  for (const std::string rel : {"disk/hand_lowres.obj", "disk/alligator.obj"}) {
    const auto path = scm::test::shared_corpus_file(rel);
    SKIP_WITHOUT_SHARED_CORPUS(path, rel);
    INFO(rel);
    const TriangleMesh disk = read_disk(*path);
    const scm::MipsHierarchy h = scm::build_mips_hierarchy(disk);
    REQUIRE(h.levels.size() > 2);
    CHECK(h.levels.front().triangles == disk.triangles);
    CHECK(h.levels.back().collapses.empty());
    const std::set<Edge> boundary = check_disk(disk.triangles);
    for (std::size_t k = 0; k + 1 < h.levels.size(); ++k) {
      INFO("level " << k);
      const scm::MipsLevel& level = h.levels[k];
      const scm::MipsLevel& coarse = h.levels[k + 1];
      CHECK(check_disk(coarse.triangles) == boundary);  // boundary untouched
      std::set<Edge> edges;
      std::set<int> fine_vertices, coarse_vertices, boundary_vertices;
      for (const Triangle& t : level.triangles)
        for (int i = 0; i < 3; ++i) {
          edges.insert({t[i], t[(i + 1) % 3]});
          fine_vertices.insert(t[i]);
        }
      for (const Triangle& t : coarse.triangles) coarse_vertices.insert(t.begin(), t.end());
      for (const Edge& e : boundary) boundary_vertices.insert(e.first);
      std::set<int> removed;
      for (const auto& [v, u] : level.collapses) {
        CHECK(boundary_vertices.count(v) == 0);                // only interior vertices go
        CHECK(edges.count({v, u}) + edges.count({u, v}) > 0);  // onto a ring neighbour
        removed.insert(v);
      }
      CHECK(removed.size() == level.collapses.size());
      for (const auto& vu : level.collapses) CHECK(removed.count(vu.second) == 0);
      std::size_t adjacent_removed = 0;  // independent set: no edge between two removed vertices
      for (const Edge& e : edges) adjacent_removed += removed.count(e.first) * removed.count(e.second);
      CHECK(adjacent_removed == 0);
      CHECK(coarse_vertices.size() + removed.size() == fine_vertices.size());
      for (int v : removed) CHECK(coarse_vertices.count(v) == 0);
      CHECK(coarse.triangles.size() == level.triangles.size() - 2 * removed.size());
    }
  }
}

TEST_CASE("multilevel MIPS flips no triangle on corpus disks, and unfolds the planar alligator", "[param]") {
  for (const std::string rel : {"disk/hand_lowres.obj", "disk/camel_b.obj", "disk/alligator.obj"}) {
    const auto path = scm::test::shared_corpus_file(rel);
    SKIP_WITHOUT_SHARED_CORPUS(path, rel);
    INFO(rel);
    const TriangleMesh disk = read_disk(*path);
    std::vector<Vec2> uv;
    scm::MipsMultilevelOptions o;
    o.finest.relative_tolerance = 1e-6;
    const scm::MipsResult r = scm::mips_optimize_multilevel(disk, uv, o);
    CHECK(r.levels > 1);
    CHECK(scm::count_flipped_triangles(disk, uv) == 0);
    CHECK(std::isfinite(r.mean_energy));
    if (rel == "disk/alligator.obj") CHECK(r.mean_energy < 2.0 + 1e-2);
  }
}

TEST_CASE("parametrize uses multilevel MIPS by default and keeps the single-level path", "[param]") {
  const TriangleMesh m = cylinder_patch(24);
  scm::ParametrizeOptions o;
  o.mips.relative_tolerance = 1e-6;
  CHECK(o.multilevel);
  const scm::Parametrization multi = scm::parametrize(m, o);
  o.multilevel = false;
  const scm::Parametrization single = scm::parametrize(m, o);
  CHECK(multi.levels > 1);
  CHECK(single.levels == 1);
  for (const scm::Parametrization* p : {&multi, &single}) {
    CHECK(p->flipped_triangles == 0);
    CHECK(p->mean_energy < 2.0 + 1e-3);
  }
}

TEST_CASE("a level check stops multilevel MIPS on a coarser level, and one that goes on changes nothing", "[param]") {
  const TriangleMesh m = jittered_grid(40, 3);
  scm::ParametrizeOptions plain;
  const scm::Parametrization whole = scm::parametrize(m, plain);
  REQUIRE(whole.levels >= 3);
  REQUIRE_FALSE(whole.stopped);

  std::vector<int> seen;
  const scm::MipsLevelCheck watch = [&](int level, const TriangleMesh& level_mesh, const std::vector<Vec2>& level_uv) {
    seen.push_back(level);
    CHECK(level_uv.size() == level_mesh.points.size());
    CHECK(scm::count_flipped_triangles(level_mesh, level_uv) == 0);
    return true;
  };
  const scm::Parametrization same = scm::parametrize(m, plain, watch);
  // Every level but the finest, coarsest first; the map is the plain one.
  REQUIRE(static_cast<int>(seen.size()) == whole.levels - 1);
  for (std::size_t i = 0; i < seen.size(); ++i) CHECK(seen[i] == whole.levels - 1 - static_cast<int>(i));
  CHECK_FALSE(same.stopped);
  CHECK(same.uv == whole.uv);
  CHECK(same.mean_energy == whole.mean_energy);

  int calls = 0;
  const scm::MipsLevelCheck stop_at_level_1 = [&](int level, const TriangleMesh&, const std::vector<Vec2>&) {
    ++calls;
    return level != 1;
  };
  const scm::Parametrization stopped = scm::parametrize(m, plain, stop_at_level_1);
  CHECK(stopped.stopped);
  CHECK(stopped.uv.empty());
  CHECK(std::isinf(stopped.mean_energy));
  CHECK(calls == whole.levels - 1);
}
