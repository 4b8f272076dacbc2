// Normal lifting, and the writer's vertex placement it plugs into: moved
// vertices lie on the input, coded by their normal offset alone.
#include "scm/format/normal_lift.h"
#include "format/prediction.h"
#include "scm/core/error.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/boundary.h"
#include "scm/topology/validate.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace scm;

namespace {

struct Remeshed {
  TriangleMesh input;
  ScmHierarchy h;
};

Remeshed remesh_of(const char* name, int levels) {
  Remeshed r;
  r.input = require_disk(read_raw_mesh(test::project_corpus_file(name)));
  RemeshOptions o;
  o.refine.levels = levels;
  r.h = remesh(r.input, o).remesh.hierarchy;
  return r;
}

ScmHierarchy decode_all(const std::vector<std::uint8_t>& file) {
  ScmDecoder d;
  REQUIRE(d.feed(file.data(), file.size()) == ScmDecoder::Status::Complete);
  return d.take_hierarchy();
}

}  // namespace

TEST_CASE("A vertex placement sees the decoder's predictions and frames, and its targets are what the file holds",
          "[format][lift]") {
  const Remeshed r = remesh_of("hemisphere_cap.obj", 3);
  ScmEncodeOptions o;
  o.quantization_bits = 12;
  o.local_frame = true;
  // Every new vertex on its prediction's normal line, a whole number of
  // steps out: the decoder must land on exactly that point.
  struct Seen {
    std::vector<Vec3> predictions;
    std::vector<CoefficientFrame> frames;
    std::vector<double> offsets;
    std::size_t first = 0;
    double step = 0.0;
  };
  std::vector<Seen> seen;
  o.place_new_vertices = [&](const ScmNewVertices& level, std::vector<Vec3>& targets) {
    REQUIRE(targets.size() == level.count);
    REQUIRE(level.level == static_cast<int>(seen.size()) + 1);
    Seen s;
    s.first = level.hierarchy->levels[level.level].first_new_vertex;
    s.step = level.step;
    for (std::size_t i = 0; i < level.count; ++i) {
      const double k =
          std::nearbyint(OpenMesh::dot(targets[i] - level.predictions[i], level.frames[i][2]) / level.step);
      targets[i] = level.predictions[i] + (k * level.step) * level.frames[i][2];
      s.predictions.push_back(level.predictions[i]);
      s.frames.push_back(level.frames[i]);
      s.offsets.push_back(k);
    }
    seen.push_back(std::move(s));
  };
  const ScmHierarchy got = decode_all(encode_scm(r.h, o));
  REQUIRE(seen.size() == static_cast<std::size_t>(r.h.finest_level()));
  std::size_t off_line = 0, moved = 0;
  for (const Seen& s : seen)
    for (std::size_t i = 0; i < s.predictions.size(); ++i) {
      // What the decoder computes from residuals (0, 0, k), bit for bit.
      const double residual[3] = {0.0, 0.0, s.offsets[i]};
      off_line += got.positions[s.first + i] != from_frame(s.predictions[i], s.frames[i], residual, s.step);
      moved += got.positions[s.first + i] != r.h.positions[s.first + i];
    }
  CHECK(moved > 0);
  CHECK(off_line == 0);

  // A placement needs quantized local frames, and may not change the count.
  ScmEncodeOptions xyz = o;
  xyz.local_frame = false;
  CHECK_THROWS_AS(encode_scm(r.h, xyz), Error);
  ScmEncodeOptions lossless = o;
  lossless.quantization_bits = 0;
  CHECK_THROWS_AS(encode_scm(r.h, lossless), Error);
  ScmEncodeOptions shrink = o;
  shrink.place_new_vertices = [](const ScmNewVertices&, std::vector<Vec3>& targets) { targets.pop_back(); };
  CHECK_THROWS_AS(encode_scm(r.h, shrink), Error);
  ScmEncodeOptions nan = o;
  nan.place_new_vertices = [](const ScmNewVertices&, std::vector<Vec3>& targets) { targets[0][1] = std::nan(""); };
  CHECK_THROWS_AS(encode_scm(r.h, nan), Error);
}

