// The .scm file against Draco, per disk of the shared corpus and
// per quantization bit count N, on the same remesh:
//
//   1. size: the .scm with quantization_bits = N, in each quantized
//      position coding (x, y, z: coding 1; the local frame of the parent
//      edge: coding 2) and predictor (edge midpoint or butterfly; the
//      default of scm-remesh is butterfly-frame), bytes per level (the
//      level's chunk; the base level also carries the magic and HEAD) and
//      the cumulative prefix, against draco_encoder -qp N (default settings
//      otherwise) on the finest level exported as an OBJ; every level's
//      stored coefficients (entropy per component), which bound what any
//      coder of them could write, beside what Draco spends on connectivity
//      (draco_encoder -qp 1), which is all the .scm saves by construction;
//      the geometric error of both
//      decoded finest levels (surface distance to the unquantized remesh),
//      which --tangent-shifts T1,T2 (frame codings, format-spec "The tangent
//      shift") trades for bytes;
//   2. speed: decoding every level of the .scm in memory (ScmDecoder fed the
//      whole file, then every level's mesh: level_view, or level_mesh where
//      a level has no view; owning level_mesh copies timed beside) against
//      decoding the .drc in this process with the Draco library (when the
//      build found it), the two interleaved, median of --repeat runs each;
//      and the draco_decoder CLI (process start and writing a PLY included)
//      in a loop of its own.
//
//   build/bench/scm_vs_draco [--bits 11,14] [--coding midpoint-xyz,butterfly-frame,...] [--tangent-shifts 0,1]
//                            [--levels 5] [--max-error E] [--repeat 5] [--normal-lift] [MESH ...]
//
// --normal-lift writes every frame coding with normal lifting
// (format/normal_lift.h; give --tangent-shifts 2 for what scm-remesh does),
// and gives Draco, per bit count, the finest level that lifted file
// decodes to (the first frame coding's): the mesh it ships. Its geometry
// table then measures against that mesh; bench/normal_lift_report compares
// both remeshes with the input.
//
// Without meshes, every disk of the shared corpus. --max-error E remeshes
// adaptively to E times the bounding-box diagonal instead of uniformly to
// --levels. The tables go to stdout as Markdown, progress to stderr; every
// file goes to one temporary directory, removed at the end.
#include "bench_common.h"
#include "scm/core/error.h"
#include "scm/format/normal_lift.h"
#include "scm/format/scm_file.h"
#include "scm/io/mesh_io.h"
#include "scm/metrics/distance.h"
#include "scm/remesh.h"
#include "scm/topology/validate.h"


#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using scm::bench::quoted;
using scm::bench::read_bytes;
using scm::bench::run_quiet;
using scm::bench::triangles_of;

namespace fs = std::filesystem;
using scm::bench::Clock;
using scm::bench::seconds_since;
using scm::bench::ScmDecodeTime;
using scm::bench::time_scm_decode;
#if defined(SCM_DRACO_LIB)
using scm::bench::time_draco_library;
#endif

/// The targets the format aims for.
constexpr double kSizeTarget = 0.5;   // scm finest prefix / draco bytes, at most
constexpr double kSpeedTarget = 3.0;  // draco ns per triangle / scm ns per triangle, at least

/// A quantized position coding of the .scm format: predictor and frame.
struct Coding {
  const char* name;
  bool local_frame;
  scm::ScmPredictor predictor;
};
constexpr Coding kCodings[] = {{"midpoint-xyz", false, scm::ScmPredictor::Midpoint},
                               {"midpoint-frame", true, scm::ScmPredictor::Midpoint},
                               {"butterfly-xyz", false, scm::ScmPredictor::Butterfly},
                               {"butterfly-frame", true, scm::ScmPredictor::Butterfly}};

struct Args {
  std::vector<int> bits{11, 14};
  std::vector<Coding> codings{std::begin(kCodings), std::end(kCodings)};
  std::vector<int> tangent_shifts{0};  ///< for the frame codings (xyz ones take 0 only)
  int levels = 5;
  double max_error = 0.0;  ///< relative to the diagonal; 0: uniform
  int repeat = 5;
  bool normal_lift = false;
  std::vector<std::string> meshes;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "scm_vs_draco: %s\nusage: scm_vs_draco [--bits N1,N2,...] [--coding midpoint-xyz,butterfly-frame,...] "
               "[--tangent-shifts T1,T2,...] [--levels L] [--max-error E] [--repeat K] [--normal-lift] [MESH ...]\n",
               why.c_str());
  std::exit(2);
}

/// A comma-separated list of integers in [lo, hi]; `what` names them in errors.
std::vector<int> parse_int_list(const std::string& list, long lo, long hi, const std::string& what) {
  std::vector<int> values;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long n = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || n < lo || n > hi)
      usage("bad " + what + " '" + item + "' (" + std::to_string(lo) + "-" + std::to_string(hi) + ")");
    values.push_back(static_cast<int>(n));
  }
  if (values.empty()) usage("the list of " + what + "s needs at least one value");
  return values;
}

