#include "scm/param/conformal.h"
#include "scm/io/mesh_io.h"
#include "scm/param/mips.h"
#include "scm/param/mips_multilevel.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace scm;

namespace {

TriangleMesh load_project_disk(const std::string& name) {
  return require_disk(read_raw_mesh(test::project_corpus_file(name)));
}

/// Largest relative difference between a parameter edge and its 3D edge.
double worst_edge_stretch(const TriangleMesh& disk, const std::vector<Vec2>& uv) {
  double worst = 0.0;
  for (const Triangle& t : disk.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const double l3 = (disk.points[b] - disk.points[a]).norm(), l2 = (uv[b] - uv[a]).norm();
      worst = std::max(worst, std::abs(l2 - l3) / l3);
    }
  return worst;
}

}  // namespace

TEST_CASE("The least-squares conformal map of a planar disk is an isometry, in 3D units", "[param]") {
  // A grid tilted out of every coordinate plane: the map must undo the tilt.
  TriangleMesh grid = test::grid_mesh(7, 5, 3.0, 2.0);
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (Vec3& p : grid.points) p = Vec3(c * p[0] - s * p[2], p[1], s * p[0] + c * p[2]) + Vec3(0.5, -2.0, 1.0);
  const std::vector<Vec2> uv = least_squares_conformal_map(grid);
  REQUIRE(uv.size() == grid.points.size());
  CHECK(count_flipped_triangles(grid, uv) == 0);
  CHECK(worst_edge_stretch(grid, uv) < 1e-9);
  CHECK(mips_mean_energy(grid, uv) == Approx(2.0).epsilon(1e-9));
}

TEST_CASE("The least-squares conformal map of developable patches is nearly conformal and embeds", "[param]") {
  for (const char* name : {"cylinder_patch.obj", "cone_patch.obj"}) {
    INFO(name);
    const TriangleMesh disk = load_project_disk(name);
    const std::vector<Vec2> uv = least_squares_conformal_map(disk);
    REQUIRE(uv.size() == disk.points.size());
    CHECK(count_flipped_triangles(disk, uv) == 0);
    CHECK(count_boundary_crossings(disk, uv) == 0);
    // Conformal, not isometric: eq. (1) measures the angle distortion alone
    // (2 = none); the scale drifts across the patch where its chords are not
    // exactly developable.
    CHECK(mips_mean_energy(disk, uv) < 2.01);
  }
}

TEST_CASE("Multilevel MIPS from the conformal start reaches the energy of the mean-value start", "[param]") {
  for (const char* name : {"heightfield_corners.obj", "hemisphere_cap.obj", "cone_patch.obj"}) {
    INFO(name);
    const TriangleMesh disk = load_project_disk(name);
    MipsMultilevelOptions from_circle, from_conformal;
    from_conformal.conformal_start = true;
    std::vector<Vec2> a, b;
    const MipsResult ra = mips_optimize_multilevel(disk, a, from_circle);
    const MipsResult rb = mips_optimize_multilevel(disk, b, from_conformal);
    CHECK(count_flipped_triangles(disk, b) == 0);
    CHECK(rb.converged);
    // The same minimum up to the stopping tolerance (relative 1e-6 per sweep)...
    CHECK(rb.mean_energy == Approx(ra.mean_energy).epsilon(1e-3));
    // ...and the conformal start was taken: its boundary needs no carrying.
    REQUIRE(ra.levels > 1);
    CHECK(rb.level_sweeps.back() < ra.level_sweeps.back());
  }
}