TEST_CASE("Normal lifting puts vertices on the input, one residual each, and makes the file smaller", "[lift]") {
  for (const char* name : {"hemisphere_cap.obj", "heightfield_corners.obj"}) {
    INFO(name);
    const Remeshed r = remesh_of(name, 4);
    ScmEncodeOptions o;
    o.quantization_bits = 12;
    o.local_frame = true;
    o.tangent_shift = 2;
    const std::vector<std::uint8_t> plain = encode_scm(r.h, o);
    NormalLift lift(r.input);
    o.place_new_vertices = lift.placement();
    const std::vector<std::uint8_t> lifted = encode_scm(r.h, o);
    // The same decisions every time: scm-remesh encodes twice.
    CHECK(encode_scm(r.h, o) == lifted);
    const ScmHierarchy got = decode_all(lifted);
    ScmDecoder d;
    d.feed(lifted.data(), lifted.size());
    const double step = d.level_step().back();
    REQUIRE(lift.levels().size() == static_cast<std::size_t>(r.h.finest_level()));

    std::size_t on_line = 0, all = 0;
    for (const NormalLiftLevel& l : lift.levels()) {
      CHECK(l.on_normal_line + l.no_hit + l.too_far + l.boundary + l.kept + l.folded == l.new_vertices);
      on_line += l.on_normal_line, all += l.new_vertices;
    }
    CHECK(lift.levels()[0].kept == lift.levels()[0].new_vertices);  // first_level 2
    // Most vertices of these smooth surfaces go onto their normal lines.
    CHECK(static_cast<double>(on_line) >= 0.6 * static_cast<double>(all));

    const TriangleDistanceIndex surface(r.input);
    const std::vector<int> loop = boundary_loop(r.input);
    auto distance_to_boundary = [&](const Vec3& x) {
      double best = 1e300;
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const Vec3& a = r.input.points[loop[k]];
        const Vec3& b = r.input.points[loop[(k + 1) % loop.size()]];
        const Vec3 ab = b - a;
        const double t = std::clamp(OpenMesh::dot(x - a, ab) / OpenMesh::dot(ab, ab), 0.0, 1.0);
        best = std::min(best, (x - (a + t * ab)).norm());
      }
      return best;
    };
    std::size_t slid = 0;
    for (const NormalLiftLevel& l : lift.levels()) slid += l.boundary_slid;
    CHECK(slid > 0);
    const double tangential_bound = std::sqrt(2.0 * 16.0 + 1.0) / 2.0 * step;  // tangent shift 2
    std::size_t within_half_step = 0, lifted_interior = 0;
    for (int level = 1; level <= r.h.finest_level(); ++level) {
      const ScmLevel& L = r.h.levels[level];
      for (std::size_t v = L.first_new_vertex; v < L.n_vertices; ++v) {
        if (level == 1) {
          // Kept: the remesh's vertex, as quantized coding keeps it.
          CHECK((got.positions[v] - r.h.positions[v]).norm() <= tangential_bound * (1 + 1e-9));
          continue;
        }
        if (r.h.on_boundary[v]) {
          // Kept or slid along the input's boundary: on it, up to rounding.
          CHECK(distance_to_boundary(got.positions[v]) <= tangential_bound * (1 + 1e-9));
          continue;
        }
        ++lifted_interior;
        // On a normal line or at the surface point nearest the guide: on
        // the input up to the rounding of its residuals.
        const double off = surface.distance(got.positions[v]);
        CHECK(off <= tangential_bound * (1 + 1e-9));
        within_half_step += off <= 0.5 * step * (1 + 1e-9);
        CHECK(lift.moved()[v].triangle >= 0);
      }
    }
    CHECK(within_half_step >= on_line);
    CHECK(lifted_interior > 0);
    // No triangle turned over against the remesh.
    const TriangleMesh a = r.h.level_mesh(r.h.finest_level()), b = got.level_mesh(got.finest_level());
    std::size_t turned = 0;
    for (const Triangle& t : a.triangles) {
      const Vec3 na = OpenMesh::cross(a.points[t[1]] - a.points[t[0]], a.points[t[2]] - a.points[t[0]]);
      const Vec3 nb = OpenMesh::cross(b.points[t[1]] - b.points[t[0]], b.points[t[2]] - b.points[t[0]]);
      turned += OpenMesh::dot(na, nb) <= 0.0;
    }
    CHECK(turned == 0);
    CHECK(lifted.size() < plain.size());
  }
}