std::vector<Coding> parse_codings(const std::string& list) {
  std::vector<Coding> codings;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto it =
        std::find_if(std::begin(kCodings), std::end(kCodings), [&](const Coding& c) { return item == c.name; });
    if (it == std::end(kCodings))
      usage("bad coding '" + item + "' (midpoint-xyz, midpoint-frame, butterfly-xyz or butterfly-frame)");
    codings.push_back(*it);
  }
  if (codings.empty()) usage("--coding needs at least one value");
  return codings;
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(s + " needs a value");
      return argv[++i];
    };
    // 30 bits is the most both sides take (ScmEncodeOptions and draco's -qp).
    if (s == "--bits") a.bits = parse_int_list(value(), 1, 30, "bit count");
    else if (s == "--tangent-shifts")
      a.tangent_shifts = parse_int_list(value(), 0, scm::ScmHeader::kMaxTangentShift, "tangent shift");
    else if (s == "--coding") a.codings = parse_codings(value());
    else if (s == "--levels") a.levels = std::atoi(value().c_str());
    else if (s == "--max-error") a.max_error = std::atof(value().c_str());
    else if (s == "--normal-lift") a.normal_lift = true;
    else if (s == "--repeat") a.repeat = std::max(1, std::atoi(value().c_str()));
    else if (s == "--help" || s == "-h") usage("compares .scm with Draco in size and decoding speed");
    else if (!s.empty() && s[0] == '-') usage("unknown option " + s);
    else a.meshes.push_back(s);
  }
  if (a.levels < 1) usage("--levels must be at least 1");
  if (!(a.max_error >= 0.0) || !std::isfinite(a.max_error)) usage("--max-error must be a finite number >= 0");
  if (a.meshes.empty()) a.meshes = scm::bench::shared_disks();
  if (a.normal_lift) {
    // Normal lifting places vertices along the local frame's normal.
    a.codings.erase(std::remove_if(a.codings.begin(), a.codings.end(), [](const Coding& c) { return !c.local_frame; }),
                    a.codings.end());
    if (a.codings.empty()) usage("--normal-lift needs a frame coding (butterfly-frame or midpoint-frame)");
    if (a.max_error > 0.0) usage("--normal-lift is for uniform remeshes (scm-remesh refuses it with --max-error)");
  }
  return a;
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }


double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// What the .scm file of one hierarchy and bit count holds, per level.
struct ScmSize {
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> level_bytes;   ///< per level: its chunk (level 0: + magic + HEAD)
  std::vector<std::size_t> prefix_bytes;  ///< per level: the file up to the end of its chunk
  std::vector<std::size_t> level_triangles;
  double max_error_steps = 0.0;  ///< largest decoded coordinate error, in grid steps (<= 0.5)
  /// The decoded finest level against the unquantized one as surfaces
  /// (both directions, samples + vertices), in grid steps.
  double surface_rms_steps = 0.0, surface_max_steps = 0.0;
  /// The finest level's grid residuals (what its chunk codes): mean |r| and
  /// their order-0 entropy as bytes (one model per component), the least an
  /// entropy coder that looks at one residual at a time would need for them.
  double finest_mean_abs_residual = 0.0;
  double finest_entropy_bytes = 0.0;
  /// Per level 1..L, per stored component (frame codings: along the parent
  /// edge, across it, along the normal), the entropy in bytes of its
  /// coefficients given their parents' size (coefficient_stats).
  std::vector<std::array<double, 3>> level_entropy_bytes;
  /// Level 0 as stored (magic, HEAD, BASE) plus every level's coefficient
  /// entropy: the finest prefix an ideal coder of these coefficients would
  /// write (no mask, header, CRC or code tables); and the same with the
  /// normal component alone, what a normal mesh (tangential coefficients
  /// all zero) of these levels would need at best.
  double prefix_bound_bytes() const {
    double b = level_bytes.empty() ? 0.0 : static_cast<double>(level_bytes[0]);
    for (const auto& e : level_entropy_bytes) b += e[0] + e[1] + e[2];
    return b;
  }
  double normal_only_bound_bytes() const {
    double b = level_bytes.empty() ? 0.0 : static_cast<double>(level_bytes[0]);
    for (const auto& e : level_entropy_bytes) b += e[2];
    return b;
  }
};

/// One level's coefficients as the file stores them, whatever the predictor
/// and frame: its LEVL chunk inflated, the 32-bit values rebuilt from their
/// byte planes (format-spec/README.md, LEVL), unzigzagged; component-major
/// (c n_new + i). Empty if the chunk is not a quantized LEVL of that size.
std::vector<std::int32_t> level_coefficients(const std::vector<std::uint8_t>& file, const scm::ScmChunkInfo& chunk,
                                             std::size_t n_parents, std::size_t n_new) {
  constexpr std::size_t kChunkHeader = 16;
  const std::uint8_t* stored = file.data() + chunk.offset + kChunkHeader;
  const std::size_t stored_size = chunk.file_bytes - kChunkHeader - 4;
  std::vector<std::uint8_t> raw(chunk.raw_bytes);
  if (file[chunk.offset + 4] == 1) {
    uLongf n = static_cast<uLongf>(raw.size());
    if (uncompress(raw.data(), &n, stored, static_cast<uLong>(stored_size)) != Z_OK) return {};
  } else {
    std::copy(stored, stored + stored_size, raw.begin());
  }
  if (raw.size() < 21 || n_new == 0) return {};
  const int k = raw[20];                                           // bytes per coefficient
  const std::size_t planes = 4 + 8 + 8 + 1 + (n_parents + 7) / 8;  // level, error, step, k, mask
  if (raw.size() != planes + 3 * k * n_new) return {};
  std::vector<std::int32_t> r(3 * n_new);
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < n_new; ++i) {
      std::uint32_t u = 0;
      for (int byte = 0; byte < k; ++byte)
        u |= static_cast<std::uint32_t>(raw[planes + (3 * byte + c) * n_new + i]) << (8 * byte);
      r[c * n_new + i] = static_cast<std::int32_t>(u >> 1) ^ -static_cast<std::int32_t>(u & 1);
    }
  return r;
}

