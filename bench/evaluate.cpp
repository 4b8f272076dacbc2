// The evaluation against the peers, side by side in one run, as CSV files
// that scripts/evaluate.sh turns into plots and docs/evaluation.md:
//
//   lod.csv      per disk: symmetric Hausdorff and RMS distance to the input
//                against triangle count, for our uniform levels, our
//                adaptive remeshes at several bounds, and meshoptimizer's
//                simplifier (meshopt_simplify, no border lock) at each of
//                our triangle counts below the input's;
//   rate.csv     per disk: bytes against PSNR = 20 log10(diagonal / RMS),
//                the .scm quantized to N bits read level by level (the
//                prefix up to each level) against Draco (draco_encoder -qp)
//                on the original mesh;
//   decode.csv   per disk: decoding every level of the .scm against Draco's
//                library (and CLI) decoding the finest level, median times;
//   scaling.csv  one disk scaled up by flat 1-to-4 splits from about 10k to
//                1M triangles: time and peak memory of every stage of
//                scm-remesh's default job, each size in a process of its own.
//
//   build/bench/evaluate --out DIR [--quick] [MESH ...]
//
// Without meshes, every disk of the shared corpus (in --quick, the two
// smallest); without the corpus, the disks of corpus/ (generated). Progress
// on stderr. Figures are deterministic (fixed seeds) except times and memory.
#include "bench_common.h"
#include "scm/core/error.h"
#include "scm/core/geometry.h"
#include "scm/fit/fit.h"
#include "scm/format/scm_encode.h"
#include "scm/format/scm_file.h"
#include "scm/io/gltf_read.h"
#include "scm/io/gltf_write.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"

#if defined(SCM_MESHOPT)
#include <meshoptimizer.h>
#endif

#include <sys/resource.h>
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using scm::bench::Clock;
using scm::bench::seconds_since;

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kB on Linux
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

struct Settings {
  bool quick = false;
  std::size_t samples = 100000;             // per surface and direction
  int uniform_levels = 8;                   // at most; fewer where that passes max_uniform_triangles
  std::size_t max_uniform_triangles = 600000;
  std::vector<double> bounds{0.01, 0.005, 0.002, 0.001};
  std::vector<int> scm_bits{10, 12, 14};
  std::vector<double> step_fractions{2.0, 4.0};  // level_steps_from_errors (0.25-1: larger files still)
  double step_growth = 2.0;
  std::vector<int> draco_bits{6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  int repeat = 7;
  int scale_steps = 4;                      // 16.7k .. 1.07M triangles from demosthenes
};

Settings quick_settings() {
  Settings s;
  s.quick = true;
  s.samples = 10000;
  s.uniform_levels = 3;
  s.bounds = {0.01, 0.005};
  s.scm_bits = {12};
  s.step_fractions = {2.0};
  s.draco_bits = {10, 14};
  s.repeat = 3;
  s.scale_steps = 2;
  return s;
}

// Symmetric distances: the Hausdorff distance with every vertex measured
// too (vertices hold extreme points more often than samples do); mean and
// RMS over area-uniform samples alone, or a remesh's many vertices, which
// lie on the input, would pull its RMS down against a codec's few.
scm::SurfaceDistance distance_to(const scm::TriangleMesh& input, const scm::TriangleMesh& other, const Settings& s) {
  scm::DistanceOptions o;
  o.samples = s.samples;
  scm::SurfaceDistance d = scm::surface_distance(input, other, o);
  o.include_vertices = false;
  const scm::SurfaceDistance area = scm::surface_distance(input, other, o);
  d.mean = area.mean;
  d.rms = area.rms;
  return d;
}

class Csv {
 public:
  Csv(const fs::path& path, const std::string& header) : out_(path) {
    if (!out_) throw scm::Error(scm::ErrorCode::Io, "cannot write " + path.string());
    out_ << header << "\n";
  }
  template <class... T>
  void row(const T&... fields) {
    std::ostringstream line;
    line.precision(9);
    int i = 0;
    ((line << (i++ ? "," : "") << fields), ...);
    out_ << line.str() << "\n";
    out_.flush();
  }

