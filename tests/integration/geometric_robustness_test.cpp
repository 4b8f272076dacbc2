// Hard geometry: long thin domains, sharp wedges, tiny and huge
// coordinates. Each case remeshes with every vertex on the surface, or is
// refused with a message naming the problem; folds (triangles turned over
// in their parameter domain, or without area) are never left unsaid.
#include "scm/core/error.h"
#include "scm/io/mesh_io.h"
#include "scm/remesh_to_scm.h"
#include "support/robustness_record.h"
#include "support/test_meshes.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

using namespace scm;

namespace {

RawMesh as_raw(const TriangleMesh& m) {
  RawMesh raw;
  raw.points = m.points;
  for (const Triangle& t : m.triangles) raw.faces.push_back({t[0], t[1], t[2]});
  return raw;
}

/// A flat fan of `n` triangles around the origin spanning `degrees`, in
/// `rings` rings out to radius 1.
TriangleMesh wedge(double degrees, int n, int rings) {
  TriangleMesh m;
  m.points.push_back(Vec3(0, 0, 0));
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k <= n; ++k) {
      const double a = degrees * M_PI / 180.0 * k / n, radius = static_cast<double>(r) / rings;
      m.points.push_back(Vec3(radius * std::cos(a), radius * std::sin(a), 0));
    }
  auto at = [&](int r, int k) { return r == 0 ? 0 : 1 + (r - 1) * (n + 1) + k; };
  for (int k = 0; k < n; ++k) m.triangles.push_back({0, at(1, k), at(1, k + 1)});
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < n; ++k) {
      m.triangles.push_back({at(r, k), at(r + 1, k), at(r + 1, k + 1)});
      m.triangles.push_back({at(r, k), at(r + 1, k + 1), at(r, k + 1)});
    }
  return m;
}

std::size_t total_folds(const RemeshToScmResult& r) {
  std::size_t n = 0;
  for (const FoldCount& f : r.remesh.folds) n += f.total();
  return n;
}

bool has_fold_note(const RemeshToScmResult& r) {
  for (const std::string& note : r.notes)
    if (note.find("the remesh folds") != std::string::npos) return true;
  return false;
}

// A figure for a record, to two digits.
std::string figure(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2g", value);
  return text;
}

}  // namespace

TEST_CASE("long thin strips and sharp wedges: folds are counted, said, refused on request or avoided", "[remesh]") {
  struct Case {
    const char* name;
    TriangleMesh mesh;
  };
  TriangleMesh strip = test::grid_mesh(20, 20, 1.0, 0.001);
  const Case cases[] = {{"1000:1 strip", strip}, {"1-degree wedge", wedge(1.0, 2, 20)}};
  RemeshToScmOptions mips;
  mips.remesh.refine.levels = 4;
  std::vector<RemeshToScmResult> results;
  for (const Case& c : cases) {
    INFO(c.name);
    RemeshToScmOptions options = mips;
    const RemeshToScmResult& r = results.emplace_back(remesh_to_scm(as_raw(c.mesh), options));
    REQUIRE(r.remesh.folds.size() == 5);  // one count per level
    // Whatever it holds is said: the note appears exactly when there are folds.
    CHECK(has_fold_note(r) == (total_folds(r) > 0));
    // The caller may refuse them: the error names the level and the counts.
    options.remesh.refuse_folds = true;
    std::string refused;
    if (total_folds(r) > 0) {
      try {
        remesh_to_scm(as_raw(c.mesh), options);
        FAIL("folds not refused");
      } catch (const Error& e) {
        CHECK(e.code() == ErrorCode::NumericalFailure);
        CHECK(std::string(e.what()).find("turned over") != std::string::npos);
        refused = "; with refuse_folds, Error(" + std::string(to_string(e.code())) + "): '" +
                  scm::test::record_excerpt(e.what()) + "'";
      }
    }
    test::record_robustness("geometry", "a long thin domain or a sharp wedge", c.name,
                            "remeshed to level 4: " + std::to_string(total_folds(r)) + " folds, " +
                                (has_fold_note(r) ? "said in a note" : "no note") + refused);
  }
  // The strip folds with MIPS (its domain is as thin as the strip); a
  // harmonic map puts its boundary on a circle, and nothing folds.
  const RemeshToScmResult& folded = results[0];
  CHECK(total_folds(folded) > 0);
  CHECK(folded.remesh.folds[0].total() == 0);  // the base does not fold
  // A file cut short (here at the base, the first level within a target
  // error of the whole diagonal) counts and notes only the levels it keeps.
  RemeshToScmOptions cut = mips;
  cut.target_error_relative = 1.0;
  const RemeshToScmResult base_only = remesh_to_scm(as_raw(strip), cut);
  REQUIRE(base_only.remesh.remesh.hierarchy.finest_level() == 0);
  REQUIRE(base_only.remesh.folds.size() == 1);
  CHECK(base_only.remesh.folds[0].total() == folded.remesh.folds[0].total());
  CHECK(has_fold_note(base_only) == (total_folds(base_only) > 0));
  // Cut where a kept level folds (the strip's base does not, its finer
  // levels do): the note stays and names no level the file lacks.
  cut.target_error_relative = folded.level_error[3] / folded.report.bbox_diagonal * (1.0 + 1e-9);
  const RemeshToScmResult upto3 = remesh_to_scm(as_raw(strip), cut);
  const int last = upto3.remesh.remesh.hierarchy.finest_level();
  REQUIRE(last < 4);
  REQUIRE(upto3.remesh.folds.size() == static_cast<std::size_t>(last) + 1);
  REQUIRE(total_folds(upto3) > 0);
  CHECK(has_fold_note(upto3));
  for (const std::string& note : upto3.notes) CHECK(note.find("level 4") == std::string::npos);
  RemeshToScmOptions harmonic = mips;
  harmonic.remesh.param.method = ParamMethod::Harmonic;
  harmonic.remesh.refuse_folds = true;
  const RemeshToScmResult h = remesh_to_scm(as_raw(strip), harmonic);
  CHECK(total_folds(h) == 0);
  CHECK(!has_fold_note(h));
  test::record_robustness("geometry", "a long thin domain or a sharp wedge", "1000:1 strip, harmonic map",
                          "remeshed to level 4 with refuse_folds: " + std::to_string(total_folds(h)) + " folds, " +
                              (has_fold_note(h) ? "a note" : "no note"));
}