/// The empirical entropy in bytes of values[i] given context[i]: what an
/// entropy coder with one adaptive model per context would need at best
/// (less than any real one, which also pays for learning its models).
double conditional_entropy_bytes(const std::int32_t* values, const std::vector<int>& context, std::size_t n) {
  std::map<std::pair<int, std::int32_t>, std::size_t> joint;
  std::map<int, std::size_t> marginal;
  for (std::size_t i = 0; i < n; ++i) ++joint[{context[i], values[i]}], ++marginal[context[i]];
  double bits = 0.0;
  for (const auto& [key, count] : joint)
    bits -= static_cast<double>(count) * std::log2(static_cast<double>(count) / marginal[key.first]);
  return bits / 8.0;
}

/// A coarse size class of a mean coefficient magnitude (in steps).
int magnitude_class(double m) { return m == 0.0 ? 0 : m <= 1.0 ? 1 : m <= 2.0 ? 2 : m <= 4.0 ? 3 : m <= 8.0 ? 4 : 5; }

/// Per level of the file, the entropy of its stored coefficients, each
/// component apart, given the size class of the coefficients of the parent
/// edge's endpoints where the previous level made them (in wavelet terms,
/// the parents: on smooth parts both are small, on detail both large), which
/// is never more than their order-0 entropy. Also the finest level's mean
/// |coefficient| and order-0 entropy (table_residuals).
void coefficient_stats(const std::vector<std::uint8_t>& file, const scm::ScmDecoder& d, ScmSize& s) {
  const scm::ScmHierarchy& h = d.hierarchy();
  std::vector<double> magnitude(h.positions.size(), 0.0);  // mean |coefficient| of a vertex, where it has one
  std::vector<int> made_on(h.positions.size(), 0);         // the level that made a vertex
  std::size_t chunk = 0;
  for (int l = 1; l <= h.finest_level(); ++l) {
    while (chunk < d.chunks().size() && d.chunks()[chunk].level != l) ++chunk;
    if (chunk == d.chunks().size()) return;
    const scm::ScmLevel& L = h.levels[l];
    const std::size_t n = L.n_vertices - L.first_new_vertex;
    const std::vector<std::int32_t> r =
        level_coefficients(file, d.chunks()[chunk], h.levels[l - 1].triangles.size(), n);
    if (r.empty()) return;
    std::vector<int> parents(n), none(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      int count = 0;
      for (const int e : L.parent_edge[i])
        if (l > 1 && made_on[e] == l - 1) sum += magnitude[e], ++count;
      parents[i] = count == 0 ? 6 : magnitude_class(sum / count);
    }
    std::array<double, 3> bytes{};
    double order0 = 0.0, sum_abs = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double h0 = conditional_entropy_bytes(&r[c * n], none, n);
      order0 += h0;
      bytes[c] = conditional_entropy_bytes(&r[c * n], parents, n);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t v = L.first_new_vertex + i;
      const double m = (std::abs(double(r[i])) + std::abs(double(r[n + i])) + std::abs(double(r[2 * n + i]))) / 3.0;
      magnitude[v] = m, made_on[v] = l;
      sum_abs += 3.0 * m;
    }
    s.level_entropy_bytes.push_back(bytes);
    s.finest_mean_abs_residual = sum_abs / (3.0 * static_cast<double>(n));
    s.finest_entropy_bytes = order0;  // the last level's, when the loop ends
  }
}

/// A decoded mesh against the unquantized one, as surfaces: what a
/// quantization moved off the surface, as opposed to along it.
scm::SurfaceDistance surface_error(const scm::TriangleMesh& reference, const scm::TriangleMesh& decoded) {
  scm::DistanceOptions o;
  o.samples = 20000;
  return scm::surface_distance(reference, decoded, o);
}