 private:
  std::ofstream out_;
};

// The input's triangles simplified by meshoptimizer to about `target`
// triangles, on the input's own vertices (meshopt_simplify only rewrites
// the index buffer); what a LOD pipeline built on it ships.
#if defined(SCM_MESHOPT)
scm::TriangleMesh meshopt_lod(const scm::TriangleMesh& input, std::size_t target) {
  std::vector<unsigned> indices;
  for (const scm::Triangle& t : input.triangles)
    for (int v : t) indices.push_back(static_cast<unsigned>(v));
  std::vector<float> xyz;
  for (const scm::Vec3& p : input.points)
    for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(p[c]));
  std::vector<unsigned> out(indices.size());
  // target_error 1 (the whole extent): the triangle count decides.
  const std::size_t n = meshopt_simplify(out.data(), indices.data(), indices.size(), xyz.data(), input.points.size(),
                                         3 * sizeof(float), 3 * target, 1.0f, 0, nullptr);
  scm::TriangleMesh m;
  m.points = input.points;
  for (std::size_t i = 0; i + 2 < n; i += 3)
    m.triangles.push_back({static_cast<int>(out[i]), static_cast<int>(out[i + 1]), static_cast<int>(out[i + 2])});
  return m;
}
#endif

// A level placed by least squares against the input (fit/fit.h), as
// scm-remesh --fit writes it; seconds are the fit's alone.
template <class Parameter>
void fitted_row(const std::string& name, const char* method, Parameter parameter, const scm::TriangleMesh& input,
                const scm::TriangleMesh& level, const Settings& s, Csv& lod) {
  const auto t0 = Clock::now();
  const scm::TriangleMesh m = scm::fit_to_surface(level, input);
  const double seconds = seconds_since(t0);
  const scm::SurfaceDistance d = distance_to(input, m, s);
  lod.row(name, method, parameter, m.triangles.size(), d.hausdorff / d.diagonal, d.rms / d.diagonal, seconds);
}

// gltfpack, meshoptimizer's command-line tool (its npm build in
// bench/gltfpack, which scripts/setup.sh installs), as a user calls it for
// a LOD: gltfpack -i IN.glb -o OUT.glb -si RATIO -noq (no quantization, so
// that the simplification alone is measured). The input as a GLB of its
// own; nullopt without Node.js or the package.
std::string gltfpack_cli() {
  const fs::path cli = fs::path(SCM_SOURCE_DIR) / "bench" / "gltfpack" / "node_modules" / "gltfpack" / "cli.js";
  return fs::exists(cli) && scm::bench::run_quiet("node --version") ? cli.string() : "";
}

