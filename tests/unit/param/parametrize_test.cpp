#include "scm/param/parametrize.h"
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/param/fixed_boundary.h"
#include "scm/param/mips.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace scm;

namespace {

TriangleMesh load_project_disk(const std::string& name) {
  return require_disk(read_raw_mesh(test::project_corpus_file(name)));
}

}  // namespace

TEST_CASE("Fixed-boundary embeddings put the boundary on the unit circle by arc length", "[param]") {
  const TriangleMesh disk = load_project_disk("heightfield_corners.obj");
  for (EmbeddingWeights w : {EmbeddingWeights::Uniform, EmbeddingWeights::MeanValue}) {
    const std::vector<Vec2> uv = fixed_boundary_embedding(disk, w);
    CHECK(count_flipped_triangles(disk, uv) == 0);  // convex combinations: Tutte / Floater
    const std::vector<int> loop = boundary_loop(disk);
    double L = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      L += (disk.points[loop[(i + 1) % loop.size()]] - disk.points[loop[i]]).norm();
    double s = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec2 p = uv[loop[i]];
      CHECK(p.norm() == Approx(1.0).epsilon(1e-12));
      const double angle = std::atan2(p[1], p[0]);
      const double expected = 2.0 * M_PI * s / L;
      CHECK(std::remainder(angle - expected, 2.0 * M_PI) == Approx(0.0).margin(1e-9));
      s += (disk.points[loop[(i + 1) % loop.size()]] - disk.points[loop[i]]).norm();
    }
  }
}

TEST_CASE("The energy of eq. (1) is 2 exactly for a similarity and larger otherwise", "[param]") {
  TriangleMesh grid = test::grid_mesh(4, 3, 2.0, 1.5);
  std::vector<Vec2> uv;
  for (const Vec3& p : grid.points) uv.push_back(Vec2(0.5 * p[0] - 0.3 * p[1], 0.3 * p[0] + 0.5 * p[1]));
  CHECK(mips_mean_energy(grid, uv) == Approx(2.0).epsilon(1e-12));
  for (Vec2& p : uv) p[0] *= 2.0;  // anisotropic stretch by 2: kappa_F = 2 + 1/2
  CHECK(mips_mean_energy(grid, uv) == Approx(2.5).epsilon(1e-12));
  std::swap(uv[6], uv[7]);
  CHECK(std::isinf(mips_mean_energy(grid, uv)));
  CHECK(count_flipped_triangles(grid, uv) > 0);
}

TEST_CASE("MIPS reaches an isometry on developable patches and never flips", "[param]") {
  for (const char* name : {"cylinder_patch.obj", "cone_patch.obj"}) {
    INFO(name);
    const TriangleMesh disk = load_project_disk(name);
    const Parametrization p = parametrize(disk);
    CHECK(p.flipped_triangles == 0);
    CHECK(p.mean_energy - 2.0 < 1e-3);
    CHECK(p.mean_energy >= 2.0 - 1e-12);
    CHECK(p.boundary_crossings == 0);
    // Multilevel: several levels, and the work counts every level's sweeps.
    CHECK(p.levels > 1);
    CHECK(p.full_sweep_equivalents > p.sweeps);
  }
}

TEST_CASE("All three parametrizations of a height field are valid embeddings", "[param]") {
  const TriangleMesh disk = load_project_disk("heightfield_corners.obj");
  double energy[3];
  int i = 0;
  for (ParamMethod m : {ParamMethod::Uniform, ParamMethod::Harmonic, ParamMethod::Mips}) {
    ParametrizeOptions o;
    o.method = m;
    const Parametrization p = parametrize(disk, o);
    CHECK(p.flipped_triangles == 0);
    energy[i++] = p.mean_energy;
  }
  // MIPS minimises exactly this energy, so it must beat both linear maps.
  CHECK(energy[2] < energy[1]);
  CHECK(energy[2] < energy[0]);
  CHECK(parse_param_method("harmonic") == ParamMethod::Harmonic);
  CHECK_THROWS_AS(parse_param_method("lscm"), Error);
}

TEST_CASE("MIPS refuses an invalid start", "[param]") {
  TriangleMesh grid = test::grid_mesh(3, 3);
  std::vector<Vec2> uv;
  for (const Vec3& p : grid.points) uv.push_back(Vec2(p[0], p[1]));
  std::swap(uv[5], uv[6]);
  CHECK_THROWS_AS(mips_optimize(grid, uv), Error);
}