/// Encodes `h` with N bits and reads the chunk list back: the chunk that
/// completes a level ends that level's prefix; what lies between the
/// previous prefix and it (magic and HEAD, for the base) is the level's.
ScmSize measure_scm(const scm::ScmHierarchy& h, const scm::TriangleMesh& finest_mesh, int bits, const Coding& coding,
                    int tangent_shift, const scm::ScmVertexPlacement& place = {}) {
  ScmSize s;
  scm::ScmEncodeOptions o;
  o.quantization_bits = bits;
  o.local_frame = coding.local_frame;
  o.predictor = coding.predictor;
  o.tangent_shift = tangent_shift;
  o.place_new_vertices = place;
  s.bytes = scm::encode_scm(h, o);
  scm::ScmDecoder d;
  if (d.feed(s.bytes) != scm::ScmDecoder::Status::Complete) throw scm::Error(scm::ErrorCode::Io, d.error());
  std::size_t previous_end = 0;
  for (const scm::ScmChunkInfo& c : d.chunks()) {
    if (c.level < 0) continue;
    const std::size_t end = c.offset + c.file_bytes;
    s.level_bytes.push_back(end - previous_end);
    s.prefix_bytes.push_back(end);
    previous_end = end;
  }
  const scm::ScmHierarchy& got = d.hierarchy();
  for (int l = 0; l <= got.finest_level(); ++l) s.level_triangles.push_back(got.level_mesh(l).triangles.size());
  // The quantization both sides are given is the same only if the step is
  // what -qp means; the error in steps shows the grid was honoured.
  const double step = d.level_step().back();
  for (std::size_t v = 0; v < h.positions.size() && !place; ++v)
    for (int c = 0; c < 3; ++c)
      s.max_error_steps = std::max(s.max_error_steps, std::abs(got.positions[v][c] - h.positions[v][c]) / step);
  if (place) s.max_error_steps = std::nan("");  // moved on purpose: no bound against h
  const int finest = got.finest_level();
  const scm::SurfaceDistance sd = surface_error(finest_mesh, got.level_mesh(finest));
  s.surface_rms_steps = sd.rms / step;
  s.surface_max_steps = sd.hausdorff / step;
  coefficient_stats(s.bytes, d, s);
  return s;
}

/// draco_decoder as a user runs it: wall time of the process, which starts
/// up, decodes and writes a PLY. Negative if it failed.
double time_draco_cli(const fs::path& drc, const fs::path& out) {
  const auto t0 = Clock::now();
  const bool ok = run_quiet("draco_decoder -i " + quoted(drc) + " -o " + quoted(out));
  return ok ? seconds_since(t0) : -1.0;
}

/// Everything one (mesh, bit count) row of the tables needs.
struct Row {
  std::string mesh;
  int bits = 0;
  Coding coding{};
  int tangent_shift = 0;
  bool normal_lift = false;
  std::size_t f_in = 0;
  ScmSize scm;
  std::size_t draco_bytes = 0;  ///< 0: draco_encoder failed
  /// draco_encoder -qp 1 on the same mesh: positions on a grid of one step
  /// per axis cost next to nothing, so this is at most what Draco spends on
  /// connectivity and its header (0: not measured).
  std::size_t draco_connectivity_bytes = 0;
  std::size_t finest_triangles = 0, all_triangles = 0;
  double scm_s = 0.0, draco_lib_s = -1.0, draco_cli_s = -1.0;  ///< medians; < 0: not measured
  double scm_feed_s = 0.0, scm_meshes_s = 0.0;                 ///< medians of the two parts of scm_s
  double scm_copies_s = 0.0;                                   ///< median of feed + level_mesh copies of every level
  std::size_t draco_faces = 0;
  std::size_t new_vertices_finest = 0;
  double draco_surface_rms_steps = -1.0, draco_surface_max_steps = -1.0;  ///< < 0: not measured
  /// The coding as the tables name it: "-tN" for a tangent shift N.
  std::string coding_name() const {
    return std::string(coding.name) + (tangent_shift > 0 ? "-t" + std::to_string(tangent_shift) : "") +
           (normal_lift ? "-lift" : "");
  }
};

/// The finest level as a mesh file, encoded by draco_encoder with default
/// settings but -qp N. Returns the .drc's bytes (empty on failure).
std::vector<std::uint8_t> draco_encode(const fs::path& obj, const fs::path& drc, int bits) {
  if (!run_quiet("draco_encoder -i " + quoted(obj) + " -o " + quoted(drc) + " -qp " + std::to_string(bits))) return {};
  return read_bytes(drc);
}

/// The two in-process decoders interleaved within each repetition, taking
/// turns at going first, so that any drift of the machine (frequency, other
/// load) and the state each leaves behind hit them alike; the draco_decoder
/// process apart, afterwards: starting it forks this process, and the
/// copy-on-write faults that follows would fall on whichever decoder ran
/// next.
void measure_speed(Row& r, const std::vector<std::uint8_t>& drc_bytes, const fs::path& drc, const fs::path& out,
                   int repeat) {
  std::vector<double> scm_s, feed_s, meshes_s, copies_s, lib_s, cli_s;
  auto scm = [&]() {
    const ScmDecodeTime t = time_scm_decode(r.scm.bytes, r.all_triangles);
    scm_s.push_back(t.feed + t.meshes);
    feed_s.push_back(t.feed);
    meshes_s.push_back(t.meshes);
    copies_s.push_back(t.feed + t.copies);
  };
  auto library = [&]() {
#if defined(SCM_DRACO_LIB)
    if (!drc_bytes.empty()) lib_s.push_back(time_draco_library(drc_bytes, r.draco_faces));
#endif
  };
  for (int i = 0; i < repeat; ++i) {
    if (i % 2 == 0) scm(), library();
    else library(), scm();
  }
  for (int i = 0; i < repeat && !drc_bytes.empty(); ++i) {
    const double c = time_draco_cli(drc, out);
    if (c >= 0.0) cli_s.push_back(c);
  }
  r.scm_s = median(scm_s);
  r.scm_feed_s = median(feed_s);
  r.scm_meshes_s = median(meshes_s);
  r.scm_copies_s = median(copies_s);
  if (!lib_s.empty()) r.draco_lib_s = median(lib_s);
  if (!cli_s.empty()) r.draco_cli_s = median(cli_s);
}