TEST_CASE("the same disk at 1e-8 and 1e8 scale remeshes alike", "[remesh]") {
  // Nothing in the pipeline may depend on absolute units. Scaled by a power
  // of two every value scales exactly, so the remesh must be the same bit
  // for bit; at 1e-8 and 1e8 rounding differs and breaks the grid's ties
  // otherwise, so the counts and the fit to the input are compared there.
  const TriangleMesh base = test::grid_mesh(6, 5, 2.0, 1.5);
  RemeshToScmOptions options;
  options.remesh.refine.levels = 2;
  options.remesh.refuse_folds = true;
  const RemeshToScmResult unit = remesh_to_scm(as_raw(base), options);
  const ScmHierarchy& a = unit.remesh.remesh.hierarchy;
  for (double scale : {std::ldexp(1.0, -27), std::ldexp(1.0, 27), 1e-8, 1e8}) {
    INFO("scale " << scale);
    TriangleMesh scaled = base;
    for (Vec3& p : scaled.points) p *= scale;
    const RemeshToScmResult r = remesh_to_scm(as_raw(scaled), options);
    const ScmHierarchy& b = r.remesh.remesh.hierarchy;
    REQUIRE(a.positions.size() == b.positions.size());
    REQUIRE(a.levels.back().triangles.size() == b.levels.back().triangles.size());
    int exponent = 0;
    const bool exact = std::frexp(scale, &exponent) == 0.5;
    std::string outcome = "remeshed: " + std::to_string(b.positions.size()) + " vertices, " +
                          std::to_string(b.levels.back().triangles.size()) + " triangles, as at scale 1";
    if (exact) {
      CHECK(a.levels.back().triangles == b.levels.back().triangles);
      double worst = 0.0;
      for (std::size_t v = 0; v < a.positions.size(); ++v)
        worst = std::max(worst, (b.positions[v] / scale - a.positions[v]).norm());
      CHECK(worst == 0.0);
      outcome += ", the same bit for bit once scaled back";
    }
    // Every vertex on the (planar) input, within round-off of its scale.
    double off_plane = 0.0;
    for (const Vec3& p : b.positions) {
      CHECK(std::abs(p[2]) <= 1e-12 * scale);
      off_plane = std::max(off_plane, std::abs(p[2]) / scale);
    }
    test::record_robustness(
        "geometry", "tiny and huge coordinates",
        exact ? "the disk scaled by 2^" + std::to_string(exponent - 1) : "the disk scaled by " + figure(scale),
        outcome + "; the farthest vertex off the plane by " + figure(off_plane) + " x the scale");
  }
}
