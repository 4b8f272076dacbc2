// End-to-end properties of the remesher, on the project's own
// disks and on every disk of the shared corpus.
#include "scm/remesh.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/metrics/quality.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <map>
#include <set>

using namespace scm;

namespace {

/// Checks what every remesh must satisfy and returns nothing: failures are
/// reported by Catch with the mesh name in INFO.
void check_subdivision_connectivity(const ScmHierarchy& h) {
  const std::size_t f0 = h.levels[0].triangles.size();
  const std::size_t base_vertices = h.levels[0].n_vertices;
  for (int l = 0; l <= h.finest_level(); ++l) {
    const ScmLevel& L = h.levels[l];
    CHECK(L.triangles.size() == f0 << (2 * l));
    std::map<std::pair<int, int>, int> uses;
    std::set<std::pair<int, int>> directed;
    for (const Triangle& t : L.triangles)
      for (int k = 0; k < 3; ++k) {
        ++uses[std::minmax(t[k], t[(k + 1) % 3])];
        CHECK(directed.insert({t[k], t[(k + 1) % 3]}).second);  // consistently oriented
      }
    std::vector<int> valence(L.n_vertices, 0);
    std::vector<char> boundary(L.n_vertices, 0);
    std::size_t boundary_edges = 0;
    bool manifold = true;
    for (const auto& [e, n] : uses) {
      ++valence[e.first];
      ++valence[e.second];
      if (n == 1) {
        boundary[e.first] = boundary[e.second] = 1;
        ++boundary_edges;
      }
      manifold = manifold && (n == 1 || n == 2);
    }
    CHECK(manifold);
    const long chi =
        static_cast<long>(L.n_vertices) - static_cast<long>(uses.size()) + static_cast<long>(L.triangles.size());
    CHECK(chi == 1);
    std::size_t bad_valence = 0, boundary_vertices = 0;
    for (std::size_t v = 0; v < L.n_vertices; ++v) {
      boundary_vertices += boundary[v];
      if (v >= base_vertices && !boundary[v] && valence[v] != 6) ++bad_valence;
    }
    CHECK(bad_valence == 0);
    CHECK(boundary_vertices == boundary_edges);
    // Exactly one boundary loop: following the boundary edges (a -> b with no
    // b -> a) from any of them visits all of them.
    std::map<int, int> next;
    for (const auto& [a, b] : directed)
      if (!directed.count({b, a})) next[a] = b;
    REQUIRE(!next.empty());
    std::size_t loop_length = 0;
    int v = next.begin()->first;
    do {
      v = next.at(v);
      ++loop_length;
    } while (v != next.begin()->first && loop_length <= next.size());
    CHECK(loop_length == boundary_edges);
  }
}

struct LevelDistance {
  double hausdorff, rms, on_surface;
};

std::vector<LevelDistance> level_distances(const TriangleMesh& input, const ScmHierarchy& h) {
  std::vector<LevelDistance> out;
  DistanceOptions o;
  o.samples = 20000;
  const double diag = bbox_diagonal(input);
  const DistanceReference reference(input, o);
  for (int l = 0; l <= h.finest_level(); ++l) {
    const TriangleMesh m = h.level_mesh(l);
    const SurfaceDistance d = reference.compare(m);
    out.push_back({d.hausdorff / diag, d.rms / diag, reference.max_vertex_distance(m) / diag});
  }
  return out;
}

void check_remesh(const std::string& name, const TriangleMesh& input, int levels) {
  INFO(name);
  RemeshOptions options;
  options.refine.levels = levels;
  const RemeshResult r = remesh(input, options);
  CHECK(r.param.flipped_triangles == 0);
  check_subdivision_connectivity(r.remesh.hierarchy);
  const auto d = level_distances(input, r.remesh.hierarchy);
  for (std::size_t l = 0; l < d.size(); ++l) {
    INFO("level " << l << ": Hausdorff " << d[l].hausdorff << ", RMS " << d[l].rms);
    CHECK(d[l].on_surface <= 1e-6);  // lifting puts every vertex on the input
  }
  // Distance to the input falls as the level rises: RMS at every step, the
  // Hausdorff distance from the base to the finest level.
  // (A planar input remeshed exactly stays at zero.)
  const double exact = 1e-12;
  for (std::size_t l = 1; l < d.size(); ++l) CHECK((d[l].rms < d[l - 1].rms || d[l].rms < exact));
  CHECK((d.back().hausdorff < d.front().hausdorff || d.back().hausdorff < exact));
  WARN(name << ": base " << r.base.triangles.size() << " triangles, MIPS energy " << r.param.mean_energy << ", level "
            << levels << " Hausdorff " << d.back().hausdorff << " RMS " << d.back().rms);
}

}  // namespace