std::string ratio_cell(double num, double den) {
  if (num < 0.0 || den <= 0.0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", num / den);
  return buf;
}

std::string ns_cell(double seconds, std::size_t triangles) {
  if (seconds < 0.0 || triangles == 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", seconds * 1e9 / static_cast<double>(triangles));
  return buf;
}

std::string ms_cell(double seconds) {
  if (seconds < 0.0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", seconds * 1e3);
  return buf;
}

/// The grid step of N bits over the largest bounding-box extent of `m`
/// (what -qp N and quantization_bits = N both mean).
double grid_step(const scm::TriangleMesh& m, int bits) {
  scm::Vec3 lo = m.points[0], hi = lo;
  for (const scm::Vec3& p : m.points) lo.minimize(p), hi.maximize(p);
  const scm::Vec3 ext = hi - lo;
  return std::max({ext[0], ext[1], ext[2]}) / static_cast<double>((1ll << bits) - 1);
}

/// Remeshes one disk as the command line says; throws scm::Error.
scm::RemeshResult remesh_disk(const scm::TriangleMesh& input, const Args& args) {
  scm::RemeshOptions o;
  if (args.max_error > 0.0) {
    o.refine.adaptive = true;
    o.refine.max_error = args.max_error * scm::bbox_diagonal(input);
  } else {
    o.refine.levels = args.levels;
  }
  return scm::remesh(input, o);
}

/// All rows of one mesh (one per bit count); none if it is missing or fails.
std::vector<Row> measure_mesh(const std::string& path, const Args& args, const fs::path& dir) {
  const std::string name = file_name(path);
  if (!fs::exists(path)) {
    std::printf("SKIPPED: %s not found (the shared corpus is absent)\n\n", path.c_str());
    return {};
  }
  scm::TriangleMesh input;
  scm::RemeshResult result;
  try {
    input = scm::require_disk(scm::read_raw_mesh(path));
    result = remesh_disk(input, args);
  } catch (const scm::Error& e) {
    std::printf("SKIPPED: %s: %s\n\n", path.c_str(), e.what());
    return {};
  }
  const scm::ScmHierarchy& h = result.remesh.hierarchy;
  const scm::TriangleMesh remesh_finest = h.level_mesh(h.finest_level());
  std::unique_ptr<scm::NormalLift> lift;
  if (args.normal_lift) lift = std::make_unique<scm::NormalLift>(input);
  std::fprintf(stderr, "scm_vs_draco: %s: %zu -> %zu triangles, levels 0-%d, remesh %.2f s\n", name.c_str(),
               input.triangles.size(), remesh_finest.triangles.size(), h.finest_level(), result.timings.total);
  // OBJ: shortest round-trip decimals, which Draco's OBJ reader takes as
  // positions only (no normals or texture coordinates to encode).
  const fs::path obj = dir / (name + ".finest.obj");
  scm::write_mesh(obj.string(), remesh_finest);
  const std::size_t connectivity_bytes = draco_encode(obj, dir / (name + ".qp1.drc"), 1).size();
  std::vector<Row> rows;
  for (int bits : args.bits) {
    // What Draco is given: the remesh's finest level, or the one the lifted
    // file decodes to (the same connectivity).
    scm::TriangleMesh finest = remesh_finest;
    if (lift) {
      scm::ScmEncodeOptions o;
      o.quantization_bits = bits;
      o.local_frame = true;
      o.predictor = args.codings[0].predictor;
      o.tangent_shift = args.tangent_shifts[0];
      o.place_new_vertices = lift->placement();
      scm::ScmDecoder d;
      const std::vector<std::uint8_t> bytes = scm::encode_scm(h, o);
      if (d.feed(bytes) != scm::ScmDecoder::Status::Complete) throw scm::Error(scm::ErrorCode::Io, d.error());
      finest = d.hierarchy().level_mesh(d.hierarchy().finest_level());
      scm::write_mesh(obj.string(), finest);
    }
    const fs::path drc = dir / (name + "." + std::to_string(bits) + ".drc");
    const std::vector<std::uint8_t> drc_bytes = draco_encode(obj, drc, bits);
    if (drc_bytes.empty()) std::fprintf(stderr, "scm_vs_draco: %s: draco_encoder failed\n", name.c_str());
    // Draco's decoded mesh against the same reference, on the same grid step.
    double draco_rms = -1.0, draco_max = -1.0;
    const fs::path drc_obj = dir / (name + ".draco.obj");
    if (!drc_bytes.empty() && run_quiet("draco_decoder -i " + quoted(drc) + " -o " + quoted(drc_obj))) {
      const scm::SurfaceDistance sd = surface_error(finest, triangles_of(scm::read_raw_mesh(drc_obj.string())));
      const double step = grid_step(finest, bits);
      draco_rms = sd.rms / step;
      draco_max = sd.hausdorff / step;
      fs::remove(drc_obj);
    }
    for (const Coding& coding : args.codings)
      for (int tangent_shift : coding.local_frame ? args.tangent_shifts : std::vector<int>{0}) {
        Row r;
        r.mesh = name;
        r.bits = bits;
        r.coding = coding;
        r.tangent_shift = tangent_shift;
        r.normal_lift = args.normal_lift;
        r.f_in = input.triangles.size();
        r.draco_surface_rms_steps = draco_rms;
        r.draco_surface_max_steps = draco_max;
        r.scm =
            measure_scm(h, finest, bits, coding, tangent_shift, lift ? lift->placement() : scm::ScmVertexPlacement{});
        r.finest_triangles = finest.triangles.size();
        r.new_vertices_finest = h.levels.back().parent_edge.size();
        r.draco_bytes = drc_bytes.size();
        r.draco_connectivity_bytes = connectivity_bytes;
        // Draco is timed again beside each coding: side by side, not from memory.
        measure_speed(r, drc_bytes, drc, dir / (name + ".decoded.ply"), args.repeat);
        std::fprintf(stderr,
                     "scm_vs_draco: %s -qp %d %s: scm %zu B, draco %zu B; decode scm %.3f ms, draco lib %.3f ms, "
                     "draco CLI %.3f ms\n",
                     name.c_str(), bits, r.coding_name().c_str(), r.scm.bytes.size(), r.draco_bytes, r.scm_s * 1e3,
                     r.draco_lib_s * 1e3, r.draco_cli_s * 1e3);
        rows.push_back(std::move(r));
      }
  }
  fs::remove(obj);
  return rows;
}

void table_size(const std::vector<Row>& rows) {
  std::printf("## Size: .scm against draco_encoder -qp N on the finest level\n\n");
  std::printf(
      "Both on the same remesh and the same grid (2^N - 1 steps over the largest bbox extent). "
      "*finest chunk* is the finest level's LEVL chunk alone (not decodable without the coarser ones); "
      "*finest prefix* is the file up to the end of that chunk, i.e. the whole chain of levels 0..L that "
      "a reader needs for the finest mesh; *total* adds the END chunk. Draco stores the single finest "
      "level. Target: finest prefix / draco <= %.1f. Coding *xyz* (1) rounds each coordinate to Draco's "
      "grid; *frame* (2) rounds along/across the parent edge and along the normal with the same step, so "
      "a coordinate may be off by up to sqrt(3)/2 steps, not 1/2 as Draco's. *max err* is the largest "
      "decoded .scm coordinate error in grid steps.\n\n",
      kSizeTarget);
  std::printf(
      "| mesh | N | coding | F finest | scm finest chunk B | scm finest prefix B | scm total B | draco B | "
      "scm B/F | draco B/F | finest chunk / draco | finest prefix / draco | total / draco | target met | "
      "scm max err (steps) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const double prefix = static_cast<double>(r.scm.prefix_bytes.back());
    const double draco = static_cast<double>(r.draco_bytes);
    const double f = static_cast<double>(r.finest_triangles);
    const std::string met = r.draco_bytes == 0 ? "-" : prefix / draco <= kSizeTarget ? "yes" : "NO";
    std::printf("| %s | %d | %s | %zu | %zu | %zu | %zu | %zu | %.3f | %s | %s | %s | %s | %s | %.3f |\n",
                r.mesh.c_str(), r.bits, r.coding_name().c_str(), r.finest_triangles, r.scm.level_bytes.back(),
                r.scm.prefix_bytes.back(), r.scm.bytes.size(), r.draco_bytes, prefix / f, ratio_cell(draco, f).c_str(),
                ratio_cell(static_cast<double>(r.scm.level_bytes.back()), draco).c_str(),
                ratio_cell(prefix, draco).c_str(), ratio_cell(static_cast<double>(r.scm.bytes.size()), draco).c_str(),
                met.c_str(), r.scm.max_error_steps);
  }
  std::printf("\n");
}

/// What each quantization costs in geometry: vertices moved off the
/// surface, which a tangential step does little of, against Draco's.
void table_geometry(const std::vector<Row>& rows) {
  std::printf("## Geometric error of the decoded finest level\n\n");
  std::printf(
      "The decoded finest level against the unquantized remesh, as surfaces (area-uniform samples and "
      "vertices of both, both directions), in grid steps of N bits; Draco's decoded .drc against the same "
      "reference on the same step. *coord err* is the largest error of a decoded .scm coordinate (a "
      "vertex may slide along the surface by up to this much). *-tN* codings put the tangential frame "
      "residuals on a step 2^N times coarser.\n\n");
  std::printf(
      "| mesh | N | coding | scm coord err max | scm surface RMS | scm surface max | draco surface RMS | "
      "draco surface max | RMS scm / draco | finest chunk / draco | finest prefix / draco |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const double draco = static_cast<double>(r.draco_bytes);
    std::printf("| %s | %d | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %s | %s |\n", r.mesh.c_str(), r.bits,
                r.coding_name().c_str(), r.scm.max_error_steps, r.scm.surface_rms_steps, r.scm.surface_max_steps,
                r.draco_surface_rms_steps, r.draco_surface_max_steps,
                ratio_cell(r.scm.surface_rms_steps, r.draco_surface_rms_steps).c_str(),
                ratio_cell(static_cast<double>(r.scm.level_bytes.back()), draco).c_str(),
                ratio_cell(static_cast<double>(r.scm.prefix_bytes.back()), draco).c_str());
  }
  std::printf("\n");
}

/// Why the finest chunk is the size it is: how large its residuals are and
/// what an ideal order-0 coder of them would take, beside Draco's whole file.
void table_residuals(const std::vector<Row>& rows) {
  std::printf("## The finest level's residuals\n\n");
  std::printf(
      "Per new vertex of the finest level, its three stored coefficients (grid residuals against the "
      "prediction, in x, y, z or in the local frame), read back from the file. *order-0 entropy B*: "
      "their empirical entropy per component, i.e. what an entropy coder taking one coefficient at a "
      "time would need at best (the chunk also holds the mask and a 20-byte header + 4-byte CRC).\n\n");
  std::printf(
      "| mesh | N | coding | new vertices | mean abs coefficient (steps) | order-0 entropy B | finest chunk B | "
      "chunk / entropy | draco B |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const std::size_t new_vertices = r.new_vertices_finest;
    std::printf(
        "| %s | %d | %s | %zu | %.2f | %.0f | %zu | %s | %zu |\n", r.mesh.c_str(), r.bits, r.coding_name().c_str(),
        new_vertices, r.scm.finest_mean_abs_residual, r.scm.finest_entropy_bytes, r.scm.level_bytes.back(),
        ratio_cell(static_cast<double>(r.scm.level_bytes.back()), r.scm.finest_entropy_bytes).c_str(), r.draco_bytes);
  }
  std::printf("\n");
}

/// Whether any coder of these coefficients could meet the size target, and
/// what the target's premise (connectivity is what .scm saves) is worth.
void table_bound(const std::vector<Row>& rows) {
  std::printf("## How small the finest prefix could be\n\n");
  std::printf(
      "*draco connectivity B*: draco_encoder -qp 1 on the same mesh (positions on a 1-step grid cost "
      "next to nothing), an upper bound on what Draco spends on connectivity and header, which is all the "
      ".scm saves by construction. *entropy bound B*: level 0 as stored plus, for every level and "
      "component, the empirical entropy of its stored coefficients given the size of the parent edge's "
      "coefficients: the prefix an ideal entropy coder of these coefficients would write, with no mask, "
      "header, CRC or code table. *normal only*: the same with "
      "the normal coefficients alone, i.e. a normal mesh of the same levels (tangential coefficients all "
      "zero, which a different remesh would be). *tangential share*: of the finest level's entropy.\n\n");
  std::printf(
      "| mesh | N | coding | draco B | draco connectivity B | connectivity / draco | finest prefix B | "
      "entropy bound B | bound / draco | prefix / bound | normal only B | normal only / draco | "
      "tangential share |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const double draco = static_cast<double>(r.draco_bytes), bound = r.scm.prefix_bound_bytes();
    const double prefix = static_cast<double>(r.scm.prefix_bytes.back());
    const bool frame = r.coding.local_frame && !r.scm.level_entropy_bytes.empty();
    std::string normal = "-", normal_ratio = "-", share = "-";
    if (frame) {
      const auto& e = r.scm.level_entropy_bytes.back();
      normal = std::to_string(static_cast<long>(std::lround(r.scm.normal_only_bound_bytes())));
      normal_ratio = ratio_cell(r.scm.normal_only_bound_bytes(), draco);
      share = ratio_cell(e[0] + e[1], e[0] + e[1] + e[2]);
    }
    std::printf("| %s | %d | %s | %zu | %zu | %s | %.0f | %.0f | %s | %s | %s | %s | %s |\n", r.mesh.c_str(), r.bits,
                r.coding_name().c_str(), r.draco_bytes, r.draco_connectivity_bytes,
                ratio_cell(static_cast<double>(r.draco_connectivity_bytes), draco).c_str(), prefix, bound,
                ratio_cell(bound, draco).c_str(), ratio_cell(prefix, bound).c_str(), normal.c_str(),
                normal_ratio.c_str(), share.c_str());
  }
  std::printf("\n");
}

void table_levels(const std::vector<Row>& rows) {
  std::printf("## Size per level of the .scm\n\n");
  std::printf(
      "Level bytes: that level's chunk (level 0: magic + HEAD + BASE). Prefix: the file up to and "
      "including it, what a progressive reader has downloaded to show that level.\n\n");
  std::printf(
      "| mesh | N | coding | level | F of level mesh | level B | prefix B | level B / new F | prefix / draco |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    for (std::size_t l = 0; l < r.scm.level_bytes.size(); ++l) {
      const std::size_t f_prev = l == 0 ? 0 : r.scm.level_triangles[l - 1];
      const double new_f = static_cast<double>(r.scm.level_triangles[l]) - static_cast<double>(f_prev);
      std::printf("| %s | %d | %s | %zu | %zu | %zu | %zu | %s | %s |\n", r.mesh.c_str(), r.bits,
                  r.coding_name().c_str(), l, r.scm.level_triangles[l], r.scm.level_bytes[l], r.scm.prefix_bytes[l],
                  ratio_cell(static_cast<double>(r.scm.level_bytes[l]), new_f).c_str(),
                  ratio_cell(static_cast<double>(r.scm.prefix_bytes[l]), static_cast<double>(r.draco_bytes)).c_str());
    }
  std::printf("\n");
}

void table_speed(const std::vector<Row>& rows, int repeat) {
  std::printf("## Decoding speed: all .scm levels against Draco's finest level\n\n");
  std::printf(
      "Medians of %d runs; scm and draco lib interleaved in one process, taking turns at going first, "
      "draco CLI in a loop of its own (its fork would leave copy-on-write faults to the next decoder). "
      "*scm* = ScmDecoder fed the whole file from memory "
      "+ every level's mesh as the hierarchy holds it (level_view: positions[0, n_l) and the level's "
      "triangles, no copy; level_mesh where a level has no view, i.e. adaptive ones); *with copies* "
      "takes level_mesh (an owning copy) of every level instead. ns/F *all* divides by the triangles of "
      "all level meshes, *finest* "
      "by the finest level's only (the same time). *draco lib* = draco::Decoder::DecodeMeshFromBuffer in "
      "memory, per finest triangle%s. *draco CLI* = wall time of `draco_decoder -i F.drc -o OUT.ply`, "
      "which includes process start-up and writing the PLY: not a decoder figure. Speed-up = draco ns/F "
      "over scm ns/F; target >= %.0f.\n\n",
      repeat,
#if defined(SCM_DRACO_LIB)
      "",
#else
      " (not measured: the build did not find the Draco library)",
#endif
      kSpeedTarget);
  std::printf(
      "| mesh | N | coding | F finest | F all levels | scm ms | scm feed ms | scm level meshes ms | scm ns/F all | scm "
      "ns/F finest | draco lib ms | "
      "draco lib ns/F | draco CLI ms | draco CLI ns/F | speed-up lib / scm all | speed-up lib / scm finest | "
      "target met (lib / scm all) | scm with copies ms | speed-up lib / scm all with copies | "
      "speed-up CLI / scm all |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const double scm_all = r.scm_s * 1e9 / static_cast<double>(r.all_triangles);
    const double scm_finest = r.scm_s * 1e9 / static_cast<double>(r.finest_triangles);
    const double lib = r.draco_lib_s < 0.0 ? -1.0 : r.draco_lib_s * 1e9 / static_cast<double>(r.finest_triangles);
    const double cli = r.draco_cli_s < 0.0 ? -1.0 : r.draco_cli_s * 1e9 / static_cast<double>(r.finest_triangles);
    const std::string met = lib < 0.0 ? "-" : lib / scm_all >= kSpeedTarget ? "yes" : "NO";
    const double copies = r.scm_copies_s * 1e9 / static_cast<double>(r.all_triangles);
    std::printf(
        "| %s | %d | %s | %zu | %zu | %s | %s | %s | %.1f | %.1f | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
        r.mesh.c_str(), r.bits, r.coding_name().c_str(), r.finest_triangles, r.all_triangles, ms_cell(r.scm_s).c_str(),
        ms_cell(r.scm_feed_s).c_str(), ms_cell(r.scm_meshes_s).c_str(), scm_all, scm_finest,
        ms_cell(r.draco_lib_s).c_str(), ns_cell(r.draco_lib_s, r.finest_triangles).c_str(),
        ms_cell(r.draco_cli_s).c_str(), ns_cell(r.draco_cli_s, r.finest_triangles).c_str(),
        ratio_cell(lib, scm_all).c_str(), ratio_cell(lib, scm_finest).c_str(), met.c_str(),
        ms_cell(r.scm_copies_s).c_str(), ratio_cell(lib, copies).c_str(), ratio_cell(cli, scm_all).c_str());
  }
  std::printf("\n");
}

/// Sanity of the comparison: Draco must decode as many faces as the
/// finest level has, or its figures are of another mesh.
void check_face_counts(const std::vector<Row>& rows) {
  for (const Row& r : rows)
    if (r.draco_bytes > 0 && r.draco_lib_s >= 0.0 && r.draco_faces != r.finest_triangles)
      std::printf("WARNING: %s -qp %d: Draco decoded %zu faces, the finest level has %zu\n", r.mesh.c_str(), r.bits,
                  r.draco_faces, r.finest_triangles);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  if (!run_quiet("command -v draco_encoder") || !run_quiet("command -v draco_decoder"))
    std::printf("WARNING: draco_encoder/draco_decoder not on PATH: no Draco figures\n\n");
  const fs::path dir = fs::temp_directory_path() / ("scm_vs_draco." + std::to_string(::getpid()));
  fs::create_directories(dir);
  if (args.max_error > 0.0)
    std::printf("# .scm against Draco (adaptive remesh, E = %g x diagonal)\n\n", args.max_error);
  else std::printf("# .scm against Draco (uniform remesh, %d levels)\n\n", args.levels);
  std::fflush(stdout);
  std::vector<Row> rows;
  for (const std::string& path : args.meshes) {
    try {
      std::vector<Row> r = measure_mesh(path, args, dir);
      rows.insert(rows.end(), std::make_move_iterator(r.begin()), std::make_move_iterator(r.end()));
    } catch (const std::exception& e) {  // one bad mesh must not lose the others' figures
      std::printf("SKIPPED: %s: %s\n\n", path.c_str(), e.what());
    }
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  if (rows.empty()) return 0;
  table_size(rows);
  table_geometry(rows);
  table_residuals(rows);
  table_bound(rows);
  table_levels(rows);
  table_speed(rows, args.repeat);
  check_face_counts(rows);
  return 0;
}