TEST_CASE("Normal lifting refuses a surface without triangles", "[lift]") {
  TriangleMesh empty;
  empty.points.push_back(Vec3(0, 0, 0));
  CHECK_THROWS_AS(NormalLift(empty), Error);
}

TEST_CASE("Normal lifting on every disk of the shared corpus: on the input, smaller, nothing turned over",
          "[lift][corpus]") {
  for (const std::string& name : test::shared_disk_meshes()) {
    const auto path = test::shared_corpus_file(name);
    SKIP_WITHOUT_SHARED_CORPUS(path, name);
    INFO(name << ", uniform level 4, 11 bits");
    const TriangleMesh input = require_disk(read_raw_mesh(*path));
    RemeshOptions ro;
    ro.refine.levels = 4;
    const ScmHierarchy h = remesh(input, ro).remesh.hierarchy;
    ScmEncodeOptions o;
    o.quantization_bits = 11;
    o.local_frame = true;
    const std::vector<std::uint8_t> plain = encode_scm(h, o);
    NormalLift lift(input);
    o.tangent_shift = 2;
    o.place_new_vertices = lift.placement();
    const std::vector<std::uint8_t> lifted = encode_scm(h, o);
    ScmDecoder d;
    REQUIRE(d.feed(lifted.data(), lifted.size()) == ScmDecoder::Status::Complete);
    const ScmHierarchy& got = d.hierarchy();
    const double step = d.level_step().back();

    std::size_t on_line = 0, all = 0;
    for (const NormalLiftLevel& l : lift.levels()) on_line += l.on_normal_line, all += l.new_vertices;
    // Every interior vertex of levels 2.. lies on the input, up to its
    // residuals' rounding (tangent shift 2).
    const TriangleDistanceIndex surface(input);
    double worst = 0.0;
    for (int level = 2; level <= h.finest_level(); ++level)
      for (std::size_t v = h.levels[level].first_new_vertex; v < h.levels[level].n_vertices; ++v)
        if (!h.on_boundary[v]) worst = std::max(worst, surface.distance(got.positions[v]));
    const TriangleMesh a = h.level_mesh(h.finest_level()), b = got.level_mesh(got.finest_level());
    std::size_t turned = 0, turned_not_sliver = 0;
    for (const Triangle& t : a.triangles) {
      const Vec3 na = OpenMesh::cross(a.points[t[1]] - a.points[t[0]], a.points[t[2]] - a.points[t[0]]);
      const Vec3 nb = OpenMesh::cross(b.points[t[1]] - b.points[t[0]], b.points[t[2]] - b.points[t[0]]);
      if (OpenMesh::dot(na, nb) > 0.0) continue;
      ++turned;
      // Turned over where the remesh has a sliver (smallest angle under 10
      // degrees), whose orientation any move of a corner may reverse, or not.
      double smallest = 180.0;
      for (int k = 0; k < 3; ++k) {
        const Vec3 u = a.points[t[(k + 1) % 3]] - a.points[t[k]], w = a.points[t[(k + 2) % 3]] - a.points[t[k]];
        const double c = OpenMesh::dot(u, w) / (u.norm() * w.norm());
        smallest = std::min(smallest, std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / M_PI);
      }
      turned_not_sliver += smallest >= 10.0;
    }
    WARN(name << ": " << on_line << " of " << all << " on their normal lines, " << lifted.size() << " bytes against "
              << plain.size() << ", worst off-surface " << worst / step << " steps, " << turned << " of "
              << a.triangles.size() << " triangles turned over (" << turned_not_sliver
              << " not slivers of the remesh)");
    CHECK(worst <= std::sqrt(33.0) / 2.0 * step * (1 + 1e-9));
    CHECK(static_cast<double>(on_line) >= 0.7 * static_cast<double>(all));
    CHECK(static_cast<double>(lifted.size()) <= 0.75 * static_cast<double>(plain.size()));
    // A few triangles turn over, most of them slivers of the remesh, near
    // the boundary notches of camel_b and the alligator (format-spec).
    CHECK(static_cast<double>(turned) <= 0.01 * static_cast<double>(a.triangles.size()));
    CHECK(static_cast<double>(turned_not_sliver) <= 0.005 * static_cast<double>(a.triangles.size()));
  }
}