TEST_CASE("Remeshing the project's disks gives subdivision connectivity on the surface", "[remesh]") {
  for (const char* name :
       {"heightfield_corners.obj", "cylinder_patch.obj", "cone_patch.obj", "hemisphere_cap.obj", "tiny_square.obj"}) {
    const TriangleMesh input = require_disk(read_raw_mesh(test::project_corpus_file(name)));
    check_remesh(name, input, 4);
  }
}

TEST_CASE("Remeshing every disk of the shared corpus", "[remesh][corpus]") {
  for (const std::string& name : test::shared_disk_meshes()) {
    const auto path = test::shared_corpus_file(name);
    SKIP_WITHOUT_SHARED_CORPUS(path, name);
    const TriangleMesh input = require_disk(read_raw_mesh(*path));
    check_remesh(name, input, 4);
  }
}

TEST_CASE("Uniform levels 4 and 5 of every shared disk have no slivers (5th-percentile smallest angle >= 15 degrees)",
          "[remesh][corpus]") {
  test::for_each_shared_disk([](const std::string& name, const TriangleMesh& input) {
    RemeshOptions o;
    o.refine.levels = 5;
    const RemeshResult r = remesh(input, o);
    for (int level : {4, 5}) {
      const TriangleQuality q = triangle_quality(r.remesh.hierarchy.level_mesh(level));
      INFO(name << " level " << level << ": " << r.base.triangles.size() << " base triangles, p05 smallest angle "
                << q.min_angle_p05_deg << " degrees");
      CHECK(q.min_angle_p05_deg >= 15.0);
    }
  });
}

TEST_CASE("Fig. 10: MIPS beats harmonic and harmonic beats uniform in triangle quality", "[remesh]") {
  // On disks whose boundary is far from a circle: there the fixed circle
  // boundary of the linear maps distorts most, and the free MIPS boundary
  // helps most (the paper: "further improved at the boundary by MIPS").
  for (const char* name : {"heightfield_corners.obj", "cone_patch.obj"}) {
    INFO(name);
    const TriangleMesh input = require_disk(read_raw_mesh(test::project_corpus_file(name)));
    double p05[3], cv[3];
    int i = 0;
    for (ParamMethod m : {ParamMethod::Uniform, ParamMethod::Harmonic, ParamMethod::Mips}) {
      RemeshOptions o;
      o.param.method = m;
      o.refine.levels = 4;
      const RemeshResult r = remesh(input, o);
      const TriangleQuality q = triangle_quality(r.remesh.hierarchy.level_mesh(4));
      p05[i] = q.min_angle_p05_deg;
      cv[i] = q.area_cv;
      ++i;
    }
    INFO("p05 min angle " << p05[0] << " " << p05[1] << " " << p05[2] << ", area cv " << cv[0] << " " << cv[1] << " "
                          << cv[2]);
    CHECK(p05[2] > p05[1]);
    CHECK(p05[1] > p05[0]);
    CHECK(cv[2] < cv[1]);
    CHECK(cv[1] < cv[0]);
  }
}