// "1.3.0 (npm, -noq)" from the package's package.json, or why it is absent.
std::string gltfpack_version() {
  if (gltfpack_cli().empty()) return "not installed (scripts/setup.sh installs it with npm)";
  std::ifstream in(fs::path(SCM_SOURCE_DIR) / "bench" / "gltfpack" / "node_modules" / "gltfpack" / "package.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "\"version\": \"";
  const auto at = text.find(key);
  const auto end = at == std::string::npos ? at : text.find('"', at + key.size());
  return (end == std::string::npos ? std::string("?") : text.substr(at + key.size(), end - at - key.size())) +
         " (npm, -noq)";
}

std::optional<scm::TriangleMesh> gltfpack_lod(const scm::TriangleMesh& input, double ratio, const fs::path& work) {
  static const std::string cli = gltfpack_cli();
  if (cli.empty()) return std::nullopt;
  const fs::path in = work / "gltfpack_in.glb", out = work / "gltfpack_out.glb";
  scm::write_gltf(in.string(), {scm::LodMesh{input, {}, 0.0, ""}}, nullptr, {}, {});
  char r[32];
  std::snprintf(r, sizeof r, "%.6f", ratio);
  if (!scm::bench::run_quiet("node " + scm::bench::quoted(cli) + " -i " + scm::bench::quoted(in) + " -o " +
                             scm::bench::quoted(out) + " -si " + r + " -noq"))
    return std::nullopt;
  const scm::TriangleMesh m = scm::bench::triangles_of(scm::read_gltf(out.string()));
  fs::remove(in);
  fs::remove(out);
  return m;
}

void evaluate_lod(const std::string& name, const scm::TriangleMesh& input, const scm::RemeshResult& remesh,
                  double uniform_seconds, const Settings& s, const fs::path& work, Csv& lod) {
  const scm::ScmHierarchy& uniform = remesh.remesh.hierarchy;
  std::vector<std::size_t> counts;
  for (int l = 0; l <= uniform.finest_level(); ++l) {
    const scm::TriangleMesh m = uniform.level_mesh(l);
    const scm::SurfaceDistance d = distance_to(input, m, s);
    lod.row(name, "scm-uniform", l, m.triangles.size(), d.hausdorff / d.diagonal, d.rms / d.diagonal,
            l == uniform.finest_level() ? uniform_seconds : 0.0);
    if (l > 0) counts.push_back(m.triangles.size());
    if (l > 0 && m.triangles.size() < input.triangles.size()) fitted_row(name, "scm-uniform-fit", l, input, m, s, lod);
  }
  const double diag = scm::bbox_diagonal(input);
  for (double e : s.bounds) {
    // The same parametrization and base mesh as the uniform remesh.
    scm::RefineOptions o;
    o.adaptive = true;
    o.max_error = e * diag;
    const auto t0 = Clock::now();
    const scm::RefinedRemesh r = scm::refine(*remesh.domain, remesh.base, o);
    const double seconds = seconds_since(t0) + remesh.timings.parametrize + remesh.timings.base_mesh;
    const scm::TriangleMesh m = r.hierarchy.level_mesh(r.hierarchy.finest_level());
    const scm::SurfaceDistance d = distance_to(input, m, s);
    lod.row(name, "scm-adaptive", e, m.triangles.size(), d.hausdorff / d.diagonal, d.rms / d.diagonal, seconds);
    counts.push_back(m.triangles.size());
    if (m.triangles.size() < input.triangles.size()) fitted_row(name, "scm-adaptive-fit", e, input, m, s, lod);
    std::fprintf(stderr, "evaluate: %s adaptive %g: %zu triangles\n", name.c_str(), e, m.triangles.size());
  }
  // Levels of detail for engines: a triangle budget at 1/4, 1/8 and 1/16
  // of the input's, fitted (scm-remesh --triangles N --fit).
  for (int divisor : {4, 8, 16}) {
    // The same parametrization; the base mesh the budget asks for
    // (RemeshOptions::budget_base_divisor).
    scm::RemeshOptions ro;
    scm::RefineOptions& o = ro.refine;
    o.adaptive = true;
    o.target_triangles = input.triangles.size() / divisor;
    const auto t0 = Clock::now();
    const scm::BaseMesh base = scm::build_base_mesh(*remesh.domain, scm::base_options_for(ro));
    if (o.target_triangles < base.triangles.size()) continue;
    const scm::RefinedRemesh r = scm::refine(*remesh.domain, base, o);
    const scm::TriangleMesh level = r.hierarchy.level_mesh(r.hierarchy.finest_level());
    const double level_seconds = seconds_since(t0) + remesh.timings.parametrize;
    const scm::TriangleMesh m = scm::fit_to_surface(level, input);
    const double seconds = seconds_since(t0) + remesh.timings.parametrize;
    const scm::SurfaceDistance d = distance_to(input, m, s);
    lod.row(name, "scm-budget-fit", o.target_triangles, m.triangles.size(), d.hausdorff / d.diagonal,
            d.rms / d.diagonal, seconds);
    const scm::SurfaceDistance dl = distance_to(input, level, s);
    lod.row(name, "scm-budget", o.target_triangles, level.triangles.size(), dl.hausdorff / dl.diagonal,
            dl.rms / dl.diagonal, level_seconds);
    counts.push_back(m.triangles.size());
    std::fprintf(stderr, "evaluate: %s budget %zu: %zu triangles\n", name.c_str(), o.target_triangles,
                 m.triangles.size());
    // gltfpack at the same fraction of the input.
    const auto g0 = Clock::now();
    if (const auto g = gltfpack_lod(input, 1.0 / divisor, work)) {
      const double g_seconds = seconds_since(g0);
      const scm::SurfaceDistance dg = distance_to(input, *g, s);
      lod.row(name, "gltfpack", o.target_triangles, g->triangles.size(), dg.hausdorff / dg.diagonal,
              dg.rms / dg.diagonal, g_seconds);
    }
  }
#if defined(SCM_MESHOPT)
  for (std::size_t target : counts) {
    if (target >= input.triangles.size()) continue;
    const auto t0 = Clock::now();
    const scm::TriangleMesh m = meshopt_lod(input, target);
    const double seconds = seconds_since(t0);
    if (m.triangles.empty()) continue;
    const scm::SurfaceDistance d = distance_to(input, m, s);
    lod.row(name, "meshopt", target, m.triangles.size(), d.hausdorff / d.diagonal, d.rms / d.diagonal, seconds);
  }
#endif
}

double psnr(const scm::SurfaceDistance& d) { return 20.0 * std::log10(d.diagonal / d.rms); }

// The byte offset at which each level of an .scm file is complete.
std::vector<std::size_t> level_prefix_bytes(const scm::ScmDecoder& d) {
  std::vector<std::size_t> ends;
  for (const scm::ScmChunkInfo& c : d.chunks())
    if (c.level >= 0) ends.push_back(c.offset + c.file_bytes);
  return ends;
}

void evaluate_rate(const std::string& name, const scm::TriangleMesh& input, const scm::ScmHierarchy& uniform,
                   const Settings& s, const fs::path& work, Csv& rate) {
  // The file read level by level: the bytes up to each level, its PSNR.
  auto prefixes = [&](const scm::ScmEncodeOptions& o, const char* codec, double parameter) {
    const std::vector<std::uint8_t> bytes = scm::encode_scm(uniform, o);
    scm::ScmDecoder d;
    if (d.feed(bytes) != scm::ScmDecoder::Status::Complete) throw scm::Error(scm::ErrorCode::Io, d.error());
    const std::vector<std::size_t> ends = level_prefix_bytes(d);
    const scm::ScmHierarchy& got = d.hierarchy();
    for (int l = 0; l <= got.finest_level() && l < static_cast<int>(ends.size()); ++l) {
      const scm::TriangleMesh m = got.level_mesh(l);
      const scm::SurfaceDistance dist = distance_to(input, m, s);
      rate.row(name, codec, parameter, l, m.triangles.size(), ends[l], psnr(dist), dist.rms / dist.diagonal);
    }
  };
  for (int bits : s.scm_bits) {
    scm::ScmEncodeOptions o;
    o.quantization_bits = bits;
    prefixes(o, "scm", bits);
  }
  // A step per level from each level's own error (level_steps_from_errors),
  // the 24-bit grid as the floor.
  std::vector<double> level_rms;
  for (int l = 0; l <= uniform.finest_level(); ++l) level_rms.push_back(distance_to(input, uniform.level_mesh(l), s).rms);
  for (double fraction : s.step_fractions) {
    scm::ScmEncodeOptions o;
    o.quantization_bits = 24;
    const double floor = scm::quantization_step(scm::bounding_box(uniform.positions), o.quantization_bits);
    o.level_steps = scm::level_steps_from_errors(level_rms, floor, fraction, s.step_growth);
    prefixes(o, "scm-steps", fraction);
  }
  for (int bits : s.draco_bits) {
    const scm::bench::DracoRoundTrip r = scm::bench::draco_round_trip(input, bits, work, true);
    if (r.bytes == 0 || !r.decoded) continue;
    const scm::SurfaceDistance dist = distance_to(input, *r.decoded, s);
    rate.row(name, "draco", bits, -1, r.decoded->triangles.size(), r.bytes, psnr(dist), dist.rms / dist.diagonal);
  }
}

void evaluate_decode(const std::string& name, const scm::ScmHierarchy& uniform, const Settings& s,
                     const fs::path& work, Csv& decode) {
  constexpr int kBits = 12;
  scm::ScmEncodeOptions o;
  o.quantization_bits = kBits;
  const std::vector<std::uint8_t> bytes = scm::encode_scm(uniform, o);
  const scm::TriangleMesh finest = uniform.level_mesh(uniform.finest_level());
  const fs::path obj = work / "finest.obj", drc = work / "finest.drc", back = work / "finest_out.ply";
  scm::write_mesh(obj.string(), finest);
  if (!scm::bench::run_quiet("draco_encoder -i " + scm::bench::quoted(obj) + " -o " + scm::bench::quoted(drc) +
                             " -qp " + std::to_string(kBits)))
    return;
  const std::vector<std::uint8_t> drc_bytes = scm::bench::read_bytes(drc);
  std::vector<double> scm_times, lib_times, cli_times;
  std::size_t triangles = 0;
  for (int i = 0; i < s.repeat; ++i) {
    // Interleaved, so that load on the machine hits both alike.
    const scm::bench::ScmDecodeTime t = scm::bench::time_scm_decode(bytes, triangles);
    scm_times.push_back(t.feed + t.meshes);
#if defined(SCM_DRACO_LIB)
    std::size_t faces = 0;
    const double lib = scm::bench::time_draco_library(drc_bytes, faces);
    lib_times.push_back(faces > 0 ? lib : std::nan(""));
#endif
    auto t0 = Clock::now();
    const bool ok = scm::bench::run_quiet("draco_decoder -i " + scm::bench::quoted(drc) + " -o " +
                                          scm::bench::quoted(back));
    cli_times.push_back(ok ? seconds_since(t0) : std::nan(""));
  }
  decode.row(name, kBits, finest.triangles.size(), bytes.size(), drc_bytes.size(), median(scm_times),
             lib_times.empty() ? std::nan("") : median(lib_times), median(cli_times), triangles);
  for (const auto& f : {obj, drc, back}) fs::remove(f);
}

// Flat 1-to-4 splits: the same surface with four times the triangles.
scm::TriangleMesh split_flat(const scm::TriangleMesh& m) {
  scm::TriangleMesh out;
  out.points = m.points;
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    out.points.push_back((m.points[a] + m.points[b]) * 0.5);
    const int id = static_cast<int>(out.points.size()) - 1;
    midpoint.emplace(key, id);
    return id;
  };
  for (const scm::Triangle& t : m.triangles) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

// One size of the scaling study, in this process (run as a child so that
// its peak memory is its own): reads, remeshes as scm-remesh does by
// default (uniform, 4 levels), encodes and decodes, and prints one CSV row
// of seconds and peak resident megabytes after each stage.
int scale_one(const std::string& path) {
  auto t0 = Clock::now();
  const scm::TriangleMesh input = scm::require_disk(scm::read_raw_mesh(path));
  const double read_s = seconds_since(t0), read_mb = peak_rss_mb();
  double param_mb = 0.0, base_mb = 0.0;
  bool in_base = false;
  scm::RemeshOptions o;
  o.progress = [&](const std::string& stage, double fraction) {
    if (stage == "base mesh" && fraction == 0.0) param_mb = peak_rss_mb(), in_base = true;
    if (stage == "base mesh" && fraction == 1.0 && in_base) base_mb = peak_rss_mb();
  };
  const scm::RemeshResult r = scm::remesh(input, o);
  const double refine_mb = peak_rss_mb();
  t0 = Clock::now();
  const std::vector<std::uint8_t> bytes = scm::encode_scm(r.remesh.hierarchy, {});
  const double encode_s = seconds_since(t0), encode_mb = peak_rss_mb();
  t0 = Clock::now();
  scm::ScmDecoder d;
  if (d.feed(bytes) != scm::ScmDecoder::Status::Complete) throw scm::Error(scm::ErrorCode::Io, d.error());
  const double decode_s = seconds_since(t0), decode_mb = peak_rss_mb();
  std::printf("%zu,%.6f,%.6f,%.6f,%.6f,%.6f,%.7f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f\n", input.triangles.size(), read_s,
              r.timings.parametrize, r.timings.base_mesh, r.timings.refine, encode_s, decode_s, read_mb, param_mb,
              base_mb, refine_mb, encode_mb, decode_mb);
  return 0;
}

void evaluate_scaling(const std::string& self, const std::string& source, const Settings& s, const fs::path& work,
                      Csv& scaling) {
  scm::TriangleMesh m = scm::require_disk(scm::read_raw_mesh(source));
  for (int step = 0; step < s.scale_steps; ++step, m = split_flat(m)) {
    const fs::path file = work / ("scaled_" + std::to_string(step) + ".ply");
    scm::write_mesh(file.string(), m);
    const std::string command = scm::bench::quoted(self) + " --scale-one " + scm::bench::quoted(file);
    std::FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw scm::Error(scm::ErrorCode::Io, "cannot run " + command);
    char line[512] = {0};
    const bool got = std::fgets(line, sizeof line, pipe) != nullptr;
    const int status = pclose(pipe);
    fs::remove(file);
    if (!got || status != 0) throw scm::Error(scm::ErrorCode::Io, "the scaling run failed: " + command);
    std::string row(line);
    while (!row.empty() && (row.back() == '\n' || row.back() == '\r')) row.pop_back();
    scaling.row(fs::path(source).stem().string(), row);
    std::fprintf(stderr, "evaluate: scaling %zu triangles done\n", m.triangles.size());
  }
}

std::vector<std::string> default_meshes(bool quick) {
  std::vector<std::string> meshes = scm::bench::shared_disks();
  if (meshes.empty()) {
    // No shared corpus: the generated disks of corpus/.
    for (const char* name : {"hemisphere_cap.obj", "heightfield_corners.obj", "cone_patch.obj", "cylinder_patch.obj"})
      meshes.push_back((fs::path(SCM_SOURCE_DIR) / "corpus" / name).string());
    std::sort(meshes.begin(), meshes.end());
  }
  if (quick && meshes.size() > 2) {
    std::sort(meshes.begin(), meshes.end(),
              [](const std::string& a, const std::string& b) { return fs::file_size(a) < fs::file_size(b); });
    meshes.resize(2);
  }
  return meshes;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string out;
    bool quick = false;
    bool lod_only = false;   // only lod.csv (for work on the LODs)
    bool rate_only = false;  // only rate.csv (for work on the coding)
    std::vector<std::string> meshes;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--scale-one" && i + 1 < argc) return scale_one(argv[i + 1]);
      if (a == "--out" && i + 1 < argc) out = argv[++i];
      else if (a == "--quick") quick = true;
      else if (a == "--lod-only") lod_only = true;
      else if (a == "--rate-only") rate_only = true;
      else if (a == "-h" || a == "--help") {
        std::printf("usage: evaluate --out DIR [--quick] [--lod-only | --rate-only] [MESH ...]\n");
        return 0;
      } else meshes.push_back(a);
    }
    if (out.empty()) {
      std::fprintf(stderr, "evaluate: --out DIR is required\nusage: evaluate --out DIR [--quick] [MESH ...]\n");
      return 2;
    }
    Settings s = quick ? quick_settings() : Settings{};
    if (const char* f = std::getenv("SCM_EVAL_STEP_FRACTIONS")) {  // experiments: "2,4,8"
      s.step_fractions.clear();
      for (std::stringstream in(f); in.good();) {
        double v = 0.0;
        char comma = 0;
        if (in >> v) s.step_fractions.push_back(v);
        in >> comma;
      }
    }
    if (const char* g = std::getenv("SCM_EVAL_STEP_GROWTH")) s.step_growth = std::atof(g);
    if (meshes.empty()) meshes = default_meshes(quick);
    fs::create_directories(out);
    const fs::path work = fs::path(out) / "work";
    fs::create_directories(work);

    Csv lod(fs::path(out) / "lod.csv", "mesh,method,parameter,triangles,hausdorff,rms,seconds");
    Csv rate(fs::path(out) / "rate.csv", "mesh,codec,bits,level,triangles,bytes,psnr,rms");
    Csv decode(fs::path(out) / "decode.csv",
               "mesh,bits,triangles,scm_bytes,drc_bytes,scm_seconds,draco_library_seconds,draco_cli_seconds,"
               "scm_triangles_all_levels");
    Csv inputs(fs::path(out) / "inputs.csv", "mesh,triangles,vertices,diagonal");
    for (const std::string& path : meshes) {
      const std::string name = fs::path(path).stem().string();
      std::fprintf(stderr, "evaluate: %s\n", name.c_str());
      const scm::TriangleMesh input = scm::require_disk(scm::read_raw_mesh(path));
      inputs.row(name, input.triangles.size(), input.points.size(), scm::bbox_diagonal(input));
      // The parametrization and base mesh first: how deep the uniform
      // levels go depends on the base mesh's size.
      scm::RemeshOptions o;
      o.refine.levels = 0;
      auto t0 = Clock::now();
      scm::RemeshResult uniform = scm::remesh(input, o);
      int levels = 0;
      while (levels < s.uniform_levels &&
             (uniform.base.triangles.size() << (2 * (levels + 1))) <= s.max_uniform_triangles)
        ++levels;
      scm::RefineOptions refine;
      refine.levels = levels;
      const auto t1 = Clock::now();
      uniform.remesh = scm::refine(*uniform.domain, uniform.base, refine);
      uniform.timings.refine = seconds_since(t1);
      const double seconds = seconds_since(t0);
      if (!rate_only) evaluate_lod(name, input, uniform, seconds, s, work, lod);
      if (lod_only) continue;
      evaluate_rate(name, input, uniform.remesh.hierarchy, s, work, rate);
      if (rate_only) continue;
      evaluate_decode(name, uniform.remesh.hierarchy, s, work, decode);
    }

    if (lod_only || rate_only) return 0;
    Csv scaling(fs::path(out) / "scaling.csv",
                "source,triangles,read_s,parametrize_s,base_mesh_s,refine_s,encode_s,decode_s,read_mb,"
                "parametrize_mb,base_mesh_mb,refine_mb,encode_mb,decode_mb");
    std::string source;
    for (const std::string& m : meshes)
      if (fs::path(m).stem() == "demosthenes-low-res") source = m;
    if (source.empty()) source = meshes.front();
    evaluate_scaling(fs::canonical("/proc/self/exe").string(), source, s, work, scaling);

    utsname u{};
    uname(&u);
    std::string cpu = u.machine;
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);)
      if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
        cpu = line.substr(line.find(':') + 2);
        break;
      }
    std::ofstream about(fs::path(out) / "about.txt");
    about << "machine: " << cpu << ", " << std::thread::hardware_concurrency() << " cores, " << u.sysname << " "
          << u.release << "\n"
          << "meshoptimizer: "
#if defined(SCM_MESHOPT)
          << MESHOPTIMIZER_VERSION / 1000 << "." << MESHOPTIMIZER_VERSION % 1000 / 10
#else
          << "not built in"
#endif
          << "\ngltfpack: " << gltfpack_version()
          << "\nmode: " << (quick ? "quick" : "full") << "\nsamples: " << s.samples << "\n";
    fs::remove_all(work);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate: %s\n", e.what());
    return 1;
  }
}
