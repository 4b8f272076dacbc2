// libFuzzer target for the whole remesher on small meshes: the bytes are a
// mesh (not a file), so the fuzzer reaches the parametrization, the base
// mesh, refinement and the charts with geometry no file format would
// produce by chance: needles, zero-area and coplanar-degenerate triangles,
// duplicate positions, far outliers, every connectivity that passes
// validation.
//
// Layout: byte 0 picks the refinement (uniform levels 0-2, or adaptive);
// byte 1 the number of points n (3 + byte % 30); then per point three
// signed bytes (coordinates on a small grid, scaled by byte 2 so that both
// tiny and huge coordinates occur), then triangles as three bytes each
// (indices mod n). What validation refuses ends there; what it accepts
// must remesh, or fail with scm::Error, into a hierarchy whose triangles
// index its points. Any other exception escapes and libFuzzer reports it.
//
// Built and run by scripts/fuzz.sh (clang, ASan, UBSan).
#include "scm/core/error.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"

#include <cmath>
#include <cstdint>

namespace {

inline void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  const int mode = data[0] % 4;
  const std::size_t n = 3 + data[1] % 30;
  const double scale = std::ldexp(1.0, static_cast<int>(data[2] % 64) - 32);  // 2^-32 .. 2^31
  std::size_t at = 3;
  if (size < at + 3 * n) return 0;
  scm::RawMesh raw;
  for (std::size_t i = 0; i < n; ++i, at += 3)
    raw.points.emplace_back(scale * static_cast<std::int8_t>(data[at]), scale * static_cast<std::int8_t>(data[at + 1]),
                            scale * static_cast<std::int8_t>(data[at + 2]));
  for (; at + 3 <= size && raw.faces.size() < 64; at += 3)
    raw.faces.push_back({data[at] % static_cast<int>(n), data[at + 1] % static_cast<int>(n),
                         data[at + 2] % static_cast<int>(n)});

  scm::TriangleMesh surface;
  try {
    surface = scm::require_manifold(raw);
  } catch (const scm::Error&) {
    return 0;
  }
  scm::RemeshOptions options;
  options.base.target_triangles = 8;
  options.refine.max_triangles = 1u << 14;  // each input at most a few ms
  // Smoothing's sweeps are most of the time under the fuzzer's comparison
  // tracing (a 64-triangle input through charts: 0.05 s optimised, 30 s
  // instrumented with the default 40 sweeps); a few reach the same code.
  options.refine.smoothing.max_iterations = 4;
  // Through charts, a base mesh of 16 triangles per chart on an 8-face
  // octahedron is 352 triangles in 7 charts, whose optimisation takes 6 s
  // instrumented (0.08 s optimised); 4 per chart reach the same code.
  options.atlas.base_triangles_per_chart = 4.0;
  if (mode < 3) {
    options.refine.levels = mode;
  } else {
    options.refine.max_error = 0.05 * scale * 128.0;
    options.refine.max_level = 4;
  }
  try {
    const scm::RemeshResult r = scm::remesh_surface(surface, options);
    const scm::ScmHierarchy& h = r.remesh.hierarchy;
    for (int l = 0; l <= h.finest_level(); ++l) {
      const scm::TriangleMesh m = h.level_mesh(l);
      require(m.points.size() <= h.positions.size());
      for (const scm::Triangle& t : m.triangles)
        for (int v : t) require(v >= 0 && static_cast<std::size_t>(v) < m.points.size());
      for (const scm::Vec3& p : m.points) require(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
    }
  } catch (const scm::Error&) {
  }
  return 0;
}
